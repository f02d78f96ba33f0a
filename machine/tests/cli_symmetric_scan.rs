//! Symmetric and global localization of robust scans through `cas localize` (issue 24): an
//! unlabelled scan of the shaft (a solid of revolution about z: G0 is the rotation about its
//! axis) with 15 % outliers, localized by `--algorithm sfsl --symmetry auto --robust tukey` from a
//! start 3° and 1 mm off, and by `--global --robust tukey` without a start. Both runs are one run
//! of the executor; the pose is checked modulo G0 against the truth (g_true⁻¹·g must be a
//! rotation about the model's z axis), and the free rotation about the axis is reported.

mod common;
use common::{cas_json, corpus, model, on_faces, pose_file, pose_of, temp};
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;

/// The scan (machine frame) and the number of inliers (first).
fn scan(truth: &SE3<f64>, rng: &mut Rng) -> (Vec<Vector3<f64>>, usize) {
    let m = model(&corpus("shaft"));
    let mut pts: Vec<Vector3<f64>> = on_faces(&m, 150, rng)
        .into_iter()
        .map(|(x, n, _)| truth.act_point(&(x + n * rng.normal() * 0.002)))
        .collect();
    let inliers = pts.len();
    for i in 0..inliers * 15 / 85 {
        let q = if i % 2 == 0 {
            Vector3::new(rng.range(-30.0, 30.0), rng.range(-30.0, 30.0), -3.0)
        } else {
            let k = ((rng.uniform() * inliers as f64) as usize).min(inliers - 1);
            truth.inverse_act_point(&pts[k]) + rng.unit_vector() * rng.range(0.3, 3.0)
        };
        pts.push(truth.act_point(&q));
    }
    (pts, inliers)
}

/// The error of `pose` modulo the rotations about the model's z axis: (translation of
/// g_true⁻¹·g, angle between its image of z and z in degrees).
fn error_modulo_axis(truth: &SE3<f64>, pose: &SE3<f64>) -> (f64, f64) {
    let d = truth.inverse() * *pose;
    let z = d.rotation().act(&Vector3::z());
    (
        d.translation().norm(),
        z.dot(&Vector3::z()).clamp(-1.0, 1.0).acos().to_degrees(),
    )
}

/// The free twists of a result that are rotations about the model's z axis through the origin.
fn axis_twists(j: &serde_json::Value) -> usize {
    j["free_twists"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|t| {
            let t: Vec<f64> = t
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let w = Vector3::new(t[3], t[4], t[5]);
            let v = Vector3::new(t[0], t[1], t[2]);
            w.norm() > 0.0 && w.normalize().z.abs() > 1.0 - 1e-6 && v.norm() < 1e-6 * w.norm()
        })
        .count()
}

#[test]
fn symmetric_and_global_localization_of_robust_scans() {
    let mut rng = Rng::new(9);
    let truth = SE3::from_yaw_pitch_roll(0.5, 0.3, -0.2, Vector3::new(-40.0, 25.0, 60.0));
    let (pts, inliers) = scan(&truth, &mut rng);
    let f = temp("shaft-scan.ply", "");
    std::fs::write(&f, machine::io::write_ply(&pts)).unwrap();
    let path = corpus("shaft");
    let start = truth
        * SE3::from_axis_angle(
            &Vector3::new(1.0, 1.0, 0.0).normalize(),
            3f64.to_radians(),
            Vector3::new(0.6, -0.5, 0.6),
        )
        .unwrap();
    let init = pose_file(&start);
    let base = [
        "localize",
        "--model",
        path.as_str(),
        "--points",
        f.to_str().unwrap(),
        "--robust",
        "tukey",
        "--json",
    ];
    let mut symmetric = base.to_vec();
    symmetric.extend([
        "--algorithm",
        "sfsl",
        "--symmetry",
        "auto",
        "--init",
        init.to_str().unwrap(),
    ]);
    let mut global = base.to_vec();
    global.push("--global");
    for (name, args) in [("sfsl", symmetric), ("global", global)] {
        let j = cas_json(&args);
        let (t, a) = error_modulo_axis(&truth, &pose_of(&j));
        let outliers = j["outliers"].as_array().unwrap();
        let true_flagged = outliers
            .iter()
            .filter(|i| (i.as_u64().unwrap() as usize) < inliers)
            .count();
        eprintln!(
            "{name}: {} ({}), {t:.2e} mm {a:.2e}° modulo the axis, {} outliers ({true_flagged} of the inliers), {} free twists",
            j["status"],
            j["reason"],
            outliers.len(),
            j["free_twists"].as_array().unwrap().len()
        );
        assert!(t < 2e-3 && a < 2e-3, "{name}: {t} mm, {a}°: {j}");
        assert_eq!(
            axis_twists(&j),
            1,
            "{name}: the axis is free: {}",
            j["free_twists"]
        );
        assert!(
            outliers.len() >= (pts.len() - inliers) * 9 / 10 && true_flagged <= inliers / 100,
            "{name}: {} outliers, {true_flagged} of them inliers",
            outliers.len()
        );
        assert_eq!(j["assignment"].as_array().unwrap().len(), pts.len());
    }
}
