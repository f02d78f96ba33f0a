//! [`HomeSurface`]: the foot-point solver of one face (thesis §2.5, Fig. 2.3-2.5).
//!
//! 1. Analytic surfaces: the closed form on the untrimmed surface; if
//!    it lands inside the trim box it is the answer.
//! 2. Otherwise (NURBS, swept surfaces, helicoids, aspheres, or a closed form outside the trim):
//!    Newton's method with an active set for the bounds from several seeds — the nearest reference points of a sampled
//!    grid found with a k-d tree (Fig. 2.5), plus the projected closed form — and the nearest
//!    result wins. The active set of the refinement handles edges and corners, so a query
//!    beyond an edge gets the true nearest boundary point, not a perpendicular foot.
//! 3. Warm start: from the previous parameters, accepted only if the result is at least as near
//!    as the nearest reference point (it is then not a worse local minimum than one the cold
//!    search would start from) and lies inside the box; a warm result held at a bound competes
//!    with the cold search, and otherwise the cold search runs.

use crate::closed_form::{closed_form_foot, LocalFoot};
use crate::error::{Error, Result};
use crate::foot::{FootPoint, Location, Side, Status};
use crate::kdtree::KdTree;
use crate::refine::{refine, ParamBox, Refined};
use lie::SE3;
use nalgebra::Vector3;
use surfaces::{AnySurface, Face, Surface};

/// Reference points of a face: parameters and local-frame points of a grid, in a k-d tree.
#[derive(Debug, Clone)]
struct Samples {
    params: Vec<(f64, f64)>,
    /// Grid indices (i, j) of each sample.
    cells: Vec<(i32, i32)>,
    tree: KdTree,
    /// The local-frame points, in grid order (index i · nv + j on a two-way grid).
    points: Vec<Vector3<f64>>,
    /// The grid's counts (nu, nv).
    dims: (usize, usize),
    /// For a face bounded by loops: whether each sample lies inside them.
    inside: Option<Vec<bool>>,
    /// The largest distance between grid neighbours (along u, v or a diagonal).
    spacing: f64,
}

/// The foot-point solver of one face. Build it once per face and query it many times.
#[derive(Debug, Clone)]
pub struct HomeSurface {
    face: Face,
    to_local: SE3<f64>,
    bounds: ParamBox,
    /// The reference grid, sampled on first use: most queries on analytic faces never need it
    /// (the closed form lands in the box), so a model of many planes costs no grids.
    samples: std::sync::OnceLock<Option<Samples>>,
    scale: f64,
    /// Number of reference points used as seeds in a cold search.
    seeds: usize,
}

fn grid_counts(s: &AnySurface) -> (usize, usize) {
    match s {
        AnySurface::Nurbs(n) => {
            let spans = |k: &[f64]| k.windows(2).filter(|w| w[1] > w[0]).count();
            let c = |n: usize| (4 * n + 1).clamp(17, 65);
            (c(spans(n.knots_u())), c(spans(n.knots_v())))
        }
        AnySurface::Extrusion(e) => ((8 * (e.curve().control_points().len())).clamp(33, 129), 1),
        AnySurface::Revolution(r) => (33, (8 * r.profile().control_points().len()).clamp(33, 129)),
        _ => (33, 33),
    }
}

impl HomeSurface {
    /// Prepares the solver of a face (samples the reference grid where one is needed).
    pub fn new(face: &Face) -> Self {
        let d = face.domain();
        let bounds = ParamBox {
            u: d.u,
            v: d.v,
            periodic_u: d.periodic_u,
            periodic_v: d.periodic_v,
        };
        let surface = face.surface();
        let scale = face.size().max(surface.size()).max(1e-9);
        Self {
            face: face.clone(),
            to_local: face.placement().inverse(),
            bounds,
            samples: std::sync::OnceLock::new(),
            scale,
            seeds: 4,
        }
    }

    /// The reference grid (sampled the first time it is asked for).
    fn samples(&self) -> Option<&Samples> {
        self.samples
            .get_or_init(|| {
                let surface = self.face.surface();
                let (nu, nv) = grid_counts(surface);
                let mut samples = sample(surface, &self.bounds, nu, nv);
                if let (Some(s), Some(b)) = (&mut samples, self.face.boundary()) {
                    s.inside = Some(s.params.iter().map(|&(u, v)| b.contains(u, v)).collect());
                }
                samples
            })
            .as_ref()
    }

    /// The estimated cost of one query in units of a closed-form query (1), for batching: 25 for
    /// faces solved by Newton's method.
    pub fn work_units(&self) -> usize {
        match self.face.surface() {
            AnySurface::Plane(_)
            | AnySurface::Sphere(_)
            | AnySurface::Cylinder(_)
            | AnySurface::Cone(_)
            | AnySurface::Torus(_)
            | AnySurface::Paraboloid(_) => 1,
            _ => 25,
        }
    }

    /// The face.
    pub fn face(&self) -> &Face {
        &self.face
    }

    /// The length scale used for tolerances.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    fn samples_near(&self, ql: &Vector3<f64>, k: usize) -> Option<Vec<(f64, usize)>> {
        self.samples().map(|s| {
            let mut out = Vec::with_capacity(k);
            s.tree.nearest(ql, k, &mut out);
            out
        })
    }

    /// The nearest point of the face to `q` (model frame), optionally warm-started from the
    /// parameters of a previous foot point. A face bounded by edge loops
    /// ([`surfaces::boundary`]): the foot on its parameter box when that lies inside the loops,
    /// else the nearest point of the loops' edges ([`Location::Boundary`]).
    pub fn foot_point(&self, q: &Vector3<f64>, warm: Option<(f64, f64)>) -> Result<FootPoint> {
        let f = self.foot_in_box(q, warm)?;
        let Some(b) = self.face.boundary() else {
            return Ok(f);
        };
        if b.contains(f.u, f.v) {
            return Ok(f);
        }
        let Some((p, l, e)) = b.nearest(q) else {
            return Ok(f);
        };
        let diff = q - p;
        let dist = diff.norm();
        // A freeform face can have another local minimum inside its loops, nearer than the
        // boundary: from the seeds inside the loops.
        if let Some(r) = self.interior_minimum(q, b, dist) {
            if r.dist2 < dist * dist {
                return Ok(self.finish(q, &r, f.status));
            }
        }
        // The surface's normal at the boundary point, for the side of q.
        let at = self.foot_in_box(&p, None)?;
        let sign = if diff.dot(&at.normal) < 0.0 {
            -1.0
        } else {
            1.0
        };
        Ok(FootPoint {
            point: p,
            normal: at.normal,
            u: at.u,
            v: at.v,
            signed_distance: sign * dist,
            location: Location::Boundary {
                loop_index: l,
                edge: e,
            },
            status: f.status,
            iterations: f.iterations,
        })
    }

    /// The nearest interior local minimum of the distance inside the loops of a bounded freeform
    /// face (B-spline, swept or custom surface) nearer than `reach` (the boundary's distance):
    /// Newton from the seeds of the reference grid (or the section or meridian samples) that lie
    /// inside the loops, or from both feet of a spindle torus; none on the other analytic
    /// surfaces, whose one interior minimum the closed form finds.
    fn interior_minimum(
        &self,
        q: &Vector3<f64>,
        b: &surfaces::boundary::FaceBoundary,
        reach: f64,
    ) -> Option<Refined> {
        let surface = self.face.surface();
        let ql = self.to_local.act_point(q);
        // A spindle torus has two: the feet on both tube circles of q's meridian plane.
        let spindle = match surface {
            AnySurface::Torus(t) if t.is_spindle() => crate::closed_form::spindle_feet(t, &ql),
            _ => None,
        };
        if spindle.is_none()
            && !matches!(
                surface,
                AnySurface::Nurbs(_)
                    | AnySurface::Extrusion(_)
                    | AnySurface::Revolution(_)
                    | AnySurface::Custom(_)
            )
        {
            return None;
        }
        let mut seeds = self.custom_seeds(&ql);
        seeds.extend(spindle.into_iter().flatten());
        if let (true, Some(s)) = (
            matches!(surface, AnySurface::Nurbs(_) | AnySurface::Custom(_)),
            self.samples(),
        ) {
            seeds.extend(
                grid_minima(s, &ql, 8, reach)
                    .into_iter()
                    .map(|i| s.params[i]),
            );
        }
        let mut best: Option<Refined> = None;
        for (u, v) in seeds.into_iter().filter(|&(u, v)| b.contains(u, v)) {
            let r = refine(surface, &ql, u, v, &self.bounds, self.scale);
            let interior = r.at_u.is_none() && r.at_v.is_none() && b.contains(r.u, r.v);
            if interior && best.as_ref().is_none_or(|x| r.dist2 < x.dist2) {
                best = Some(r);
            }
        }
        best
    }

    /// The nearest point of the face's parameter box to `q`.
    fn foot_in_box(&self, q: &Vector3<f64>, warm: Option<(f64, f64)>) -> Result<FootPoint> {
        if !q.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { index: 0 });
        }
        let ql = self.to_local.act_point(q);
        let surface = self.face.surface();
        // The closed form on the untrimmed surface: the answer when it lands inside the box,
        // else (projected into the box) one more seed.
        let mut projected_closed_form = None;
        if let Some(lf) = closed_form_foot(surface, &ql) {
            let (pu, pv) = self.bounds.project(lf.u, lf.v);
            if (self.bounds.periodic_u || pu == lf.u) && (self.bounds.periodic_v || pv == lf.v) {
                return Ok(self.finish_closed(&ql, &lf, pu, pv));
            }
            // A plane (u, v isometric) and a cylinder (d² separates into a term of the angle
            // and one of the height) have their nearest box point in closed form too: the
            // clamped parameters, the angle to the nearer end of its range.
            if let Some((u, v, status)) = self.box_foot(surface, &ql, &lf) {
                let r = refine(surface, &ql, u, v, &self.bounds, self.scale);
                return Ok(self.finish(q, &r, status));
            }
            projected_closed_form = Some((pu, pv));
        }
        let mut warm_result = None;
        if let Some((u, v)) = warm {
            let r = refine(surface, &ql, u, v, &self.bounds, self.scale);
            // Accepted only if at least as near as the nearest reference point (then it is not a
            // worse local minimum than one the cold search would start from) and inside the box:
            // a minimum held at a bound is often a constrained local minimum beside a nearer
            // interior one (seen on the blade's patches and workpiece A's extrusion when the
            // points move by degrees per iteration), so it competes with the cold search.
            let bound = self
                .samples()
                .and_then(|s| s.tree.nearest_one(&ql))
                .map_or(f64::INFINITY, |x| x.0);
            let interior = r.at_u.is_none() && r.at_v.is_none();
            if r.dist2 <= bound * (1.0 + 1e-12) {
                if interior {
                    return Ok(self.finish(
                        q,
                        &r,
                        if r.degenerate {
                            Status::NonUnique
                        } else {
                            Status::Unique
                        },
                    ));
                }
                warm_result = Some(r);
            }
        }
        let mut seeds: Vec<(f64, f64)> = Vec::with_capacity(self.seeds + 8);
        if let (Some(n), Some(s)) = (self.samples_near(&ql, 2 * self.seeds), self.samples()) {
            // Distinct basins only: a reference point next to (within one grid cell of) a
            // nearer one would lead Newton to the same minimum.
            let mut chosen: Vec<(i32, i32)> = Vec::with_capacity(self.seeds);
            for (_, i) in &n {
                let c = s.cells[*i];
                if chosen.len() < self.seeds
                    && chosen
                        .iter()
                        .all(|d| (d.0 - c.0).abs() > 1 || (d.1 - c.1).abs() > 1)
                {
                    chosen.push(c);
                    seeds.push(s.params[*i]);
                }
            }
        }
        seeds.extend(projected_closed_form);
        seeds.extend(self.custom_seeds(&ql));
        if seeds.is_empty() {
            seeds.push(self.bounds.project(0.0, 0.0));
        }
        let mut best: Option<Refined> = None;
        let mut tie = false;
        if let Some(r) = warm_result {
            seeds.retain(|&(u, v)| (u, v) != (r.u, r.v));
            best = Some(r);
        }
        for (u, v) in seeds {
            let r = refine(surface, &ql, u, v, &self.bounds, self.scale);
            match &best {
                None => best = Some(r),
                Some(b) => {
                    let eps = 1e-12 * (b.dist2 + self.scale * self.scale * 1e-12);
                    if r.dist2 < b.dist2 - eps {
                        tie = false;
                        best = Some(r);
                    } else if (r.dist2 - b.dist2).abs() <= eps
                        && (r.point - b.point).norm() > 1e-6 * self.scale
                    {
                        tie = true;
                    }
                }
            }
        }
        let best = best.unwrap_or_else(|| refine(surface, &ql, 0.0, 0.0, &self.bounds, self.scale));
        let status = if tie || best.degenerate {
            Status::NonUnique
        } else {
            Status::Unique
        };
        Ok(self.finish(q, &best, status))
    }

    /// The nearest point of the parameter box of a plane or a cylinder to `ql` when the
    /// unconstrained foot `lf` lies outside it: (u, v, status); `None` for other surfaces and
    /// for a point on a cylinder's axis.
    fn box_foot(
        &self,
        surface: &AnySurface,
        ql: &Vector3<f64>,
        lf: &LocalFoot,
    ) -> Option<(f64, f64, Status)> {
        let b = &self.bounds;
        match surface {
            AnySurface::Plane(_) => {
                let (u, v) = b.project(lf.u, lf.v);
                Some((u, v, Status::Unique))
            }
            AnySurface::Cylinder(_) if lf.status == Status::Unique && ql.xy().norm() > 0.0 => {
                let tau = core::f64::consts::TAU;
                let v = b.project(lf.u, lf.v).1;
                let (lo, hi) = (b.u.min, b.u.max);
                if b.periodic_u || !(lo.is_finite() && hi.is_finite()) || hi - lo >= tau {
                    return Some((b.project(lf.u, lf.v).0, v, Status::Unique));
                }
                let w = lo + (lf.u - lo).rem_euclid(tau);
                if w <= hi {
                    return Some((w, v, Status::Unique));
                }
                let (to_hi, to_lo) = (w - hi, lo + tau - w);
                let status = if (to_hi - to_lo).abs() <= 1e-12 * tau {
                    Status::NonUnique
                } else {
                    Status::Unique
                };
                Some((if to_hi <= to_lo { hi } else { lo }, v, status))
            }
            _ => None,
        }
    }

    /// Seeds that the reference grid cannot give: the meridian of
    /// surfaces of revolution, the turns of a helicoid, the section of an extrusion.
    fn custom_seeds(&self, ql: &Vector3<f64>) -> Vec<(f64, f64)> {
        let surface = self.face.surface();
        let mut out = Vec::new();
        let phi = ql.y.atan2(ql.x).rem_euclid(core::f64::consts::TAU);
        match surface {
            AnySurface::Helicoid(h) => {
                // |z − h u*| ≤ ρ at the minimum: sample that range of turns.
                let rho = ql.xy().norm();
                let c = ql.z / h.pitch();
                let half = rho / h.pitch().abs() + core::f64::consts::PI;
                let n = ((2.0 * half) / (core::f64::consts::PI / 8.0))
                    .ceil()
                    .min(256.0) as usize;
                for k in 0..=n {
                    let u = c - half + 2.0 * half * k as f64 / n as f64;
                    out.push(self.bounds.project(u, rho * (phi - u).cos()));
                }
            }
            AnySurface::Extrusion(_) => {
                if let Some(s) = self.samples() {
                    let mut near = Vec::new();
                    s.tree
                        .nearest(&Vector3::new(ql.x, ql.y, 0.0), self.seeds, &mut near);
                    out.extend(
                        near.iter()
                            .map(|(_, i)| self.bounds.project(s.params[*i].0, ql.z)),
                    );
                }
            }
            AnySurface::Revolution(_) => {
                if let Some(s) = self.samples() {
                    let mut near = Vec::new();
                    let rho = ql.xy().norm();
                    s.tree
                        .nearest(&Vector3::new(rho, 0.0, ql.z), self.seeds, &mut near);
                    out.extend(
                        near.iter()
                            .map(|(_, i)| self.bounds.project(phi, s.params[*i].1)),
                    );
                }
            }
            _ => {}
        }
        out
    }

    /// A closed-form foot inside the box: no re-evaluation of the surface.
    fn finish_closed(&self, ql: &Vector3<f64>, lf: &LocalFoot, u: f64, v: f64) -> FootPoint {
        let g = self.face.placement();
        let o = self.face.orientation();
        let diff = ql - lf.point;
        let dist = diff.norm();
        let sign = if diff.dot(&lf.normal) * o < 0.0 {
            -1.0
        } else {
            1.0
        };
        let location = self.location(None, None, u, v);
        FootPoint {
            point: g.act_point(&lf.point),
            normal: g.act_vector(&lf.normal) * o,
            u,
            v,
            signed_distance: sign * dist,
            location,
            status: lf.status,
            iterations: 0,
        }
    }

    fn location(&self, at_u: Option<bool>, at_v: Option<bool>, u: f64, v: f64) -> Location {
        let b = &self.bounds;
        let side = |at: Option<bool>,
                    t: f64,
                    i: &surfaces::Interval,
                    periodic: bool,
                    lo: Side,
                    hi: Side| match at {
            Some(m) => Some(if m { hi } else { lo }),
            None if periodic => None,
            None if t <= i.min => Some(lo),
            None if t >= i.max => Some(hi),
            None => None,
        };
        match (
            side(at_u, u, &b.u, b.periodic_u, Side::UMin, Side::UMax),
            side(at_v, v, &b.v, b.periodic_v, Side::VMin, Side::VMax),
        ) {
            (None, None) => Location::Interior,
            (Some(s), None) | (None, Some(s)) => Location::Edge(s),
            (Some(a), Some(c)) => Location::Corner(a, c),
        }
    }

    fn finish(&self, q: &Vector3<f64>, r: &Refined, status: Status) -> FootPoint {
        let g = self.face.placement();
        let point = g.act_point(&r.point);
        let diff = q - point;
        let dist = diff.norm();
        // NURBS normals are ψ_u × ψ_v: reuse the last derivatives instead of evaluating again.
        let natural = match self.face.surface() {
            AnySurface::Nurbs(_) => {
                let n = r.cross.norm();
                (n > 0.0).then(|| g.act_vector(&(r.cross / n)) * self.face.orientation())
            }
            _ => self.face.outward_normal(r.u, r.v),
        };
        let normal = natural.unwrap_or_else(|| {
            if dist > 0.0 {
                diff / dist
            } else {
                g.act_vector(&Vector3::z())
            }
        });
        let sign = if diff.dot(&normal) < 0.0 { -1.0 } else { 1.0 };
        let location = self.location(r.at_u, r.at_v, r.u, r.v);
        FootPoint {
            point,
            normal,
            u: r.u,
            v: r.v,
            signed_distance: sign * dist,
            location,
            status,
            iterations: r.iterations,
        }
    }
}

/// The samples inside a bounded face's loops that are nearer `ql` than their grid neighbours
/// inside the loops (the discrete local minima of the distance: each lies by a basin of the
/// face), the `k` nearest of them within `reach` + the grid's spacing (a minimum nearer than
/// `reach` has a sample within the spacing of it).
fn grid_minima(s: &Samples, ql: &Vector3<f64>, k: usize, reach: f64) -> Vec<usize> {
    let Some(inside) = &s.inside else {
        return Vec::new();
    };
    let (nu, nv) = s.dims;
    if nu * nv != s.points.len() {
        return Vec::new();
    }
    let d2: Vec<f64> = s
        .points
        .iter()
        .zip(inside)
        .map(|(p, &i)| {
            if i {
                (p - ql).norm_squared()
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let cutoff = (reach + s.spacing).powi(2);
    let mut minima: Vec<usize> = (0..d2.len())
        .filter(|&idx| {
            let (i, j) = ((idx / nv) as i64, (idx % nv) as i64);
            d2[idx] < cutoff
                && (-1..=1).all(|di| {
                    (-1..=1).all(|dj| {
                        let (a, b) = (i + di, j + dj);
                        (di, dj) == (0, 0)
                            || a < 0
                            || b < 0
                            || a >= nu as i64
                            || b >= nv as i64
                            || d2[(a as usize) * nv + b as usize] >= d2[idx]
                    })
                })
        })
        .collect();
    minima.sort_by(|a, b| d2[*a].total_cmp(&d2[*b]));
    minima.truncate(k);
    minima
}

/// Samples the reference grid of a face: a bounded box in both directions, or for an
/// extrusion the section curve (v = 0), or for a surface of revolution the profile (u = 0).
fn sample(s: &AnySurface, b: &ParamBox, nu: usize, nv: usize) -> Option<Samples> {
    let lin = |i: usize, n: usize, lo: f64, hi: f64| {
        if n <= 1 {
            lo
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    };
    let mut params = Vec::new();
    let mut cells = Vec::new();
    match s {
        AnySurface::Extrusion(_) if b.u.is_bounded() => {
            for i in 0..nu {
                params.push((lin(i, nu, b.u.min, b.u.max), 0.0));
                cells.push((i as i32, 0));
            }
        }
        AnySurface::Revolution(_) if b.v.is_bounded() => {
            for j in 0..nv {
                params.push((0.0, lin(j, nv, b.v.min, b.v.max)));
                cells.push((0, j as i32));
            }
        }
        _ if b.u.is_bounded() && b.v.is_bounded() => {
            for i in 0..nu {
                for j in 0..nv {
                    params.push((lin(i, nu, b.u.min, b.u.max), lin(j, nv, b.v.min, b.v.max)));
                    cells.push((i as i32, j as i32));
                }
            }
        }
        _ => return None,
    }
    let points: Vec<Vector3<f64>> = params.iter().map(|(u, v)| s.point(*u, *v)).collect();
    let dims = cells.iter().fold((0, 0), |(a, b), &(i, j)| {
        (a.max(i as usize + 1), b.max(j as usize + 1))
    });
    let spacing = if dims.0 * dims.1 == points.len() {
        let at = |i: usize, j: usize| points[i * dims.1 + j];
        let mut h = 0.0f64;
        for i in 0..dims.0 {
            for j in 0..dims.1 {
                for (a, b) in [(i + 1, j), (i, j + 1), (i + 1, j + 1)] {
                    if a < dims.0 && b < dims.1 {
                        h = h.max((at(a, b) - at(i, j)).norm());
                    }
                }
                if i + 1 < dims.0 && j > 0 {
                    h = h.max((at(i + 1, j - 1) - at(i, j)).norm());
                }
            }
        }
        h
    } else {
        f64::INFINITY
    };
    Some(Samples {
        tree: KdTree::new(&points),
        params,
        cells,
        points,
        dims,
        inside: None,
        spacing,
    })
}
