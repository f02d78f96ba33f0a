//! Edges, corners and seams: queries beyond each edge and corner of a NURBS patch get the true
//! nearest boundary point (checked against a dense search of the boundary curves), and points near
//! the seam of a closed NURBS cylinder find their foot across the seam.

mod common;
use common::Rng;
use homing::{HomeSurface, Location, Side};
use lie::SE3;
use nalgebra::Vector3;
use surfaces::nurbs::{interpolate_grid, NurbsSurface};
use surfaces::{AnySurface, Face, Surface};

fn wavy_patch() -> NurbsSurface {
    let grid: Vec<Vec<Vector3<f64>>> = (0..7)
        .map(|i| {
            (0..6)
                .map(|j| {
                    let (x, y) = (10.0 * i as f64, 12.0 * j as f64);
                    Vector3::new(
                        x + 2.0 * (y / 20.0).sin(),
                        y,
                        5.0 * (x / 25.0).sin() * (y / 30.0).cos() + 0.02 * x * y / 10.0,
                    )
                })
                .collect()
        })
        .collect();
    interpolate_grid(&grid, 3, 3).unwrap()
}

/// Minimum distance from q to the boundary curves by dense sampling plus golden-section
/// refinement on each edge (an independent 1-D search).
fn boundary_distance(s: &NurbsSurface, q: &Vector3<f64>) -> f64 {
    let d = s.domain();
    let edges: [Box<dyn Fn(f64) -> Vector3<f64>>; 4] = [
        Box::new(|t| s.point(d.u.min, d.v.min + t * d.v.length())),
        Box::new(|t| s.point(d.u.max, d.v.min + t * d.v.length())),
        Box::new(|t| s.point(d.u.min + t * d.u.length(), d.v.min)),
        Box::new(|t| s.point(d.u.min + t * d.u.length(), d.v.max)),
    ];
    let mut best = f64::INFINITY;
    for e in &edges {
        let n = 1500;
        let mut k0 = 0;
        let mut b0 = f64::INFINITY;
        for k in 0..=n {
            let dd = (e(k as f64 / n as f64) - q).norm();
            if dd < b0 {
                (b0, k0) = (dd, k);
            }
        }
        let (mut a, mut b) = (
            ((k0 as f64) - 1.0).max(0.0) / n as f64,
            ((k0 as f64) + 1.0).min(n as f64) / n as f64,
        );
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..90 {
            let (c, dd) = (b - g * (b - a), a + g * (b - a));
            if (e(c) - q).norm() < (e(dd) - q).norm() {
                b = dd
            } else {
                a = c
            }
        }
        best = best.min(b0).min((e(0.5 * (a + b)) - q).norm());
    }
    best
}

#[test]
fn queries_beyond_edges_and_corners_find_the_nearest_boundary_point() {
    let s = wavy_patch();
    let face = Face::new("p", AnySurface::Nurbs(s.clone()), SE3::identity());
    let solver = HomeSurface::new(&face);
    let d = s.domain();
    let mut rng = Rng::new(77);
    let mut counts = [0usize; 2];
    // 200 queries beyond each of the four edges and 200 beyond each corner.
    for case in 0..8 {
        for _ in 0..200 {
            let (u, v) = match case {
                0 => (d.u.min, rng.range(d.v.min, d.v.max)),
                1 => (d.u.max, rng.range(d.v.min, d.v.max)),
                2 => (rng.range(d.u.min, d.u.max), d.v.min),
                3 => (rng.range(d.u.min, d.u.max), d.v.max),
                4 => (d.u.min, d.v.min),
                5 => (d.u.max, d.v.min),
                6 => (d.u.min, d.v.max),
                _ => (d.u.max, d.v.max),
            };
            let der = s.derivatives(u, v);
            // Outward in the tangent plane (away from the patch) plus a normal component.
            let n = der.du.cross(&der.dv).normalize();
            let out_u = if u == d.u.min {
                -der.du.normalize()
            } else if u == d.u.max {
                der.du.normalize()
            } else {
                Vector3::zeros()
            };
            let out_v = if v == d.v.min {
                -der.dv.normalize()
            } else if v == d.v.max {
                der.dv.normalize()
            } else {
                Vector3::zeros()
            };
            let q = der.point + (out_u + out_v) * rng.range(0.5, 30.0) + n * rng.range(-10.0, 10.0);
            let f = solver.foot_point(&q, None).unwrap();
            let dense = boundary_distance(&s, &q);
            let got = f.signed_distance.abs();
            assert!(got <= dense + 1e-9, "case {case}: foot at {got} but the boundary has a point at {dense} (q = {q:?}, foot {f:?})");
            // The foot is on the boundary here, never an interior perpendicular point farther away.
            assert!(
                matches!(f.location, Location::Edge(_) | Location::Corner(_, _)),
                "case {case}: {f:?}"
            );
            counts[usize::from(matches!(f.location, Location::Corner(_, _)))] += 1;
        }
    }
    assert!(
        counts[0] > 0 && counts[1] > 0,
        "edges {} corners {}",
        counts[0],
        counts[1]
    );
}

#[test]
fn edge_location_names_the_side() {
    let s = wavy_patch();
    let d = s.domain();
    let face = Face::new("p", AnySurface::Nurbs(s.clone()), SE3::identity());
    let solver = HomeSurface::new(&face);
    let der = s.derivatives(d.u.max, 0.5 * (d.v.min + d.v.max));
    let q = der.point + der.du.normalize() * 5.0;
    let f = solver.foot_point(&q, None).unwrap();
    assert_eq!(f.location, Location::Edge(Side::UMax));
}

/// A full NURBS cylinder of radius 10 (four rational quadratic quarter arcs, closed in u).
fn closed_cylinder() -> NurbsSurface {
    let w = 0.5f64.sqrt();
    let ring = [
        (1.0, 0.0, 1.0),
        (1.0, 1.0, w),
        (0.0, 1.0, 1.0),
        (-1.0, 1.0, w),
        (-1.0, 0.0, 1.0),
        (-1.0, -1.0, w),
        (0.0, -1.0, 1.0),
        (1.0, -1.0, w),
        (1.0, 0.0, 1.0),
    ];
    let pts: Vec<Vec<Vector3<f64>>> = ring
        .iter()
        .map(|(x, y, _)| {
            vec![
                Vector3::new(10.0 * x, 10.0 * y, 0.0),
                Vector3::new(10.0 * x, 10.0 * y, 40.0),
            ]
        })
        .collect();
    let wts: Vec<Vec<f64>> = ring.iter().map(|(_, _, w)| vec![*w, *w]).collect();
    let ku = vec![
        0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0,
    ];
    NurbsSurface::new(2, 1, ku, vec![0.0, 0.0, 1.0, 1.0], pts, Some(wts)).unwrap()
}

#[test]
fn seam_of_a_closed_nurbs_cylinder() {
    let s = closed_cylinder();
    assert!(s.is_closed_u() && !s.is_closed_v());
    let face = Face::new("c", AnySurface::Nurbs(s), SE3::identity());
    let solver = HomeSurface::new(&face);
    let mut rng = Rng::new(5);
    for _ in 0..400 {
        // Angles within ±0.05 rad of the seam at angle 0 (u = 0 ≡ u = 1).
        let a = rng.range(-0.05, 0.05);
        let r = rng.range(11.0, 30.0);
        let q = Vector3::new(r * a.cos(), r * a.sin(), rng.range(1.0, 39.0));
        // Warm start from the far side of the seam as well as cold.
        for warm in [None, Some((0.999, 0.5)), Some((0.001, 0.5))] {
            let f = solver.foot_point(&q, warm).unwrap();
            let expected = Vector3::new(10.0 * a.cos(), 10.0 * a.sin(), q.z);
            assert!(
                (f.point - expected).norm() <= 1e-9,
                "q = {q:?}, warm {warm:?}: {f:?}"
            );
            assert!((f.signed_distance - (r - 10.0)).abs() <= 1e-9);
            assert_eq!(f.location, Location::Interior, "the seam is not an edge");
        }
    }
}

#[test]
fn warm_starts_agree_with_cold_searches() {
    let s = wavy_patch();
    let face = Face::new("p", AnySurface::Nurbs(s.clone()), SE3::identity());
    let solver = HomeSurface::new(&face);
    let d = s.domain();
    let mut rng = Rng::new(8);
    for _ in 0..500 {
        let (u, v) = (rng.range(d.u.min, d.u.max), rng.range(d.v.min, d.v.max));
        let q = s.point(u, v) + rng.unit_vector() * rng.range(0.0, 3.0);
        let cold = solver.foot_point(&q, None).unwrap();
        // Warm from a nearby guess and from a bad one (the opposite corner): both must agree.
        for warm in [(u + 0.01, v - 0.01), (d.u.max - u, d.v.max - v)] {
            let w = solver.foot_point(&q, Some(warm)).unwrap();
            assert!(
                (w.signed_distance.abs() - cold.signed_distance.abs()).abs() <= 1e-9,
                "warm {warm:?}: {w:?} vs cold {cold:?}"
            );
        }
    }
}

/// The wavy patch bounded by edge loops: its natural boundary and a hole over the middle of its
/// parameter square, each side an exact iso-parameter B-spline curve of the surface. The foot
/// point is never farther than any point of the face that a brute-force search visits (a
/// 240 × 240 grid of the parameter square outside the hole, and the edges' own nearest points),
/// nor more than the grid's resolution nearer: an interior local minimum beside the hole is
/// found even when the box's own foot falls in the hole.
#[test]
fn a_holed_freeform_face_against_brute_force() {
    let s = wavy_patch();
    let mut rng = Rng::new(31);
    // Over the hole, above and below the surface.
    let n = holed_against_brute_force(
        &s,
        [0.3, 0.7, 0.3, 0.7],
        |s, d, rng| {
            let (u, v) = (
                rng.range(d.u.min + 0.3 * d.u.length(), d.u.min + 0.7 * d.u.length()),
                rng.range(d.v.min + 0.3 * d.v.length(), d.v.min + 0.7 * d.v.length()),
            );
            let der = s.derivatives(u, v);
            der.point + der.du.cross(&der.dv).normalize() * rng.range(-25.0, 25.0)
        },
        &mut rng,
    );
    eprintln!("wavy patch: {n} of 300 feet inside the loops, nearer than the boundary");
    // Two valleys, z = 3 cos(2π x / 30), the one at x = 15 in the hole: from far below between
    // them the box's foot is in the hole, the face's in the other valley (nearer than the
    // hole's edge).
    let rows: Vec<Vec<Vector3<f64>>> = (0..=24)
        .map(|i| {
            let x = 2.5 * i as f64;
            (0..=4)
                .map(|j| {
                    Vector3::new(
                        x,
                        15.0 * j as f64,
                        3.0 * (core::f64::consts::TAU * x / 30.0).cos(),
                    )
                })
                .collect()
        })
        .collect();
    let valleys = interpolate_grid(&rows, 3, 3).unwrap();
    let n = holed_against_brute_force(
        &valleys,
        [0.05, 0.45, 0.05, 0.95],
        |_, _, rng| {
            Vector3::new(
                rng.range(28.0, 30.0),
                rng.range(25.0, 35.0),
                rng.range(-42.0, -38.0),
            )
        },
        &mut rng,
    );
    eprintln!("two valleys: {n} of 300 feet inside the loops, nearer than the boundary");
    assert!(n > 250, "{n}");
}

/// The foot points of 300 queries on the surface `s` bounded by its natural boundary and a
/// hole (the fractions [u_a, u_b, v_a, v_b] of its parameter square) against brute force; the
/// number of feet inside the loops nearer than the boundary.
fn holed_against_brute_force(
    s: &NurbsSurface,
    hole: [f64; 4],
    query: impl Fn(&NurbsSurface, &surfaces::Domain, &mut Rng) -> Vector3<f64>,
    rng: &mut Rng,
) -> usize {
    use surfaces::boundary::{BoundaryLoop, EdgeCurve, FaceBoundary};
    use surfaces::nurbs::NurbsCurve;
    let d = s.domain();
    let (ua, ub) = (
        d.u.min + hole[0] * d.u.length(),
        d.u.min + hole[1] * d.u.length(),
    );
    let (va, vb) = (
        d.v.min + hole[2] * d.v.length(),
        d.v.min + hole[3] * d.v.length(),
    );
    let (p, q) = s.degrees();
    let grid = s.control_grid();
    // The iso-curve v = v0 (a B-spline in u whose control points are each row's curve at v0)
    // and u = u0 (likewise by columns).
    let iso_v = |v0: f64| {
        let cps = grid
            .iter()
            .map(|row| {
                NurbsCurve::new(q, s.knots_v().to_vec(), row.clone(), None)
                    .unwrap()
                    .eval(v0)
                    .point
            })
            .collect();
        NurbsCurve::new(p, s.knots_u().to_vec(), cps, None).unwrap()
    };
    let iso_u = |u0: f64| {
        let cps = (0..grid[0].len())
            .map(|j| {
                let col: Vec<Vector3<f64>> = grid.iter().map(|row| row[j]).collect();
                NurbsCurve::new(p, s.knots_u().to_vec(), col, None)
                    .unwrap()
                    .eval(u0)
                    .point
            })
            .collect();
        NurbsCurve::new(q, s.knots_v().to_vec(), cps, None).unwrap()
    };
    // A rectangle in (u, v), counterclockwise.
    let rect = |u0: f64, u1: f64, v0: f64, v1: f64, outer: bool| {
        BoundaryLoop::new(
            vec![
                EdgeCurve::Nurbs {
                    curve: iso_v(v0),
                    t0: u0,
                    t1: u1,
                },
                EdgeCurve::Nurbs {
                    curve: iso_u(u1),
                    t0: v0,
                    t1: v1,
                },
                EdgeCurve::Nurbs {
                    curve: iso_v(v1),
                    t0: u1,
                    t1: u0,
                },
                EdgeCurve::Nurbs {
                    curve: iso_u(u0),
                    t0: v1,
                    t1: v0,
                },
            ],
            vec![[u0, v0], [u1, v0], [u1, v1], [u0, v1]],
            outer,
        )
    };
    let boundary = FaceBoundary::new(
        vec![
            rect(d.u.min, d.u.max, d.v.min, d.v.max, true),
            rect(ua, ub, va, vb, false),
        ],
        None,
        None,
    );
    let face = Face::new("holed", AnySurface::Nurbs(s.clone()), SE3::identity())
        .bounded(boundary.clone())
        .unwrap();
    let solver = HomeSurface::new(&face);
    let n = 240;
    let mut dense = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (u, v) = (
                d.u.min + d.u.length() * i as f64 / n as f64,
                d.v.min + d.v.length() * j as f64 / n as f64,
            );
            if boundary.contains(u, v) {
                dense.push(s.point(u, v));
            }
        }
    }
    let mut interior_beside_the_hole = 0;
    for _ in 0..300 {
        let q = query(s, &d, rng);
        let f = solver.foot_point(&q, None).unwrap();
        let got = f.signed_distance.abs();
        let on_grid = dense
            .iter()
            .map(|p| (p - q).norm())
            .fold(f64::INFINITY, f64::min);
        let on_edges = boundary
            .loops
            .iter()
            .flat_map(|l| &l.edges)
            .map(|e| (e.nearest(&q) - q).norm())
            .fold(f64::INFINITY, f64::min);
        let brute = on_grid.min(on_edges);
        assert!(
            got <= brute + 1e-9,
            "q = {q:?}: ours {got}, a face point at {brute}"
        );
        assert!(
            got >= brute - 0.05,
            "q = {q:?}: ours {got}, brute force {brute}"
        );
        if matches!(f.location, Location::Interior) && got < on_edges - 1e-6 {
            interior_beside_the_hole += 1;
        }
    }
    interior_beside_the_hole
}
