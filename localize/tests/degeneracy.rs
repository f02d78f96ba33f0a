//! Degenerate inputs: points that cannot determine every motion return `Degenerate` with the
//! undetermined twists (one plane: 3; one cylinder: 2; two parallel planes: 3), and the pose is
//! still right modulo them.

mod common;
use common::*;
use lie::{CosetSpace, Subalgebra, SE3};
use localize::*;
use nalgebra::Vector3;
use surfaces::Model;

fn run(model: &Model, faces: &[&str], truth: &SE3<f64>, rng: &mut Rng) -> LocalizeResult {
    let mut m = Vec::new();
    for f in faces {
        let face = model.face(f).unwrap();
        let d = face.domain();
        for _ in 0..15 {
            let x = face.point(
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            );
            m.push(Measurement::new(truth.act_point(&x), *f));
        }
    }
    let p = Problem::new(model.clone(), &m).unwrap();
    let start = perturbed(truth, rng, 0.1, 2.0);
    localize(&p, &mut HongTan, &start, &LocalizeOptions::default(), None).unwrap()
}

#[test]
fn degenerate_inputs_report_their_free_twists() {
    let bracket = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(41);
    let l = bracket.size();
    let cases: [(&[&str], usize); 3] = [
        (&["base-bottom"], 3),
        (&["bore"], 2),
        (&["base-bottom", "base-top"], 3),
    ];
    for (faces, dim) in cases {
        let truth = random_pose(&mut rng);
        let r = run(&bracket, faces, &truth, &mut rng);
        assert_eq!(r.status, Status::Degenerate, "{faces:?}");
        assert_eq!(r.free_twists.len(), dim, "{faces:?}: {:?}", r.free_twists);
        // The free twists span the symmetry of the faces (thesis Fig. 4.1), and the pose is
        // right modulo that symmetry.
        let g0 = faces
            .iter()
            .map(|f| bracket.face(f).unwrap().symmetry(l).unwrap())
            .reduce(|a, b| a.intersection(&b).unwrap())
            .unwrap();
        let free = Subalgebra::span(&r.free_twists, l).unwrap();
        assert!(
            free.same_subspace(&g0),
            "{faces:?}: free twists are not the symmetry"
        );
        let space = CosetSpace::new(g0);
        assert!(space.distance(&truth, &r.pose).combined < 1e-8, "{faces:?}");
    }
    // A regular problem has none.
    let truth = random_pose(&mut rng);
    let r = run(
        &bracket,
        &["base-bottom", "upright-back", "left-base"],
        &truth,
        &mut rng,
    );
    assert!(r.free_twists.is_empty() && matches!(r.status, Status::Converged { .. }));
}

#[test]
fn every_strategy_reports_degeneracy() {
    let bracket = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(42);
    let truth = random_pose(&mut rng);
    let face = bracket.face("base-bottom").unwrap();
    let d = face.domain();
    let m: Vec<Measurement> = (0..20)
        .map(|_| {
            Measurement::new(
                truth.act_point(&face.point(
                    d.u.min + rng.uniform() * d.u.length(),
                    d.v.min + rng.uniform() * d.v.length(),
                )),
                "base-bottom",
            )
        })
        .collect();
    let p = Problem::new(bracket.clone(), &m).unwrap();
    for s in localize::Regular::ALL.map(|r| r.as_str()) {
        let r = localize(
            &p,
            s.parse::<localize::Regular>()
                .ok()
                .map(|r| r.strategy())
                .unwrap()
                .as_mut(),
            &perturbed(&truth, &mut rng, 0.2, 3.0),
            &LocalizeOptions::default(),
            None,
        )
        .unwrap();
        assert_eq!(r.status, Status::Degenerate, "{s}");
        assert_eq!(r.free_twists.len(), 3, "{s}");
        assert!(r.pose.to_homogeneous().iter().all(|x| x.is_finite()));
    }
}

#[test]
fn bad_inputs_are_errors() {
    let model = Model::catalog("bracket").unwrap();
    let m = |p: [f64; 3], f: &str| Measurement::new(Vector3::from(p), f);
    let e = Problem::new(
        model.clone(),
        &[m([0.0; 3], "base-top"), m([1.0, 0.0, 0.0], "base-top")],
    )
    .unwrap_err();
    assert!(e.to_string().contains("at least 3"), "{e}");
    let e = Problem::new(
        model.clone(),
        &[
            m([0.0; 3], "base-top"),
            m([f64::NAN, 0.0, 0.0], "base-top"),
            m([1.0; 3], "base-top"),
        ],
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("measurement 1") && e.to_string().contains("NaN"),
        "{e}"
    );
    let e = Problem::new(
        model.clone(),
        &[
            m([0.0; 3], "base-top"),
            m([1.0; 3], "nope"),
            m([2.0; 3], "base-top"),
        ],
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("'nope'") && e.to_string().contains("base-top"),
        "{e}"
    );
    let mut w = m([0.0; 3], "base-top");
    w.weight = -1.0;
    assert!(Problem::new(
        model.clone(),
        &[w, m([1.0; 3], "base-top"), m([2.0; 3], "base-top")]
    )
    .is_err());
    // Four points on faces that together fix all six motions: too few.
    let four = [
        m([0.0; 3], "base-top"),
        m([1.0; 3], "upright-back"),
        m([2.0; 3], "left-base"),
        m([3.0; 3], "bore"),
    ];
    let e = Problem::new(model.clone(), &four).unwrap_err();
    assert!(e.to_string().contains("at least 6"), "{e}");
    // Three points on one plane fix its three motions: enough.
    assert!(Problem::new(
        model.clone(),
        &[
            m([0.0; 3], "base-top"),
            m([1.0, 0.0, 0.0], "base-top"),
            m([0.0, 1.0, 0.0], "base-top")
        ]
    )
    .is_ok());
    let mut six = four.to_vec();
    six.extend([m([4.0; 3], "bore"), m([5.0; 3], "base-end")]);
    let p = Problem::new(model, &six).unwrap();
    let bad = LocalizeOptions::new().with_max_iterations(0);
    assert!(localize(&p, &mut HongTan, &SE3::identity(), &bad, None)
        .unwrap_err()
        .to_string()
        .contains("max_iterations"));
    let bad = LocalizeOptions::new().with_relative_decrease(-1.0);
    assert!(localize(&p, &mut HongTan, &SE3::identity(), &bad, None).is_err());
}
