//! Symmetry subalgebras of thesis Fig. 4.1, their intersections, complements and conjugation.

mod common;
use common::Rng;
use lie::symmetry::SymmetryKind;
use lie::{Subalgebra, Twist, SE3, SO3};
use nalgebra::Vector3;

const L: f64 = 100.0;

fn tw(v: [f64; 3], w: [f64; 3]) -> Twist<f64> {
    Twist::new(Vector3::from(v), Vector3::from(w))
}

/// Points of a canonical feature, to check that exp(λ) for λ ∈ 𝒢0 maps the feature to itself.
fn on_feature(kind: SymmetryKind, rng: &mut Rng) -> Vector3<f64> {
    let (a, b) = (rng.range(-50.0, 50.0), rng.range(-3.0, 3.0));
    match kind {
        SymmetryKind::Sphere => rng.unit_vector() * 20.0,
        SymmetryKind::Plane => Vector3::new(a, rng.range(-50.0, 50.0), 0.0),
        SymmetryKind::Cylinder => Vector3::new(10.0 * b.cos(), 10.0 * b.sin(), a),
        // Two planes x = 0 and y = 0 meeting along z.
        SymmetryKind::IntersectingPlanes => {
            if rng.uniform() < 0.5 {
                Vector3::new(0.0, rng.range(-50.0, 50.0), a)
            } else {
                Vector3::new(rng.range(-50.0, 50.0), 0.0, a)
            }
        }
        // Cone z = r (half angle 45°).
        SymmetryKind::Revolution => {
            let r = rng.range(1.0, 30.0);
            Vector3::new(r * b.cos(), r * b.sin(), r)
        }
        // Extrusion along z of the curve y = x² / 20.
        SymmetryKind::Extrusion => {
            let x = rng.range(-20.0, 20.0);
            Vector3::new(x, x * x / 20.0, a)
        }
        SymmetryKind::Sculptured => Vector3::new(a, 0.0, 0.0),
        // Helicoid with pitch h: (r cos t, r sin t, h t).
        SymmetryKind::Helicoid { pitch } => {
            let r = rng.range(1.0, 30.0);
            Vector3::new(r * b.cos(), r * b.sin(), pitch * b)
        }
    }
}

/// Distance from a point to the canonical feature.
fn distance_to_feature(kind: SymmetryKind, x: &Vector3<f64>) -> f64 {
    match kind {
        SymmetryKind::Sphere => (x.norm() - 20.0).abs(),
        SymmetryKind::Plane => x.z.abs(),
        SymmetryKind::Cylinder => (x.xy().norm() - 10.0).abs(),
        SymmetryKind::IntersectingPlanes => x.x.abs().min(x.y.abs()),
        SymmetryKind::Revolution => (x.z - x.xy().norm()).abs() / 2f64.sqrt(),
        SymmetryKind::Extrusion => (x.y - x.x * x.x / 20.0).abs(),
        SymmetryKind::Sculptured => 0.0,
        SymmetryKind::Helicoid { pitch } => {
            // On the helicoid iff atan2(y, x) ≡ z / h (mod 2π); measure the arc mismatch.
            let t = x.y.atan2(x.x) - x.z / pitch;
            let wrapped = (t + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
                - core::f64::consts::PI;
            wrapped.abs() * x.xy().norm()
        }
    }
}

#[test]
fn every_fig_4_1_row_has_its_subalgebra_and_dimension() {
    let expected = [
        (SymmetryKind::Sphere, 3, 3),
        (SymmetryKind::Plane, 3, 3),
        (SymmetryKind::Cylinder, 2, 4),
        (SymmetryKind::IntersectingPlanes, 1, 5),
        (SymmetryKind::Revolution, 1, 5),
        (SymmetryKind::Extrusion, 1, 5),
        (SymmetryKind::Sculptured, 0, 6),
        (SymmetryKind::Helicoid { pitch: 1.0 }, 1, 5),
    ];
    assert_eq!(expected.len(), SymmetryKind::ALL.len());
    let mut rng = Rng::new(41);
    for (kind, dim, quotient) in expected {
        let g0 = kind.canonical_subalgebra(L).unwrap();
        assert_eq!(g0.dim(), dim, "{kind:?}");
        assert_eq!(g0.quotient_dim(), quotient, "{kind:?}");
        assert_eq!(kind.configuration_space_dim(), quotient, "{kind:?}");
        assert!(
            g0.is_closed_under_bracket(),
            "{kind:?} is not a Lie subalgebra"
        );
        // Every element exp(λ), λ ∈ 𝒢0, maps the feature onto itself.
        for _ in 0..200 {
            let c: Vec<f64> = (0..dim).map(|_| rng.range(-2.0, 2.0) * L).collect();
            let g = SE3::exp(&g0.from_coordinates(&c));
            let x = on_feature(kind, &mut rng);
            assert!(
                distance_to_feature(kind, &x) < 1e-9,
                "{kind:?}: sample not on the feature"
            );
            let y = g.act_point(&x);
            assert!(
                distance_to_feature(kind, &y) < 1e-9,
                "{kind:?}: exp(λ) moved {x:?} off the feature to {y:?}"
            );
        }
        // And no direction of the complement does: each moves some point off the feature.
        if kind != SymmetryKind::Sculptured {
            for m in g0.complement().basis() {
                let g = SE3::exp(&m.scale(0.1 * L));
                let moved = (0..50)
                    .map(|_| on_feature(kind, &mut rng))
                    .map(|x| distance_to_feature(kind, &g.act_point(&x)))
                    .fold(0.0, f64::max);
                assert!(
                    moved > 1e-3,
                    "{kind:?}: complement direction {m:?} keeps the feature"
                );
            }
        }
    }
}

#[test]
fn two_planes_at_90_degrees_leave_exactly_the_translation_along_their_line() {
    // Top plane z = 10 (normal z) and side plane y = 5 (normal y): common line parallel to x.
    let top = Subalgebra::plane(&Vector3::new(0.0, 0.0, 10.0), &Vector3::z(), L).unwrap();
    let side = Subalgebra::plane(&Vector3::new(3.0, 5.0, 0.0), &Vector3::y(), L).unwrap();
    let both = top.intersection(&side).unwrap();
    assert_eq!(both.dim(), 1);
    let b = both.basis()[0];
    let sign = b.v.x.signum();
    let err = (b.scale(sign).to_vector() - tw([1.0, 0.0, 0.0], [0.0; 3]).to_vector()).norm();
    assert!(err <= 1e-15, "basis {b:?}, error {err:e}");
    // Rotated copies: the planes placed by a random pose intersect in the moved line.
    let mut rng = Rng::new(9);
    for _ in 0..100 {
        let g = SE3::from_parts(
            SO3::exp(&(rng.unit_vector() * rng.range(0.0, 3.1))),
            rng.unit_vector() * 200.0,
        );
        let both = top.conjugate(&g).intersection(&side.conjugate(&g)).unwrap();
        assert_eq!(both.dim(), 1);
        let d = g.act_vector(&Vector3::x());
        let b = both.basis()[0];
        let b = b.scale(b.v.dot(&d).signum());
        assert!(
            (b.v - d).norm() <= 1e-12 && b.omega.norm() <= 1e-14,
            "{b:?} vs {d:?}"
        );
    }
}

#[test]
fn plane_and_normal_cylinder_leave_exactly_the_rotation_about_the_axis() {
    let plane = Subalgebra::plane(&Vector3::new(0.0, 0.0, -4.0), &Vector3::z(), L).unwrap();
    let axis_point = Vector3::new(12.0, -7.0, 0.0);
    let cyl = Subalgebra::cylinder(&axis_point, &Vector3::z(), L).unwrap();
    let both = plane.intersection(&cyl).unwrap();
    assert_eq!(both.dim(), 1);
    let b = both.basis()[0];
    let b = b.scale(1.0 / b.omega.z);
    // Rotation about the axis line through q = (12, −7, ·): e_z × q = (7, 12, 0), so
    // ξ = (−e_z × q, e_z) = (−7, −12, 0 | 0, 0, 1).
    let expected = tw([-7.0, -12.0, 0.0], [0.0, 0.0, 1.0]);
    assert!(
        (b.to_vector() - expected.to_vector()).norm() <= 1e-12,
        "{b:?}"
    );
    let sub = lie::OneParameterSubgroup::rotation_about(&axis_point, &Vector3::z()).unwrap();
    assert!(both.contains(sub.generator()));
}

#[test]
fn intersections_of_thesis_4_2_combinations() {
    let o = Vector3::zeros();
    let plane_z = Subalgebra::plane(&o, &Vector3::z(), L).unwrap();
    // Two parallel planes: SE(2) (dimension 3).
    let plane_z2 = Subalgebra::plane(&Vector3::new(0.0, 0.0, 25.0), &Vector3::z(), L).unwrap();
    assert_eq!(plane_z.intersection(&plane_z2).unwrap().dim(), 3);
    // Three planes in general position: {0}.
    let px = Subalgebra::plane(&o, &Vector3::x(), L).unwrap();
    let py = Subalgebra::plane(&o, &Vector3::y(), L).unwrap();
    assert_eq!(
        plane_z
            .intersection(&px)
            .unwrap()
            .intersection(&py)
            .unwrap()
            .dim(),
        0
    );
    // Plane and a cylinder whose axis lies in a parallel plane: translation along the axis.
    let cyl_x = Subalgebra::cylinder(&Vector3::new(0.0, 0.0, 30.0), &Vector3::x(), L).unwrap();
    let both = plane_z.intersection(&cyl_x).unwrap();
    assert_eq!(both.dim(), 1);
    assert!(both.contains(&tw([1.0, 0.0, 0.0], [0.0; 3])));
    // Sphere and plane through its center: rotation about the normal through the center.
    let sphere = Subalgebra::sphere(&Vector3::new(1.0, 2.0, 0.0), L).unwrap();
    let both = sphere.intersection(&plane_z).unwrap();
    assert_eq!(both.dim(), 1);
    assert!(both.contains(&tw([2.0, -1.0, 0.0], [0.0, 0.0, 1.0])));
    // Coaxial cylinder and cone: rotation about the axis only.
    let cyl = Subalgebra::cylinder(&o, &Vector3::z(), L).unwrap();
    let cone = Subalgebra::revolution(&o, &Vector3::z(), L).unwrap();
    assert_eq!(cyl.intersection(&cone).unwrap().dim(), 1);
    // Nearly parallel planes (1e-6 rad apart) are resolved: the line remains.
    let tilted = Subalgebra::plane(&o, &Vector3::new(0.0, 1e-6, 1.0), L).unwrap();
    assert_eq!(plane_z.intersection(&tilted).unwrap().dim(), 1);
}

#[test]
fn complement_is_a_direct_orthogonal_sum() {
    let mut rng = Rng::new(12);
    for kind in SymmetryKind::ALL {
        let g0 = kind.canonical_subalgebra(L).unwrap();
        for _ in 0..20 {
            let g = SE3::from_parts(
                SO3::exp(&(rng.unit_vector() * 2.0)),
                rng.unit_vector() * 300.0,
            );
            let g = g0.conjugate(&g);
            let m0 = g.complement();
            assert_eq!(m0.dim() + g.dim(), 6, "{kind:?}");
            assert_eq!(g.sum(&m0).dim(), 6);
            assert_eq!(g.intersection(&m0).unwrap().dim(), 0);
            for a in g.basis() {
                for b in m0.basis() {
                    let ip = a.v.dot(&b.v) + L * L * a.omega.dot(&b.omega);
                    assert!(ip.abs() <= 1e-12, "{kind:?}: not orthogonal ({ip:e})");
                }
            }
            // Projection is idempotent and lands in the subspace.
            let xi = tw(
                [rng.normal(), rng.normal(), rng.normal()],
                [rng.normal(), rng.normal(), rng.normal()],
            );
            let p = g.project(&xi);
            assert!(g.contains(&p));
            assert!(
                (g.project(&p).to_vector() - p.to_vector()).norm()
                    <= 1e-12 * (1.0 + p.to_vector().norm())
            );
            assert!(m0.contains(&(xi - p)));
        }
    }
}

#[test]
fn conjugation_matches_placed_constructors() {
    // A feature placed by g0 has the subalgebra Ad_{g0}(𝒢0) (thesis §4.2).
    let mut rng = Rng::new(13);
    for _ in 0..100 {
        let g = SE3::from_parts(
            SO3::exp(&(rng.unit_vector() * rng.range(0.0, 3.1))),
            rng.unit_vector() * 150.0,
        );
        let o = *g.translation();
        let z = g.act_vector(&Vector3::z());
        let pairs = [
            (SymmetryKind::Plane, Subalgebra::plane(&o, &z, L).unwrap()),
            (SymmetryKind::Sphere, Subalgebra::sphere(&o, L).unwrap()),
            (
                SymmetryKind::Cylinder,
                Subalgebra::cylinder(&o, &z, L).unwrap(),
            ),
            (
                SymmetryKind::Revolution,
                Subalgebra::revolution(&o, &z, L).unwrap(),
            ),
            (
                SymmetryKind::Extrusion,
                Subalgebra::extrusion(&z, L).unwrap(),
            ),
            (
                SymmetryKind::Helicoid { pitch: 1.0 },
                Subalgebra::helicoid(&o, &z, 1.0, L).unwrap(),
            ),
        ];
        for (kind, placed) in pairs {
            let conj = kind.canonical_subalgebra(L).unwrap().conjugate(&g);
            assert!(conj.same_subspace(&placed), "{kind:?}");
        }
    }
}

#[test]
fn rank_decisions_do_not_depend_on_units() {
    // The same geometry in metres and in millimetres gives the same dimensions.
    for (scale, l) in [(1.0, 100.0), (1e-3, 0.1)] {
        let a = Subalgebra::plane(&Vector3::new(0.0, 0.0, 10.0 * scale), &Vector3::z(), l).unwrap();
        let b =
            Subalgebra::cylinder(&Vector3::new(5.0 * scale, 0.0, 0.0), &Vector3::z(), l).unwrap();
        assert_eq!(a.intersection(&b).unwrap().dim(), 1);
    }
}

#[test]
fn bad_inputs_are_errors() {
    let o = Vector3::zeros();
    assert!(matches!(
        Subalgebra::plane(&o, &Vector3::zeros(), L),
        Err(lie::Error::ZeroDirection { .. })
    ));
    assert!(matches!(
        Subalgebra::plane(&o, &Vector3::z(), 0.0),
        Err(lie::Error::NotPositive { .. })
    ));
    assert!(matches!(
        Subalgebra::plane(&o, &Vector3::z(), f64::NAN),
        Err(lie::Error::NotPositive { .. })
    ));
    assert!(matches!(
        Subalgebra::sphere(&Vector3::new(f64::NAN, 0.0, 0.0), L),
        Err(lie::Error::NonFinite { .. })
    ));
    assert!(matches!(
        Subalgebra::span(&[tw([f64::INFINITY, 0.0, 0.0], [0.0; 3])], L),
        Err(lie::Error::NonFinite { .. })
    ));
    let g = Subalgebra::full(L).unwrap();
    assert!(g.clone().with_tolerance(-1.0).is_err());
    let msg = Subalgebra::cylinder(&o, &Vector3::zeros(), L)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("cylinder axis") && msg.contains("zero length"),
        "{msg}"
    );
}
