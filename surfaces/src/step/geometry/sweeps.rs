//! Swept STEP surfaces: SURFACE_OF_LINEAR_EXTRUSION and SURFACE_OF_REVOLUTION.
//!
//! A swept surface that is analytic becomes that analytic surface, so that its symmetry and
//! closed-form foot points are found as for a CYLINDRICAL_SURFACE written as such:
//!
//! | swept curve | extrusion along d | revolution about an axis |
//! |---|---|---|
//! | LINE | a plane (the line not along d) | in a plane with the axis: a cylinder (parallel), a plane (perpendicular), a cone (the nappe holding the line's point) |
//! | CIRCLE | a cylinder (d along the circle's normal) | in a plane through the axis: a sphere (centre on the axis), a torus |
//!
//! Other circles, ellipses (exact rational quadratic B-splines) and B-spline curves become an
//! [`crate::swept::Extrusion`] or a [`crate::swept::Revolution`]. A surface found here may have
//! its natural normal opposite to the file's ψ_u × ψ_v (a cylinder's normal points away from
//! its axis, whatever way the circle runs): [`Placed::reversed`] says so, found by comparing the
//! two normals at a point of the swept curve (the middle of a TRIMMED_CURVE's range, else its
//! first point, or the next one off the axis). A TRIMMED_CURVE sweeps its basis curve (the
//! face's loops bound the surface), run backwards when its sense does not agree.

use super::curves::bspline_curve;
use super::parameters::{parameters, SeedGrid};
use super::placed::{Placed, UvMap};
use crate::analytic::{Cone, Cylinder, Plane, Sphere, Torus};
use crate::any::AnySurface;
use crate::nurbs::NurbsCurve;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use crate::surface::Surface;
use core::f64::consts::{FRAC_1_SQRT_2, TAU};
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};

/// The swept curve: a LINE (a point and its unit direction), a CIRCLE (its placement and
/// radius), or a B-spline curve (ellipses and circles in other positions made exact B-splines).
enum Generatrix {
    Line(Vector3<f64>, Vector3<f64>),
    Circle(SE3<f64>, f64),
    Curve(NurbsCurve),
}

impl Generatrix {
    /// A point and a tangent (in the curve's direction) at the fraction `t` ∈ [0, 1] of the
    /// curve (of a unit length along a line, of a turn round a circle).
    fn at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Self::Line(p, d) => (p + d * t, *d),
            Self::Circle(g, radius) => {
                let (c, s) = ((TAU * t).cos(), (TAU * t).sin());
                (
                    g.act_point(&Vector3::new(radius * c, radius * s, 0.0)),
                    g.act_vector(&Vector3::new(-s, c, 0.0)),
                )
            }
            Self::Curve(c) => {
                let d = c.domain();
                let e = c.eval(d.min + d.length() * t);
                (e.point, e.d1)
            }
        }
    }

    /// A B-spline curve of the same points, parameter increasing the same way.
    fn into_curve(self) -> NurbsCurve {
        match self {
            Self::Curve(c) => c,
            Self::Circle(g, radius) => conic(&g, radius, radius),
            // (Lines are taken before: a line is no bounded curve.)
            Self::Line(p, d) => NurbsCurve::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![p, p + d], None)
                .expect("two points of degree 1 are a valid curve"),
        }
    }
}

/// The ellipse of semi-axes `a` (along the placement's x) and `b` (along y), counterclockwise
/// about z, as an exact rational quadratic B-spline: nine control points on the circumscribed
/// rectangle, weights 1 at the axes and 1/√2 at the corners, double knots at the quarters.
fn conic(g: &SE3<f64>, a: f64, b: f64) -> NurbsCurve {
    let corner = [
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (-1.0, 1.0),
        (-1.0, 0.0),
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
        (1.0, 0.0),
    ];
    let points = corner
        .iter()
        .map(|(x, y)| g.act_point(&Vector3::new(a * x, b * y, 0.0)))
        .collect();
    let weights = (0..9)
        .map(|i| if i % 2 == 0 { 1.0 } else { FRAC_1_SQRT_2 })
        .collect();
    let knots = vec![
        0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0,
    ];
    NurbsCurve::new(2, knots, points, Some(weights))
        .expect("the rational quadratic ellipse is a valid curve")
}

/// The curve swept by a swept surface, as the file runs it: the generatrix, whether it runs
/// along it (a TRIMMED_CURVE whose sense does not agree runs against its basis), and the point
/// and tangent (in the file's direction) in the middle of a TRIMMED_CURVE's range when its
/// trims are parameter values.
struct Swept {
    generatrix: Generatrix,
    sense: bool,
    middle: Option<(Vector3<f64>, Vector3<f64>)>,
}

impl Swept {
    /// Points of the curve and tangents in the file's direction: the middle of its trimmed
    /// range first, then [`FRACTIONS`] of the basis.
    fn samples(&self) -> Vec<(Vector3<f64>, Vector3<f64>)> {
        let sign = if self.sense { 1.0 } else { -1.0 };
        self.middle
            .into_iter()
            .chain(FRACTIONS.iter().map(|&t| {
                let (q, tangent) = self.generatrix.at(t);
                (q, tangent * sign)
            }))
            .collect()
    }
}

/// The curve swept by a swept surface (`what`: "an extrusion", …), TRIMMED_CURVEs taken to
/// their basis.
fn swept(r: &Reader<'_>, curve: u64, what: &str) -> R<Swept> {
    let (basis, sense) = super::curves::trimmed_basis(r, curve, true)?;
    let generatrix = generatrix(r, basis, what)?;
    let trims = r.params(curve, &["TRIMMED_CURVE"]).ok().map(|(_, t)| {
        let value = |k: usize| {
            t.get(k)?.as_list()?.iter().find_map(|v| match v {
                Value::Typed(name, x) if name == "PARAMETER_VALUE" => x.as_f64(),
                _ => None,
            })
        };
        (value(2), value(3))
    });
    let middle = match (trims, &generatrix) {
        (Some((Some(a), Some(b))), g) if a.is_finite() && b.is_finite() => {
            let sign = if sense { 1.0 } else { -1.0 };
            match g {
                Generatrix::Line(p, d) => {
                    let length = line_length(r, basis)?;
                    Some((p + d * (0.5 * (a + b) * length), d * sign))
                }
                Generatrix::Circle(..) => {
                    // Angles: the range from a to b in the file's direction, round the circle.
                    let (a, mut b) = (a * r.angle, b * r.angle);
                    if sense {
                        b = a + (b - a).rem_euclid(TAU);
                    } else {
                        b = a - (a - b).rem_euclid(TAU);
                    }
                    let (q, tangent) = g.at(0.5 * (a + b) / TAU);
                    Some((q, tangent * sign))
                }
                Generatrix::Curve(c) => c.domain().contains(0.5 * (a + b), 0.0).then(|| {
                    let e = c.eval(0.5 * (a + b));
                    (e.point, e.d1 * sign)
                }),
            }
        }
        _ => None,
    };
    Ok(Swept {
        generatrix,
        sense,
        middle,
    })
}

/// The length of a LINE's VECTOR (the parameter's unit along it), in millimetres.
fn line_length(r: &Reader<'_>, line: u64) -> R<f64> {
    let (_, l) = r.params(line, &["LINE"])?;
    let v = r.reference(line, l, 2)?;
    let (_, vp) = r.params(v, &["VECTOR"])?;
    r.length(v, vp, 2)
}

/// A swept curve other than a TRIMMED_CURVE.
fn generatrix(r: &Reader<'_>, curve: u64, what: &str) -> R<Generatrix> {
    let inst = r.get(curve)?;
    if let Some(l) = inst.part("LINE") {
        let p = r.point(r.reference(curve, &l.params, 1)?)?;
        let v = r.reference(curve, &l.params, 2)?;
        let (_, vp) = r.params(v, &["VECTOR"])?;
        return Ok(Generatrix::Line(p, r.direction(r.reference(v, vp, 1)?)?));
    }
    if let Some(c) = inst.part("CIRCLE") {
        let g = r.placement(r.reference(curve, &c.params, 1)?)?;
        let radius = r.length(curve, &c.params, 2)?;
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(r.err(Some(curve), "the radius of a circle must be positive"));
        }
        return Ok(Generatrix::Circle(g, radius));
    }
    if let Some(e) = inst.part("ELLIPSE") {
        let g = r.placement(r.reference(curve, &e.params, 1)?)?;
        let (a, b) = (
            r.length(curve, &e.params, 2)?,
            r.length(curve, &e.params, 3)?,
        );
        if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite()) {
            return Err(r.err(Some(curve), "the semi-axes of an ellipse must be positive"));
        }
        return Ok(Generatrix::Curve(conic(&g, a, b)));
    }
    if super::curves::is_bspline_curve(inst) {
        return Ok(Generatrix::Curve(bspline_curve(r, curve)?));
    }
    Err(r.err(
        Some(curve),
        format!(
            "{what} of a {} is not supported yet (of lines, circles, ellipses and B-spline curves it is)",
            inst.type_name()
        ),
    ))
}

/// A frame with its z on the unit vector `z`, its x on the part of `x` normal to it (or any
/// normal direction when `x` is along z), and its origin at `o`.
fn frame(o: Vector3<f64>, z: Vector3<f64>, x: Vector3<f64>) -> SE3<f64> {
    let mut x = x - z * x.dot(&z);
    if x.norm() < 1e-9 * (1.0 + x.norm()) {
        x = if z.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        x -= z * x.dot(&z);
    }
    let x = x.normalize();
    let y = z.cross(&x);
    SE3::from_parts(
        SO3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])),
        o,
    )
}

/// Whether the surface (local frame, placed by `g`) has its normal opposite to the file's at
/// the first point of `samples` (model frame; (point, the file's ψ_u × ψ_v there)) where the
/// latter is not zero. The point must lie on the surface: a guard on the recognition above.
fn reversed(
    r: &Reader<'_>,
    s: u64,
    surface: &AnySurface,
    g: &SE3<f64>,
    samples: &[(Vector3<f64>, Vector3<f64>)],
) -> R<bool> {
    let size = surface.size();
    for (q, n_file) in samples {
        if !(n_file.norm() > 1e-12 * (1.0 + q.norm()).powi(2)) {
            continue;
        }
        let ql = g.inverse().act_point(q);
        let [u, v] = parameters(r, s, surface, &ql, None, &SeedGrid::default())?;
        let off = (surface.point(u, v) - ql).norm();
        if !(off <= 1e-6 * (1.0 + size + ql.norm())) {
            return Err(r.err(
                Some(s),
                format!("the swept surface taken as a {} misses its curve by {off:.3e} mm: not supported", surface.type_name()),
            ));
        }
        if let Some(n) = surface.normal(u, v) {
            return Ok(g.act_vector(&n).dot(n_file) < 0.0);
        }
    }
    Err(r.err(Some(s), "the swept surface has no normal: no surface"))
}

/// The sweep `s` as the surface placed by `g`, its normal's sense found at `samples` (see
/// [`reversed`]), its parameters mapped by `uv`.
fn placed(
    r: &Reader<'_>,
    s: u64,
    surface: AnySurface,
    g: SE3<f64>,
    samples: &[(Vector3<f64>, Vector3<f64>)],
    uv: Option<UvMap>,
) -> R<Placed> {
    let reversed = reversed(r, s, &surface, &g, samples)?;
    Ok(Placed {
        surface,
        placement: g,
        reversed,
        uv,
    })
}

/// Fractions of the swept curve at which the normals are compared: its start first. (A full
/// circle centred on the axis sweeps its sphere twice, with opposite normals ψ_u × ψ_v on its
/// two halves: the half that holds the circle's first point, or follows it when that is a
/// pole, gives the normal.)
const FRACTIONS: [f64; 5] = [0.0, 0.125, 0.875, 0.0625, 0.5];

/// A SURFACE_OF_LINEAR_EXTRUSION(name, swept curve, VECTOR): ψ(u, v) = c(u) + v d, normal
/// c′ × d. A line becomes a plane, a circle along its normal a cylinder; other curves the
/// extrusion of the curve's projection on the plane normal to d (every point moves along d
/// only), placed with its local z on d.
pub(crate) fn extrusion(r: &Reader<'_>, s: u64, p: &[Value]) -> R<Placed> {
    let curve = r.reference(s, p, 1)?;
    let vector = r.reference(s, p, 2)?;
    let (_, vp) = r.params(vector, &["VECTOR"])?;
    let d = r.direction(r.reference(vector, vp, 1)?)?;
    let c = swept(r, curve, "an extrusion")?;
    let samples: Vec<_> = c
        .samples()
        .into_iter()
        .map(|(q, tangent)| (q, tangent.cross(&d)))
        .collect();
    let (surface, g) = match c.generatrix {
        Generatrix::Line(o, l) => {
            let n = l.cross(&d);
            if n.norm() < 1e-9 {
                return Err(r.err(Some(s), "a line extruded along itself: no surface"));
            }
            (AnySurface::Plane(Plane), frame(o, n.normalize(), l))
        }
        Generatrix::Circle(g, radius) if g.act_vector(&Vector3::z()).cross(&d).norm() < 1e-12 => (
            AnySurface::Cylinder(
                Cylinder::new(radius).map_err(|e| r.err(Some(curve), e.to_string()))?,
            ),
            g,
        ),
        other => flat_extrusion(r, s, curve, other.into_curve(), d)?,
    };
    // (This crate's v of an extrusion is measured from its curve's first control point.)
    let uv = None;
    placed(r, s, surface, g, &samples, uv)
}

/// The extrusion along `d` of a B-spline curve, as the extrusion of its projection on the plane
/// normal to `d` (local z on `d`, origin at the curve's first control point).
fn flat_extrusion(
    r: &Reader<'_>,
    s: u64,
    curve: u64,
    c: NurbsCurve,
    d: Vector3<f64>,
) -> R<(AnySurface, SE3<f64>)> {
    let o = c.control_points()[0];
    let g = frame(o, d, Vector3::x());
    let local: Vec<Vector3<f64>> = c
        .control_points()
        .iter()
        .map(|q| {
            let w = g.inverse().act_point(q);
            Vector3::new(w.x, w.y, 0.0)
        })
        .collect();
    let flat = with_points(r, curve, &c, local)?;
    let e = crate::swept::Extrusion::new(flat).map_err(|e| r.err(Some(s), e.to_string()))?;
    Ok((AnySurface::Extrusion(e), g))
}

/// The curve `c` (of the instance `curve`) with other control points: its degree, knots and
/// weights.
fn with_points(
    r: &Reader<'_>,
    curve: u64,
    c: &NurbsCurve,
    points: Vec<Vector3<f64>>,
) -> R<NurbsCurve> {
    NurbsCurve::new(
        c.degree(),
        c.knots().to_vec(),
        points,
        Some(c.weights().to_vec()),
    )
    .map_err(|e| r.err(Some(curve), format!("inconsistent B-spline curve: {e}")))
}

/// A SURFACE_OF_REVOLUTION(name, swept curve, AXIS1_PLACEMENT): the curve rotated by the angle
/// u about the axis, ψ(u, v) = Rot(u) c(v), u = 0 on the curve itself, normal ψ_u × ψ_v with
/// ψ_u = a × (c − o). Lines and circles in a plane through the axis become planes, cylinders,
/// cones, spheres and tori; a B-spline curve in a plane through the axis (a meridian) is the
/// profile of a [`crate::swept::Revolution`] placed with its local z on the axis and its local
/// x towards the curve (so that u and v are the file's). Curves off such a plane (a line skew
/// to the axis sweeps a hyperboloid) are not supported yet.
pub(crate) fn revolution(r: &Reader<'_>, s: u64, p: &[Value]) -> R<Placed> {
    let curve = r.reference(s, p, 1)?;
    let axis = r.reference(s, p, 2)?;
    let (_, ap) = r.params(axis, &["AXIS1_PLACEMENT"])?;
    let o = r.point(r.reference(axis, ap, 1)?)?;
    let a = match r.param(axis, ap, 2)? {
        Value::Unset => Vector3::z(),
        _ => r.direction(r.reference(axis, ap, 2)?)?,
    };
    let c = swept(r, curve, "a surface of revolution")?;
    let bspline = super::curves::trimmed_basis(r, curve, true)
        .ok()
        .and_then(|(b, _)| r.get(b).ok())
        .is_some_and(super::curves::is_bspline_curve);
    let middle = c.middle.map(|m| m.0);
    let samples: Vec<_> = c
        .samples()
        .into_iter()
        .map(|(q, tangent)| (q, a.cross(&(q - o)).cross(&tangent)))
        .collect();
    // The part of a vector normal to the axis.
    let radial = |w: Vector3<f64>| w - a * w.dot(&a);
    let bad = |e: crate::Error| r.err(Some(s), e.to_string());
    let (surface, g) = match c.generatrix {
        Generatrix::Line(q, l) => {
            let w = q - o;
            let size = 1.0 + w.norm();
            if w.dot(&a.cross(&l)).abs() > 1e-9 * size {
                return Err(r.err(
                    Some(s),
                    "a surface of revolution of a line skew to the axis (a hyperboloid) is not supported yet",
                ));
            }
            let (lr, la) = (radial(l), l.dot(&a));
            if lr.norm() < 1e-12 {
                let rho = radial(w);
                (
                    AnySurface::Cylinder(Cylinder::new(rho.norm()).map_err(bad)?),
                    frame(o, a, rho),
                )
            } else if la.abs() < 1e-12 {
                (AnySurface::Plane(Plane), frame(o + a * w.dot(&a), a, lr))
            } else {
                // The apex: where the line meets the axis; the nappe of the middle of a trimmed
                // line, else of the line's point (or of the point a unit further when that is
                // the apex).
                let t = -radial(w).dot(&lr) / lr.norm_squared();
                let apex = q + l * t;
                let inside = match middle {
                    Some(m) if (m - apex).norm() > 1e-9 * size => m,
                    _ if t.abs() < 1e-9 => q + l,
                    _ => q,
                };
                let z = a * (inside - apex).dot(&a).signum();
                let half = (lr.norm() / la.abs()).atan();
                (
                    AnySurface::Cone(Cone::new(half).map_err(bad)?),
                    frame(apex, z, radial(inside - apex)),
                )
            }
        }
        Generatrix::Circle(g, radius) if in_a_plane_through(&g, o, a) => {
            let c = *g.translation();
            let centre = radial(c - o);
            let foot = o + a * (c - o).dot(&a);
            if centre.norm() <= 1e-9 * (1.0 + radius) {
                (
                    AnySurface::Sphere(Sphere::new(radius).map_err(bad)?),
                    frame(foot, a, g.act_vector(&Vector3::x())),
                )
            } else {
                (
                    AnySurface::Torus(Torus::new(centre.norm(), radius).map_err(bad)?),
                    frame(foot, a, centre),
                )
            }
        }
        other => meridian_revolution(r, s, curve, other.into_curve(), o, a)?,
    };
    // A B-spline meridian's revolution has the file's u (the angle from the curve) and v (the
    // curve's parameter); other revolutions here are parametrized otherwise.
    let uv = match &surface {
        AnySurface::Revolution(_) if bspline => Some(UvMap {
            su: r.angle,
            sv: 1.0,
            ov: 0.0,
            turns: [true, false],
        }),
        _ => None,
    };
    placed(r, s, surface, g, &samples, uv)
}

/// Whether the circle placed by `g` lies in a plane through the axis (o, a).
fn in_a_plane_through(g: &SE3<f64>, o: Vector3<f64>, a: Vector3<f64>) -> bool {
    let n = g.act_vector(&Vector3::z());
    let w = g.translation() - o;
    n.dot(&a).abs() < 1e-12 && w.dot(&n).abs() <= 1e-9 * (1.0 + w.norm())
}

/// The revolution about (o, a) of a B-spline curve in a half-plane through the axis.
fn meridian_revolution(
    r: &Reader<'_>,
    s: u64,
    curve: u64,
    c: NurbsCurve,
    o: Vector3<f64>,
    z: Vector3<f64>,
) -> R<(AnySurface, SE3<f64>)> {
    let radial = |q: &Vector3<f64>| {
        let w = q - o;
        w - z * w.dot(&z)
    };
    let size = c
        .control_points()
        .iter()
        .map(|q| (q - o).norm())
        .fold(0.0, f64::max);
    let far = c
        .control_points()
        .iter()
        .map(radial)
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .filter(|w| w.norm() > 1e-12 * (1.0 + size))
        .ok_or_else(|| r.err(Some(s), "the swept curve lies on the axis: no surface"))?;
    let g = frame(o, z, far);
    let tol = 1e-9 * (1.0 + size);
    let mut profile = Vec::new();
    for q in c.control_points() {
        let w = g.inverse().act_point(q);
        if w.y.abs() > tol || w.x < -tol {
            return Err(r.err(
                Some(curve),
                format!(
                    "a surface of revolution whose curve leaves the half-plane through the axis \
                     ({:.3e} mm off it, {:.3e} mm from the axis) is not supported yet",
                    w.y, w.x
                ),
            ));
        }
        profile.push(Vector3::new(w.x.max(0.0), 0.0, w.z));
    }
    let profile = with_points(r, curve, &c, profile)?;
    let rev = crate::swept::Revolution::new(profile).map_err(|e| r.err(Some(s), e.to_string()))?;
    Ok((AnySurface::Revolution(rev), g))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rational quadratic ellipse: every point on (x/a)² + (y/b)² = 1, counterclockwise,
    /// and its length (by its derivative) that of the ellipse (a circle: 2πa).
    #[test]
    fn the_conic_is_the_ellipse() {
        let g = SE3::exp(&lie::Twist::new(
            Vector3::new(1.0, -2.0, 3.0),
            Vector3::new(0.3, 0.2, -0.1),
        ));
        for (a, b) in [(5.0, 5.0), (7.0, 2.0)] {
            let c = conic(&g, a, b);
            let n = 20_000;
            let mut length = 0.0;
            let mut last_angle = None::<f64>;
            for k in 0..=n {
                let t = k as f64 / n as f64;
                let e = c.eval(t);
                let l = g.inverse().act_point(&e.point);
                assert!(((l.x / a).powi(2) + (l.y / b).powi(2) - 1.0).abs() < 1e-14);
                assert!(l.z.abs() < 1e-12);
                let angle = l.y.atan2(l.x).rem_euclid(TAU);
                if let Some(p) = last_angle {
                    let step = (angle - p).rem_euclid(TAU);
                    assert!(step < 0.01, "counterclockwise at {t}: {step}");
                }
                last_angle = Some(angle);
                if k < n {
                    length += c.eval(t + 0.5 / n as f64).d1.norm() / n as f64;
                }
            }
            if a == b {
                assert!((length - TAU * a).abs() < 1e-6, "{length}");
            }
        }
    }
}
