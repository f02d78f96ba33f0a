//! Invariants of the executor and the updates: monotone objective (thesis eq. 2.30) for the
//! Variational and ICP updates, whose every step solves the least-squares problem of its
//! correspondences exactly; the backtracking acceptance rule checked against an independent
//! evaluation of the objective at every accepted pose; equivariance (localizing h·y gives h·g);
//! invariance under reordering the points; ICP and Variational agree for fixed correspondences
//! (they solve the same problem, eq. 2.10 and 2.19).

mod common;
use common::*;
use lie::SE3;
use localize::*;
use nalgebra::Vector3;
use surfaces::Model;

/// E(g) = Σ w d² by cold foot points (no warm start, no state of the run).
fn independent_objective(p: &Problem, g: &SE3<f64>) -> f64 {
    let (_, feet) = p.feet_at(g).unwrap();
    feet.iter()
        .zip(p.weights())
        .map(|(f, w)| w * f.signed_distance * f.signed_distance)
        .sum()
}

/// The objective history of a run and the poses its observer saw accepted.
fn run(
    p: &Problem,
    s: &mut dyn UpdateStrategy,
    start: &SE3<f64>,
    acceptance: Acceptance,
) -> (Vec<f64>, Vec<SE3<f64>>) {
    let opts = LocalizeOptions::new()
        .with_max_iterations(60)
        .with_acceptance(acceptance);
    let mut poses = vec![*start];
    let mut seen = |it: &Iteration| {
        if it.accepted {
            poses.push(it.pose)
        }
    };
    let r = localize(p, s, start, &opts, Some(&mut seen)).unwrap();
    (r.objective_history, poses)
}

/// Six noisy point sets on each of three catalog parts, with starts 25° off.
fn noisy_cases() -> Vec<(&'static str, Problem, SE3<f64>)> {
    let mut rng = Rng::new(31);
    let mut out = Vec::new();
    for name in ["bracket", "turbine-blade", "workpiece-a"] {
        let model = Model::catalog(name).unwrap();
        for _ in 0..6 {
            let truth = random_pose(&mut rng);
            let m = sample(&model, &truth, 50, &mut rng, 0.01, 0.02);
            let p = Problem::new(model.clone(), &m).unwrap();
            let start = perturbed(&truth, &mut rng, 25f64.to_radians(), 5.0);
            out.push((name, p, start));
        }
    }
    out
}

fn non_increasing(h: &[f64]) -> Option<(f64, f64)> {
    // Allow rounding of the sum itself.
    h.windows(2)
        .find(|w| w[1] > w[0] * (1.0 + 1e-12) + 1e-18)
        .map(|w| (w[0], w[1]))
}

#[test]
fn exact_least_squares_updates_are_monotone_without_a_safeguard() {
    // The Variational and ICP steps minimize Σ w‖g⁻¹y − x‖² exactly for fixed x, and new foot
    // points cannot be farther: E never increases (thesis eq. 2.30), with acceptance off.
    for (name, p, start) in noisy_cases() {
        for s in [&mut Variational as &mut dyn UpdateStrategy, &mut Icp] {
            let (h, _) = run(&p, s, &start, Acceptance::None);
            assert!(h.len() > 2, "{name}: the run must take steps");
            if let Some((a, b)) = non_increasing(&h) {
                panic!("{name} {}: {a} -> {b}", s.name());
            }
        }
    }
}

#[test]
fn backtracking_accepts_only_poses_that_truly_do_not_increase_the_objective() {
    // The rule is checked against an independent evaluation: E at every accepted pose with cold
    // foot points equals what the executor recorded, and does not increase. Menq from 25° on
    // the blade and the Tangent update on workpiece A take steps that the rule must shorten.
    let mut backtracked = 0;
    for (name, p, start) in noisy_cases() {
        for s in [
            &mut Tangent as &mut dyn UpdateStrategy,
            &mut Variational,
            &mut HongTan,
            &mut Menq::default(),
        ] {
            let (h, poses) = run(&p, s, &start, Acceptance::Backtracking);
            let plain = run(&p, s, &start, Acceptance::None).0;
            if h.len() > 1 && plain.len() > 1 && plain[1] > plain[0] {
                backtracked += 1;
            }
            let e: Vec<f64> = poses.iter().map(|g| independent_objective(&p, g)).collect();
            assert_eq!(e.len(), h.len());
            for (a, b) in e.iter().zip(&h) {
                assert!(
                    (a - b).abs() <= 1e-9 * a.max(1e-12),
                    "{name} {}: recorded {b}, independent {a}",
                    s.name()
                );
            }
            if let Some((a, b)) = non_increasing(&e) {
                panic!("{name} {}: independent objective {a} -> {b}", s.name());
            }
        }
    }
    assert!(
        backtracked > 0,
        "no run needed the rule: the test would not catch a broken one"
    );
}

#[test]
fn localization_is_equivariant_and_order_independent() {
    let model = Model::catalog("turbine-blade").unwrap();
    let mut rng = Rng::new(32);
    for _ in 0..4 {
        let truth = random_pose(&mut rng);
        let m = sample(&model, &truth, 60, &mut rng, 0.0, 0.01);
        let start = perturbed(&truth, &mut rng, 20f64.to_radians(), 3.0);
        let h = random_pose(&mut rng);
        let moved: Vec<Measurement> = m
            .iter()
            .map(|x| Measurement::new(h.act_point(&x.point), x.face.clone()))
            .collect();
        let mut shuffled = m.clone();
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        for s in [&mut HongTan as &mut dyn UpdateStrategy, &mut Variational] {
            let o = LocalizeOptions::default();
            let a = localize(
                &Problem::new(model.clone(), &m).unwrap(),
                s,
                &start,
                &o,
                None,
            )
            .unwrap();
            let b = localize(
                &Problem::new(model.clone(), &moved).unwrap(),
                s,
                &(h * start),
                &o,
                None,
            )
            .unwrap();
            let c = localize(
                &Problem::new(model.clone(), &shuffled).unwrap(),
                s,
                &start,
                &o,
                None,
            )
            .unwrap();
            let eb = (h * a.pose).error_to(&b.pose);
            let ec = a.pose.error_to(&c.pose);
            assert!(
                eb.rotation < 1e-9 && eb.translation < 1e-7,
                "{}: equivariance {eb:?}",
                s.name()
            );
            assert!(
                ec.rotation < 1e-9 && ec.translation < 1e-7,
                "{}: reordering {ec:?}",
                s.name()
            );
        }
    }
}

#[test]
fn icp_and_variational_solve_the_same_problem() {
    let mut rng = Rng::new(33);
    for _ in 0..200 {
        let g = random_pose(&mut rng);
        let x: Vec<Vector3<f64>> = (0..12)
            .map(|_| {
                Vector3::new(
                    rng.range(-50.0, 50.0),
                    rng.range(-30.0, 30.0),
                    rng.range(-10.0, 10.0),
                )
            })
            .collect();
        let y: Vec<Vector3<f64>> = x
            .iter()
            .map(|p| g.act_point(p) + Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 0.5)
            .collect();
        let t: Vec<Vector3<f64>> = y.iter().map(|p| g.inverse_act_point(p)).collect();
        let n = vec![Vector3::z(); 12];
        let w = vec![1.0; 12];
        let faces = vec![0; 12];
        let fp: Vec<homing::FootPoint> = x
            .iter()
            .zip(&t)
            .map(|(xi, ti)| {
                homing::FootPoint::new(
                    *xi,
                    Vector3::z(),
                    (0.0, 0.0),
                    (ti - xi).z,
                    homing::Location::Interior,
                )
            })
            .collect();
        let c = Correspondences::new(&g, &y, &t, &x, &n, &fp, &faces, &w, 100.0);
        let (Proposal::Pose(a), Proposal::Pose(b)) = (
            Variational.propose(&c, &IterState::first(&c)).unwrap(),
            Icp.propose(&c, &IterState::first(&c)).unwrap(),
        ) else {
            panic!("singular")
        };
        let e = a.error_to(&b);
        assert!(e.rotation < 1e-12 && e.translation < 1e-10, "{e:?}");
        // Exact correspondences give the exact pose for the closed forms and Menq.
        let yx: Vec<Vector3<f64>> = x.iter().map(|p| g.act_point(p)).collect();
        let tx = x.clone();
        let c = Correspondences::new(&g, &yx, &tx, &x, &n, &fp, &faces, &w, 100.0);
        for s in [
            &mut Variational as &mut dyn UpdateStrategy,
            &mut Icp,
            &mut Menq::default(),
            &mut Menq::new(true, false),
        ] {
            let Proposal::Pose(r) = s.propose(&c, &IterState::first(&c)).unwrap() else {
                panic!("{} singular", s.name())
            };
            let e = g.error_to(&r);
            assert!(
                e.rotation < 1e-12 && e.translation < 1e-10,
                "{}: {e:?}",
                s.name()
            );
        }
    }
}

#[test]
fn a_weight_of_two_equals_a_point_given_twice() {
    // Weighted versions: weight w on a point is the same least-squares problem as the point
    // repeated w times (for integer w), so both give the same pose, for every update.
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(34);
    let truth = random_pose(&mut rng);
    let m = sample(&model, &truth, 40, &mut rng, 0.0, 0.02);
    let mut weighted = m.clone();
    let mut repeated = m.clone();
    for (i, p) in m.iter().enumerate().filter(|(i, _)| i % 3 == 0) {
        weighted[i].weight = 2.0;
        repeated.push(p.clone());
    }
    let start = perturbed(&truth, &mut rng, 15f64.to_radians(), 2.0);
    let (pw, pr) = (
        Problem::new(model.clone(), &weighted).unwrap(),
        Problem::new(model.clone(), &repeated).unwrap(),
    );
    let opts = LocalizeOptions::new().with_max_iterations(3000);
    for s in localize::Regular::ALL
        .map(|r| r.as_str())
        .iter()
        .filter(|s| **s != "menq")
    {
        let mut strat = s
            .parse::<localize::Regular>()
            .ok()
            .map(|r| r.strategy())
            .unwrap();
        let a = localize(&pw, strat.as_mut(), &start, &opts, None).unwrap();
        let b = localize(&pr, strat.as_mut(), &start, &opts, None).unwrap();
        let e = a.pose.error_to(&b.pose);
        assert!(e.rotation < 1e-9 && e.translation < 1e-7, "{s}: {e:?}");
        // And the weights matter: the unweighted fit differs.
        let c = localize(
            &Problem::new(model.clone(), &m).unwrap(),
            strat.as_mut(),
            &start,
            &opts,
            None,
        )
        .unwrap();
        assert!(
            a.pose.error_to(&c.pose).translation > 1e-6,
            "{s}: weights had no effect"
        );
    }
}

/// Issue 24: weights spanning more than `MAX_WEIGHT` (the lighter points below the rounding of
/// the normal equations) are refused, naming both measurements; a span of exactly the limit
/// is accepted.
#[test]
fn weights_beyond_the_conditioning_limit_are_refused() {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(35);
    let truth = random_pose(&mut rng);
    let mut m = sample(&model, &truth, 40, &mut rng, 0.0, 0.0);
    m[3].weight = 1e-4;
    m[7].weight = 1e-4 * MAX_WEIGHT * 1.5;
    match Problem::new(model.clone(), &m) {
        Err(Error::WeightRatio { heavy, light, .. }) => assert_eq!((heavy, light), (7, 3)),
        other => panic!("expected a weight-ratio error, got {other:?}"),
    }
    let text = Problem::new(model.clone(), &m).unwrap_err().to_string();
    assert!(
        text.contains("measurement 7") && text.contains("measurement 3"),
        "{text}"
    );
    m[7].weight = 1e-4 * MAX_WEIGHT;
    assert!(Problem::new(model, &m).is_ok());
}
