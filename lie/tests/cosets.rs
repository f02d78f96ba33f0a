//! Coordinates on SE(3)/G0 (thesis eq. 4.8-4.9), equivalence modulo G0 and the coset distance.

mod common;
use common::Rng;
use lie::symmetry::SymmetryKind;
use lie::{CosetSpace, Subalgebra, Twist, SE3, SO3};
use nalgebra::Vector3;

const L: f64 = 50.0;

fn random_pose(rng: &mut Rng, angle: f64, dist: f64) -> SE3<f64> {
    SE3::from_parts(
        SO3::exp(&(rng.unit_vector() * rng.range(0.0, angle))),
        rng.unit_vector() * rng.range(0.0, dist),
    )
}

fn spaces() -> Vec<(SymmetryKind, CosetSpace<f64>)> {
    SymmetryKind::ALL
        .iter()
        .map(|k| (*k, CosetSpace::new(k.canonical_subalgebra(L).unwrap())))
        .collect()
}

#[test]
fn split_reconstructs_g_with_parts_in_m0_and_g0() {
    let mut rng = Rng::new(21);
    for (kind, space) in spaces() {
        for _ in 0..200 {
            let g = random_pose(&mut rng, 0.8, 40.0);
            let (m, lambda) = space.split(&g).unwrap();
            assert!(space.m0().contains(&m), "{kind:?}: m ∉ 𝓜0");
            assert!(space.g0().contains(&lambda), "{kind:?}: λ ∉ 𝒢0");
            let back = SE3::exp(&m) * SE3::exp(&lambda);
            let e = g.error_to(&back);
            assert!(
                e.rotation <= 1e-13 && e.translation <= 1e-11,
                "{kind:?}: {e:?}"
            );
        }
    }
}

#[test]
fn coordinates_do_not_depend_on_the_representative() {
    // Eq. (4.9) is well defined: gG0 and g·exp(λ)G0 have the same coordinates.
    let mut rng = Rng::new(22);
    for (kind, space) in spaces() {
        let n = space.g0().dim();
        for _ in 0..100 {
            let g = random_pose(&mut rng, 0.6, 30.0);
            let c: Vec<f64> = (0..n).map(|_| rng.range(-0.3, 0.3) * L).collect();
            let h = g * SE3::exp(&space.g0().from_coordinates(&c));
            let a = space.coordinates(&g).unwrap();
            let b = space.coordinates(&h).unwrap();
            assert!((a - b).norm() <= 1e-10 * L, "{kind:?}");
            // And exp(m̂) is a representative of the same coset.
            let rep = space.from_coordinates(space.coordinates(&g).unwrap().as_slice());
            assert!(space.equivalent(&rep, &g, 1e-9), "{kind:?}");
        }
    }
}

#[test]
fn equivalence_modulo_g0() {
    let mut rng = Rng::new(23);
    for (kind, space) in spaces() {
        let n = space.g0().dim();
        for _ in 0..100 {
            let g = random_pose(&mut rng, 3.1, 200.0);
            // Large motions along G0, including rotations beyond π about symmetry axes.
            let c: Vec<f64> = (0..n).map(|_| rng.range(-1.0, 1.0) * 2.0 * L).collect();
            let h = g * SE3::exp(&space.g0().from_coordinates(&c));
            assert!(
                space.equivalent(&g, &h, 1e-9),
                "{kind:?}: g·exp(λ) not equivalent to g"
            );
            let d = space.distance(&g, &h);
            assert!(d.combined <= 1e-9, "{kind:?}: distance {d:?}");
            // A motion along 𝓜0 of size 0.01·L is never equivalent.
            let m = space.m0().basis()[rng.next_u64() as usize % space.dim()];
            let k = h * SE3::exp(&m.scale(0.01 * L));
            assert!(
                !space.equivalent(&g, &k, 1e-6),
                "{kind:?}: an 𝓜0 motion was absorbed"
            );
        }
    }
}

#[test]
fn distance_between_planes_is_their_offset_and_tilt() {
    // Plane cosets: a pure offset along the normal and a pure tilt.
    let space = CosetSpace::new(Subalgebra::plane(&Vector3::zeros(), &Vector3::z(), L).unwrap());
    let g = SE3::identity();
    let mut rng = Rng::new(24);
    for _ in 0..50 {
        let offset = rng.range(0.0, 5.0);
        // Moving the plane by 'offset' along its normal and anywhere within it.
        let slide = SE3::exp(&Twist::new(
            Vector3::new(rng.range(-30.0, 30.0), rng.range(-30.0, 30.0), 0.0),
            Vector3::new(0.0, 0.0, rng.range(-2.0, 2.0)),
        ));
        let h = SE3::from_translation(Vector3::new(0.0, 0.0, offset)) * slide;
        let d = space.distance(&g, &h);
        assert!(
            (d.translation - offset).abs() <= 1e-9 && d.rotation <= 1e-10,
            "{d:?}"
        );
        // Tilt about the x-axis through the origin: the angle is the distance in rotation.
        let tilt = rng.range(0.01, 1.0);
        let h = SE3::from_axis_angle(&Vector3::x(), tilt, Vector3::zeros()).unwrap() * slide;
        let d = space.distance(&g, &h);
        assert!(
            (d.rotation - tilt).abs() <= 1e-9 && d.translation <= 1e-8,
            "{d:?} for tilt {tilt}"
        );
        // Symmetric.
        let e = space.distance(&h, &g);
        assert!((e.combined - d.combined).abs() <= 1e-9);
    }
}

#[test]
fn distance_of_trivial_g0_is_the_pose_error() {
    let space = CosetSpace::new(Subalgebra::trivial(L).unwrap());
    let mut rng = Rng::new(25);
    for _ in 0..50 {
        let a = random_pose(&mut rng, 3.0, 100.0);
        let b = random_pose(&mut rng, 3.0, 100.0);
        let d = space.distance(&a, &b);
        let rel = a.inverse() * b;
        assert!((d.rotation - rel.rotation().angle()).abs() <= 1e-12);
        assert!((d.translation - rel.translation().norm()).abs() <= 1e-10);
    }
}

#[test]
fn invalid_complement_is_rejected() {
    let g0 = Subalgebra::plane(&Vector3::zeros(), &Vector3::z(), L).unwrap();
    // 𝓜0 overlapping 𝒢0 (contains the x translation) is not a direct complement.
    let bad = Subalgebra::span(&[Twist::basis(0), Twist::basis(2), Twist::basis(3)], L).unwrap();
    let err = CosetSpace::with_complement(g0.clone(), bad).unwrap_err();
    assert!(err.to_string().contains("direct sum"), "{err}");
    // A non-orthogonal but direct complement is accepted and splits consistently.
    let skew = Subalgebra::span(
        &[
            Twist::basis(2),
            Twist::basis(3) + Twist::basis(0),
            Twist::basis(4),
        ],
        L,
    )
    .unwrap();
    let space = CosetSpace::with_complement(g0, skew).unwrap();
    let g = SE3::exp(&Twist::new(
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(0.1, -0.2, 0.3),
    ));
    let (m, l) = space.split(&g).unwrap();
    let back = SE3::exp(&m) * SE3::exp(&l);
    assert!(g.error_to(&back).translation <= 1e-12);
}

#[test]
fn reductive_complements_are_invariant_under_the_symmetry_group() {
    // For every Fig. 4.1 feature placed by a random pose, the complement about the point of the
    // symmetry axes nearest a random point is mapped onto itself by Ad(exp λ̂), λ ∈ 𝒢0 (checked
    // at the group level, independently of the bracket test inside), and 𝓜0 ⊕ 𝒢0 = se(3).
    let mut rng = Rng::new(808);
    for kind in SymmetryKind::ALL {
        for _ in 0..10 {
            let place = random_pose(&mut rng, 3.0, 200.0);
            let g0 = kind.canonical_subalgebra(L).unwrap().conjugate(&place);
            let near = rng.unit_vector() * rng.range(0.0, 300.0);
            let m0 = g0
                .reductive_complement(&near)
                .unwrap_or_else(|| panic!("{kind:?}: no reductive complement"));
            assert_eq!(m0.dim() + g0.dim(), 6, "{kind:?}");
            assert!(CosetSpace::with_complement(g0.clone(), m0.clone()).is_ok());
            for _ in 0..5 {
                let c: Vec<f64> = (0..g0.dim()).map(|_| rng.range(-1.0, 1.0) * L).collect();
                let h = SE3::exp(&g0.from_coordinates(&c));
                for b in m0.basis() {
                    let moved = h.adjoint_act(&b);
                    assert!(
                        m0.contains(&moved),
                        "{kind:?}: Ad(G0) moves a complement twist out of M0"
                    );
                }
            }
        }
    }
    // The metric complement about the origin is not invariant when the axis misses the origin.
    let g0 = SymmetryKind::Revolution
        .canonical_subalgebra(L)
        .unwrap()
        .conjugate(&SE3::from_translation(nalgebra::Vector3::new(
            100.0, 0.0, 0.0,
        )));
    let m0 = g0.complement();
    let h = SE3::exp(&g0.from_coordinates(&[0.5 * L]));
    assert!(m0.basis().iter().any(|b| !m0.contains(&h.adjoint_act(b))));
}
