//! `cargo xtask step-corpus DIR [PART]`: every STEP file (whose name contains PART) of DIR that has OpenCASCADE's reading in
//! `DIR/reference/FILE.json` (the layout of `../shared/step-corpus/`: face count, per-face kind
//! and area, and points with OCCT's unsigned distance to the whole shape from
//! `BRepExtrema_DistShapeShape`), imported by `surfaces::step` and compared: whether it imports
//! (fully, with skipped faces, or not), faces ours/OCCT, the summed area per surface kind, and
//! the points whose distance to the model (the nearest face's foot point, `homing`) differs
//! from OCCT's by more than 1e-6 of the part's diagonal.
//!
//! It prints one line per file and a summary; it asserts nothing (a study, not a test). With
//! `STEP_CORPUS_POINTS=1` in the environment it also lists each point that differs.

use homing::ModelHoming;
use nalgebra::Vector3;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;
use surfaces::step::{import, parse, ImportOptions};

/// OCCT's kind names for our STEP surface types.
fn kind(step_type: &str) -> &'static str {
    match step_type {
        "PLANE" => "plane",
        "CYLINDRICAL_SURFACE" => "cylinder",
        "CONICAL_SURFACE" => "cone",
        "SPHERICAL_SURFACE" => "sphere",
        "TOROIDAL_SURFACE" | "DEGENERATE_TOROIDAL_SURFACE" => "torus",
        "SURFACE_OF_REVOLUTION" => "revolution",
        "SURFACE_OF_LINEAR_EXTRUSION" => "extrusion",
        "OFFSET_SURFACE" => "offset",
        _ => "bspline",
    }
}

/// One file's comparison.
struct Row {
    file: String,
    outcome: String,
    faces: (usize, usize),
    /// Per kind: (ours, OCCT) summed area.
    areas: BTreeMap<String, (f64, f64)>,
    wrong_points: usize,
    points: usize,
    worst: f64,
    seconds: f64,
    occt_seconds: f64,
    /// (ours, OCCT's) solids.
    solids: (usize, usize),
}

fn study(step: &Path, reference: &Value) -> Row {
    let file = step
        .file_name()
        .map_or(String::new(), |f| f.to_string_lossy().into_owned());
    let mut row = Row {
        file,
        outcome: String::new(),
        faces: (0, reference["nfaces"].as_u64().unwrap_or(0) as usize),
        areas: BTreeMap::new(),
        wrong_points: 0,
        points: 0,
        worst: 0.0,
        seconds: 0.0,
        occt_seconds: reference["t_read"].as_f64().unwrap_or(f64::NAN),
        solids: (0, reference["solids"].as_u64().unwrap_or(0) as usize),
    };
    for f in reference["faces"].as_array().into_iter().flatten() {
        let k = f["kind"].as_str().unwrap_or("?").to_string();
        row.areas.entry(k).or_insert((0.0, 0.0)).1 += f["area"].as_f64().unwrap_or(0.0);
    }
    let start = Instant::now();
    let text = match std::fs::read(step) {
        Ok(b) => String::from_utf8_lossy(&b).into_owned(),
        Err(e) => {
            row.outcome = format!("unreadable: {e}");
            return row;
        }
    };
    let imported = parse(&text).map_err(|e| e.to_string()).and_then(|x| {
        import(&x, "part", &ImportOptions::default().skipping_unsupported())
            .map_err(|e| e.to_string())
    });
    row.seconds = start.elapsed().as_secs_f64();
    let imp = match imported {
        Ok(imp) => imp,
        Err(e) => {
            row.outcome = format!("refused: {}", e.chars().take(110).collect::<String>());
            return row;
        }
    };
    row.outcome = if imp.skipped.is_empty() {
        "imported".into()
    } else {
        format!("{} faces skipped", imp.skipped.len())
    };
    row.faces.0 = imp.model.faces().len();
    row.solids.0 = imp.solids.len();
    for (t, a) in imp.surface_types.iter().zip(&imp.areas) {
        row.areas.entry(kind(t).to_string()).or_insert((0.0, 0.0)).0 += a;
    }
    let diag = reference["diag"].as_f64().unwrap_or(1.0);
    let pts: Vec<(Vector3<f64>, f64)> = reference["points"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|p| {
            let c = p["p"].as_array()?;
            Some((
                Vector3::new(c[0].as_f64()?, c[1].as_f64()?, c[2].as_f64()?),
                p["occ"].as_f64()?,
            ))
        })
        .collect();
    if imp.model.faces().is_empty() {
        return row;
    }
    let homing = ModelHoming::new(&imp.model);
    let q: Vec<Vector3<f64>> = pts.iter().map(|p| p.0).collect();
    match homing.nearest_faces(&q) {
        Ok(feet) => {
            row.points = pts.len();
            let verbose = std::env::var_os("STEP_CORPUS_POINTS").is_some();
            for ((p, occ), (face, foot)) in pts.iter().zip(&feet) {
                let d = (foot.signed_distance.abs() - occ).abs();
                row.worst = row.worst.max(d);
                if d > 1e-6 * diag {
                    row.wrong_points += 1;
                    if verbose {
                        eprintln!(
                            "{}: at {p:?} face {} is {:.6} mm away, OCCT's shape {occ:.6}",
                            row.file,
                            imp.model.faces()[*face].id(),
                            foot.signed_distance.abs()
                        );
                    }
                }
            }
        }
        Err(e) => row.outcome = format!("{}; distances failed: {e}", row.outcome),
    }
    row
}

/// Runs the study on `dir`.
pub fn run(dir: &Path, only: Option<&str>) -> Result<(), String> {
    let refs = dir.join("reference");
    let mut names: Vec<_> = std::fs::read_dir(&refs)
        .map_err(|e| format!("{}: {e}", refs.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json") && only.is_none_or(|o| n.contains(o)))
        .collect();
    names.sort();
    let (mut full, mut right, mut refused) = (0, 0, 0);
    let systems = systems(dir);
    println!(
        "| file | system | outcome | faces ours/OCCT | solids ours/OCCT | points off (of) | worst mm | area ours/OCCT per kind off by > 1e-4 | import s ours/OCCT | peak MB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for n in &names {
        let step = dir.join(n.trim_end_matches(".json"));
        let reference: Value = std::fs::read_to_string(refs.join(n))
            .map_err(|e| e.to_string())
            .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
            .map_err(|e| format!("{n}: {e}"))?;
        let r = study(&step, &reference);
        let areas: Vec<String> = r
            .areas
            .iter()
            .filter(|(_, (a, b))| (a - b).abs() > 1e-4 * b.abs().max(1e-9))
            .map(|(k, (a, b))| format!("{k} {a:.4}/{b:.4}"))
            .collect();
        if r.outcome == "imported" {
            full += 1;
            if r.wrong_points == 0 && r.faces.0 == r.faces.1 {
                right += 1;
            }
        } else if r.outcome.starts_with("refused") {
            refused += 1;
        }
        println!(
            "| {} | {} | {} | {}/{} | {}/{} | {} ({}) | {:.2e} | {} | {:.2}/{:.2} | {} |",
            r.file,
            systems.get(&r.file).map_or("?", String::as_str),
            r.outcome,
            r.faces.0,
            r.faces.1,
            r.solids.0,
            r.solids.1,
            r.wrong_points,
            r.points,
            r.worst,
            areas.join(", "),
            r.seconds,
            r.occt_seconds,
            peak_of(&step).map_or("?".into(), |b| format!("{:.0}", b as f64 / 1e6)),
        );
    }
    println!(
        "\n{} files: {full} import fully ({right} of them with OCCT's face count and every point's distance within 1e-6 of the diagonal), {refused} refused",
        names.len()
    );
    Ok(())
}

/// The peak resident memory of this process so far, bytes (Linux's VmHWM; 0 elsewhere).
fn peak_rss() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

/// `cargo xtask step-parse FILE`: the parse's time and its memory per instance (peak resident
/// memory beyond the file's text, which the reader holds while it parses).
pub fn parse_memory(file: &Path) -> Result<(), String> {
    let before = peak_rss();
    let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let text = String::from_utf8(bytes)
        .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned());
    let with_text = before + text.len() as u64;
    let t = std::time::Instant::now();
    let x = surfaces::step::parse(&text).map_err(|e| e.to_string())?;
    let secs = t.elapsed().as_secs_f64();
    let peak = peak_rss();
    let n = x.instances.len().max(1) as u64;
    println!(
        "{}: {:.1} MB, {} instances, parsed in {secs:.2} s ({:.0} MB/s); peak resident {:.0} MB, {} bytes per instance beyond the text",
        file.display(),
        text.len() as f64 / 1e6,
        x.instances.len(),
        text.len() as f64 / 1e6 / secs.max(1e-9),
        peak as f64 / 1e6,
        peak.saturating_sub(with_text) / n
    );
    Ok(())
}

/// The writing system of each file, from the corpus's MANIFEST.md table (its fourth column).
fn systems(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_to_string(dir.join("MANIFEST.md"))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            (cells.len() > 5 && cells[1].contains('.'))
                .then(|| (cells[1].to_string(), cells[4].to_string()))
        })
        .collect()
}

/// The peak resident memory of reading `step` (parse and import) in a process of its own:
/// this program run as `xtask step-memory FILE`.
fn peak_of(step: &Path) -> Option<u64> {
    let out = std::process::Command::new(std::env::current_exe().ok()?)
        .arg("step-memory")
        .arg(step)
        .output()
        .ok()?;
    String::from_utf8_lossy(&out.stdout).trim().parse().ok()
}

/// `xtask step-memory FILE`: reads the file (parse and import, as `cas` does) and prints the
/// process's peak resident memory in bytes.
pub fn import_memory(file: &Path) -> Result<(), String> {
    let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let text = String::from_utf8_lossy(&bytes).into_owned();
    drop(bytes);
    let x = parse(&text).map_err(|e| e.to_string())?;
    let imp = import(&x, "part", &ImportOptions::default().skipping_unsupported())
        .map_err(|e| e.to_string())?;
    drop(x);
    println!("{}", peak_rss());
    drop(imp);
    Ok(())
}
