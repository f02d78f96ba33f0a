//! One face: its surface, placement, outward orientation and loops as a bounded [`Face`];
//! its STEP surface type and its area (Green's theorem over the loops,
//! [`crate::boundary::area`]).

use super::loops::{loop_uv, read_loop, OnSurface, RawLoop};
use crate::any::AnySurface;
use crate::boundary::area::{patch_area, signed_area_with, Strips};
use crate::boundary::periodic::periods;
use crate::boundary::{BoundaryLoop, EdgeCurve, FaceBoundary};
use crate::face::Face;
use crate::step::geometry::surfaces::surface;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use crate::surface::Surface;
use lie::SE3;
use nalgebra::Vector3;

/// One face: its surface, placement, orientation and loops; its STEP surface type and area.
///
/// A loop that goes once round the periodic direction u without a seam edge (a full cylinder
/// bounded by two circles, a spherical cap by one, as some writers give them) is not closed in
/// the unwrapped parameter plane: it is closed there by the level v = V, up from its end, back
/// along V and down to its start. With V above every such loop, the even-odd rule gives the
/// band between two of them; a face with an odd number of them holds a pole, and V is the
/// domain's end on the side the loops' orientation puts the face (the face lies left of its
/// loops seen from its outward normal: above a loop that runs towards +u when the face agrees
/// with ψ_u × ψ_v). Its area is the sum of the closed polygons' signed areas (the levels
/// cancel), less the holes'.
pub(crate) fn face(r: &Reader<'_>, f: u64, p: &[Value], id: &str) -> R<ReadFace> {
    let bounds = r.list(f, p, 1)?;
    let surface_ref = r.reference(f, p, 2)?;
    let (ty, placed) = surface(r, surface_ref)?;
    let (surface, mut placement, mut uv_map) = (placed.surface, placed.placement, placed.uv);
    let mut reversed = placed.reversed;
    let mut raws = Vec::new();
    for b in bounds {
        raws.extend(read_loop(r, f, b, surface_ref)?);
    }
    if raws.is_empty() {
        return Err(r.err(Some(f), "the face has no edge loop"));
    }
    // A CONICAL_SURFACE is both nappes: a face beyond the apex (EUCLID writes them) lies on
    // the other one, this crate's cone turned half a turn about its x-axis. There the file's
    // normal ψ_u × ψ_v points towards the axis (its radius R + v sin α is negative), against
    // this cone's outward one, and the file's (u, v) run otherwise (its pcurves are not read).
    if let AnySurface::Cone(_) = surface {
        let first = placement.inverse_act_point(&raws[0].edges[0].point(0.0));
        if first.z < -1e-9 * (1.0 + first.norm()) {
            placement = placement
                * SE3::from_axis_angle(&Vector3::x(), core::f64::consts::PI, Vector3::zeros())
                    .map_err(|e| r.err(Some(f), e.to_string()))?;
            reversed = !reversed;
            uv_map = None;
        }
    }
    // The face's normal against the natural normal of this crate's surface.
    let same_sense = (r.boolean(f, p, 3)? != reversed) != r.flip;
    let local = placement.inverse();
    let (period_u, period_v) = periods(&surface.domain());
    let on = OnSurface {
        f,
        surface: &surface,
        local: &local,
        map: uv_map,
        same_sense,
        grid: Default::default(),
    };
    let polygon = |l: &RawLoop, refine: usize| loop_uv(r, &on, l, refine, period_u, period_v);
    // The polygons of the point-in-face test: 2° pieces, 4× finer where an ellipse or a
    // B-spline edge lies on a curved surface (its image in (u, v) bends there).
    let mut base = Vec::new();
    let mut edges = (0, 0);
    for l in &raws {
        let bends = !matches!(surface, AnySurface::Plane(_))
            && l.edges
                .iter()
                .any(|e| matches!(e, EdgeCurve::Ellipse { .. } | EdgeCurve::Nurbs { .. }));
        let (uv, given) = polygon(l, if bends { 4 } else { 1 })?;
        edges.0 += given;
        edges.1 += l.edges.len();
        base.push(uv);
    }
    // How many times each loop goes round u (and v).
    let mut turns = Vec::new();
    for (l, uv) in raws.iter().zip(&base) {
        let (Some(first), Some(last)) = (uv.first(), uv.last()) else {
            return Err(r.err(Some(l.n), "an edge loop without points"));
        };
        let round =
            |i: usize, p: Option<f64>| p.map_or(0.0, |p| ((last[i] - first[i]) / p).round());
        let (ku, kv) = (round(0, period_u), round(1, period_v));
        if kv != 0.0 || ku.abs() > 1.0 {
            return Err(r.err(Some(l.n), "the loop runs round the surface's v direction, or more than once round u, without a seam edge: not supported yet"));
        }
        turns.push(ku);
    }
    let (level, shift) = closing_level(r, f, &surface, same_sense, &raws, &base, &turns, period_v)?;
    // A loop's polygon shifted and closed; the closing sides in `pieces` steps each (the
    // area's integrands vary along them).
    let close = |mut uv: Vec<[f64; 2]>, i: usize, pieces: usize| {
        let k = turns[i];
        for p in &mut uv {
            p[1] += shift[i];
        }
        if let (Some(p), Some(v_level), Some(&[u0, v0])) = (period_u, level, uv.first()) {
            if k != 0.0 {
                for to in [[u0 + k * p, v0], [u0 + k * p, v_level], [u0, v_level]] {
                    let from = uv.last().copied().unwrap_or(to);
                    for s in 1..=pieces {
                        let t = s as f64 / pieces as f64;
                        uv.push([
                            from[0] + t * (to[0] - from[0]),
                            from[1] + t * (to[1] - from[1]),
                        ]);
                    }
                }
            }
        }
        uv
    };
    // Each loop's signed area: Green's theorem on 4× and 8× finer polygons, extrapolated
    // (Richardson: the trapezoidal error is c h² on the curved edges).
    // (On a B-spline face every vertex costs a strip integral: refinements 2 and 4 there.)
    let coarse = if matches!(surface, AnySurface::Nurbs(_)) {
        2
    } else {
        4
    };
    let mut signed = Vec::new();
    let strips = Strips::default();
    for (i, l) in raws.iter().enumerate() {
        let a4 = signed_area_with(
            &surface,
            &close(polygon(l, coarse)?.0, i, coarse * 64),
            Some(&strips),
        );
        let a8 = signed_area_with(
            &surface,
            &close(polygon(l, 2 * coarse)?.0, i, 2 * coarse * 64),
            Some(&strips),
        );
        signed.push((4.0 * a8 - a4) / 3.0);
    }
    let winding = turns.iter().any(|k| *k != 0.0);
    let mut loops: Vec<BoundaryLoop> = raws
        .iter()
        .zip(base)
        .zip(&turns)
        .enumerate()
        .map(|(i, ((l, uv), &k))| BoundaryLoop {
            edges: l.edges.clone(),
            uv: close(uv, i, 1),
            // With loops round u, those are the outer ones; the others are holes.
            outer: if winding { k != 0.0 } else { l.outer },
        })
        .collect();
    if !loops.iter().any(|l| l.outer) {
        // Writers may give every loop as a FACE_BOUND: the outer one encloses the most.
        if let Some(k) =
            (0..loops.len()).max_by(|&a, &b| signed[a].abs().total_cmp(&signed[b].abs()))
        {
            loops[k].outer = true;
        }
    }
    // A B-spline face bounded by its natural boundary (one loop, every point on the box's
    // edges): its area is that of the whole patch.
    let natural = match &surface {
        AnySurface::Nurbs(n) => {
            let d = n.domain();
            let e = 1e-6 * (d.u.length() + d.v.length());
            let on_edge = |p: &[f64; 2]| {
                (p[0] - d.u.min).abs() < e
                    || (p[0] - d.u.max).abs() < e
                    || (p[1] - d.v.min).abs() < e
                    || (p[1] - d.v.max).abs() < e
            };
            loops.len() == 1 && loops[0].uv.iter().all(on_edge)
        }
        _ => false,
    };
    let holes: f64 = loops
        .iter()
        .zip(&signed)
        .filter(|(l, _)| !l.outer)
        .map(|(_, a)| a.abs())
        .sum();
    let area = match &surface {
        AnySurface::Nurbs(n) if natural => patch_area(n),
        // The closed polygons' signed areas, each in the direction its bound gives it.
        _ if winding => {
            raws.iter()
                .zip(&signed)
                .zip(&turns)
                .filter(|(_, k)| **k != 0.0)
                .map(|((l, a), _)| if l.sense { *a } else { -a })
                .sum::<f64>()
                .abs()
                - holes
        }
        _ => {
            loops
                .iter()
                .zip(&signed)
                .filter(|(l, _)| l.outer)
                .map(|(_, a)| a.abs())
                .sum::<f64>()
                - holes
        }
    };
    let boundary = FaceBoundary::new(loops, period_u, period_v);
    let face = Face::new(id, surface, placement)
        .reversed(!same_sense)
        .bounded(boundary)
        .map_err(|e| r.err(Some(f), e.to_string()))?;
    let warnings = raws
        .iter()
        .flat_map(|l| l.snapped.iter().cloned())
        .collect();
    Ok(ReadFace {
        face,
        surface_type: ty,
        area,
        edges,
        warnings,
    })
}

/// A face read from the file: the face, its STEP surface type, its area, (its edge uses whose
/// (u, v) came from a PCURVE, all its edge uses), and the warnings about it.
pub(crate) struct ReadFace {
    pub(crate) face: Face,
    pub(crate) surface_type: String,
    pub(crate) area: f64,
    pub(crate) edges: (usize, usize),
    pub(crate) warnings: Vec<String>,
}

/// The level V at which the loops that go round u are closed (none without such loops), and
/// the shift in v of each loop. Seen from the outward normal a face lies left of its loops:
/// above (+v) a loop that runs towards +u when the face's normal is ψ_u × ψ_v. On a surface
/// closed in v (a torus) the loops' order is cyclic: the lowest loop moves up a period until
/// the face lies below the highest one (between two loops). Then V lies above them all when
/// they are even in number; with an odd number the face holds a pole, and V is the end of the v
/// domain on the face's side of the highest loop.
#[allow(clippy::too_many_arguments)]
fn closing_level(
    r: &Reader<'_>,
    f: u64,
    surface: &AnySurface,
    same_sense: bool,
    raws: &[RawLoop],
    base: &[Vec<[f64; 2]>],
    turns: &[f64],
    period_v: Option<f64>,
) -> R<(Option<f64>, Vec<f64>)> {
    let mut shift = vec![0.0; raws.len()];
    let round: Vec<usize> = (0..raws.len()).filter(|&i| turns[i] != 0.0).collect();
    let face_above = |i: usize| ((turns[i] > 0.0) == raws[i].sense) == same_sense;
    let extreme = |shift: &[f64], high: bool| {
        let level = |i: &usize| {
            let vs = base[*i].iter().map(|p| p[1] + shift[*i]);
            if high {
                vs.fold(f64::NEG_INFINITY, f64::max)
            } else {
                -vs.fold(f64::INFINITY, f64::min)
            }
        };
        round
            .iter()
            .copied()
            .max_by(|a, b| level(a).total_cmp(&level(b)))
    };
    // A spindle torus: a face lies on its outer part (the apple, |v| ≤ v_c with
    // R + r cos v_c = 0) or on its inner part (the lemon, v_c ≤ v ≤ 2π − v_c), where the
    // outward normal is −ψ_u × ψ_v (the face lies on the other side of its loops). A face
    // with an odd number of loops round u holds a cusp on the axis, at the end of its part on
    // its side; the band of an even number lies between its lowest and highest loops.
    if let AnySurface::Torus(t) = surface {
        if t.is_spindle() {
            let v_c = (-t.major_radius() / t.minor_radius())
                .clamp(-1.0, 1.0)
                .acos();
            let tau = core::f64::consts::TAU;
            let slack = 1e-9;
            let lemon = |v: f64| t.major_radius() + t.minor_radius() * v.cos() < 0.0;
            let inner = base.iter().flatten().any(|p| lemon(p[1]));
            let (low_end, high_end) = if inner { (v_c, tau - v_c) } else { (-v_c, v_c) };
            // Every loop brought into its part's period (holes too: `close` shifts them).
            for (i, uv) in base.iter().enumerate() {
                let v0 = uv.first().map_or(0.0, |p| p[1]);
                shift[i] = -tau * ((v0 - (low_end + high_end) / 2.0 + tau / 2.0) / tau).floor();
            }
            let inside = base.iter().enumerate().all(|(i, uv)| {
                uv.iter().all(|p| {
                    let v = p[1] + shift[i];
                    v >= low_end - slack && v <= high_end + slack
                })
            });
            if !inside {
                return Err(r.err(
                    Some(f),
                    "a face of a spindle torus that crosses its cusps (from its outer part to its inner) is not supported yet",
                ));
            }
            let above = |i: usize| face_above(i) != inner;
            let Some(highest) = extreme(&shift, true) else {
                return Ok((None, shift));
            };
            if round.len() % 2 == 1 {
                let v = if above(highest) { high_end } else { low_end };
                return Ok((Some(v), shift));
            }
            // (The complement of such a band would hold both cusps.)
            let (Some(high), Some(low)) = (extreme(&shift, true), extreme(&shift, false)) else {
                return Ok((None, shift));
            };
            if above(high) || !above(low) {
                return Err(r.err(
                    Some(f),
                    "a face of a spindle torus that holds both its cusps is not supported yet",
                ));
            }
            let top = base[high]
                .iter()
                .map(|p| p[1] + shift[high])
                .fold(f64::NEG_INFINITY, f64::max);
            return Ok((Some(top), shift));
        }
    }
    let Some(mut highest) = extreme(&shift, true) else {
        return Ok((None, shift));
    };
    if let Some(p) = period_v {
        for _ in 0..round.len() {
            if !face_above(highest) {
                break;
            }
            if let Some(lowest) = extreme(&shift, false) {
                shift[lowest] += p;
            }
            highest = extreme(&shift, true).unwrap_or(highest);
        }
    }
    let top = base[highest]
        .iter()
        .map(|p| p[1] + shift[highest])
        .fold(f64::NEG_INFINITY, f64::max);
    if round.len() % 2 == 0 {
        return Ok((Some(top), shift));
    }
    let d = surface.domain().v;
    let v = if face_above(highest) { d.max } else { d.min };
    if !v.is_finite() {
        return Err(r.err(
            Some(f),
            "a loop round the surface bounds no finite face (the surface is open on the face's side)",
        ));
    }
    Ok((Some(v), shift))
}
