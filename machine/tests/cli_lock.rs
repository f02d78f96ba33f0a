//! `cas localize --lock` (issue 24): workpiece-a on a table, probed on its sides. With z, rx
//! and ry locked in the machine frame the fit ends where the 2.5D fit (`--contact-face bottom
//! --algorithm variational`) ends; the JSON names the locked motions; the bounds are formed in
//! the three free motions (n − 3 degrees of freedom); the motion from the start is a rotation
//! about the machine z axis and a shift in x, y.

mod common;
use common::{cas_json, cas_json_exit, points_csv, pose_file, pose_of, temp};
use lie::random::Rng;
use lie::{SE2, SE3};
use localize::planar::PlanarFrame;
use localize::{Measurement, Problem};
use nalgebra::{Vector2, Vector3};
use surfaces::Model;

#[test]
fn a_machine_frame_lock_through_the_command_line_is_the_2_5d_fit() {
    let model = Model::catalog("workpiece-a").unwrap();
    let mut rng = Rng::new(3);
    let sides = ["front", "ellipse", "parabola", "hyperbola", "left"];
    let probe = |truth: &SE3<f64>, rng: &mut Rng, sigma: f64| -> Vec<Measurement> {
        let mut out = Vec::new();
        for f in sides {
            let face = model.face(f).unwrap();
            let d = face.domain();
            for _ in 0..10 {
                let u = d.u.min + (0.05 + 0.9 * rng.uniform()) * d.u.length();
                let v = 3.0 + 14.0 * rng.uniform();
                let n = face.outward_normal(u, v).unwrap();
                let x = face.point(u, v) + n * sigma * rng.normal();
                out.push(Measurement::new(truth.act_point(&x), f));
            }
        }
        out
    };
    let m0 = probe(&SE3::identity(), &mut rng, 0.0);
    let frame =
        PlanarFrame::new(&Problem::new(model.clone(), &m0).unwrap(), "bottom", 0.0).unwrap();
    let truth = frame.pose(&SE2::new(0.8, Vector2::new(60.0, -30.0)));
    let m = probe(&truth, &mut rng, 0.01);
    let start = frame.pose(&SE2::new(0.9, Vector2::new(62.0, -33.0)));
    let pts = temp("sides.csv", &points_csv(&m));
    let init = pose_file(&start);
    let base = [
        "localize",
        "--model",
        "workpiece-a",
        "--points",
        pts.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--tolerance",
        "1e-15",
        "--max-iterations",
        "3000",
        "--json",
    ];
    let mut planar = base.to_vec();
    planar.extend(["--contact-face", "bottom", "--algorithm", "variational"]);
    let mut locked = base.to_vec();
    locked.extend([
        "--lock",
        "z,rx,ry",
        "--lock-frame",
        "machine",
        "--confidence",
        "0.99",
    ]);
    let p = cas_json(&planar);
    // The locked fit cannot reach the truth: a face's zone exceeds its tolerance (exit 3).
    let l = cas_json_exit(&locked, 3);
    assert!(
        l["faces"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["within_tolerance"] == false),
        "{}",
        l["faces"]
    );
    let e = pose_of(&p).error_to(&pose_of(&l));
    assert!(e.rotation < 1e-9 && e.translation < 1e-7, "{e:?}");
    assert!(truth.error_to(&pose_of(&l)).translation > 1e-4);
    assert_eq!(l["lock"]["locked"], serde_json::json!(["z", "rx", "ry"]));
    assert_eq!(l["lock"]["frame"], "machine");
    assert_eq!(l["reliability"]["dof"], 50 - 3);
    assert_eq!(l["reliability"]["determined"], 3);
    let d = pose_of(&l) * start.inverse();
    assert!((d.rotation().act(&Vector3::z()) - Vector3::z()).norm() < 1e-12);
    assert!(d.translation().z.abs() < 1e-10, "{d:?}");
}
