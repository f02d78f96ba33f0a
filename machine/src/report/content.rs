//! What a report page shows ([`Report`]), built from a problem and a pose.

use super::mesh::{tessellate, FaceMesh};
use lie::SE3;
use localize::Problem;
use tolerance::{FaceZone, Reliability};

/// At most this many points are drawn in the 3-D view.
pub const DISPLAY_POINTS: usize = 30_000;

/// One measured point as the report shows it.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportPoint {
    /// The point in the model frame, g⁻¹y.
    pub position: nalgebra::Vector3<f64>,
    /// The index of its face in the model.
    pub face: usize,
    /// The signed deviation from the exact face (positive: outside the material).
    pub deviation: f64,
}

impl ReportPoint {
    /// A point at `position` (model frame) on face `face` with signed deviation `deviation`.
    pub fn new(position: nalgebra::Vector3<f64>, face: usize, deviation: f64) -> Self {
        Self {
            position,
            face,
            deviation,
        }
    }
}

/// What a report page shows. Build it with [`Report::new`] and the `with_` methods.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Report {
    /// The title of the page.
    pub title: String,
    /// The model's name.
    pub model: String,
    /// The model's length unit.
    pub units: String,
    /// The face ids, in model order.
    pub face_ids: Vec<String>,
    /// The face meshes, in model order.
    pub meshes: Vec<FaceMesh>,
    /// The pose (model → machine).
    pub pose: SE3<f64>,
    /// Every measured point the statistics count.
    pub points: Vec<ReportPoint>,
    /// The points a robust fit left out (outliers): drawn apart (grey) in the 3-D view, counted
    /// in the summary, and kept out of the zones, percentiles, colour scale and histogram.
    pub outliers: Vec<ReportPoint>,
    /// The per-face zones ([`tolerance::tolerance_zones`]).
    pub zones: Vec<FaceZone>,
    /// (algorithm, iterations, status) of the run, when known.
    pub run: Option<(String, usize, String)>,
    /// The reliability bounds, when computed.
    pub reliability: Option<Reliability>,
    /// Why there are no reliability bounds, when there are none.
    pub reliability_note: Option<String>,
    /// Objective histories (label, Σd² per iteration) for the convergence chart.
    pub convergence: Vec<(String, Vec<f64>)>,
    /// The options of the run (name, value), shown as given.
    pub options: Vec<(String, String)>,
    /// GD&T results ([`tolerance::gdt`]), when a specification was evaluated.
    pub gdt: Vec<tolerance::gdt::ControlResult>,
    /// Size checks ([`tolerance::gdt::SizeResult`]), when the specification has any.
    pub sizes: Vec<tolerance::gdt::SizeResult>,
}

impl Report {
    /// The report of `problem`'s points placed by `pose`: deviations on the exact faces (for a
    /// symmetric problem on the untrimmed symmetric faces, as [`tolerance::tolerance_zones`]
    /// takes them), the zones per face, and the meshes.
    pub fn new(title: &str, problem: &Problem, pose: &SE3<f64>) -> tolerance::Result<Self> {
        let zones = tolerance::tolerance_zones(problem, pose)?;
        let evaluated = problem.for_coset_poses()?;
        let (q, feet) = evaluated.feet_at(pose)?;
        let model = problem.model();
        let points: Vec<ReportPoint> = q
            .iter()
            .zip(&feet)
            .zip(problem.faces())
            .map(|((q, f), &face)| ReportPoint {
                position: *q,
                face,
                deviation: f.signed_distance,
            })
            .collect();
        let size = model.size();
        let meshes = model
            .faces()
            .iter()
            .enumerate()
            .map(|(i, face)| {
                let uv: Vec<(f64, f64)> = feet
                    .iter()
                    .zip(problem.faces())
                    .filter(|(_, &f)| f == i)
                    .map(|(f, _)| (f.u, f.v))
                    .collect();
                tessellate(face, &uv, size)
            })
            .collect();
        Ok(Self {
            title: title.to_string(),
            model: model.name().to_string(),
            units: model.units().to_string(),
            face_ids: model.faces().iter().map(|f| f.id().to_string()).collect(),
            meshes,
            pose: *pose,
            points,
            outliers: Vec::new(),
            zones,
            run: None,
            reliability: None,
            reliability_note: None,
            convergence: Vec::new(),
            options: Vec::new(),
            gdt: Vec::new(),
            sizes: Vec::new(),
        })
    }

    /// Sets the algorithm, its iterations and its status.
    pub fn with_run(mut self, algorithm: &str, iterations: usize, status: &str) -> Self {
        self.run = Some((algorithm.into(), iterations, status.into()));
        self
    }

    /// Sets the reliability bounds.
    pub fn with_reliability(mut self, reliability: Reliability) -> Self {
        self.reliability = Some(reliability);
        self
    }

    /// Says why there are no reliability bounds.
    pub fn with_reliability_note(mut self, note: &str) -> Self {
        self.reliability_note = Some(note.into());
        self
    }

    /// Adds an objective history to the convergence chart.
    pub fn with_convergence(mut self, label: &str, history: &[f64]) -> Self {
        self.convergence.push((label.into(), history.to_vec()));
        self
    }

    /// Adds the results of a GD&T specification (a table, and the verdict fails when one
    /// control fails).
    pub fn with_gdt(mut self, controls: &[tolerance::gdt::ControlResult]) -> Self {
        self.gdt = controls.to_vec();
        self
    }

    /// Sets the size checks (shown under the GD&T controls, and judged in the verdict).
    pub fn with_sizes(mut self, sizes: &[tolerance::gdt::SizeResult]) -> Self {
        self.sizes = sizes.to_vec();
        self
    }

    /// Sets the points a robust fit left out, shown apart ([`Report::outliers`]).
    pub fn with_outliers(mut self, outliers: Vec<ReportPoint>) -> Self {
        self.outliers = outliers;
        self
    }

    /// The 5th percentile, the median and the 95th percentile of the signed deviations of the
    /// points of face `face` (model index), by nearest rank; None without points there.
    pub fn percentiles(&self, face: usize) -> Option<[f64; 3]> {
        let d: Vec<f64> = self
            .points
            .iter()
            .filter(|p| p.face == face)
            .map(|p| p.deviation)
            .collect();
        if d.is_empty() {
            return None;
        }
        let q = |p| localize::weighting::percentile(&d, p);
        Some([q(0.05), q(0.5), q(0.95)])
    }

    /// Adds an option of the run.
    pub fn with_option(mut self, name: &str, value: &str) -> Self {
        self.options.push((name.into(), value.into()));
        self
    }

    /// The smallest and largest deviation over every point (0, 0 without points).
    pub fn deviation_range(&self) -> (f64, f64) {
        if self.points.is_empty() {
            return (0.0, 0.0);
        }
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.deviation), b.max(p.deviation))
            })
    }

    /// The indices of the displayed points: all up to [`DISPLAY_POINTS`], else every k-th and
    /// the two extremes.
    pub fn displayed(&self) -> Vec<usize> {
        let n = self.points.len();
        if n <= DISPLAY_POINTS {
            return (0..n).collect();
        }
        let k = n.div_ceil(DISPLAY_POINTS - 2);
        let mut keep: Vec<usize> = (0..n).step_by(k).collect();
        let by = |a: &usize, b: &usize| {
            self.points[*a]
                .deviation
                .total_cmp(&self.points[*b].deviation)
        };
        if let (Some(lo), Some(hi)) = ((0..n).min_by(by), (0..n).max_by(by)) {
            keep.extend([lo, hi]);
        }
        keep.sort_unstable();
        keep.dedup();
        keep
    }

    /// The tightest profile tolerance of the measured faces, if any has one.
    pub fn tightest_tolerance(&self) -> Option<f64> {
        self.zones
            .iter()
            .filter_map(|z| z.tolerance)
            .min_by(f64::total_cmp)
    }
}

/// The verdict: Some(true) when every toleranced face is within its tolerance and every GD&T
/// control and size check passes, Some(false) when one does not, None with nothing to judge.
pub fn verdict(
    zones: &[FaceZone],
    gdt: &[tolerance::gdt::ControlResult],
    sizes: &[tolerance::gdt::SizeResult],
) -> Option<bool> {
    let judged: Vec<bool> = zones
        .iter()
        .filter_map(|z| z.within_tolerance)
        .chain(gdt.iter().map(|c| c.pass))
        .chain(sizes.iter().map(|z| z.pass))
        .collect();
    (!judged.is_empty()).then(|| judged.iter().all(|&b| b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::*;
    use lie::random::Rng;
    use localize::Measurement;
    use nalgebra::Vector3;
    use surfaces::Model;

    fn bracket(n: usize) -> Report {
        let model = Model::catalog("bracket").unwrap();
        let m =
            localize::simulate::sample(&model, &SE3::identity(), n, &mut Rng::new(3), 0.0, 0.01);
        let problem = Problem::new(model, &m).unwrap();
        Report::new("t", &problem, &SE3::identity()).unwrap()
    }

    #[test]
    fn trimmed_faces_mesh_their_trim_boxes_on_the_exact_surface() {
        let r = bracket(50);
        let model = Model::catalog("bracket").unwrap();
        for (face, mesh) in model.faces().iter().zip(&r.meshes) {
            let (u, v) = face.trim().expect("the bracket's faces are trimmed");
            // The grid's corners are the trim box's corners, every vertex lies on the surface.
            let n = mesh.vertices.len() / 3;
            assert_eq!(n, 33 * 33);
            let at = |k: usize| {
                Vector3::new(
                    mesh.vertices[3 * k],
                    mesh.vertices[3 * k + 1],
                    mesh.vertices[3 * k + 2],
                )
            };
            assert!((at(0) - face.point(u.min, v.min)).norm() < 1e-12);
            assert!((at(n - 1) - face.point(u.max, v.max)).norm() < 1e-12);
            assert_eq!(mesh.triangles.len(), 3 * 2 * 32 * 32, "{}", face.id());
            assert!(mesh.triangles.iter().all(|&k| (k as usize) < n));
        }
    }

    #[test]
    fn unbounded_faces_are_clipped_to_their_points() {
        // An untrimmed plane z = 0 with points over [10, 30] × [−5, 5].
        let model = Model::from_json_str(
            r#"{"name": "p", "units": "mm", "faces": [{"id": "z", "surface": {"type": "plane",
            "origin": [0, 0, 0], "normal": [0, 0, 1], "x_axis": [1, 0, 0]}}]}"#,
        )
        .unwrap();
        let m: Vec<Measurement> = [(10.0, -5.0), (30.0, 5.0), (20.0, 0.0), (15.0, 2.0)]
            .iter()
            .map(|&(x, y)| Measurement::new(Vector3::new(x, y, 0.1), "z"))
            .collect();
        let problem = Problem::new(model, &m).unwrap();
        let r = Report::new("t", &problem, &SE3::identity()).unwrap();
        let v = &r.meshes[0].vertices;
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for p in v.chunks(3) {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        // The points' range widened by a fifth on each side (at least 5% of the model's size).
        assert!(lo[0] <= 10.0 && hi[0] >= 30.0 && lo[1] <= -5.0 && hi[1] >= 5.0);
        assert!(hi[0] - lo[0] < 3.0 * 20.0 && hi[1] - lo[1] < 3.0 * 10.0 + 1.0);
        assert!(lo[2] == 0.0 && hi[2] == 0.0);
        assert!(r.points.iter().all(|p| (p.deviation - 0.1).abs() < 1e-12));
    }

    #[test]
    fn the_display_keeps_at_most_its_budget_and_both_extremes() {
        let mut r = bracket(10);
        let n = 3 * DISPLAY_POINTS + 7;
        r.points = (0..n)
            .map(|i| ReportPoint {
                position: Vector3::zeros(),
                face: 0,
                deviation: ((i * 7919) % n) as f64,
            })
            .collect();
        let shown = r.displayed();
        assert!(shown.len() <= DISPLAY_POINTS);
        assert!(shown.windows(2).all(|w| w[0] < w[1]));
        let (lo, hi) = r.deviation_range();
        assert!(shown.iter().any(|&i| r.points[i].deviation == lo));
        assert!(shown.iter().any(|&i| r.points[i].deviation == hi));
        assert_eq!((lo, hi), (0.0, (n - 1) as f64));
    }

    #[test]
    fn the_histogram_counts_every_point_and_the_data_island_is_inert() {
        let r = bracket(500);
        let (edge, w, counts) = histogram_bins(&r).unwrap();
        assert_eq!(counts.iter().sum::<usize>(), 500);
        let (lo, hi) = r.deviation_range();
        assert!(edge <= lo && edge + w * counts.len() as f64 >= hi);
        assert!((10..=60).contains(&counts.len()), "{} bins", counts.len());
        // Each bin holds exactly the points in [edge + k w, edge + (k + 1) w).
        for (k, &c) in counts.iter().enumerate() {
            let (a, b) = (edge + k as f64 * w, edge + (k + 1) as f64 * w);
            let inside = r
                .points
                .iter()
                .filter(|p| {
                    p.deviation >= a - 1e-15 && (p.deviation < b - 1e-15 || k + 1 == counts.len())
                })
                .count();
            assert_eq!(inside, c, "bin {k}");
        }
        assert_eq!(
            histogram(&r).unwrap().matches("<rect x=").count(),
            counts.len() + 1,
            "a bar per bin and the frame"
        );
        let json = data_json(&r);
        assert!(!json.contains('<') && !json.contains('>') && !json.contains('&'));
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["points_total"], 500);
        assert_eq!(v["faces"].as_array().unwrap().len(), r.face_ids.len());
    }
}
