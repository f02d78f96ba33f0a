//! `cas deviations --model M --points P [--transform RESULT.json] [--format csv|xyz|ply]
//! [--max-distance D] [--json]`: the basic deviation report of an inspection. For each point y
//! (machine frame), its model-frame position q = g⁻¹y (g from `--transform`, the identity
//! without it), its face (the labelled one, or for a point without a face the nearest face of
//! the model), the foot point on that face (exact trimmed faces included), the outward normal
//! there and the signed distance, positive outside the material; then a summary per face
//! (count, min, max, mean, RMS; for a finished face with a profile tolerance, its profile zone
//! 2·max |d| and whether it is within the tolerance: exit status 3 when one is not). With
//! `--max-distance` the points farther than D from their face are listed as `outliers` and left
//! out of the summary.
//!
//! JSON (keys pinned): `transform`, `points` [{`index`, `face`, `point` (q), `foot`, `normal`,
//! `distance` (the signed distance; also as `deviation`)}], `faces` [{`id`, `points` (the
//! count; also as `count`), `min`, `max`, `mean`, `rms`, and with a tolerance `tolerance`,
//! `profile_zone`, `within_tolerance`}], `outliers` (indices).

use super::args::FormatArg;
use super::streams::{print, Failure, Streams};
use crate::io::files::{import_options, load_model, load_pose, load_scan_points};
use lie::SE3;
use std::fmt::Write as _;

/// The arguments of `cas deviations`.
#[derive(clap::Args)]
pub struct Args {
    /// The model: model JSON, STEP (.step/.stp) or a catalog name.
    #[arg(long)]
    model: String,
    /// A STEP assembly: only these solids (a number from `cas model info`'s list, a path of
    /// placement names, or a solid's name).
    #[arg(long, value_name = "SELECTOR")]
    solid: Option<String>,
    /// A STEP model: skip the faces of unsupported geometry (listed on stderr) instead of
    /// failing.
    #[arg(long)]
    skip_unsupported: bool,
    /// The points (machine frame): CSV with a header x,y,z and optionally face (numbers only, no header: unlabelled x,y,z); PLY; XYZ.
    #[arg(long)]
    points: String,
    /// The pose (a JSON object with a `transform`, e.g. the output of cas localize --json);
    /// default: the identity (the points are in the model frame).
    #[arg(long)]
    transform: Option<String>,
    /// The points file's format (default: from its extension).
    #[arg(long, value_enum)]
    format: Option<FormatArg>,
    /// Points farther than this from their face are outliers: listed, not summarized.
    #[arg(long)]
    max_distance: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Also write the results as a QIF 3.0 document (a feature per face with its points and
    /// deviations, a profile characteristic per toleranced face, the pose).
    #[arg(long, value_name = "FILE")]
    qif: Option<String>,
}

struct Row {
    face: usize,
    q: nalgebra::Vector3<f64>,
    foot: homing::FootPoint,
}

/// Runs `cas deviations`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let model = load_model(
        &a.model,
        &import_options(a.solid.as_deref(), a.skip_unsupported),
    )?;
    let ms = load_scan_points(&a.points, a.format)?;
    if ms.is_empty() {
        return Err(Failure::input(format!("{}: no points", a.points)));
    }
    if let Some(d) = a.max_distance.filter(|d| !(d.is_finite() && *d > 0.0)) {
        return Err(Failure::input(format!(
            "--max-distance {d}: must be a positive distance"
        )));
    }
    let pose = match &a.transform {
        Some(p) => load_pose(p)?,
        None => SE3::identity(),
    };
    let h = homing::ModelHoming::new(&model);
    let q: Vec<nalgebra::Vector3<f64>> = ms
        .iter()
        .map(|m| pose.inverse_act_point(&m.point))
        .collect();
    let mut faces = vec![0usize; ms.len()];
    let mut unl = Vec::new();
    for (i, m) in ms.iter().enumerate() {
        if m.face.is_empty() {
            unl.push(i);
        } else {
            faces[i] =
                model.face_index(&m.face).ok_or_else(|| {
                    Failure::input(format!(
                    "{}: point {} names face '{}', which the model does not have (its faces: {})",
                    a.points,
                    i,
                    m.face,
                    model.faces().iter().map(|f| f.id()).collect::<Vec<_>>().join(", ")
                ))
                })?;
        }
    }
    let fail = |e: homing::Error| Failure::input(format!("{}: {e}", a.points));
    // Unlabelled points: the nearest-face search gives their foot points; labelled ones are
    // homed on their own face.
    let near = h
        .nearest_faces(&unl.iter().map(|&i| q[i]).collect::<Vec<_>>())
        .map_err(fail)?;
    let lab: Vec<usize> = (0..ms.len()).filter(|i| !ms[*i].face.is_empty()).collect();
    let lab_feet = h
        .foot_points(
            &lab.iter().map(|&i| q[i]).collect::<Vec<_>>(),
            &lab.iter().map(|&i| faces[i]).collect::<Vec<_>>(),
            &vec![None; lab.len()],
        )
        .map_err(fail)?;
    let mut feet: Vec<Option<homing::FootPoint>> = vec![None; ms.len()];
    for (&i, (f, foot)) in unl.iter().zip(near) {
        faces[i] = f;
        feet[i] = Some(foot);
    }
    for (&i, foot) in lab.iter().zip(lab_feet) {
        feet[i] = Some(foot);
    }
    let rows: Vec<Row> = q
        .into_iter()
        .zip(feet)
        .zip(&faces)
        .filter_map(|((q, foot), &face)| foot.map(|foot| Row { face, q, foot }))
        .collect();
    let outliers: Vec<usize> = match a.max_distance {
        Some(d) => (0..rows.len())
            .filter(|&i| rows[i].foot.signed_distance.abs() > d)
            .collect(),
        None => Vec::new(),
    };
    // The summary per face, in model order, of the points kept; a finished face with a
    // profile tolerance says whether its zone holds (exit 3 when one does not).
    let mut summary = Vec::new();
    for (f, face) in model.faces().iter().enumerate() {
        let d: Vec<f64> = rows
            .iter()
            .enumerate()
            .filter(|(i, r)| r.face == f && outliers.binary_search(i).is_err())
            .map(|(_, r)| r.foot.signed_distance)
            .collect();
        if d.is_empty() {
            continue;
        }
        let mut z = tolerance::face_zone(face, &d);
        if face.role() != surfaces::Role::Finished {
            z.tolerance = None;
            z.within_tolerance = None;
        }
        summary.push(z);
    }
    let code = super::verdict::exit_status(
        true,
        summary.iter().all(|z| z.within_tolerance != Some(false)),
    );
    if let Some(out) = &a.qif {
        let mut ins = crate::qif::Inspection::new("cas deviations")
            .with_model(&model, &a.model)
            .with_model_frame_points(
                rows.iter().map(|r| r.q).collect(),
                rows.iter().map(|r| Some(r.face)).collect(),
            )
            .with_deviations(rows.iter().map(|r| r.foot.signed_distance).collect())
            .with_pose(pose);
        for z in &summary {
            if let (Some(t), Some(w), Some(f)) =
                (z.tolerance, z.within_tolerance, model.face_index(&z.id))
            {
                ins = ins.with_face_tolerance(f, t, z.profile_zone, w);
            }
        }
        super::qif::write_file(out, &ins)?;
    }
    if a.json {
        let points: Vec<serde_json::Value> = rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                serde_json::json!({
                    "index": i,
                    "face": model.faces()[r.face].id(),
                    "point": [r.q.x, r.q.y, r.q.z],
                    "foot": [r.foot.point.x, r.foot.point.y, r.foot.point.z],
                    "normal": [r.foot.normal.x, r.foot.normal.y, r.foot.normal.z],
                    "distance": r.foot.signed_distance,
                    "deviation": r.foot.signed_distance,
                })
            })
            .collect();
        let faces: Vec<serde_json::Value> = summary
            .iter()
            .map(|z| {
                let mut v = serde_json::json!({"id": z.id, "points": z.points, "count": z.points, "min": z.min, "max": z.max, "mean": z.mean, "rms": z.rms});
                if let Some(t) = z.tolerance {
                    v["tolerance"] = t.into();
                    v["profile_zone"] = z.profile_zone.into();
                    v["within_tolerance"] = z.within_tolerance.into();
                }
                v
            })
            .collect();
        let doc = serde_json::json!({
            "transform": crate::io::pose_json(&pose),
            "points": points,
            "faces": faces,
            "outliers": outliers,
        });
        print(io, &format!("{doc}\n"))?;
        return Ok(code);
    }
    let mut s = format!(
        "{:<16} {:>8} {:>12} {:>12} {:>12} {:>12}\n",
        "face", "points", "min", "max", "mean", "rms"
    );
    for z in &summary {
        let _ = writeln!(
            s,
            "{:<16} {:>8} {:>12.6} {:>12.6} {:>12.6} {:>12.6}{}",
            z.id,
            z.points,
            z.min,
            z.max,
            z.mean,
            z.rms,
            super::output::tolerance_verdict(z.within_tolerance)
        );
    }
    if !outliers.is_empty() {
        let _ = writeln!(
            s,
            "outliers    {} points beyond --max-distance",
            outliers.len()
        );
    }
    let _ = writeln!(
        s,
        "\nindex,face,x,y,z,foot_x,foot_y,foot_z,nx,ny,nz,deviation"
    );
    for (i, r) in rows.iter().enumerate() {
        let _ = writeln!(
            s,
            "{i},{},{},{},{},{},{},{},{},{},{},{}",
            model.faces()[r.face].id(),
            r.q.x,
            r.q.y,
            r.q.z,
            r.foot.point.x,
            r.foot.point.y,
            r.foot.point.z,
            r.foot.normal.x,
            r.foot.normal.y,
            r.foot.normal.z,
            r.foot.signed_distance
        );
    }
    print(io, &s)?;
    Ok(code)
}
