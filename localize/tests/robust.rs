//! Robust localization against contaminated data whose truth is known: 200 points on the bracket
//! (σ = 0.002 mm) with 50 gross outliers (0.5–3 mm off in random directions), a scan with 30%
//! of its points on a fixture 2 mm away (trimmed mode), a distance gate; the least-squares fit
//! of the same data as the baseline that fails; every kernel, two strategies.

use lie::random::Rng;
use lie::SE3;
use localize::simulate::sample;
use localize::{
    localize, robust_localize, HongTan, Kernel, LocalizeOptions, Measurement, Problem,
    RobustOptions, Variational,
};
use nalgebra::Vector3;
use surfaces::Model;

fn truth() -> SE3<f64> {
    SE3::from_yaw_pitch_roll(0.3, -0.15, 0.1, Vector3::new(120.0, -40.0, 15.0))
}

/// 200 inliers and `outliers` gross outliers (their indices last).
fn contaminated(outliers: usize, seed: u64) -> (Model, Vec<Measurement>) {
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(seed);
    let mut m = sample(&model, &truth(), 200 + outliers, &mut rng, 0.0, 0.002);
    for p in m.iter_mut().skip(200) {
        let d = rng.unit_vector() * rng.range(0.5, 3.0);
        p.point += d;
    }
    (model, m)
}

fn start() -> SE3<f64> {
    // The operator's guess: 2° and 2 mm off.
    truth() * SE3::from_yaw_pitch_roll(0.02, -0.02, 0.03, Vector3::new(1.5, -1.0, 1.0))
}

#[test]
fn every_kernel_beats_least_squares_on_gross_outliers() {
    let (model, m) = contaminated(50, 1);
    let problem = Problem::new(model.clone(), &m).unwrap();
    let ls = localize(
        &problem,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    let e_ls = truth().error_to(&ls.pose);
    // The oracle: least squares on the inliers alone.
    let inliers = Problem::new(model, &m[..200]).unwrap();
    let oracle = localize(
        &inliers,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    let e_or = truth().error_to(&oracle.pose);
    eprintln!(
        "least squares: {:.2e} mm, {:.2e} rad; inliers only: {:.2e} mm, {:.2e} rad",
        e_ls.translation, e_ls.rotation, e_or.translation, e_or.rotation
    );
    assert!(e_ls.translation > 0.02, "the outliers spoil least squares");
    for k in Kernel::ALL {
        let r = robust_localize(
            &problem,
            &mut HongTan,
            &start(),
            &RobustOptions::new(Some(k)),
        )
        .unwrap();
        let e = truth().error_to(&r.pose);
        let caught = r.outliers.iter().filter(|&&i| i >= 200).count();
        let false_alarms = r.outliers.iter().filter(|&&i| i < 200).count();
        eprintln!(
            "{:>13}: {:.2e} mm, {:.2e} rad, {} rounds, scale {:.2e}, {caught}/50 outliers caught, {false_alarms} inliers flagged",
            k.as_str(),
            e.translation,
            e.rotation,
            r.rounds,
            r.scale
        );
        assert_eq!(r.residuals.len(), 250);
        if k == Kernel::Huber {
            // Not redescending: each outlier keeps a bounded pull.
            assert!(e.translation < e_ls.translation / 4.0, "{}", k.as_str());
        } else {
            assert!(
                e.translation < 3.0 * e_or.translation + 5e-4,
                "{}: {e:?}",
                k.as_str()
            );
            assert!(
                e.rotation < 3.0 * e_or.rotation + 1e-5,
                "{}: {e:?}",
                k.as_str()
            );
            assert!(caught >= 48, "{}: {caught}/50 caught", k.as_str());
            assert!(
                false_alarms <= 4,
                "{}: {false_alarms} inliers flagged",
                k.as_str()
            );
        }
    }
}

#[test]
fn the_kernel_works_with_any_strategy() {
    let (model, m) = contaminated(40, 2);
    let problem = Problem::new(model, &m).unwrap();
    let o = RobustOptions::new(Some(Kernel::Tukey));
    let a = robust_localize(&problem, &mut HongTan, &start(), &o).unwrap();
    let b = robust_localize(&problem, &mut Variational, &start(), &o).unwrap();
    let d = a.pose.error_to(&b.pose);
    assert!(d.translation < 1e-7 && d.rotation < 1e-9, "{d:?}");
    assert_eq!(a.outliers, b.outliers);
}

#[test]
fn trimmed_mode_for_partial_overlap() {
    // 30% of the scan lies on a fixture 2 mm outside the part's faces: keep 70%.
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(3);
    let mut m = sample(&model, &truth(), 200, &mut rng, 0.0, 0.002);
    let fixture: Vec<usize> = (0..200).filter(|i| i % 10 < 3).collect();
    let normals: Vec<Vector3<f64>> = {
        let p = Problem::new(model.clone(), &m).unwrap();
        let (_, feet) = p.feet_at(&truth()).unwrap();
        feet.iter().map(|f| truth().act_vector(&f.normal)).collect()
    };
    for &i in &fixture {
        m[i].point += normals[i] * 2.0;
    }
    let problem = Problem::new(model, &m).unwrap();
    let r = robust_localize(
        &problem,
        &mut HongTan,
        &start(),
        &RobustOptions::new(None).with_trim(0.7),
    )
    .unwrap();
    let e = truth().error_to(&r.pose);
    assert!(e.translation < 2e-3 && e.rotation < 5e-5, "{e:?}");
    assert_eq!(r.outliers, fixture, "the trimmed points are the fixture's");
}

#[test]
fn a_distance_gate_from_a_good_start() {
    // 30 of 230 points 0.5–3 mm off their faces along the normals: a gate of 0.1 mm from a start
    // near the truth keeps exactly the 200 others.
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(4);
    let mut m = sample(&model, &truth(), 230, &mut rng, 0.0, 0.002);
    let p = Problem::new(model.clone(), &m).unwrap();
    let (_, feet) = p.feet_at(&truth()).unwrap();
    for (i, f) in feet.iter().enumerate().skip(200) {
        m[i].point += truth().act_vector(&f.normal)
            * rng.range(0.5, 3.0)
            * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    let problem = Problem::new(model.clone(), &m).unwrap();
    let near = truth() * SE3::from_yaw_pitch_roll(1e-4, 0.0, 0.0, Vector3::new(0.01, 0.0, 0.0));
    let r = robust_localize(
        &problem,
        &mut HongTan,
        &near,
        &RobustOptions::new(None).with_gate(0.1),
    )
    .unwrap();
    assert_eq!(r.outliers, (200..230).collect::<Vec<_>>());
    assert_eq!(
        r.problem.len(),
        200,
        "the bounds are formed on the 200 kept points"
    );
    // Least squares on the kept points is the fit of the inliers alone.
    let inliers = Problem::new(model, &m[..200]).unwrap();
    let oracle = localize(
        &inliers,
        &mut HongTan,
        &near,
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    let d = oracle.pose.error_to(&r.pose);
    assert!(d.translation < 1e-8 && d.rotation < 1e-10, "{d:?}");
}

#[test]
fn bad_options_are_errors() {
    let (model, m) = contaminated(0, 5);
    let problem = Problem::new(model, &m).unwrap();
    for o in [
        RobustOptions::new(None),
        RobustOptions::new(None).with_trim(1.5),
        RobustOptions::new(Some(Kernel::Huber)).with_scale(-1.0),
        RobustOptions::new(Some(Kernel::Huber)).with_gate(f64::NAN),
        RobustOptions::new(Some(Kernel::Cauchy)).with_constant(0.0),
    ] {
        assert!(
            robust_localize(&problem, &mut HongTan, &start(), &o).is_err(),
            "{o:?}"
        );
    }
    // A gate that keeps too few points says so.
    let e = robust_localize(
        &problem,
        &mut HongTan,
        &start(),
        &RobustOptions::new(None).with_gate(1e-9),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("points kept"), "{e}");
}

#[test]
fn a_partial_scan_with_a_fixture_and_spikes() {
    // 3000 points on 30% of each face's parameter box (σ = 0.002 mm) and 750 gross outliers
    // (20%): half on a fixture plate 5 mm under the base, half spikes 0.5-10 mm off in random
    // directions. Tukey recovers the pose within 1e-3 mm and 1e-3°; least squares does not.
    let model = Model::catalog("bracket").unwrap();
    let mut rng = Rng::new(77);
    let mut m =
        localize::simulate::sample_clustered(&model, &truth(), 3000, &mut rng, 0.0, 0.002, 0.3);
    let down = truth().act_vector(&Vector3::new(0.0, 0.0, -1.0));
    for k in 0..750 {
        let base = m[k * 4].clone();
        let p = if k % 2 == 0 {
            base.point
                + down * 5.0
                + truth().act_vector(&Vector3::new(
                    rng.range(-20.0, 20.0),
                    rng.range(-20.0, 20.0),
                    0.0,
                ))
        } else {
            base.point + rng.unit_vector() * rng.range(0.5, 10.0)
        };
        m.push(Measurement::new(p, base.face.clone()));
    }
    let problem = Problem::new(model, &m).unwrap();
    let ls = localize(
        &problem,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    let r = robust_localize(
        &problem,
        &mut HongTan,
        &start(),
        &RobustOptions::new(Some(Kernel::Tukey)),
    )
    .unwrap();
    let (e_ls, e) = (truth().error_to(&ls.pose), truth().error_to(&r.pose));
    eprintln!(
        "partial scan + 20% outliers: least squares {:.2e} mm / {:.2e}°, Tukey {:.2e} mm / {:.2e}°, {} outliers flagged",
        e_ls.translation,
        e_ls.rotation.to_degrees(),
        e.translation,
        e.rotation.to_degrees(),
        r.outliers.len()
    );
    assert!(
        e.translation < 1e-3 && e.rotation.to_degrees() < 1e-3,
        "{e:?}"
    );
    assert!(
        e_ls.translation > 1e-2,
        "least squares is thrown off: {e_ls:?}"
    );
    assert!(r.outliers.iter().filter(|&&i| i >= 3000).count() >= 730);
}
