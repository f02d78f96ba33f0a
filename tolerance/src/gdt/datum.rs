//! Datum simulators and the datum reference frame.
//!
//! The datums are fitted in order of precedence, each over the motions the datums before it
//! left free: a primary plane fixes its normal (2 rotations) and its offset; a secondary plane,
//! constrained perpendicular to the primary, fixes the rotation about the primary's normal and
//! its own offset; a tertiary plane, perpendicular to both, only its offset; a cylinder axis
//! constrained parallel to a primary plane's normal fixes the two translations across it; a
//! sphere its centre. In the language of thesis Fig. 4.1: datum k removes the motions of the
//! frame left free by datums 1…k−1 that are not in the symmetry subgroup G0 of its simulator.
//!
//! The simulated datum geometry is found in the coordinates of an approximate pose (a
//! least-squares localization of all the points), where each simulator is near its nominal, and
//! the frame maps the nominal datum geometry of the model onto it: the rotation from the
//! direction pairs (the primary's exactly, the next independent one as closely as it allows),
//! the translation from the datums' offset equations taken in order, each keeping the ones
//! before it.

use super::nominal::Nominal;
use super::spec::DatumMethod;
use crate::elements::{fit, ElementFit, ElementKind, FitMethod};
use crate::error::ElementError;
use crate::error::{Error, Result};
use envelope::lp::Subproblem;
use envelope::trust::{minimize, Step, TrustModel, TrustOptions};
use localize::Status;
use nalgebra::{DVector, Vector2, Vector3};

/// A simulated datum in the approximate frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Simulated {
    /// A plane: point and outward normal.
    Plane {
        /// A point of it.
        point: Vector3<f64>,
        /// The outward unit normal.
        normal: Vector3<f64>,
    },
    /// An axis: point and direction, with the mating size (diameter).
    Axis {
        /// A point of it.
        point: Vector3<f64>,
        /// The unit direction.
        direction: Vector3<f64>,
        /// The diameter of the simulator (the mating envelope's).
        size: f64,
    },
    /// A centre point, with the mating size (diameter).
    Point {
        /// The centre.
        center: Vector3<f64>,
        /// The diameter.
        size: f64,
    },
}

/// An orthonormal basis (t₁, t₂) of n⊥.
use lie::subalgebra::tangents;

fn element_error(what: &str, e: Error) -> Error {
    Error::gdt_because(what, e)
}

/// The element fit of a datum feature; one that did not converge is an error (a datum frame
/// from an uncertified fit would place every control on it).
fn datum_fit(
    kind: ElementKind,
    points: &[Vector3<f64>],
    method: FitMethod,
    what: &str,
) -> Result<ElementFit> {
    let f = fit(kind, points, method).map_err(|e| element_error(what, e))?;
    if f.status.is_converged() || f.status == Status::Degenerate {
        Ok(f)
    } else {
        Err(Error::gdt(
            what,
            format!(
                "the {} {} fit ended {} after {} iterations: the datum is not certified",
                method.as_str(),
                kind.as_str(),
                f.status.reason(),
                f.iterations
            ),
        ))
    }
}

/// The least-absolute-deviation plane (3-D) or line (2-D, `free` one tangent) as a model of
/// the trust-region core: the unit normal n, corrected by a = Σ a_k b_k over the tangents b_k
/// (n ← (n + Σ a_k b_k)/‖·‖), the merit Σ|nᵀx_i − d| with d the median, the model the LP
/// min Σ s_i, ±(nᵀx_i + Σ a_k b_kᵀx_i − d) ≤ s_i, within the box |a_k| ≤ Δ.
struct L1Plane<'a> {
    /// The points less their centroid.
    centred: Vec<Vector3<f64>>,
    free: &'a [Vector3<f64>],
}

impl L1Plane<'_> {
    fn basis(&self, n: &Vector3<f64>) -> Vec<Vector3<f64>> {
        self.free
            .iter()
            .map(|t| (t - n * n.dot(t)).normalize())
            .collect()
    }
}

impl TrustModel for L1Plane<'_> {
    type Point = Vector3<f64>;
    type Error = Error;
    fn merit(&self, n: &Vector3<f64>) -> f64 {
        let h: Vec<f64> = self.centred.iter().map(|x| n.dot(x)).collect();
        let d = median(h.clone());
        h.iter().map(|v| (v - d).abs()).sum()
    }
    fn step(&mut self, n: &Vector3<f64>, merit: f64, radius: f64) -> Result<Step> {
        let k = self.free.len();
        let m = self.centred.len();
        // Variables: a (k), d, s (m slacks).
        let nv = k + 1 + m;
        let mut lp = Subproblem::new(nv);
        let mut cost = DVector::zeros(nv);
        for i in 0..m {
            cost[k + 1 + i] = 1.0;
        }
        lp.set_costs(cost);
        let basis = self.basis(n);
        for (i, x) in self.centred.iter().enumerate() {
            for sign in [1.0, -1.0] {
                let mut row = DVector::zeros(nv);
                for (j, b) in basis.iter().enumerate() {
                    row[j] = sign * b.dot(x);
                }
                row[k] = -sign;
                row[k + 1 + i] = -1.0;
                lp.leq(row, -sign * n.dot(x));
            }
        }
        for j in 0..k {
            for sign in [1.0, -1.0] {
                let mut row = DVector::zeros(nv);
                row[j] = sign;
                lp.leq(row, radius);
            }
        }
        let solution = lp.solve().map_err(|e| {
            Error::gdt_because("L1 datum fit", Error::Element(ElementError::Solver(e)))
        })?;
        let optimum = lp.objective(&solution.x);
        Ok(Step::new(
            solution.x.iter().take(k).copied().collect(),
            merit - optimum,
            solution.resolution(optimum),
        ))
    }
    fn retract(&self, n: &Vector3<f64>, delta: &[f64]) -> Vector3<f64> {
        let step: Vector3<f64> = self.basis(n).iter().zip(delta).map(|(b, a)| b * *a).sum();
        (n + step).normalize()
    }
    fn admissible(&self, n: &Vector3<f64>) -> bool {
        n.iter().all(|x| x.is_finite())
    }
}

fn median(mut h: Vec<f64>) -> f64 {
    h.sort_by(f64::total_cmp);
    let m = h.len();
    if m == 0 {
        0.0
    } else if m % 2 == 1 {
        h[m / 2]
    } else {
        0.5 * (h[m / 2 - 1] + h[m / 2])
    }
}

/// The least-absolute-deviation line (2-D) or plane (3-D) from the direction `normal`:
/// minimize Σ|nᵀx_i − d| over the unit n (corrected along `free`) and d, by the trust-region
/// core ([`envelope::trust::minimize`]: first radius 0.2, floor 1e-13, at most 100 LPs,
/// relative test 1e-12); the offset is the exact median for the final direction. A run that
/// does not converge is an error (the datum would not be certified).
fn l1_fit(
    points: &[Vector3<f64>],
    normal: Vector3<f64>,
    free: &[Vector3<f64>],
) -> Result<(Vector3<f64>, f64)> {
    let m = points.len();
    let c: Vector3<f64> = points.iter().sum::<Vector3<f64>>() / m.max(1) as f64;
    let mut model = L1Plane {
        centred: points.iter().map(|p| p - c).collect(),
        free,
    };
    let run = minimize(
        &mut model,
        normal,
        &TrustOptions::new(0.2, 1e-13, 100).with_relative_decrease(1e-12),
    )?;
    if !run.status.is_converged() {
        return Err(Error::gdt(
            "L1 datum fit",
            format!(
                "the least-absolute-deviation fit ended {} after {} LPs: the datum is not certified",
                run.status.reason(),
                run.iterations
            ),
        ));
    }
    let n = run.point;
    let med = median(model.centred.iter().map(|x| n.dot(x)).collect());
    Ok((n, n.dot(&c) + med))
}

/// The offset of a plane of fixed unit normal `n` (outward) through the points by `method`:
/// ls the mean, minmax the tangent plane on the material side (the largest nᵀq, every point
/// inside), l1 the median.
fn offset(points: &[Vector3<f64>], n: &Vector3<f64>, method: DatumMethod) -> f64 {
    let h: Vec<f64> = points.iter().map(|p| n.dot(p)).collect();
    match method {
        DatumMethod::Ls => h.iter().sum::<f64>() / h.len() as f64,
        DatumMethod::Minmax => h.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        DatumMethod::L1 => median(h),
    }
}

/// The material-side minmax plane: the minimum-zone plane's direction (a plane tangent to the
/// material minimizing the largest gap has the minimum zone's width), pushed out to the
/// outermost point.
fn minmax_plane(
    points: &[Vector3<f64>],
    nominal: &Vector3<f64>,
    what: &str,
) -> Result<Vector3<f64>> {
    let f = datum_fit(ElementKind::Plane, points, FitMethod::Minimax, what)?;
    let (_, normal) = f.element.as_plane().ok_or_else(Error::wrong_element)?;
    Ok(if normal.dot(nominal) < 0.0 {
        -normal
    } else {
        normal
    })
}

/// A 2-D frame of a plane: origin, and the plane's axes t₁, t₂.
struct Plane2 {
    origin: Vector3<f64>,
    t1: Vector3<f64>,
    t2: Vector3<f64>,
}

impl Plane2 {
    fn new(origin: Vector3<f64>, n: Vector3<f64>) -> Self {
        let (t1, t2) = tangents(&n);
        Self { origin, t1, t2 }
    }
    /// The point projected into the plane, as 2-D coordinates (z = 0).
    fn flat(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let w = p - self.origin;
        Vector3::new(w.dot(&self.t1), w.dot(&self.t2), 0.0)
    }
    fn lift(&self, x: &Vector2<f64>) -> Vector3<f64> {
        self.origin + self.t1 * x.x + self.t2 * x.y
    }
    fn lift_dir(&self, x: &Vector2<f64>) -> Vector3<f64> {
        self.t1 * x.x + self.t2 * x.y
    }
}

/// The simulated datum of `nominal` (model frame, ≈ the approximate frame) from its points,
/// constrained by the datums already simulated (`before`: nominal, simulated pairs).
pub(super) fn simulate(
    label: &str,
    nominal: &Nominal,
    points: &[Vector3<f64>],
    method: DatumMethod,
    before: &[(Nominal, Simulated)],
) -> Result<Simulated> {
    let what = format!("datum {label}");
    let primary_plane = before.iter().find_map(|(_, s)| match s {
        Simulated::Plane { point, normal } => Some((*point, *normal)),
        _ => None,
    });
    let planes: Vec<(Vector3<f64>, Vector3<f64>)> = before
        .iter()
        .filter_map(|(n, s)| match (n, s) {
            (Nominal::Plane { normal: nn, .. }, Simulated::Plane { normal, .. }) => {
                Some((*nn, *normal))
            }
            _ => None,
        })
        .collect();
    match *nominal {
        Nominal::Plane { normal: nn, .. } => {
            let n = match planes.len() {
                0 => match method {
                    DatumMethod::Ls => {
                        let f =
                            datum_fit(ElementKind::Plane, points, FitMethod::LeastSquares, &what)?;
                        let (_, normal) = f.element.as_plane().ok_or_else(Error::wrong_element)?;
                        if normal.dot(&nn) < 0.0 {
                            -normal
                        } else {
                            normal
                        }
                    }
                    DatumMethod::Minmax => minmax_plane(points, &nn, &what)?,
                    DatumMethod::L1 => {
                        let (t1, t2) = tangents(&nn);
                        l1_fit(points, nn, &[t1, t2])?.0
                    }
                },
                1 => {
                    let (an, a) = planes[0];
                    if an.cross(&nn).norm() < 1e-6 {
                        return Err(Error::gdt(&what, "it is parallel to the primary datum and cannot fix another motion; choose a face at an angle to it"));
                    }
                    if an.dot(&nn).abs() > 1e-9 {
                        return Err(Error::gdt(&what, format!("a plane at {:.3}° to the datum before it; only perpendicular datum planes are supported",
                            an.dot(&nn).clamp(-1.0, 1.0).acos().to_degrees()
                        )));
                    }
                    // Perpendicular to the datum plane before it: a line in that plane.
                    let frame = Plane2::new(Vector3::zeros(), a);
                    let flat: Vec<Vector3<f64>> = points.iter().map(|p| frame.flat(p)).collect();
                    let nn2 = Vector2::new(nn.dot(&frame.t1), nn.dot(&frame.t2)).normalize();
                    let n2 = match method {
                        DatumMethod::Ls | DatumMethod::Minmax => {
                            let m = if method == DatumMethod::Ls {
                                FitMethod::LeastSquares
                            } else {
                                FitMethod::Minimax
                            };
                            let f = datum_fit(ElementKind::Line2, &flat, m, &what)?;
                            let (_, direction) =
                                f.element.as_line().ok_or_else(Error::wrong_element)?;
                            let n2 = Vector2::new(-direction.y, direction.x);
                            if n2.dot(&nn2) < 0.0 {
                                -n2
                            } else {
                                n2
                            }
                        }
                        DatumMethod::L1 => {
                            let n3 = Vector3::new(nn2.x, nn2.y, 0.0);
                            let t = Vector3::new(-nn2.y, nn2.x, 0.0);
                            let (n, _) = l1_fit(&flat, n3, &[t])?;
                            Vector2::new(n.x, n.y).normalize()
                        }
                    };
                    frame.lift_dir(&n2)
                }
                _ => {
                    let (an, a) = planes[0];
                    let (bn, b) = planes[1];
                    let want = an.cross(&bn);
                    if want.cross(&nn).norm() > 1e-9 {
                        return Err(Error::gdt(
                            &what,
                            "a tertiary plane must be perpendicular to both datum planes before it",
                        ));
                    }
                    let n = a.cross(&b).normalize();
                    if n.dot(&nn) < 0.0 {
                        -n
                    } else {
                        n
                    }
                }
            };
            let d = if planes.is_empty() && method == DatumMethod::L1 {
                let (t1, t2) = tangents(&nn);
                l1_fit(points, nn, &[t1, t2])?.1
            } else if planes.len() == 1 && method == DatumMethod::L1 {
                // The median after the direction was fixed by the LP.
                offset(points, &n, DatumMethod::L1)
            } else {
                offset(points, &n, method)
            };
            Ok(Simulated::Plane {
                point: n * d,
                normal: n,
            })
        }
        Nominal::Axis {
            direction: na,
            internal,
            ..
        } => {
            let m = match (method, internal) {
                (DatumMethod::Ls, _) => FitMethod::LeastSquares,
                (_, true) => FitMethod::Inscribed,
                (_, false) => FitMethod::Circumscribed,
            };
            if method == DatumMethod::L1 {
                return Err(Error::gdt(
                    &what,
                    "the l1 method applies to planar datums; use ls or minmax for a cylinder",
                ));
            }
            match primary_plane {
                Some((_, a))
                    if before
                        .iter()
                        .any(|(_, s)| matches!(s, Simulated::Plane { .. })) =>
                {
                    let an = planes[0].0;
                    if an.cross(&na).norm() > 1e-9 {
                        return Err(Error::gdt(&what, "a cylinder datum after a plane must be perpendicular to it (its axis along the plane's normal)"));
                    }
                    let frame = Plane2::new(Vector3::zeros(), a);
                    let flat: Vec<Vector3<f64>> = points.iter().map(|p| frame.flat(p)).collect();
                    let f = datum_fit(ElementKind::Circle2, &flat, m, &what)?;
                    let (center, _, radius) =
                        f.element.as_circle().ok_or_else(Error::wrong_element)?;
                    Ok(Simulated::Axis {
                        point: frame.lift(&center.xy()),
                        direction: if a.dot(&na) < 0.0 { -a } else { a },
                        size: 2.0 * radius,
                    })
                }
                _ => {
                    let f = datum_fit(ElementKind::Cylinder, points, m, &what)?;
                    let (point, direction, radius) =
                        f.element.as_cylinder().ok_or_else(Error::wrong_element)?;
                    Ok(Simulated::Axis {
                        point,
                        direction: if direction.dot(&na) < 0.0 {
                            -direction
                        } else {
                            direction
                        },
                        size: 2.0 * radius,
                    })
                }
            }
        }
        Nominal::Point { internal, .. } => {
            let m = match (method, internal) {
                (DatumMethod::Ls, _) => FitMethod::LeastSquares,
                (_, true) => FitMethod::Inscribed,
                (_, false) => FitMethod::Circumscribed,
            };
            let f = datum_fit(ElementKind::Sphere, points, m, &what)?;
            let (center, radius) = f.element.as_sphere().ok_or_else(Error::wrong_element)?;
            Ok(Simulated::Point {
                center,
                size: 2.0 * radius,
            })
        }
        Nominal::Other => Err(Error::gdt(
            &what,
            "a datum feature must be a plane, a cylinder or a sphere",
        )),
    }
}
