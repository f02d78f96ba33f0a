//! PCURVEs: an edge's curve in the (u, v) parameters of a face's surface, as the writer gives
//! it beside the 3-D curve (SURFACE_CURVE, SEAM_CURVE).
//!
//! A PCURVE(name, surface, DEFINITIONAL_REPRESENTATION(name, (curve), context)) holds a 2-D
//! LINE, CIRCLE, ELLIPSE or B-spline curve in the file's parameters of that surface: angles in
//! the file's angle unit, lengths in its length unit, a B-spline surface's knot values. A
//! [`UvMap`](super::placed::UvMap) takes them to the parameters of this crate's surface (the same parametrization up
//! to an affine map in each coordinate). The loops' polygons are taken from the pcurves where
//! they agree with the 3-D edges (see the face reader); anything else here is not an error:
//! the 3-D edge is the geometry, and its projection the fallback.

use super::curves::{bspline_curve, trimmed_basis};
use super::placed::UvMap;
use crate::nurbs::NurbsCurve;
use crate::step::reader::{Reader, R};
use nalgebra::Vector2;

/// A 2-D curve of a pcurve, in the file's parameters of its surface.
pub(crate) enum Curve2 {
    /// p + t v.
    Line(Vector2<f64>, Vector2<f64>),
    /// c + a cos(k t) x + b sin(k t) y (a circle: a = b), k the angle unit in radians.
    Conic {
        c: Vector2<f64>,
        x: Vector2<f64>,
        a: f64,
        b: f64,
        k: f64,
    },
    /// A B-spline curve (z = 0), in the file's coordinates times `scale`.
    Spline(NurbsCurve, f64),
}

impl Curve2 {
    /// The point at the curve's parameter `t`, mapped by `map`.
    pub(crate) fn uv(&self, t: f64, map: &UvMap) -> [f64; 2] {
        let p = match self {
            Self::Line(p, v) => p + v * t,
            Self::Conic { c, x, a, b, k } => {
                let y = Vector2::new(-x.y, x.x);
                c + x * (a * (k * t).cos()) + y * (b * (k * t).sin())
            }
            Self::Spline(n, scale) => {
                let d = n.domain();
                let q = n.eval(d.clamp(t)).point / *scale;
                Vector2::new(q.x, q.y)
            }
        };
        map.apply(p)
    }
}

/// The 2-D curve of the pcurve `pc` when it lies on the surface `surface` and is of a type read
/// here; `None` otherwise (and for anything malformed: the 3-D edge is then projected).
pub(crate) fn on_surface(r: &Reader<'_>, pc: u64, surface: u64) -> Option<Curve2> {
    read(r, pc, surface).ok().flatten()
}

fn read(r: &Reader<'_>, pc: u64, surface: u64) -> R<Option<Curve2>> {
    let (_, p) = r.params(pc, &["PCURVE"])?;
    if r.reference(pc, p, 1)? != surface {
        return Ok(None);
    }
    let rep = r.reference(pc, p, 2)?;
    let (_, rp) = r.params(rep, &["DEFINITIONAL_REPRESENTATION"])?;
    let Some(c) = r.list(rep, rp, 1)?.first().and_then(|v| v.as_ref_id()) else {
        return Ok(None);
    };
    let (c, forward) = trimmed_basis(r, c, true)?;
    if !forward {
        // (A trimmed curve against its basis would run the edge's parameter backwards.)
        return Ok(None);
    }
    let inst = r.get(c)?;
    let raw = |n: u64| -> R<Vector2<f64>> {
        let q = r.coordinates(n)?;
        Ok(Vector2::new(q.x, q.y))
    };
    if let Some(l) = inst.part("LINE") {
        let o = raw(r.reference(c, &l.params, 1)?)?;
        let v = r.reference(c, &l.params, 2)?;
        let (_, vp) = r.params(v, &["VECTOR"])?;
        let d = r.ratios(r.reference(v, vp, 1)?)?;
        let m = r.number(v, vp, 2)?;
        return Ok(Some(Curve2::Line(o, Vector2::new(d.x, d.y) * m)));
    }
    let conic = |params: &[crate::step::part21::Value], a: f64, b: f64| -> R<Option<Curve2>> {
        let g = r.reference(c, params, 1)?;
        let (_, gp) = r.params(g, &["AXIS2_PLACEMENT_2D"])?;
        let o = raw(r.reference(g, gp, 1)?)?;
        let x = match gp.get(2).and_then(|v| v.as_ref_id()) {
            Some(d) => {
                let d = r.ratios(d)?;
                Vector2::new(d.x, d.y).normalize()
            }
            None => Vector2::x(),
        };
        Ok(
            (x.iter().all(|v| v.is_finite()) && a > 0.0 && b > 0.0).then_some(Curve2::Conic {
                c: o,
                x,
                a,
                b,
                k: r.angle,
            }),
        )
    };
    if let Some(e) = inst.part("CIRCLE") {
        let radius = r.number(c, &e.params, 2)?;
        return conic(&e.params, radius, radius);
    }
    if let Some(e) = inst.part("ELLIPSE") {
        let (a, b) = (r.number(c, &e.params, 2)?, r.number(c, &e.params, 3)?);
        return conic(&e.params, a, b);
    }
    if super::curves::is_bspline_curve(inst) {
        return Ok(Some(Curve2::Spline(bspline_curve(r, c)?, r.scale)));
    }
    Ok(None)
}
