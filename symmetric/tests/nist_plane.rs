//! NIST ATS least-squares plane conformance (ISO 10360-6 style): symmetric localization of one
//! plane face (G0 = SE(2), 𝓜0 = {v_n, ω_t1, ω_t2}) is the least-squares plane fit. Every data set
//! in `tests/fixtures/nist-plane` must give the reference normal within 1e-9 rad and the
//! reference offset within 1e-9 mm.

use lie::SE3;
use localize::{Measurement, Problem, Status};
use nalgebra::Vector3;
use std::path::Path;
use surfaces::analytic::Plane;
use surfaces::{AnySurface, Face, Model};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect()
}

fn data_set(path: &Path) -> Vec<Vector3<f64>> {
    let v = numbers(&std::fs::read_to_string(path).unwrap());
    let n = v[0] as usize;
    assert_eq!(v.len(), 1 + 3 * n, "{}", path.display());
    (0..n)
        .map(|i| Vector3::new(v[1 + 3 * i], v[2 + 3 * i], v[3 + 3 * i]))
        .collect()
}

#[test]
fn symmetric_localization_of_a_plane_is_the_reference_least_squares_fit() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nist-plane");
    let mut checked = 0;
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "ds").then_some(p)
        })
        .collect();
    names.sort();
    for ds in names {
        let points = data_set(&ds);
        let fit = numbers(&std::fs::read_to_string(ds.with_extension("fit")).unwrap());
        let c_ref = Vector3::new(fit[0], fit[1], fit[2]);
        let n_ref = Vector3::new(fit[3], fit[4], fit[5]);
        let model = Model::new(
            "plane",
            "mm",
            vec![Face::new("p", AnySurface::Plane(Plane), SE3::identity())],
        )
        .unwrap();
        let m: Vec<Measurement> = points.iter().map(|p| Measurement::new(*p, "p")).collect();
        let problem = Problem::new(model, &m).unwrap();
        for alg in [Algorithm::Sfsl, Algorithm::Fsl] {
            let r = symmetric_localize(
                &problem,
                alg,
                &problem.initial_pose(),
                &SymmetricOptions::default(),
                None,
            )
            .unwrap();
            assert!(
                matches!(r.run.status, Status::Converged { .. }),
                "{}",
                ds.display()
            );
            // The fitted plane in the machine frame: normal R e_z through p.
            let g = r.representative;
            let n = g.rotation().matrix().column(2).into_owned();
            let n = if n.dot(&n_ref) < 0.0 { -n } else { n };
            let angle = n.cross(&n_ref).norm().atan2(n.dot(&n_ref));
            let offset_error = n.dot(&(c_ref - g.translation()));
            assert!(
                angle < 1e-9,
                "{} {alg:?}: normal off by {angle:e} rad",
                ds.display()
            );
            assert!(
                offset_error.abs() < 1e-9,
                "{} {alg:?}: offset off by {offset_error:e} mm",
                ds.display()
            );
            eprintln!(
                "{} {alg:?}: {} points, {} iterations, normal {angle:.1e} rad, offset {:.1e} mm",
                ds.file_name().unwrap().to_string_lossy(),
                points.len(),
                r.run.iterations,
                offset_error.abs()
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 4, "every data set present");
}
