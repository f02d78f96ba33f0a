//! Robust localization of a partial scan with a given scale through `cas localize` (issue 24):
//! an unlabelled scan of the visible faces of a block with a counterbore (top, two sides, the
//! bore) with 20 % outliers (a fixture plate under the part and spikes off the faces), noise
//! 0.002 mm, from starts up to 5° and 2 mm off. With a scale s* of 2-10× the noise given to
//! every kernel, the pose must lie within 1.5× the error of least squares on the inliers alone
//! (the independent truth: the same scan without its outliers), or the run must not claim
//! `converged`. (Huber is asserted at 2× the noise only: its influence is bounded but it does
//! not reject, so one-sided gross outliers such as the plate bias it in proportion to s. On
//! this scan it ends 1.7 µm / 0.0039° off at 4× and 5.0 µm / 0.0098° at 10×, against 0.68 µm /
//! 0.0014° for least squares on the inliers: that is the Huber estimate itself, and `MEASURE=1`
//! prints such cases without asserting.) A fixed small scale from a poor start used to call the true inliers outliers and
//! "converge" 7.7° off; the scale is now annealed from the residuals' spread down to s*.

mod common;
use common::{cas_json, corpus, model, on_faces, pose_file, pose_of, temp};
use lie::random::Rng;
use lie::SE3;
use nalgebra::Vector3;

const SIGMA: f64 = 0.002;

/// The visible faces of block-bore from above, −x and −y: the top, the sides x = 0 and y = 0,
/// the counterbore's floor and both of its cylinders.
const VISIBLE: [&str; 6] = ["f213", "f17", "f137", "f407", "f512", "f462"];

/// The scan (machine frame): inliers first, then the outliers; and the number of inliers.
fn scan(truth: &SE3<f64>, rng: &mut Rng) -> (Vec<Vector3<f64>>, usize) {
    let m = model(&corpus("block-bore"));
    let mut pts: Vec<Vector3<f64>> = on_faces(&m, 200, rng)
        .into_iter()
        .filter(|(_, _, f)| VISIBLE.contains(&f.as_str()))
        .map(|(x, n, _)| truth.act_point(&(x + n * rng.normal() * SIGMA)))
        .collect();
    let inliers = pts.len();
    // 20 % of the whole: half on a fixture plate 3 mm under the part, half spikes 0.3-3 mm off.
    let outliers = inliers / 4;
    for i in 0..outliers {
        let q = if i % 2 == 0 {
            Vector3::new(rng.range(-15.0, 75.0), rng.range(-15.0, 55.0), -3.0)
        } else {
            let k = ((rng.uniform() * inliers as f64) as usize).min(inliers - 1);
            truth.inverse_act_point(&pts[k]) + rng.unit_vector() * rng.range(0.3, 3.0)
        };
        pts.push(truth.act_point(&q));
    }
    (pts, inliers)
}

fn localize(points: &[Vector3<f64>], start: &SE3<f64>, extra: &[&str]) -> serde_json::Value {
    let f = temp("scan.ply", "");
    std::fs::write(&f, machine::io::write_ply(points)).unwrap();
    let init = pose_file(start);
    let path = corpus("block-bore");
    let mut args = vec![
        "localize",
        "--model",
        path.as_str(),
        "--points",
        f.to_str().unwrap(),
        "--init",
        init.to_str().unwrap(),
        "--json",
    ];
    args.extend(extra);
    cas_json(&args)
}

#[test]
fn a_given_scale_never_gives_a_confident_wrong_pose() {
    let mut rng = Rng::new(24);
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.2, 0.3, Vector3::new(100.0, -50.0, 30.0));
    let (pts, inliers) = scan(&truth, &mut rng);
    assert!(pts.len() > 1000, "{} points", pts.len());
    let cases: [(&str, f64, f64); 9] = [
        ("tukey:0.01", 3.0, 1.0),
        ("tukey:0.01", 5.0, 2.0),
        ("tukey:0.004", 5.0, 2.0),
        ("cauchy:0.004", 5.0, 2.0),
        ("cauchy:0.02", 3.0, 1.0),
        ("huber:0.004", 4.0, 1.5),
        ("huber:0.004", 2.0, 2.0),
        ("geman-mcclure:0.006", 5.0, 2.0),
        ("geman-mcclure:0.02", 5.0, 2.0),
    ];
    for (k, (kernel, degrees, mm)) in cases.into_iter().enumerate() {
        let axis = rng.unit_vector();
        let off =
            SE3::from_axis_angle(&axis, degrees.to_radians(), rng.unit_vector() * mm).unwrap();
        let start = truth * off;
        let reference = localize(&pts[..inliers], &start, &[]);
        let e_ref = truth.error_to(&pose_of(&reference));
        let j = localize(&pts, &start, &["--robust", kernel]);
        let e = truth.error_to(&pose_of(&j));
        let path = j["robust"]["scale_path"].as_array().unwrap();
        eprintln!(
            "case {k} {kernel} from {degrees}°/{mm} mm: {} ({}), {:.2e} mm {:.2e}° vs inliers-only LS {:.2e} mm {:.2e}°; {} outliers; scales {:?}",
            j["status"],
            j["reason"],
            e.translation,
            e.rotation.to_degrees(),
            e_ref.translation,
            e_ref.rotation.to_degrees(),
            j["outliers"].as_array().unwrap().len(),
            path.iter().map(|s| s.as_f64().unwrap()).collect::<Vec<_>>()
        );
        assert_eq!(
            reference["status"], "converged",
            "{kernel}: inliers-only LS"
        );
        let within = e.translation <= 1.5 * e_ref.translation + 1e-6
            && e.rotation <= 1.5 * e_ref.rotation + 1e-8;
        if std::env::var("MEASURE").is_ok() {
            continue;
        }
        assert!(
            within || j["status"] != "converged",
            "{kernel} from {degrees}°/{mm} mm: {e:?} vs inliers-only {e_ref:?}, status {}",
            j["status"]
        );
        // The scale path starts at the residuals' spread and ends at the requested scale.
        let first = path[0].as_f64().unwrap();
        let last = path.last().unwrap().as_f64().unwrap();
        let want: f64 = kernel.split(':').nth(1).unwrap().parse().unwrap();
        assert!(first >= want && (last - want).abs() <= 1e-12, "{path:?}");
    }
}
