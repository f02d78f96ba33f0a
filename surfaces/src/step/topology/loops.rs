//! The loops of a face: its bounds as closed chains of edges (closure checked), and their
//! polygons in the surface's (u, v), from the edges' pcurves where these agree with the 3-D
//! edges, else from the edges projected onto the surface; unwrapped along periodic
//! directions, continued through poles and apexes.

use super::edges::{oriented_edge, EdgeUse};
use crate::any::AnySurface;
use crate::boundary::periodic::{gaps, unwrap};
use crate::boundary::EdgeCurve;
use crate::step::geometry::parameters::{parameters, SeedGrid};
use crate::step::geometry::placed::UvMap;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use crate::surface::{Interval, Surface};
use core::f64::consts::{PI, TAU};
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
    /// Gaps at shared vertices beyond the file's tolerance that the loop was closed across
    /// (the edges joined by a straight step), described for a warning.
    pub(crate) snapped: Vec<String>,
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
    // Closed: each edge starts where the previous ended, or, within the writer's tolerance
    // ([`Reader::tolerance`]), at the vertex they share. Beyond it, up to 100 times it and a
    // hundredth of the loop's extent, the loop is closed across the gap with a warning (the
    // topology says the edges meet: the writer's geometry is off by more than it states).
    let allowed = r.tolerance;
    let extent = edges
        .iter()
        .map(EdgeCurve::bounding_box)
        .reduce(|(a, b), (c, d)| (a.inf(&c), b.sup(&d)))
        .map_or(0.0, |(lo, hi)| (hi - lo).norm());
    let snap = (100.0 * allowed).min(0.01 * extent);
    let mut snapped = Vec::new();
    for (k, gap) in gaps(&edges) {
        let next = (k + 1) % edges.len();
        let shared = uses[k].vertices.1 == uses[next].vertices.0;
        if shared && gap <= allowed {
            continue;
        }
        if shared && gap <= snap {
            snapped.push(format!(
                "loop #{lp}: edge {} ends {gap:.3e} mm from where edge {} starts at the vertex they share, beyond the file's tolerance {} mm: closed across the gap",
                k + 1,
                next + 1,
                crate::limits::short(allowed)
            ));
            continue;
        }
        let hint = if shared {
            format!(
                " (at the vertex they share, more than 100 times the file's tolerance {} mm or a hundredth of the loop's extent apart): the file is corrupt",
                crate::limits::short(allowed)
            )
        } else {
            String::new()
        };
        return Err(r.err(
            Some(lp),
            format!(
                "the loop does not close: edge {} ends {gap:.3e} mm from where edge {} starts{hint}",
                k + 1,
                next + 1
            ),
        ));
    }
    Ok(Some(RawLoop {
        n: lp,
        edges,
        uses,
        outer: kind == "FACE_OUTER_BOUND",
        sense,
        snapped,
    }))
}

/// A face's surface as the loops' polygons need it: the face, the surface (local frame), model
/// → local, and the map of the file's (u, v) to this crate's.
pub(crate) struct OnSurface<'s> {
    pub(crate) f: u64,
    pub(crate) surface: &'s AnySurface,
    pub(crate) local: &'s SE3<f64>,
    pub(crate) map: Option<UvMap>,
    /// Whether the face's outward normal is the surface's natural normal ψ_u × ψ_v.
    pub(crate) same_sense: bool,
    /// The seed grid of the point inversion on a B-spline surface (made once per face).
    pub(crate) grid: SeedGrid,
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
        let here = parameters(r, on.f, on.surface, &q, prev, &on.grid)?;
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
                    uv.push(parameters(r, on.f, on.surface, &ql, prev, &on.grid)?);
                }
            }
            singular.push(on_axis(on.surface, &ql));
        }
    }
    // At a pole or apex u is arbitrary; the loop's image there runs along the pole's line
    // v = const from the u it arrived with to the u it leaves with (a hemisphere bounded by a
    // meridian circle: up one meridian, across the pole by π, down the other). The way round
    // is the one that keeps the face on the loop's left: towards −u at the top of the domain
    // and +u at its bottom when the face's loops run counter-clockwise in (u, v).
    let ccw = l.sense == on.same_sense;
    let (uv, singular) = through_poles(on.surface, &uv, &singular);
    let (uv, singular, jumps) = across_poles(on.surface, &uv, &singular, ccw);
    let mut uv = uv;
    for (k, period) in [(0, period_u), (1, period_v)] {
        if let Some(p) = period {
            let mut xs: Vec<f64> = uv.iter().map(|x| x[k]).collect();
            if k == 0 {
                // Unwrapped, except across a pole, where the way round was chosen above.
                for i in 1..xs.len() {
                    xs[i] = match jumps[i] {
                        Some(j) => xs[i - 1] + j,
                        None => xs[i] + ((xs[i - 1] - xs[i]) / p).round() * p,
                    };
                }
            } else {
                unwrap(&mut xs, p, None);
            }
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

/// The loop's samples with each run of samples at a pole or apex (`singular`) given the u of
/// the sample before it, and, when the u after it differs, a second point at the pole with
/// that u reached the way `ccw` asks for (its jump in u, exact, in the third vector: the
/// unwrapping takes it as it is). A run whose two sides share their u (a loop that touches
/// the pole and returns along the same meridian, or the seam's two sides) keeps one u.
fn across_poles(
    surface: &AnySurface,
    uv: &[[f64; 2]],
    singular: &[bool],
    ccw: bool,
) -> (Vec<[f64; 2]>, Vec<bool>, Vec<Option<f64>>) {
    let n = uv.len();
    if !singular.iter().any(|&s| s) || singular.iter().all(|&s| s) {
        return (uv.to_vec(), singular.to_vec(), vec![None; n]);
    }
    let d = surface.domain().v;
    let regular = |i: usize, step: isize| {
        let mut j = i;
        loop {
            j = (j as isize + step).rem_euclid(n as isize) as usize;
            if !singular[j] {
                return j;
            }
        }
    };
    let (mut out, mut sing, mut jumps) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        if !singular[i] {
            out.push(uv[i]);
            sing.push(false);
            jumps.push(None);
            continue;
        }
        let v = uv[i][1];
        let (before, after) = (uv[regular(i, -1)][0], uv[regular(i, 1)][0]);
        let first = i == 0 || !singular[i - 1];
        if !first {
            out.push([after, v]);
            sing.push(true);
            jumps.push(None);
            continue;
        }
        out.push([before, v]);
        sing.push(true);
        jumps.push(None);
        let turn = (after - before).rem_euclid(TAU);
        if turn < 1e-9 || TAU - turn < 1e-9 {
            continue;
        }
        // The top of the domain (a sphere's north pole) or its bottom (a cone's apex at v = 0).
        let top = (v - d.min).abs() > (d.max - v).abs();
        let jump = if top == ccw { turn - TAU } else { turn };
        out.push([before + jump, v]);
        sing.push(true);
        jumps.push(Some(jump));
    }
    (out, sing, jumps)
}

/// The loop's samples with a sample at the pole inserted where an edge crosses a sphere's
/// pole between two samples (a meridian arc through the pole sampled at an odd count): there
/// u turns by exactly π from one sample to the next, which no unwrapping can tell from −π. A
/// curve that passes near the pole without reaching it turns by less and needs nothing.
fn through_poles(
    surface: &AnySurface,
    uv: &[[f64; 2]],
    singular: &[bool],
) -> (Vec<[f64; 2]>, Vec<bool>) {
    let AnySurface::Sphere(_) = surface else {
        return (uv.to_vec(), singular.to_vec());
    };
    let (half_pi, n) = (std::f64::consts::FRAC_PI_2, uv.len());
    let (mut out, mut sing) = (Vec::with_capacity(n + 2), Vec::with_capacity(n + 2));
    for i in 0..n {
        out.push(uv[i]);
        sing.push(singular[i]);
        let j = (i + 1) % n;
        if n < 2 || singular[i] || singular[j] {
            continue;
        }
        let (a, b) = (uv[i], uv[j]);
        let turn = (b[0] - a[0]).rem_euclid(TAU);
        let same_side = a[1].signum() == b[1].signum();
        if same_side && (turn - PI).abs() <= 1e-7 && a[1].abs().min(b[1].abs()) > 0.0 {
            out.push([a[0], half_pi.copysign(a[1])]);
            sing.push(true);
        }
    }
    (out, sing)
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
