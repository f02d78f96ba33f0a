//! `cargo xtask generate scan [--points N] [--out DIR]`: the data of the scan benchmark
//! (docs/scan-benchmark/run.py): the bracket of the catalog placed at a known pose and scanned,
//! written for `cas` and for the point-cloud peers.
//!
//! Files written to DIR (default target/scan-benchmark), for N points:
//! - `scan-N.ply`: N unlabelled points in the machine frame, binary little-endian doubles; 90%
//!   on the faces with N(0, 0.002²) noise along the normals, 5% on a fixture plate 3 mm below
//!   the part, 5% uniform spikes in the part's box widened by 20 mm;
//! - `clean-N.csv` and `clean-N.ply`: N points on the faces (the same noise, no outliers), with
//!   their faces (the labelled case) and without (for the peers);
//! - `cad-N.ply`: N points of the faces in the model frame with their exact outward normals
//!   (`nx ny nz`): the CAD as the dense cloud the peers register to;
//! - `truth.json` and `start.json`: the pose (model → machine) and the start given to every
//!   method (the truth moved by 2° and 1 mm).

use lie::random::Rng;
use lie::{Twist, SE3};
use nalgebra::Vector3;
use std::io::Write;
use std::path::Path;
use surfaces::Model;

fn ply(points: &[Vector3<f64>], normals: Option<&[Vector3<f64>]>) -> Vec<u8> {
    let mut head = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
        points.len()
    );
    if normals.is_some() {
        head.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    }
    head.push_str("end_header\n");
    let mut out = head.into_bytes();
    for (i, p) in points.iter().enumerate() {
        let n = normals.map(|n| n[i]);
        for x in p.iter().chain(n.iter().flat_map(|n| n.iter())) {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}

fn pose_file(g: &SE3<f64>) -> String {
    serde_json::json!({ "transform": machine::io::pose_json(g) }).to_string()
}

/// Points of the model's faces in its own frame with their outward normals.
fn cad_cloud(model: &Model, n: usize, rng: &mut Rng) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let faces = model.faces();
    (0..n)
        .map(|i| {
            let f = &faces[i % faces.len()];
            let d = f.domain();
            let (u, v) = (
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            );
            (
                f.point(u, v),
                f.outward_normal(u, v).unwrap_or_else(Vector3::z),
            )
        })
        .unzip()
}

/// Writes the benchmark data for `sizes` into `out`.
pub fn run(out: &Path, sizes: &[usize]) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let model = Model::catalog("bracket").expect("the catalog bracket");
    let truth = SE3::from_yaw_pitch_roll(0.7, -0.3, 0.4, Vector3::new(120.0, -40.0, 35.0));
    let nudge = Twist::new(
        Vector3::new(0.6, -0.5, 0.6),
        Vector3::new(1.0, 1.0, -1.0).normalize() * 2f64.to_radians(),
    );
    let start = truth * SE3::exp(&nudge);
    std::fs::write(out.join("truth.json"), pose_file(&truth))?;
    std::fs::write(out.join("start.json"), pose_file(&start))?;
    let mut rng = Rng::new(2026);
    let (box_lo, box_hi) = {
        let (pts, _) = cad_cloud(&model, 20_000, &mut rng);
        pts.iter().fold(
            (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN)),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        )
    };
    for &n in sizes {
        let clean = localize::simulate::sample(&model, &truth, n, &mut rng, 0.0, 0.002);
        let mut csv =
            std::io::BufWriter::new(std::fs::File::create(out.join(format!("clean-{n}.csv")))?);
        writeln!(csv, "x,y,z,face")?;
        for m in &clean {
            writeln!(csv, "{},{},{},{}", m.point.x, m.point.y, m.point.z, m.face)?;
        }
        csv.flush()?;
        let clean_pts: Vec<Vector3<f64>> = clean.iter().map(|m| m.point).collect();
        std::fs::write(out.join(format!("clean-{n}.ply")), ply(&clean_pts, None))?;
        let plate = n / 20;
        let spikes = n / 20;
        let mut scan: Vec<Vector3<f64>> = clean_pts[..n - plate - spikes].to_vec();
        let wide = Vector3::repeat(20.0);
        for _ in 0..plate {
            let q = Vector3::new(
                rng.range(box_lo.x - 20.0, box_hi.x + 20.0),
                rng.range(box_lo.y - 20.0, box_hi.y + 20.0),
                box_lo.z - 3.0,
            );
            scan.push(truth.act_point(&q));
        }
        for _ in 0..spikes {
            let (lo, hi) = (box_lo - wide, box_hi + wide);
            let q = Vector3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            );
            scan.push(truth.act_point(&q));
        }
        // Shuffled, as a scanner would not sort its outliers last.
        for i in (1..scan.len()).rev() {
            let j = (rng.uniform() * (i + 1) as f64) as usize;
            scan.swap(i, j.min(i));
        }
        std::fs::write(out.join(format!("scan-{n}.ply")), ply(&scan, None))?;
        let (cad, normals) = cad_cloud(&model, n, &mut rng);
        std::fs::write(out.join(format!("cad-{n}.ply")), ply(&cad, Some(&normals)))?;
    }
    Ok(())
}
