//! The surface of a face: analytic STEP surfaces kept analytic (placed by their
//! AXIS2_PLACEMENT_3D), B-spline surfaces (rational too), sweeps and offsets.

use super::curves::{implied_knots, knots};
use super::placed::{Placed, UvMap};
use super::sweeps::{extrusion, revolution};
use crate::analytic::{Cone, Cylinder, Plane, Sphere, Torus};
use crate::any::AnySurface;
use crate::nurbs::NurbsSurface;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use crate::surface::Surface;
use lie::SE3;
use nalgebra::Vector3;

/// The STEP type and the surface of a face ([`Placed`]).
pub(crate) fn surface(r: &Reader<'_>, s: u64) -> R<(String, Placed)> {
    let inst = r.get(s)?;
    let bad = |e: crate::Error| r.err(Some(s), e.to_string());
    if inst.part("B_SPLINE_SURFACE").is_some()
        || SURFACE_FORMS.iter().any(|f| inst.part(f).is_some())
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
            extrusion(r, s, &e.params)?,
        ));
    }
    if let Some(e) = inst.part("SURFACE_OF_REVOLUTION") {
        return Ok(("SURFACE_OF_REVOLUTION".into(), revolution(r, s, &e.params)?));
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
                "DEGENERATE_TOROIDAL_SURFACE",
            ],
        )
        .map_err(|_| {
            let ty = inst.type_name();
            if is_surface_entity(&ty) {
                r.err(Some(s), format!("the surface {ty} is not supported yet"))
            } else {
                r.err(
                    Some(s),
                    format!("a face's surface must be a surface entity, not a {ty}: the file is corrupt"),
                )
            }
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
        // DEGENERATE_TOROIDAL_SURFACE (minor ≥ major): its `select_outer` names the part of the
        // spindle its faces lie on; the face's loops trim it to that part.
        "TOROIDAL_SURFACE" | "DEGENERATE_TOROIDAL_SURFACE" => (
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
    // An offset of an offset is offset again: a chain that comes back to `s` never ends.
    let mut b = basis;
    for _ in 0..=r.x.instances.len().min(64) {
        if b == s {
            return Err(r.err(
                Some(s),
                "the offset surface is its own basis (through a cycle of OFFSET_SURFACEs): the file is corrupt",
            ));
        }
        match r.params(b, &["OFFSET_SURFACE"]) {
            Ok((_, bp)) => b = r.reference(b, bp, 1)?,
            Err(_) => break,
        }
    }
    let (_, placed) = surface(r, basis)?;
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

/// The B-spline surface forms whose knots the file lists or implies.
const SURFACE_FORMS: [&str; 4] = [
    "B_SPLINE_SURFACE_WITH_KNOTS",
    "QUASI_UNIFORM_SURFACE",
    "UNIFORM_SURFACE",
    "BEZIER_SURFACE",
];

fn bspline_surface(r: &Reader<'_>, s: u64) -> R<NurbsSurface> {
    let inst = r.get(s)?;
    // Simple form: (name, du, dv, grid, form, uc, vc, si[, um, vm, uk, vk, spec]); complex form:
    // B_SPLINE_SURFACE(du, dv, grid, form, uc, vc, si) beside B_SPLINE_SURFACE_WITH_KNOTS(um,
    // vm, uk, vk, spec) or an implied form (QUASI_UNIFORM_SURFACE(), …).
    let simple = SURFACE_FORMS.iter().find_map(|f| {
        inst.part(f)
            .filter(|e| e.params.len() >= 8)
            .map(|e| (*f, e))
    });
    let (p, k, form): (&[Value], Option<&[Value]>, &str) = if let Some((form, e)) = simple {
        if form == "B_SPLINE_SURFACE_WITH_KNOTS" {
            if e.params.len() < 12 {
                return Err(r.err(Some(s), "a B_SPLINE_SURFACE_WITH_KNOTS needs 13 parameters"));
            }
            (&e.params[1..], Some(&e.params[8..12]), form)
        } else {
            (&e.params[1..], None, form)
        }
    } else {
        let b = inst
            .part("B_SPLINE_SURFACE")
            .ok_or_else(|| r.err(Some(s), "expected B_SPLINE_SURFACE_WITH_KNOTS"))?;
        let p = if matches!(b.params.first(), Some(Value::Str(_))) {
            &b.params[1..]
        } else {
            &b.params[..]
        };
        match inst.part("B_SPLINE_SURFACE_WITH_KNOTS") {
            Some(kw) => (p, Some(kw.params.as_slice()), SURFACE_FORMS[0]),
            None => (
                p,
                None,
                SURFACE_FORMS[1..]
                    .iter()
                    .find(|f| inst.part(f).is_some())
                    .ok_or_else(|| {
                        r.err(
                            Some(s),
                            "a B_SPLINE_SURFACE needs its knots: WITH_KNOTS, QUASI_UNIFORM, UNIFORM or BEZIER",
                        )
                    })?,
            ),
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
    let (ku, kv) = match k {
        Some(k) => (
            knots(r, s, &lists(k, 0)?, &lists(k, 2)?)?,
            knots(r, s, &lists(k, 1)?, &lists(k, 3)?)?,
        ),
        None => (
            implied_knots(form, points.len(), du),
            implied_knots(form, points.first().map_or(0, Vec::len), dv),
        ),
    };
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

/// Whether an entity name is one of a surface (supported or not): what ISO 10303-42 calls
/// surfaces end in `_SURFACE` (or are PLANE), their complex forms hold one.
fn is_surface_entity(ty: &str) -> bool {
    ty.split('+').any(|part| {
        part == "PLANE" || part.ends_with("_SURFACE") || part.ends_with("_SURFACE_WITH_KNOTS")
    })
}
