//! The geometry of a B-rep's faces and edges: STEP surfaces as the surfaces of this crate
//! (analytic ones kept analytic, placed by their AXIS2_PLACEMENT_3D), B-spline curves and
//! surfaces, and the parameters (u, v) of a point of a surface.

use super::part21::Value;
use super::pcurve::UvMap;
use super::reader::{Reader, R};
use crate::analytic::{Cone, Cylinder, Plane, Sphere, Torus};
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::{AnySurface, Surface};
use core::f64::consts::TAU;
use lie::SE3;
use nalgebra::Vector3;

/// A surface of this crate for a STEP surface: the surface in its local frame, the placement
/// local → model, and whether its natural normal is opposite to the file's ψ_u × ψ_v (a swept
/// surface recognized as analytic may be).
pub(super) struct Placed {
    /// The surface, local frame.
    pub surface: AnySurface,
    /// Local → model.
    pub placement: SE3<f64>,
    /// The surface's normal is −(ψ_u × ψ_v) of the file's surface.
    pub reversed: bool,
    /// The map from the file's parameters of the surface to this crate's, when it has one
    /// here (the pcurves of its edges are read then).
    pub uv: Option<UvMap>,
}

impl Placed {
    /// A surface whose normal is the file's, with the file's parameters mapped by `uv`.
    fn same(surface: AnySurface, placement: SE3<f64>, uv: UvMap) -> Self {
        Self {
            surface,
            placement,
            reversed: false,
            uv: Some(uv),
        }
    }
}

/// The STEP type and the surface of a face ([`Placed`]).
pub(super) fn surface(r: &Reader<'_>, s: u64) -> R<(String, Placed)> {
    let inst = r.get(s)?;
    let bad = |e: crate::Error| r.err(Some(s), e.to_string());
    if inst.part("B_SPLINE_SURFACE_WITH_KNOTS").is_some() || inst.part("B_SPLINE_SURFACE").is_some()
    {
        return Ok((
            "B_SPLINE_SURFACE_WITH_KNOTS".into(),
            Placed::same(
                AnySurface::Nurbs(bspline_surface(r, s)?),
                SE3::identity(),
                UvMap::IDENTITY,
            ),
        ));
    }
    if let Some(e) = inst.part("SURFACE_OF_LINEAR_EXTRUSION") {
        return Ok((
            "SURFACE_OF_LINEAR_EXTRUSION".into(),
            super::sweeps::extrusion(r, s, &e.params)?,
        ));
    }
    if let Some(e) = inst.part("SURFACE_OF_REVOLUTION") {
        return Ok((
            "SURFACE_OF_REVOLUTION".into(),
            super::sweeps::revolution(r, s, &e.params)?,
        ));
    }
    if let Some(e) = inst.part("OFFSET_SURFACE") {
        return Ok(("OFFSET_SURFACE".into(), offset(r, s, &e.params)?));
    }
    let (name, p) = r
        .params(
            s,
            &[
                "PLANE",
                "CYLINDRICAL_SURFACE",
                "CONICAL_SURFACE",
                "SPHERICAL_SURFACE",
                "TOROIDAL_SURFACE",
            ],
        )
        .map_err(|_| {
            r.err(
                Some(s),
                format!("the surface {} is not supported yet", inst.type_name()),
            )
        })?;
    let g = r.placement(r.reference(s, p, 1)?)?;
    // The file's angles and lengths of (u, v) in this crate's radians and millimetres.
    let (a, l) = (r.angle, r.scale);
    let map = |su: f64, sv: f64, ov: f64, turns: [bool; 2]| UvMap { su, sv, ov, turns };
    let out = match name {
        "PLANE" => (AnySurface::Plane(Plane), g, map(l, l, 0.0, [false, false])),
        "CYLINDRICAL_SURFACE" => (
            AnySurface::Cylinder(Cylinder::new(r.length(s, p, 2)?).map_err(bad)?),
            g,
            map(a, l, 0.0, [true, false]),
        ),
        "SPHERICAL_SURFACE" => (
            AnySurface::Sphere(Sphere::new(r.length(s, p, 2)?).map_err(bad)?),
            g,
            map(a, a, 0.0, [true, true]),
        ),
        "TOROIDAL_SURFACE" => (
            AnySurface::Torus(Torus::new(r.length(s, p, 2)?, r.length(s, p, 3)?).map_err(bad)?),
            g,
            map(a, a, 0.0, [true, true]),
        ),
        _ => {
            // CONICAL_SURFACE: radius R at the placement, semi-angle α; the apex R / tan α
            // behind it along the axis (this crate's cone has its apex at the local origin).
            let radius = r.length(s, p, 2)?;
            let alpha = r.number(s, p, 3)? * r.angle;
            let cone = Cone::new(alpha).map_err(bad)?;
            let back = radius / alpha.tan();
            let apex = g.act_point(&Vector3::new(0.0, 0.0, -back));
            // The file's v is the height above the placement; this crate's the distance
            // from the apex along a generator.
            let c = alpha.cos();
            (
                AnySurface::Cone(cone),
                SE3::from_parts(*g.rotation(), apex),
                map(a, l / c, back / c, [true, false]),
            )
        }
    };
    Ok((name.to_string(), Placed::same(out.0, out.1, out.2)))
}

/// An OFFSET_SURFACE(name, basis, distance, self_intersect): every point of the basis moved by
/// the distance d along the basis's unit normal n (its ψ_u × ψ_v). Offsets of analytic
/// surfaces are analytic and found in closed form: a plane moves by d n; a cylinder's or a
/// sphere's radius, a torus's minor radius become r + d (n pointing away from the axis or the
/// centre; r − d when it points in); a cone of semi-angle α keeps α, its apex moving along the
/// axis by d (n_z − n_ρ / tan α), with (n_ρ, n_z) the normal's radial and axial parts (a point
/// at (ρ, z) on ρ = z tan α goes to (ρ + d n_ρ, z + d n_z)). Other bases are not supported yet.
fn offset(r: &Reader<'_>, s: u64, p: &[Value]) -> R<Placed> {
    let basis = r.reference(s, p, 1)?;
    let d = r.length(s, p, 2)?;
    let (_, placed) = self::surface(r, basis)?;
    let (surface, g, reversed) = (placed.surface, placed.placement, placed.reversed);
    // The basis normal where it is simplest: at u = 0 (on the local xz-plane), v = 1; the
    // file's normal, which the offset follows.
    let n = surface.normal(0.0, 1.0).unwrap_or_else(Vector3::z) * if reversed { -1.0 } else { 1.0 };
    let bad = |e: crate::Error| r.err(Some(s), format!("the offset surface: {e}"));
    let along = |t: Vector3<f64>| SE3::from_parts(*g.rotation(), g.act_point(&t));
    let (surface, placement) = match surface {
        AnySurface::Plane(_) => (surface, along(Vector3::new(0.0, 0.0, d * n.z))),
        AnySurface::Cylinder(c) => (
            AnySurface::Cylinder(Cylinder::new(c.radius() + d * n.x.signum()).map_err(bad)?),
            g,
        ),
        AnySurface::Sphere(sp) => (
            AnySurface::Sphere(Sphere::new(sp.radius() + d * n.x.signum()).map_err(bad)?),
            g,
        ),
        AnySurface::Torus(t) => (
            AnySurface::Torus(
                Torus::new(t.major_radius(), t.minor_radius() + d * n.x.signum()).map_err(bad)?,
            ),
            g,
        ),
        AnySurface::Cone(c) => {
            let shift = d * (n.z - n.x / c.half_angle().tan());
            (surface, along(Vector3::new(0.0, 0.0, shift)))
        }
        other => {
            return Err(r.err(
                Some(basis),
                format!(
                    "an offset of a {} surface is not supported yet (of analytic surfaces it is)",
                    other.type_name()
                ),
            ))
        }
    };
    Ok(Placed {
        surface,
        placement,
        reversed,
        uv: None,
    })
}

/// The parameter of the point of a curve nearest `q`: the best of 257 samples, then Newton
/// steps kept in the domain.
pub(super) fn invert_curve(c: &NurbsCurve, q: Vector3<f64>, hint: Option<f64>) -> f64 {
    let d = c.domain();
    // From the previous sample of a loop (continuation), kept when it lands on the point.
    if let Some(h) = hint {
        let t = newton_on_curve(c, &q, d.clamp(h));
        if (c.eval(t).point - q).norm() <= 1e-9 * (1.0 + q.norm()) {
            return t;
        }
    }
    let n = 256;
    let t = (0..=n)
        .map(|k| d.min + d.length() * k as f64 / n as f64)
        .min_by(|a, b| {
            (c.eval(*a).point - q)
                .norm()
                .total_cmp(&(c.eval(*b).point - q).norm())
        })
        .unwrap_or(d.min);
    newton_on_curve(c, &q, t)
}

/// Newton's method for the foot of `q` on a curve from `t`, kept in the domain.
fn newton_on_curve(c: &NurbsCurve, q: &Vector3<f64>, mut t: f64) -> f64 {
    let d = c.domain();
    for _ in 0..30 {
        let e = c.eval(t);
        let r = e.point - q;
        let f1 = r.dot(&e.d1);
        let f2 = e.d1.dot(&e.d1) + r.dot(&e.d2);
        if f2.abs() <= 0.0 || !f2.is_finite() {
            break;
        }
        let next = d.clamp(t - f1 / f2);
        let done = (next - t).abs() < 1e-15 * (1.0 + d.length());
        t = next;
        if done {
            break;
        }
    }
    t
}

/// Knots with multiplicities expanded.
fn knots(r: &Reader<'_>, n: u64, mults: &[Value], values: &[Value]) -> R<Vec<f64>> {
    if mults.len() != values.len() {
        return Err(r.err(
            Some(n),
            format!(
                "{} knot multiplicities for {} knots",
                mults.len(),
                values.len()
            ),
        ));
    }
    let mut out = Vec::new();
    for (m, k) in mults.iter().zip(values) {
        let m = match m {
            Value::Integer(i) if (1..=64).contains(i) => *i as usize,
            _ => {
                return Err(r.err(
                    Some(n),
                    "a knot multiplicity must be an integer from 1 to 64",
                ))
            }
        };
        let k = k
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| r.err(Some(n), "a knot must be a number"))?;
        out.extend(std::iter::repeat_n(k, m));
    }
    Ok(out)
}

fn bspline_surface(r: &Reader<'_>, s: u64) -> R<NurbsSurface> {
    let inst = r.get(s)?;
    let base = inst
        .part("B_SPLINE_SURFACE_WITH_KNOTS")
        .filter(|e| e.params.len() >= 12)
        .map(|e| (e.params.as_slice(), None))
        .or_else(|| {
            inst.part("B_SPLINE_SURFACE").map(|e| {
                (
                    e.params.as_slice(),
                    inst.part("B_SPLINE_SURFACE_WITH_KNOTS"),
                )
            })
        })
        .ok_or_else(|| r.err(Some(s), "expected B_SPLINE_SURFACE_WITH_KNOTS"))?;
    // Simple form: (name, du, dv, grid, form, uc, vc, si, um, vm, uk, vk, spec); complex form:
    // B_SPLINE_SURFACE(du, dv, grid, form, uc, vc, si) B_SPLINE_SURFACE_WITH_KNOTS(um, vm, uk, vk, spec).
    let (p, k): (&[Value], &[Value]) = match base {
        (p, None) => (&p[1..], &p[8..12]),
        (p, Some(kw)) => {
            let p = if matches!(p.first(), Some(Value::Str(_))) {
                &p[1..]
            } else {
                p
            };
            (p, kw.params.as_slice())
        }
    };
    let int = |v: &Value| match v {
        Value::Integer(i) if (1..=crate::nurbs::MAX_DEGREE as i64).contains(i) => Ok(*i as usize),
        _ => Err(r.err(
            Some(s),
            "a degree must be an integer from 1 to the supported maximum",
        )),
    };
    let du = int(r.param(s, p, 0)?)?;
    let dv = int(r.param(s, p, 1)?)?;
    let grid = r.list(s, p, 2)?;
    let mut points = Vec::new();
    for row in grid {
        let row = row
            .as_list()
            .ok_or_else(|| r.err(Some(s), "the control grid must be a list of lists"))?;
        let mut out = Vec::new();
        for c in row {
            out.push(
                r.point(
                    c.as_ref_id()
                        .ok_or_else(|| r.err(Some(s), "a control point must be a reference"))?,
                )?,
            );
        }
        points.push(out);
    }
    let lists = |k: &[Value], i: usize| -> R<Vec<Value>> {
        k.get(i)
            .and_then(Value::as_list)
            .map(<[Value]>::to_vec)
            .ok_or_else(|| r.err(Some(s), "the knot lists are missing"))
    };
    let ku = knots(r, s, &lists(k, 0)?, &lists(k, 2)?)?;
    let kv = knots(r, s, &lists(k, 1)?, &lists(k, 3)?)?;
    let weights = match inst.part("RATIONAL_B_SPLINE_SURFACE") {
        None => None,
        Some(w) => {
            let rows = w
                .params
                .first()
                .and_then(Value::as_list)
                .ok_or_else(|| r.err(Some(s), "the weights must be a list of lists"))?;
            Some(
                rows.iter()
                    .map(|row| {
                        row.as_list()
                            .map(|v| v.iter().filter_map(Value::as_f64).collect::<Vec<f64>>())
                            .ok_or_else(|| r.err(Some(s), "the weights must be a list of lists"))
                    })
                    .collect::<R<Vec<_>>>()?,
            )
        }
    };
    NurbsSurface::new(du, dv, ku, kv, points, weights)
        .map_err(|e| r.err(Some(s), format!("inconsistent B-spline surface: {e}")))
}

pub(super) fn bspline_curve(r: &Reader<'_>, c: u64) -> R<NurbsCurve> {
    let inst = r.get(c)?;
    let (p, k): (&[Value], &[Value]) = if let Some(e) = inst
        .part("B_SPLINE_CURVE_WITH_KNOTS")
        .filter(|e| e.params.len() >= 9)
    {
        (&e.params[1..], &e.params[6..9])
    } else {
        let b = inst
            .part("B_SPLINE_CURVE")
            .ok_or_else(|| r.err(Some(c), "expected B_SPLINE_CURVE_WITH_KNOTS"))?;
        let kw = inst
            .part("B_SPLINE_CURVE_WITH_KNOTS")
            .ok_or_else(|| r.err(Some(c), "expected B_SPLINE_CURVE_WITH_KNOTS"))?;
        let p = if matches!(b.params.first(), Some(Value::Str(_))) {
            &b.params[1..]
        } else {
            &b.params[..]
        };
        (p, &kw.params[..])
    };
    let degree = match r.param(c, p, 0)? {
        Value::Integer(i) if (1..=crate::nurbs::MAX_DEGREE as i64).contains(i) => *i as usize,
        _ => {
            return Err(r.err(
                Some(c),
                "the degree must be an integer from 1 to the supported maximum",
            ))
        }
    };
    let pts = r
        .list(c, p, 1)?
        .iter()
        .map(|v| {
            r.point(
                v.as_ref_id()
                    .ok_or_else(|| r.err(Some(c), "a control point must be a reference"))?,
            )
        })
        .collect::<R<Vec<_>>>()?;
    let mults = k
        .first()
        .and_then(Value::as_list)
        .ok_or_else(|| r.err(Some(c), "the knot multiplicities are missing"))?;
    let values = k
        .get(1)
        .and_then(Value::as_list)
        .ok_or_else(|| r.err(Some(c), "the knots are missing"))?;
    let kn = knots(r, c, mults, values)?;
    let weights = inst
        .part("RATIONAL_B_SPLINE_CURVE")
        .and_then(|w| w.params.first())
        .and_then(Value::as_list)
        .map(|v| v.iter().filter_map(Value::as_f64).collect());
    NurbsCurve::new(degree, kn, pts, weights)
        .map_err(|e| r.err(Some(c), format!("inconsistent B-spline curve: {e}")))
}

/// The parameters (u, v) of a point `q` of the surface (local frame); `prev`, those of the
/// previous point of a loop, seed the inversion of swept curves.
pub(super) fn parameters(
    r: &Reader<'_>,
    f: u64,
    s: &AnySurface,
    q: &Vector3<f64>,
    prev: Option<[f64; 2]>,
) -> R<[f64; 2]> {
    let ang = |y: f64, x: f64| y.atan2(x).rem_euclid(TAU);
    Ok(match s {
        AnySurface::Plane(_) => [q.x, q.y],
        AnySurface::Cylinder(_) => [ang(q.y, q.x), q.z],
        AnySurface::Cone(c) => [ang(q.y, q.x), q.z / c.half_angle().cos()],
        AnySurface::Sphere(_) => [ang(q.y, q.x), q.z.atan2(q.xy().norm())],
        AnySurface::Torus(t) => [ang(q.y, q.x), q.z.atan2(q.xy().norm() - t.major_radius())],
        AnySurface::Nurbs(n) => invert(n, q, prev),
        AnySurface::Extrusion(e) => [
            invert_curve(e.curve(), Vector3::new(q.x, q.y, 0.0), prev.map(|p| p[0])),
            q.z,
        ],
        AnySurface::Revolution(rev) => [
            ang(q.y, q.x),
            invert_curve(
                rev.profile(),
                Vector3::new(q.xy().norm(), 0.0, q.z),
                prev.map(|p| p[1]),
            ),
        ],
        _ => return Err(r.err(Some(f), "no parameters for this surface")),
    })
}

/// The parameters of the point of a B-spline surface nearest `q`: from `hint` (the previous
/// sample of a loop) when Gauss–Newton steps from there converge onto the point (within 1e-6
/// of the surface's size: intersection edges lie within their tolerance of the surface), else
/// the best of a 33 × 33 grid, then Gauss–Newton steps kept in the box.
fn invert(n: &NurbsSurface, q: &Vector3<f64>, hint: Option<[f64; 2]>) -> [f64; 2] {
    if let Some([u, v]) = hint {
        let (u, v, converged) = gauss_newton(n, q, u, v);
        if converged && (n.point(u, v) - q).norm() <= 1e-6 * (1.0 + n.size()) {
            return [u, v];
        }
    }
    let d = n.domain();
    let k = 32;
    let mut best = (d.u.min, d.v.min, f64::INFINITY);
    for i in 0..=k {
        for j in 0..=k {
            let (u, v) = (
                d.u.min + d.u.length() * i as f64 / k as f64,
                d.v.min + d.v.length() * j as f64 / k as f64,
            );
            let e = (n.point(u, v) - q).norm_squared();
            if e < best.2 {
                best = (u, v, e);
            }
        }
    }
    let (u, v, _) = gauss_newton(n, q, best.0, best.1);
    [u, v]
}

/// Gauss–Newton steps for the foot of `q` on a B-spline surface from (u, v), kept in the box:
/// (u, v, whether the steps converged).
fn gauss_newton(n: &NurbsSurface, q: &Vector3<f64>, mut u: f64, mut v: f64) -> (f64, f64, bool) {
    let d = n.domain();
    for _ in 0..30 {
        let der = n.derivatives(u, v);
        let r = der.point - q;
        let a = nalgebra::Matrix2::new(
            der.du.dot(&der.du),
            der.du.dot(&der.dv),
            der.du.dot(&der.dv),
            der.dv.dot(&der.dv),
        );
        let b = nalgebra::Vector2::new(-r.dot(&der.du), -r.dot(&der.dv));
        let Some(step) = a.lu().solve(&b) else {
            return (u, v, false);
        };
        let (nu, nv) = (d.u.clamp(u + step.x), d.v.clamp(v + step.y));
        let moved = (nu - u).hypot(nv - v);
        (u, v) = (nu, nv);
        if moved < 1e-14 * (1.0 + d.u.length() + d.v.length()) {
            return (u, v, true);
        }
    }
    (u, v, false)
}
