//! Invariants of the driver and the updates: monotone objective (thesis eq. 2.30) for the
//! Variational and ICP updates, and for the Tangent update with the safeguard; equivariance
//! (localizing h·y gives h·g); invariance under reordering the points; ICP and Variational agree
//! for fixed correspondences (they solve the same problem, eq. 2.10 and 2.19).

mod common;
use common::*;
use lie::SE3;
use localize::*;
use nalgebra::Vector3;
use surfaces::Model;

fn history(p: &Problem, s: &dyn UpdateStrategy, start: &SE3<f64>, line_search: bool) -> Vec<f64> {
    let opts = LocalizeOptions {
        max_iterations: 60,
        line_search,
        ..Default::default()
    };
    localize(p, s, start, &opts, None)
        .unwrap()
        .objective_history
}

#[test]
fn objective_is_non_increasing() {
    let mut rng = Rng::new(31);
    for name in ["bracket", "turbine-blade", "workpiece-a"] {
        let model = Model::catalog(name).unwrap();
        for _ in 0..6 {
            let truth = random_pose(&mut rng);
            let m = sample(&model, &truth, 50, &mut rng, 0.01, 0.02);
            let p = Problem::new(model.clone(), &m).unwrap();
            let start = perturbed(&truth, &mut rng, 25f64.to_radians(), 5.0);
            for (s, ls) in [
                (&Variational as &dyn UpdateStrategy, false),
                (&Icp, false),
                (&Tangent, true),
                (&Variational, true),
                (&HongTan, true),
                (&Menq::default(), true),
            ] {
                let h = history(&p, s, &start, ls);
                for w in h.windows(2) {
                    // Allow rounding of the sum itself.
                    assert!(
                        w[1] <= w[0] * (1.0 + 1e-12) + 1e-18,
                        "{name} {} (safeguard {ls}): {} -> {}",
                        s.name(),
                        w[0],
                        w[1]
                    );
                }
            }
        }
    }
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
        for s in [&HongTan as &dyn UpdateStrategy, &Variational] {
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
        let c = Correspondences {
            pose: &g,
            measured: &y,
            transformed: &t,
            feet: &x,
            normals: &n,
            weights: &w,
            length_scale: 100.0,
        };
        let (Update::Pose(a), Update::Pose(b)) = (Variational.update(&c), Icp.update(&c)) else {
            panic!("singular")
        };
        let e = a.error_to(&b);
        assert!(e.rotation < 1e-12 && e.translation < 1e-10, "{e:?}");
        // Exact correspondences give the exact pose for the closed forms and Menq.
        let yx: Vec<Vector3<f64>> = x.iter().map(|p| g.act_point(p)).collect();
        let tx = x.clone();
        let c = Correspondences {
            measured: &yx,
            transformed: &tx,
            ..c
        };
        for s in [
            &Variational as &dyn UpdateStrategy,
            &Icp,
            &Menq::default(),
            &Menq {
                linearized: true,
                orthogonalized: false,
            },
        ] {
            let Update::Pose(r) = s.update(&c) else {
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
    let opts = LocalizeOptions {
        max_iterations: 3000,
        ..Default::default()
    };
    for s in strategies::NAMES.iter().filter(|s| **s != "menq") {
        let strat = strategies::by_name(s).unwrap();
        let a = localize(&pw, strat.as_ref(), &start, &opts, None).unwrap();
        let b = localize(&pr, strat.as_ref(), &start, &opts, None).unwrap();
        let e = a.pose.error_to(&b.pose);
        assert!(e.rotation < 1e-9 && e.translation < 1e-7, "{s}: {e:?}");
        // And the weights matter: the unweighted fit differs.
        let c = localize(
            &Problem::new(model.clone(), &m).unwrap(),
            strat.as_ref(),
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
