//! `cas localize --global` on a scan of an asymmetric part from far off (issue 29, item 7): the
//! OpenCASCADE plate (a pocket, four holes and a bored boss make it asymmetric), scanned over
//! every face and turned 120° about a skew axis: the search must find the pose and not call it
//! ambiguous.

mod common;
use common::{cas_exit_json, corpus, model, on_faces, pose_of, temp};
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;

#[test]
fn an_asymmetric_part_from_120_degrees_is_found_and_not_ambiguous() {
    let m = model(&corpus("plate"));
    let mut rng = Rng::new(3);
    let axis = Vector3::new(1.0, 2.0, 2.0).normalize();
    let truth = SE3::from_parts(
        lie::SO3::exp(&(axis * 120f64.to_radians())),
        Vector3::new(300.0, -150.0, 60.0),
    );
    let pts: Vec<Vector3<f64>> = on_faces(&m, 60, &mut rng)
        .into_iter()
        .map(|(x, n, _)| truth.act_point(&(x + n * 0.002 * rng.normal())))
        .collect();
    let ply = temp("plate-scan.ply", "");
    std::fs::write(&ply, machine::io::write_ply(&pts)).unwrap();
    let (code, v) = cas_exit_json(&[
        "localize",
        "--model",
        &corpus("plate"),
        "--points",
        ply.to_str().unwrap(),
        "--global",
        "--json",
    ]);
    let e = truth.error_to(&pose_of(&v));
    assert!(
        e.translation < 1e-3 && e.rotation.to_degrees() < 1e-3,
        "{e:?}"
    );
    assert_eq!(v["global"]["ambiguous"], false, "{}", v["global"]);
    // The search's runs into the true pose's basin are one candidate (they were two, 1e-4 rad
    // apart, at RMS 0.0019 and 0.0025: a little more convergence would have called them two
    // poses fitting as well); every other candidate fits far worse than the noise.
    let c = v["global"]["candidates"].as_array().unwrap();
    let best = c[0]["rms"].as_f64().unwrap();
    assert!(best < 0.003, "{best}");
    for other in &c[1..] {
        assert!(
            other["rms"].as_f64().unwrap() > 100.0 * best,
            "{}",
            v["global"]
        );
    }
    assert_eq!(code, 0);
}
