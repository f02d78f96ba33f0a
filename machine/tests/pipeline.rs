//! The setup pipeline on the simulated machine: compensation matters (50 seeds per workpiece),
//! adaptive probing meets a requirement with fewer points than the fixed plan, and a replayed
//! log gives the same pose as `cas localize` on the same points.

use lie::SE3;
use machine::demo::hidden_pose_and_guess;
use machine::io::{parse_points, pose_json};
use machine::pipeline::{run_setup, SetupOptions, SetupResult};
use machine::replay::ReplayMachine;
use machine::simulated::SimulatedMachine;
use surfaces::Model;

fn setup(
    model: &Model,
    seed: u64,
    radius: f64,
    options: &SetupOptions,
) -> (SE3<f64>, SE3<f64>, SetupResult) {
    let (truth, guess) = hidden_pose_and_guess(seed);
    let mut m = SimulatedMachine::new(model, truth, radius, 0.0, 0.002, seed + 1000).unwrap();
    let r = run_setup(&mut m, model, &guess, options, None).unwrap();
    (truth, guess, r)
}

#[test]
fn fifty_seeds_meet_the_accuracy_and_compensation_matters() {
    for name in ["bracket", "turbine-blade"] {
        let model = Model::catalog(name).unwrap();
        let (mut worst, mut least_uncompensated) =
            ((0.0f64, 0.0f64), (f64::INFINITY, f64::INFINITY));
        for seed in 0..50 {
            let (truth, _, r) = setup(&model, seed, 1.0, &SetupOptions::default());
            let e = truth.error_to(&r.pose);
            let (t, a) = (e.translation, e.rotation.to_degrees());
            assert!(
                t <= 0.005 && a <= 0.005,
                "{name} seed {seed}: {t:.2e} mm, {a:.2e}°"
            );
            worst = (worst.0.max(t), worst.1.max(a));
            let plain = {
                let mut o = SetupOptions::default();
                o.compensate = false;
                o
            };
            let (truth, _, u) = setup(&model, seed, 1.0, &plain);
            let eu = truth.error_to(&u.pose);
            assert!(
                eu.translation >= 10.0 * t.max(1e-4)
                    || eu.rotation.to_degrees() >= 10.0 * a.max(1e-4),
                "{name} seed {seed}: without compensation {:.2e} mm, {:.2e}°",
                eu.translation,
                eu.rotation.to_degrees()
            );
            least_uncompensated = (
                least_uncompensated.0.min(eu.translation),
                least_uncompensated.1.min(eu.rotation.to_degrees()),
            );
        }
        eprintln!(
            "{name}: worst compensated error {:.2e} mm, {:.2e}°; smallest uncompensated {:.2e} mm, {:.2e}°",
            worst.0, worst.1, least_uncompensated.0, least_uncompensated.1
        );
    }
}

#[test]
fn adaptive_probing_meets_a_requirement_with_fewer_points_than_the_fixed_plan() {
    for name in ["bracket", "turbine-blade"] {
        let model = Model::catalog(name).unwrap();
        let (_, _, fixed) = setup(&model, 7, 1.0, &SetupOptions::default());
        let rel = &fixed.reliability;
        // The accuracy the fixed plan reaches (both methods), as the requirement.
        let req = machine::pipeline::Requirement::new(
            rel.f_test
                .translation_bound
                .max(rel.covariance.bounds.translation_bound),
            rel.f_test
                .rotation_bound
                .max(rel.covariance.bounds.rotation_bound),
        );
        let adaptive = {
            let mut o = SetupOptions::default();
            o.adaptive_only = true;
            o.requirement = Some(req);
            o
        };
        let (truth, _, a) = setup(&model, 7, 1.0, &adaptive);
        assert_eq!(a.requirement_met, Some(true), "{name}");
        let e = truth.error_to(&a.pose);
        eprintln!(
            "{name}: fixed plan {} points reach {:.2e} mm / {:.2e}°; adaptive probing meets that with {} points (error {:.2e} mm, {:.2e}°)",
            fixed.centers.len(),
            req.translation,
            req.rotation.to_degrees(),
            a.centers.len(),
            e.translation,
            e.rotation.to_degrees()
        );
        assert!(
            a.centers.len() < fixed.centers.len(),
            "{name}: {} vs {}",
            a.centers.len(),
            fixed.centers.len()
        );
    }
}

#[test]
fn a_replayed_log_gives_the_pose_of_cas_localize() {
    let model = Model::catalog("bracket").unwrap();
    // A log of surface points (stylus radius 0, as CMM software writes compensated points).
    let (_, guess, live) = setup(&model, 3, 0.0, &SetupOptions::default());
    let mut csv = String::from("# probe log\nx,y,z,face\n");
    for (c, f) in &live.centers {
        csv.push_str(&format!(
            "{:.17},{:.17},{:.17},{}\n",
            c.x,
            c.y,
            c.z,
            model.faces()[*f].id()
        ));
    }
    let records = parse_points(&csv, "log.csv").unwrap();
    let mut replay = ReplayMachine::new(records, &model, 0.0, 10.0);
    let r = run_setup(&mut replay, &model, &guess, &SetupOptions::default(), None).unwrap();
    assert_eq!(replay.used(), live.centers.len());
    let dir = std::env::temp_dir().join(format!("cas-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let points = dir.join("log.csv");
    std::fs::write(&points, &csv).unwrap();
    let init = dir.join("guess.json");
    std::fs::write(
        &init,
        serde_json::json!({"transform": pose_json(&guess)}).to_string(),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cas"))
        .args([
            "localize",
            "--model",
            "bracket",
            "--points",
            points.to_str().unwrap(),
            "--init",
            init.to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pose = machine::io::parse_pose(&v.to_string(), "out").unwrap();
    let e = pose.error_to(&r.pose);
    assert!(
        e.rotation < 1e-9 && e.translation < 1e-8,
        "{:.2e} rad, {:.2e} mm",
        e.rotation,
        e.translation
    );
}

#[test]
fn bad_machine_setups_are_errors() {
    let model = Model::catalog("bracket").unwrap();
    let g = SE3::identity();
    for (r, mu, s) in [
        (-1.0, 0.0, 0.0),
        (f64::NAN, 0.0, 0.0),
        (1.0, f64::INFINITY, 0.0),
        (1.0, 0.0, -0.1),
        (1.0, 0.0, f64::NAN),
    ] {
        assert!(
            SimulatedMachine::new(&model, g, r, mu, s, 1).is_err(),
            "{r} {mu} {s}"
        );
    }
}

#[test]
fn stylus_offsets_inside_the_loop_reach_the_fixed_point_of_the_compensation_iteration() {
    // On the touches of the 50-seed study, the one-loop compensation (centers fitted to the faces
    // offset by r) against the iteration of thesis §6.4.2 written out here: compensate
    // y = c − rRn(foot(g⁻¹c)), localize y, repeat until the pose stops changing. Where a stylus
    // touched a face's edge the two differ by design: the compensated point then sits on the
    // edge, where the distance has a kink, while the center stays on the smooth tube of radius r
    // around it; those touch sets are counted, and the rest must agree.
    use homing::ModelHoming;
    use localize::{localize, HongTan, LocalizeOptions, Measurement, Problem};
    use machine::pipeline::compensate;
    let r = 1.0;
    let opts = LocalizeOptions::new()
        .with_max_iterations(500)
        .with_relative_decrease(0.0);
    let mut worst = (0.0f64, 0.0f64);
    let (mut compared, mut edge) = (0, 0);
    for name in ["bracket", "turbine-blade"] {
        let model = Model::catalog(name).unwrap();
        let homing = ModelHoming::new(&model);
        for seed in 0..50 {
            let (_, guess, run) = setup(&model, seed, r, &SetupOptions::default());
            let centers = &run.centers;
            let ids = |f: usize| model.faces()[f].id().to_string();
            let offset: Vec<Measurement> = centers
                .iter()
                .map(|(c, f)| Measurement::new(*c, ids(*f)).with_offset(r))
                .collect();
            let p = Problem::new(model.clone(), &offset).unwrap();
            let one = localize(&p, &mut HongTan, &run.pose, &opts, None)
                .unwrap()
                .pose;
            let (_, feet) = p.feet_at(&one).unwrap();
            if feet
                .iter()
                .any(|f| f.location != homing::Location::Interior)
            {
                edge += 1;
                continue;
            }
            compared += 1;
            let mut g = guess;
            for _ in 0..100 {
                let y = compensate(&homing, centers, r, &g).unwrap();
                let m: Vec<Measurement> = y
                    .iter()
                    .zip(centers)
                    .map(|(y, (_, f))| Measurement::new(*y, ids(*f)))
                    .collect();
                let q = Problem::new(model.clone(), &m).unwrap();
                let next = localize(&q, &mut HongTan, &g, &opts, None).unwrap().pose;
                let change = g.error_to(&next);
                g = next;
                if change.translation < 1e-13 && change.rotation < 1e-15 {
                    break;
                }
            }
            let e = one.error_to(&g);
            worst = (worst.0.max(e.translation), worst.1.max(e.rotation));
            assert!(
                e.translation < 1e-9 && e.rotation < 1e-9,
                "{name} seed {seed}: {:.2e} mm, {:.2e} rad",
                e.translation,
                e.rotation
            );
        }
    }
    eprintln!(
        "one loop vs the iteration of §6.4.2 on {compared} touch sets: at most {:.2e} mm, {:.2e} rad apart ({edge} sets with an edge contact not compared)",
        worst.0, worst.1
    );
    assert!(compared >= 80, "only {compared} of 100 touch sets compared");
}
