//! The measurement problem: points y_i measured in the machine frame, each on a known home face
//! of the CAD model, with optional weights (thesis §2.3, Problem 2.3.1).

use crate::error::{Error, Result};
use homing::ModelHoming;
use lie::{Subalgebra, SE3};
use nalgebra::Vector3;
use surfaces::Model;

/// The largest weight of a measurement, and the largest ratio of two weights of one problem
/// (weights are relative: beyond this the lighter points fall below the rounding of the
/// normal equations, whose condition grows with the ratio).
pub const MAX_WEIGHT: f64 = 1e12;

/// One measured point.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Measurement {
    /// y_i, machine frame.
    pub point: Vector3<f64>,
    /// The id of its home face.
    pub face: String,
    /// Its weight (> 0; 1 by default).
    pub weight: f64,
    /// The signed distance at which the point lies outside its face when measured exactly
    /// (default 0): the stylus radius r for a probed stylus center, so that the point is fitted
    /// to the face offset by r along its outward normal (target x + r n, residual d − r).
    pub offset: f64,
}

impl Measurement {
    /// A measurement of weight 1.
    pub fn new(point: Vector3<f64>, face: impl Into<String>) -> Self {
        Self {
            point,
            face: face.into(),
            weight: 1.0,
            offset: 0.0,
        }
    }

    /// The same measurement at `offset` outside its face (a stylus center of radius `offset`).
    pub fn with_offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }

    /// The same measurement with weight `weight` (validated by [`Problem::new`]).
    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }
}

/// A validated localization problem: the model with its foot-point solvers and the points.
#[derive(Debug, Clone)]
pub struct Problem {
    model: Model,
    homing: ModelHoming,
    points: Vec<Vector3<f64>>,
    faces: Vec<usize>,
    weights: Vec<f64>,
    offsets: Vec<f64>,
    length_scale: f64,
    symmetry: Subalgebra<f64>,
    /// The points that name no face (a scan): the executor's correspondence stage assigns
    /// each its nearest face at every pose; `faces` holds their last assignment.
    unlabelled: Vec<usize>,
}

impl Problem {
    /// Validates the measurements against the model (finite coordinates, positive weights, known
    /// faces, at least as many points as the motions the measured faces can determine, and at
    /// least three) and prepares the foot-point solvers. A measurement with an empty `face` is
    /// unlabelled (a scanned point): the executor assigns it the nearest face of the model at
    /// every iteration, and the motions it must determine are those of the whole model.
    pub fn new(model: Model, measurements: &[Measurement]) -> Result<Self> {
        Self::build(model, measurements, None, None)
    }

    /// A problem on `model` whose foot-point solvers are already built (`homing` must be
    /// `ModelHoming::new(&model)` or a clone of it): for pipelines that make many problems of one
    /// model.
    pub fn with_homing(
        model: Model,
        homing: ModelHoming,
        measurements: &[Measurement],
    ) -> Result<Self> {
        if homing.len() != model.faces().len() {
            return Err(Error::Mismatch {
                what: "foot-point solvers (of another model)",
                got: homing.len(),
                expected: format!("a model of {} faces", model.faces().len()),
            });
        }
        Self::build(model, measurements, Some(homing), None)
    }

    /// A problem with other measurements on the same model, validated as by [`Problem::new`],
    /// reusing this problem's foot-point solvers (their seeds and search trees are built once
    /// per model, which dominates setting up a small problem) and its length scale.
    pub fn with_measurements(&self, measurements: &[Measurement]) -> Result<Self> {
        Self::build(
            self.model.clone(),
            measurements,
            Some(self.homing.clone()),
            Some(self.length_scale),
        )
    }

    fn build(
        model: Model,
        measurements: &[Measurement],
        homing: Option<ModelHoming>,
        length_scale: Option<f64>,
    ) -> Result<Self> {
        let mut faces = Vec::with_capacity(measurements.len());
        let mut unlabelled = Vec::new();
        for (i, m) in measurements.iter().enumerate() {
            if !m.point.iter().all(|x| x.is_finite()) {
                return Err(Error::NonFinite {
                    index: i,
                    what: "coordinate",
                });
            }
            if !m.weight.is_finite() {
                return Err(Error::NonFinite {
                    index: i,
                    what: "weight",
                });
            }
            if !m.offset.is_finite() {
                return Err(Error::NonFinite {
                    index: i,
                    what: "offset",
                });
            }
            if !(m.weight > 0.0 && m.weight <= MAX_WEIGHT) {
                return Err(Error::BadWeight {
                    index: i,
                    weight: m.weight,
                });
            }
            if m.face.is_empty() {
                unlabelled.push(i);
                faces.push(0);
            } else {
                faces.push(face_of(&model, i, &m.face)?);
            }
        }
        let by_weight =
            |a: &usize, b: &usize| measurements[*a].weight.total_cmp(&measurements[*b].weight);
        if let (Some(heavy), Some(light)) = (
            (0..measurements.len()).max_by(by_weight),
            (0..measurements.len()).min_by(by_weight),
        ) {
            let (hw, lw) = (measurements[heavy].weight, measurements[light].weight);
            if hw > MAX_WEIGHT * lw {
                return Err(Error::WeightRatio {
                    heavy,
                    heavy_weight: hw,
                    light,
                    light_weight: lw,
                });
            }
        }
        if model.faces().is_empty() {
            return Err(Error::Model(Box::new(surfaces::Error::Model(
                "the model has no faces".into(),
            ))));
        }
        let length_scale = length_scale.unwrap_or_else(|| model.size()).max(1e-9);
        // Each point fixes at most one motion (its normal distance): at least as many points as
        // the motions the measured faces can determine, 6 − dim G0, and at least three. The
        // faces unlabelled points may land on: all of them.
        let measured: Vec<usize> = if unlabelled.is_empty() {
            faces.clone()
        } else {
            let mut f: Vec<usize> = (0..model.faces().len()).collect();
            f.extend(&faces);
            f
        };
        let symmetry = measured_symmetry(&model, &measured, length_scale).map_err(Error::Metric)?;
        let needed = (6 - symmetry.dim()).max(3);
        if measurements.len() < needed {
            return Err(Error::TooFewPoints {
                got: measurements.len(),
                needed,
            });
        }
        let homing = homing.unwrap_or_else(|| ModelHoming::new(&model));
        Ok(Self {
            points: measurements.iter().map(|m| m.point).collect(),
            weights: measurements.iter().map(|m| m.weight).collect(),
            offsets: measurements.iter().map(|m| m.offset).collect(),
            faces,
            homing,
            model,
            length_scale,
            symmetry,
            unlabelled,
        })
    }

    /// The same points with face `faces[i]` for point i, and, with `factors`, only the points
    /// of factor > 1e-12, their weights multiplied by it (the re-assigned and re-weighted
    /// problems of unlabelled and robust fits: no re-validation of the points, no face names).
    pub(crate) fn reassigned(&self, faces: &[usize], factors: Option<&[f64]>) -> Result<Self> {
        let n = self.points.len();
        if faces.len() != n || factors.is_some_and(|w| w.len() != n) {
            return Err(Error::Mismatch {
                what: "faces of a re-assignment",
                got: faces.len(),
                expected: format!("{n} points"),
            });
        }
        let keep = |i: usize| factors.is_none_or(|w| w[i] > 1e-12);
        let kept = (0..n).filter(|&i| keep(i)).count();
        let (mut points, mut kept_faces, mut weights, mut offsets) = (
            Vec::with_capacity(kept),
            Vec::with_capacity(kept),
            Vec::with_capacity(kept),
            Vec::with_capacity(kept),
        );
        for i in (0..n).filter(|&i| keep(i)) {
            points.push(self.points[i]);
            kept_faces.push(faces[i]);
            weights.push(self.weights[i] * factors.map_or(1.0, |w| w[i]));
            offsets.push(self.offsets[i]);
        }
        let symmetry = measured_symmetry(&self.model, &kept_faces, self.length_scale)
            .map_err(Error::Metric)?;
        let needed = (6 - symmetry.dim()).max(3);
        if kept < needed {
            return Err(Error::TooFewPoints { got: kept, needed });
        }
        Ok(Self {
            model: self.model.clone(),
            homing: self.homing.clone(),
            points,
            faces: kept_faces,
            weights,
            offsets,
            length_scale: self.length_scale,
            symmetry,
            unlabelled: Vec::new(),
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The foot-point solvers.
    pub fn homing(&self) -> &ModelHoming {
        &self.homing
    }
    /// The measured points y_i (machine frame).
    pub fn points(&self) -> &[Vector3<f64>] {
        &self.points
    }
    /// The face index of each point (for an unlabelled point, a placeholder until the
    /// executor assigns it).
    pub fn faces(&self) -> &[usize] {
        &self.faces
    }
    /// The indices of the points that name no face (the executor assigns them their nearest).
    pub fn unlabelled(&self) -> &[usize] {
        &self.unlabelled
    }
    /// The same points labelled with the faces `faces` (one per point, e.g. the assignment
    /// of a finished run), and with `factors` only the points of factor > 1e-12, their weights
    /// multiplied by it: the problem a result's bounds and zones are formed on.
    pub fn labelled_as(&self, faces: &[usize], factors: Option<&[f64]>) -> Result<Self> {
        self.reassigned(faces, factors)
    }
    /// The weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// The offsets (stylus radii; 0 for surface points).
    pub fn offsets(&self) -> &[f64] {
        &self.offsets
    }
    /// The characteristic length L (the model size): rotations count as L·θ in step sizes and
    /// rank decisions.
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }
    /// 𝒢0: the motions that leave every measured face on itself, the intersection of their
    /// symmetry subalgebras in the model frame (thesis §4.2, Fig. 4.1). {0} when the measured
    /// faces fix the pose; the points cannot determine these motions whatever their number.
    pub fn symmetry(&self) -> &Subalgebra<f64> {
        &self.symmetry
    }
    /// The measurements back (point, face id, weight), in input order (an unlabelled point
    /// with an empty face).
    pub fn measurements(&self) -> Vec<Measurement> {
        let mut unlabelled = vec![false; self.points.len()];
        for &i in &self.unlabelled {
            unlabelled[i] = true;
        }
        self.points
            .iter()
            .zip(&self.faces)
            .zip(&self.weights)
            .zip(&self.offsets)
            .enumerate()
            .map(|(i, (((p, f), w), o))| Measurement {
                point: *p,
                face: if unlabelled[i] {
                    String::new()
                } else {
                    self.model.faces()[*f].id().to_string()
                },
                weight: *w,
                offset: *o,
            })
            .collect()
    }

    /// The foot points of the model-frame points `q` (one per measurement) on their faces,
    /// warm-started from `warm` (may be empty), as the localization uses them:
    /// - the normal is the gradient of the signed distance: the face's outward normal where the
    ///   foot lies inside the face, and beyond an edge or a corner the unit vector from the
    ///   boundary point toward q (signed like the distance), since there the nearest point
    ///   slides along the boundary and the face's normal says nothing about how d changes;
    /// - on the faces offset by the measurements' offsets o (stylus radii): the point is
    ///   x + o n and the signed distance d − o (parameters and location those of the face's own
    ///   foot point x).
    pub fn foot_points(
        &self,
        q: &[Vector3<f64>],
        warm: &[Option<(f64, f64)>],
    ) -> Result<Vec<homing::FootPoint>> {
        let mut feet = self.homing.foot_points(q, &self.faces, warm)?;
        self.as_localized(&mut feet, q);
        Ok(feet)
    }

    /// Foot points as the localization uses them (see [`Problem::foot_points`]): normals the
    /// gradients of the signed distances, the offsets applied.
    pub(crate) fn as_localized(&self, feet: &mut [homing::FootPoint], q: &[Vector3<f64>]) {
        for ((f, o), qi) in feet.iter_mut().zip(&self.offsets).zip(q) {
            f.normal = distance_gradient(f, qi, self.length_scale);
            if *o != 0.0 {
                f.point += f.normal * *o;
                f.signed_distance -= *o;
            }
        }
    }

    /// The points in the model frame, g⁻¹y_i, and their foot points on their faces at `pose`
    /// (an unlabelled point's on its nearest face).
    pub fn feet_at(&self, pose: &SE3<f64>) -> Result<(Vec<Vector3<f64>>, Vec<homing::FootPoint>)> {
        let q: Vec<Vector3<f64>> = self
            .points
            .iter()
            .map(|y| pose.inverse_act_point(y))
            .collect();
        let (_, feet) = self.assigned_feet(&q, None, &[])?;
        Ok((q, feet))
    }

    /// The face of every point (an unlabelled point's nearest, tried first on its face in
    /// `previous`) and its foot point, for the model-frame points `q`, warm-started from
    /// `warm` (may be empty; labelled points only): one pass over the points.
    pub fn assigned_feet(
        &self,
        q: &[Vector3<f64>],
        previous: Option<&[usize]>,
        warm: &[Option<(f64, f64)>],
    ) -> Result<(Vec<usize>, Vec<homing::FootPoint>)> {
        if self.unlabelled.is_empty() {
            return Ok((self.faces.clone(), self.foot_points(q, warm)?));
        }
        if q.len() != self.points.len() {
            return Err(Error::Mismatch {
                what: "model-frame points",
                got: q.len(),
                expected: format!("{} points", self.points.len()),
            });
        }
        let mut faces = self.faces.clone();
        let unl = &self.unlabelled;
        let lab: Vec<usize> = {
            let mut is_unl = vec![false; q.len()];
            for &i in unl {
                is_unl[i] = true;
            }
            (0..q.len()).filter(|&i| !is_unl[i]).collect()
        };
        let qu: Vec<Vector3<f64>> = unl.iter().map(|&i| q[i]).collect();
        let hints: Option<Vec<usize>> = previous.map(|p| unl.iter().map(|&i| p[i]).collect());
        let near = self.homing.nearest_faces_hinted(&qu, hints.as_deref())?;
        let mut feet: Vec<Option<homing::FootPoint>> = vec![None; q.len()];
        for (k, &i) in unl.iter().enumerate() {
            faces[i] = near[k].0;
            feet[i] = Some(near[k].1);
        }
        if !lab.is_empty() {
            let ql: Vec<Vector3<f64>> = lab.iter().map(|&i| q[i]).collect();
            let fl: Vec<usize> = lab.iter().map(|&i| self.faces[i]).collect();
            let wl: Vec<Option<(f64, f64)>> = if warm.is_empty() {
                Vec::new()
            } else {
                lab.iter()
                    .map(|&i| warm.get(i).copied().flatten())
                    .collect()
            };
            for (f, &i) in self
                .homing
                .foot_points(&ql, &fl, &wl)?
                .into_iter()
                .zip(&lab)
            {
                feet[i] = Some(f);
            }
        }
        let mut feet: Vec<homing::FootPoint> = feet
            .into_iter()
            .collect::<Option<_>>()
            .ok_or(Error::Internal("a point without a foot point"))?;
        self.as_localized(&mut feet, q);
        Ok((faces, feet))
    }

    /// The same problem with the trims removed from its symmetric faces
    /// ([`Model::with_symmetric_faces_untrimmed`]): the form symmetric localization, and
    /// anything that evaluates a coset representative (arbitrary along G0), needs.
    pub fn with_symmetric_faces_untrimmed(&self) -> Result<Self> {
        self.with_model(self.model.with_symmetric_faces_untrimmed(self.length_scale))
    }

    /// This problem where its pose may be a coset representative (G0 ≠ {I}): then the same
    /// problem on the untrimmed symmetric faces, for the representative is arbitrary along G0
    /// and a trim box would measure the distance to a patch's edge; otherwise this problem.
    pub fn for_coset_poses(&self) -> Result<std::borrow::Cow<'_, Self>> {
        Ok(if self.symmetry.dim() > 0 {
            std::borrow::Cow::Owned(self.with_symmetric_faces_untrimmed()?)
        } else {
            std::borrow::Cow::Borrowed(self)
        })
    }

    /// The same measurements against another model with the same face ids (e.g. the model with
    /// its symmetric faces untrimmed), keeping this problem's length scale L: an untrimmed plane
    /// has no size of its own, and L decides step sizes, rank tests and divergence.
    pub fn with_model(&self, model: Model) -> Result<Self> {
        Self::build(model, &self.measurements(), None, Some(self.length_scale))
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// True when there are no points (never, for a validated problem).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The spread of the points: their weighted root-mean-square distance from their centroid
    /// (pose-invariant). It scales the default objective floor where it is smaller than L, as
    /// on an unbounded surface probed over a small region.
    pub fn spread(&self) -> f64 {
        let c = self.centroid();
        let w: f64 = self.weights.iter().sum();
        let s: f64 = self
            .points
            .iter()
            .zip(&self.weights)
            .map(|(p, wi)| wi * (p - c).norm_squared())
            .sum();
        (s / w).sqrt()
    }

    /// The weighted centroid of the measured points.
    pub fn centroid(&self) -> Vector3<f64> {
        let w: f64 = self.weights.iter().sum();
        self.points
            .iter()
            .zip(&self.weights)
            .fold(Vector3::zeros(), |a, (p, wi)| a + p * *wi)
            / w
    }

    /// The default initial pose (thesis Remark 2(i)): R0 = I, with the centroid of the points
    /// matched to the weighted centroid of the centers of their home faces.
    pub fn initial_pose(&self) -> SE3<f64> {
        let w: f64 = self.weights.iter().sum();
        let centers: Vec<Vector3<f64>> = self.model.faces().iter().map(face_center).collect();
        let xbar = self
            .faces
            .iter()
            .zip(&self.weights)
            .fold(Vector3::zeros(), |a, (f, wi)| a + centers[*f] * *wi)
            / w;
        SE3::from_translation(self.centroid() - xbar)
    }
}

/// The index of face `face` of `model`, or the error naming measurement `index` and the faces
/// there are.
pub(crate) fn face_of(model: &Model, index: usize, face: &str) -> Result<usize> {
    model.face_index(face).ok_or_else(|| Error::UnknownFace {
        index,
        face: face.to_string(),
        available: model
            .faces()
            .iter()
            .map(|f| f.id())
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// The gradient of the signed distance of `q` to its face at the foot point `f`: the face's
/// outward normal where the foot lies inside the face; beyond an edge or a corner the unit
/// vector from the boundary point toward q, signed like the distance (there the nearest point
/// slides along the boundary, and the contact normal of a probe touching the edge is this
/// direction, not the face's normal). `length_scale` sets what counts as q on the face.
pub fn distance_gradient(
    f: &homing::FootPoint,
    q: &Vector3<f64>,
    length_scale: f64,
) -> Vector3<f64> {
    if f.location != homing::Location::Interior && f.signed_distance.abs() > 1e-12 * length_scale {
        (q - f.point) / f.signed_distance
    } else {
        f.normal
    }
}

/// The point at the middle of a face's parameter box (the origin of unbounded directions).
pub(crate) fn face_center(f: &surfaces::Face) -> Vector3<f64> {
    let d = f.domain();
    f.point(d.u.middle(), d.v.middle())
}

/// 𝒢0 of the faces with the given indices: the intersection of their symmetry subalgebras
/// (model frame, metric length `length_scale`). A face whose symmetry cannot be formed counts as
/// having none, and so does an empty list. Errors only for a length scale that is not a positive
/// number.
pub fn measured_symmetry(
    model: &Model,
    faces: &[usize],
    length_scale: f64,
) -> lie::Result<Subalgebra<f64>> {
    let trivial = Subalgebra::trivial(length_scale)?;
    // The distinct faces in model order (a mask: the lists run to millions of points).
    let n = model.faces().len();
    if faces.iter().any(|&f| f >= n) {
        return Ok(trivial);
    }
    let mut seen = vec![false; n];
    for &f in faces {
        seen[f] = true;
    }
    let used: Vec<usize> = (0..n).filter(|&f| seen[f]).collect();
    let mut g0: Option<Subalgebra<f64>> = None;
    for &f in &used {
        let Some(s) = model
            .faces()
            .get(f)
            .and_then(|face| face.symmetry(length_scale).ok())
        else {
            return Ok(trivial);
        };
        g0 = Some(match g0 {
            None => s,
            Some(a) => match a.intersection(&s) {
                Ok(i) => i,
                Err(_) => return Ok(trivial),
            },
        });
    }
    Ok(g0.unwrap_or(trivial))
}
