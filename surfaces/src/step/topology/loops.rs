//! The loops of a face: its bounds as closed chains of edges (closure checked), and their
//! polygons in the surface's (u, v), from the edges' pcurves where these agree with the 3-D
//! edges, else from the edges projected onto the surface; unwrapped along periodic
//! directions, continued through poles and apexes.

use super::edges::{oriented_edge, EdgeUse};
use crate::any::AnySurface;
use crate::boundary::periodic::{first_gap, unwrap};
use crate::boundary::EdgeCurve;
use crate::step::geometry::parameters::parameters;
use crate::step::geometry::placed::UvMap;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use crate::surface::{Interval, Surface};
use core::f64::consts::TAU;
use lie::SE3;
use nalgebra::Vector3;

/// A loop of a face as the file gives it: its edges (each from where the previous ended),
/// whether it is the FACE_OUTER_BOUND, and the bound's orientation flag.
pub(crate) struct RawLoop {
    pub(crate) n: u64,
    pub(crate) edges: Vec<EdgeCurve>,
    pub(crate) uses: Vec<EdgeUse>,
    pub(crate) outer: bool,
    pub(crate) sense: bool,
}

/// The loop of a face bound `b` (none for a VERTEX_LOOP, which has no extent), with the
/// pcurves of its edges that lie on the face's surface `surface`.
pub(crate) fn read_loop(r: &Reader<'_>, f: u64, b: &Value, surface: u64) -> R<Option<RawLoop>> {
    let b = b
        .as_ref_id()
        .ok_or_else(|| r.err(Some(f), "a face's bounds must be references"))?;
    let (kind, bp) = r.params(b, &["FACE_OUTER_BOUND", "FACE_BOUND"])?;
    let lp = r.reference(b, bp, 1)?;
    let sense = r.boolean(b, bp, 2).unwrap_or(true);
    if r.params(lp, &["VERTEX_LOOP"]).is_ok() {
        return Ok(None);
    }
    let (_, lpp) = r.params(lp, &["EDGE_LOOP"])?;
    let (mut edges, mut uses) = (Vec::new(), Vec::new());
    for oe in r.list(lp, lpp, 1)? {
        let oe = oe
            .as_ref_id()
            .ok_or_else(|| r.err(Some(lp), "a loop's edges must be references"))?;
        let (e, u) = oriented_edge(r, oe, surface)?;
        edges.push(e);
        uses.push(u);
    }
    if edges.is_empty() {
        return Err(r.err(Some(lp), "an edge loop without edges"));
    }
    // Closed: each edge starts where the previous ended.
    if let Some((k, gap)) = first_gap(&edges) {
        return Err(r.err(
            Some(lp),
            format!(
                "the loop does not close: edge {} ends {gap:.3e} mm from where edge {} starts",
                k + 1,
                (k + 1) % edges.len() + 1
            ),
        ));
    }
    Ok(Some(RawLoop {
        n: lp,
        edges,
        uses,
        outer: kind == "FACE_OUTER_BOUND",
        sense,
    }))
}

/// A face's surface as the loops' polygons need it: the face, the surface (local frame), model
/// → local, and the map of the file's (u, v) to this crate's.
pub(crate) struct OnSurface<'s> {
    pub(crate) f: u64,
    pub(crate) surface: &'s AnySurface,
    pub(crate) local: &'s SE3<f64>,
    pub(crate) map: Option<UvMap>,
}

/// The (u, v) of an edge's samples at the fractions `fractions` from a pcurve on the face's
/// surface, when one is read here and every sample it gives lies on the 3-D edge's sample
/// (within 1e-6 of the surface's size: the writer's tolerance); `None` otherwise. Angles are
/// brought to the turn of this crate's parameters at the middle sample (one point projected).
fn pcurve_uv(
    r: &Reader<'_>,
    on: &OnSurface<'_>,
    edge: &EdgeCurve,
    using: &EdgeUse,
    fractions: &[f64],
    prev: Option<[f64; 2]>,
) -> R<Option<Vec<[f64; 2]>>> {
    let (Some(map), Some((f0, f1))) = (on.map, using.file) else {
        return Ok(None);
    };
    let tol = 1e-6 * (1.0 + on.surface.size());
    // Checked at every fourth sample and the last (a smooth curve between them).
    let last = fractions.len().saturating_sub(1);
    let Some(mut uv) = using.pcurves.iter().find_map(|c| {
        fractions
            .iter()
            .enumerate()
            .map(|(k, &s)| {
                let uv = c.uv(f0 + (f1 - f0) * s, &map);
                let ok = uv.iter().all(|x| x.is_finite())
                    && (k % 4 != 0 && k != last || {
                        let q = on.local.act_point(&edge.point(s));
                        (on.surface.point(uv[0], uv[1]) - q).norm() <= tol
                    });
                ok.then_some(uv)
            })
            .collect::<Option<Vec<[f64; 2]>>>()
    }) else {
        return Ok(None);
    };
    if map.turns.iter().any(|&t| t) && !uv.is_empty() {
        let k = uv.len() / 2;
        let q = on.local.act_point(&edge.point(fractions[k]));
        let here = parameters(r, on.f, on.surface, &q, prev)?;
        for i in 0..2 {
            if map.turns[i] {
                let shift = TAU * ((here[i] - uv[k][i]) / TAU).round();
                for p in &mut uv {
                    p[i] += shift;
                }
            }
        }
    }
    // In the surface's domain (a B-spline surface is evaluated at its box's edge beyond it),
    // except along periodic directions.
    let d = on.surface.domain();
    let inside = |x: f64, i: &Interval, periodic: bool| {
        periodic || !i.is_bounded() || i.contains(x, 1e-9 * (1.0 + i.length()))
    };
    if !uv
        .iter()
        .all(|p| inside(p[0], &d.u, d.periodic_u) && inside(p[1], &d.v, d.periodic_v))
    {
        return Ok(None);
    }
    Ok(Some(uv))
}

/// The closed polygon in (u, v) of a loop's edges, `refine` times finer than the edges'
/// samples on curved edges, unwrapped along periodic directions; and how many edges it took
/// from their pcurves (the others are projected onto the surface).
pub(crate) fn loop_uv(
    r: &Reader<'_>,
    on: &OnSurface<'_>,
    l: &RawLoop,
    refine: usize,
    period_u: Option<f64>,
    period_v: Option<f64>,
) -> R<(Vec<[f64; 2]>, usize)> {
    let mut uv: Vec<[f64; 2]> = Vec::new();
    let mut singular: Vec<bool> = Vec::new();
    let mut from_pcurves = 0;
    for (e, using) in l.edges.iter().zip(&l.uses) {
        let fractions = e.sample_fractions(refine);
        let fractions = &fractions[..fractions.len() - 1];
        let given = pcurve_uv(r, on, e, using, fractions, uv.last().copied())?;
        from_pcurves += usize::from(given.is_some());
        for (k, &s) in fractions.iter().enumerate() {
            let ql = on.local.act_point(&e.point(s));
            match &given {
                Some(g) => uv.push(g[k]),
                None => {
                    let prev = uv.last().copied();
                    uv.push(parameters(r, on.f, on.surface, &ql, prev)?);
                }
            }
            singular.push(on_axis(on.surface, &ql));
        }
    }
    // At a pole or apex u is arbitrary: continue from the previous sample.
    for i in 0..uv.len() {
        if singular[i] {
            let prev = if i > 0 {
                uv[i - 1][0]
            } else {
                uv[(i + 1) % uv.len()][0]
            };
            uv[i][0] = prev;
        }
    }
    for (k, period) in [(0, period_u), (1, period_v)] {
        if let Some(p) = period {
            let mut xs: Vec<f64> = uv.iter().map(|x| x[k]).collect();
            unwrap(&mut xs, p, None);
            for (x, t) in uv.iter_mut().zip(xs) {
                x[k] = t;
            }
        }
    }
    // A loop through a pole that goes once round in u (a hemisphere: up the seam, down the
    // seam on its other side, round the equator) closes across the pole: the samples after it
    // move by one period.
    if let (Some(p), Some(s)) = (period_u, singular.iter().position(|&x| x)) {
        if let (Some(first), Some(last)) = (uv.first().copied(), uv.last().copied()) {
            let turns = ((last[0] - first[0]) / p).round();
            if turns != 0.0 {
                for x in &mut uv[s + 1..] {
                    x[0] -= turns * p;
                }
            }
        }
    }
    Ok((uv, from_pcurves))
}

/// Whether a point (local frame) is at a singular point of the surface's parameters: a pole of
/// a sphere, the apex of a cone, where a surface of revolution meets its axis.
fn on_axis(s: &AnySurface, q: &Vector3<f64>) -> bool {
    let rho = q.xy().norm();
    match s {
        AnySurface::Sphere(sp) => rho <= 1e-9 * sp.radius(),
        AnySurface::Cone(_) => q.norm() <= 1e-9 * (1.0 + q.norm()) || rho <= 1e-12,
        AnySurface::Revolution(rev) => rho <= 1e-9 * (1.0 + rev.size()),
        _ => false,
    }
}
