//! Unlabelled points: 300 points on the bracket with their faces removed, localized from a
//! start 2° and 2 mm off by the nearest-face assignment re-decided every iteration, against the
//! localization of the same points with their true faces; a mix of labelled and unlabelled
//! points; the per-face counts.

use lie::random::Rng;
use lie::SE3;
use localize::simulate::sample;
use localize::{localize, localize_unlabelled, HongTan, LocalizeOptions, Measurement, Problem};
use nalgebra::Vector3;
use surfaces::Model;

fn truth() -> SE3<f64> {
    SE3::from_yaw_pitch_roll(0.3, -0.15, 0.1, Vector3::new(120.0, -40.0, 15.0))
}

fn start() -> SE3<f64> {
    truth() * SE3::from_yaw_pitch_roll(0.02, -0.02, 0.03, Vector3::new(1.5, -1.0, 1.0))
}

#[test]
fn unlabelled_points_find_their_faces_and_the_pose() {
    let model = Model::catalog("bracket").unwrap();
    let m = sample(&model, &truth(), 300, &mut Rng::new(9), 0.0, 0.002);
    let labelled = Problem::new(model.clone(), &m).unwrap();
    let oracle = localize(
        &labelled,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    for keep_every in [0usize, 2] {
        // keep_every = 0: no labels at all; 2: every other point keeps its face.
        let scan: Vec<Measurement> = m
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let mut p = p.clone();
                if keep_every == 0 || i % keep_every != 0 {
                    p.face.clear();
                }
                p
            })
            .collect();
        let r = localize_unlabelled(
            &model,
            &scan,
            &mut HongTan,
            &start(),
            &LocalizeOptions::default(),
        )
        .unwrap();
        let wrong: Vec<usize> = (0..m.len())
            .filter(|&i| model.faces()[r.assignment[i]].id() != m[i].face)
            .collect();
        let d = oracle.pose.error_to(&r.fit.pose);
        let e = truth().error_to(&r.fit.pose);
        eprintln!(
            "labels kept every {keep_every}: {} rounds, {} of 300 on another face than sampled, {:.1e} mm / {:.1e} rad from the labelled fit, {:.1e} mm from the truth",
            r.rounds,
            wrong.len(),
            d.translation,
            d.rotation,
            e.translation
        );
        // A point sampled within noise of an edge may be nearer the neighbouring face; its
        // distance there is as small, so the pose barely moves.
        assert!(wrong.len() <= 6, "{wrong:?}");
        assert!(d.translation < 2e-4 && d.rotation < 5e-6, "{d:?}");
        assert!(e.translation < 3e-3, "{e:?}");
        assert_eq!(r.counts.iter().map(|c| c.1).sum::<usize>(), 300);
        if keep_every == 2 {
            for i in (0..300).step_by(2) {
                assert_eq!(
                    model.faces()[r.assignment[i]].id(),
                    m[i].face,
                    "labelled points keep their face"
                );
            }
        }
    }
}

#[test]
fn an_unknown_face_label_is_still_an_error() {
    let model = Model::catalog("bracket").unwrap();
    let mut m = sample(&model, &truth(), 30, &mut Rng::new(1), 0.0, 0.002);
    m[3].face = "no-such-face".into();
    let e = localize_unlabelled(
        &model,
        &m,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no-such-face"), "{e}");
}

#[test]
fn a_scan_from_any_orientation_without_a_start() {
    // The bracket clamped upside down and turned: no start pose; the coarse pass finds it.
    let model = Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(2.6, 1.2, -2.1, Vector3::new(300.0, -200.0, 80.0));
    let mut m = sample(&model, &truth, 400, &mut Rng::new(21), 0.0, 0.002);
    for p in &mut m {
        p.face.clear();
    }
    let t = std::time::Instant::now();
    let r =
        localize::localize_scan_global(&model, &m, &mut HongTan, &LocalizeOptions::default(), 100)
            .unwrap();
    let e = truth.error_to(&r.best.fit.pose);
    eprintln!(
        "bracket from any orientation: {} starts, {:.2} s, error {:.1e} mm / {:.1e} rad, {} distinct candidates, ambiguous {}",
        r.starts,
        t.elapsed().as_secs_f64(),
        e.translation,
        e.rotation,
        r.candidates.len(),
        r.ambiguous
    );
    assert!(e.translation < 3e-3 && e.rotation < 1e-4, "{e:?}");
    assert!(!r.ambiguous);
    assert_eq!(r.g0_dim, 0);
}

#[test]
fn a_symmetric_part_is_reported_ambiguous() {
    // A plain box 100 × 60 × 20 (six trimmed planes): turned 180° about any of its axes it is
    // the same shape, so a scan of it cannot decide between four poses.
    let plane = |id: &str, o: [f64; 3], n: [f64; 3], x: [f64; 3], u: [f64; 2], v: [f64; 2]| {
        format!(
            r#"{{"id": "{id}", "surface": {{"type": "plane", "origin": {o:?}, "normal": {n:?}, "x_axis": {x:?}}}, "trim": {{"u": {u:?}, "v": {v:?}}}}}"#
        )
    };
    let faces = [
        plane(
            "bottom",
            [0.0, 0.0, 0.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, 100.0],
            [-60.0, 0.0],
        ),
        plane(
            "top",
            [0.0, 0.0, 20.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 100.0],
            [0.0, 60.0],
        ),
        plane(
            "left",
            [0.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 60.0],
            [-20.0, 0.0],
        ),
        plane(
            "right",
            [100.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 60.0],
            [0.0, 20.0],
        ),
        plane(
            "front",
            [0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 100.0],
            [0.0, 20.0],
        ),
        plane(
            "back",
            [0.0, 60.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 100.0],
            [-20.0, 0.0],
        ),
    ];
    let model = Model::from_json_str(&format!(
        r#"{{"name": "box", "units": "mm", "faces": [{}]}}"#,
        faces.join(",")
    ))
    .unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.4, 0.3, -0.2, Vector3::new(50.0, 20.0, 10.0));
    let mut m = sample(&model, &truth, 300, &mut Rng::new(5), 0.0, 0.002);
    for p in &mut m {
        p.face.clear();
    }
    let r =
        localize::localize_scan_global(&model, &m, &mut HongTan, &LocalizeOptions::default(), 50)
            .unwrap();
    eprintln!(
        "box: {} distinct candidates, ambiguous {}",
        r.candidates.len(),
        r.ambiguous
    );
    assert!(
        r.ambiguous,
        "{:?}",
        r.candidates.iter().map(|c| c.1).collect::<Vec<_>>()
    );
    // Every near-best candidate fits the scan as well: the truth is one of them up to its
    // symmetry (the box's own turn by 180°), so the reported best is a true pose of the box.
    let e = truth.error_to(&r.best.fit.pose);
    let turned = [
        SE3::identity(),
        SE3::from_parts(
            lie::SO3::from_yaw_pitch_roll(std::f64::consts::PI, 0.0, 0.0),
            Vector3::new(100.0, 60.0, 0.0),
        ),
        SE3::from_parts(
            lie::SO3::from_yaw_pitch_roll(0.0, 0.0, std::f64::consts::PI),
            Vector3::new(0.0, 60.0, 20.0),
        ),
        SE3::from_parts(
            lie::SO3::from_yaw_pitch_roll(0.0, std::f64::consts::PI, 0.0),
            Vector3::new(100.0, 0.0, 20.0),
        ),
    ];
    let nearest = turned
        .iter()
        .map(|s| truth.error_to(&(r.best.fit.pose * *s)).translation)
        .fold(f64::INFINITY, f64::min);
    assert!(
        nearest < 3e-3,
        "the best pose is the truth up to the box's symmetry ({e:?}, {nearest})"
    );
}

#[test]
fn noise_free_unlabelled_points_recover_poses_from_30_degrees_to_1e_9() {
    // Exact points (σ = 0) on the bracket and the turbine blade, starts off the truth by a
    // rotation of 30°, 10°, 1°, 1e-3° and 1e-9 rad about a random axis (and a translation of the
    // same relative size): Hong-Tan on the unlabelled points ends at the truth, where the
    // labelled run from the same start ends.
    for name in ["bracket", "turbine-blade"] {
        let model = Model::catalog(name).unwrap();
        let size = model.size();
        let mut rng = Rng::new(31);
        for seed in 0..3 {
            let truth = SE3::from_yaw_pitch_roll(
                rng.range(-3.0, 3.0),
                rng.range(-1.5, 1.5),
                rng.range(-3.0, 3.0),
                Vector3::new(
                    rng.range(-200.0, 200.0),
                    rng.range(-200.0, 200.0),
                    rng.range(-50.0, 50.0),
                ),
            );
            let m = sample(&model, &truth, 300, &mut Rng::new(100 + seed), 0.0, 0.0);
            let bare: Vec<Measurement> = m
                .iter()
                .map(|p| {
                    let mut p = p.clone();
                    p.face.clear();
                    p
                })
                .collect();
            let labelled = Problem::new(model.clone(), &m).unwrap();
            for angle in [
                30f64.to_radians(),
                10f64.to_radians(),
                1f64.to_radians(),
                1e-3f64.to_radians(),
                1e-9,
            ] {
                let axis = rng.unit_vector();
                let shift = rng.unit_vector() * (angle * 0.1 * size);
                let start = truth * SE3::from_parts(lie::SO3::exp(&(axis * angle)), shift);
                let a = localize(
                    &labelled,
                    &mut HongTan,
                    &start,
                    &LocalizeOptions::default(),
                    None,
                )
                .unwrap();
                let b = localize_unlabelled(
                    &model,
                    &bare,
                    &mut HongTan,
                    &start,
                    &LocalizeOptions::default(),
                );
                let b = match b {
                    Ok(b) => b.fit.pose,
                    Err(e) => panic!("{name} seed {seed} from {:.1e} rad: {e}", angle),
                };
                let ea = truth.error_to(&a.pose);
                let eb = truth.error_to(&b);
                assert!(
                    eb.translation < 1e-9 * size && eb.rotation < 1e-9,
                    "{name} seed {seed} from {angle:.1e} rad: unlabelled {eb:?} (labelled {ea:?})"
                );
            }
        }
    }
}

/// `--global` on unlabelled scans of the bracket from 50 random orientations (300 points,
/// σ = 0.002 mm, translations up to 300 mm): every pose found within 5e-3 mm and 1e-4 rad, none
/// reported ambiguous (the study of issue 14; 22 s in release on the 2-core machine, 50/50,
/// worst 1.3e-3 mm). `cargo test --release -p localize --features fixtures --test unlabelled
/// fifty -- --nocapture`
#[test]
fn fifty_random_orientations_without_a_start() {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(2027);
    let (mut found, mut worst) = (0, 0.0f64);
    for k in 0..50 {
        let truth = SE3::from_parts(
            lie::SO3::exp(&(rng.unit_vector() * rng.range(0.0, std::f64::consts::PI))),
            Vector3::new(
                rng.range(-300.0, 300.0),
                rng.range(-300.0, 300.0),
                rng.range(0.0, 100.0),
            ),
        );
        let mut m = sample(&model, &truth, 300, &mut Rng::new(k), 0.0, 0.002);
        for p in &mut m {
            p.face.clear();
        }
        let r = localize::localize_scan_global(
            &model,
            &m,
            &mut HongTan,
            &LocalizeOptions::default(),
            100,
        )
        .unwrap();
        let e = truth.error_to(&r.best.fit.pose);
        worst = worst.max(e.translation);
        if e.translation < 5e-3 && e.rotation < 1e-4 && !r.ambiguous {
            found += 1;
        } else {
            eprintln!("orientation {k}: error {e:?}, ambiguous {}", r.ambiguous);
        }
    }
    eprintln!("50 random orientations: {found} found, worst translation error {worst:.1e} mm");
    assert_eq!(found, 50);
}
