//! `cargo xtask reproduce gdt`: the worked example of the drawing's own GD&T (docs/gdt/).
//!
//! NIST's seven parts (CTC 01, 02, 04 in mm; CTC 03, 05, FTC 06, 07 in inches) are "measured" by points on a grid of each
//! exact face (inside its loops), and some faces are then given deviations whose effect on
//! each control is known in closed form:
//!
//! - a face *stepped*: every other point raised δ along its outward normal. A plane's flatness
//!   and orientation to any datums are δ (two planes of the nominal orientation δ apart hold
//!   the points), any face's profile to datums that fix it 2δ (a point raised δ along the
//!   normal is δ from the face, δ below its curvature radii: deviations 0 and δ in a zone
//!   centred on the nominal);
//! - a hole *moved* d across its axis: its position is 2d (both ends of the derived axis d
//!   from the true axis), its orientation and form stay 0, its sizes (mating, minimum
//!   material, least squares: the size checks) stay the nominal, and so does an MMC bonus
//!   (the mating size's departure from MMC: the lower deviation of a hole).
//!
//! A deviation is kept only where every control on the faces it changes has a closed form for
//! it (not an unequally disposed profile, a profile without datums, runout, a stepped hole's
//! position); datum faces, and the faces of controls whose datum references may shift at
//! MMB/LMB, are left nominal. Each perturbed control gets a multiple of its tolerance (0.4, 0.8, 1.3 in turn),
//! so some pass and some fail. The points go to `docs/gdt/PART.csv`, the expected values to
//! `docs/gdt/expected.json`, and `docs/gdt/README.md` shows per control the expected value,
//! the value `cas gdt` computes and its verdict. `machine/tests/cli_gdt_example.rs` runs
//! `cas gdt` on the committed points and checks every value against `expected.json`.

use machine::cli;
use nalgebra::Vector3;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;
use surfaces::step::{import, parse, ImportOptions};
use tolerance::gdt::{Characteristic, ControlSpec, Nominal, SizeSpec, Spec};

/// The parts: (file under surfaces/tests/pmi, name of the example).
const PARTS: &[(&str, &str)] = &[
    ("nist_ctc_01_asme1_ap242-e1.stp", "ctc01"),
    ("nist_ctc_02_asme1_ap242-e2.stp", "ctc02"),
    ("nist_ctc_03_asme1_ap242-e2.stp", "ctc03"),
    ("nist_ctc_04_asme1_ap242-e1.stp", "ctc04"),
    ("nist_ctc_05_asme1_ap242-e1.stp", "ctc05"),
    ("nist_ftc_06_asme1_ap242-e2.stp", "ftc06"),
    ("nist_ftc_07_asme1_ap242-e2.stp", "ftc07"),
];

/// What was done to a face.
#[derive(Debug, Clone, Copy)]
enum Deviation {
    /// Every other point raised δ along the outward normal; `plane` when the face is one.
    Stepped { by: f64, plane: bool },
    /// Moved by the vector.
    Moved(Vector3<f64>),
}

/// The multiples of the tolerance the perturbed controls get, in turn.
const FACTORS: [f64; 3] = [0.4, 0.8, 1.3];

/// Points on a 9 × 9 grid of each face of `faces`, inside its loops: (point, outward
/// normal, face).
fn grid(
    model: &surfaces::Model,
    faces: &BTreeSet<&str>,
) -> Vec<(Vector3<f64>, Vector3<f64>, String)> {
    let mut out = Vec::new();
    for f in model.faces().iter().filter(|f| faces.contains(f.id())) {
        let d = f.domain();
        let Some(b) = f.boundary() else { continue };
        let n = 9;
        for i in 0..n {
            for j in 0..n {
                let u = d.u.min + d.u.length() * (i as f64 + 0.5) / n as f64;
                let v = d.v.min + d.v.length() * (j as f64 + 0.5) / n as f64;
                if b.contains(u, v) {
                    if let Some(normal) = f.outward_normal(u, v) {
                        out.push((f.point(u, v), normal, f.id().to_string()));
                    }
                }
            }
        }
    }
    out
}

/// The closed form of a control's value for the deviations of its faces, or `None` when the
/// constructions do not give one.
fn closed_form(c: &ControlSpec, dev: &BTreeMap<String, Deviation>) -> Option<f64> {
    let (mut steps, mut moves, mut planes) = (Vec::new(), Vec::new(), true);
    for f in &c.faces {
        match dev.get(f) {
            Some(Deviation::Stepped { by, plane }) => {
                steps.push(*by);
                planes &= *plane;
            }
            Some(Deviation::Moved(v)) => moves.push(v.norm()),
            None => {}
        }
    }
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let nominal = steps.is_empty() && moves.is_empty();
    Some(match c.characteristic {
        _ if nominal => 0.0,
        Characteristic::Flatness
        | Characteristic::Perpendicularity
        | Characteristic::Parallelism
        | Characteristic::Angularity
            if moves.is_empty() && planes =>
        {
            max(&steps)
        }
        // A hole moved keeps its orientation and form.
        Characteristic::Perpendicularity
        | Characteristic::Parallelism
        | Characteristic::Angularity
        | Characteristic::Cylindricity
        | Characteristic::Circularity
            if steps.is_empty() =>
        {
            0.0
        }
        // A point raised δ along the normal is δ from the face (δ below its curvature radii).
        Characteristic::Profile if moves.is_empty() && c.zone.is_none() && !c.datums.is_empty() => {
            2.0 * max(&steps)
        }
        Characteristic::Position if steps.is_empty() => 2.0 * max(&moves),
        _ => return None,
    })
}

/// What the example built into `faces`, for the tables.
fn built(faces: &[String], dev: &BTreeMap<String, Deviation>) -> String {
    faces
        .iter()
        .find_map(|f| dev.get(f))
        .map_or("none (nominal)".to_string(), |d| match d {
            Deviation::Stepped { by, .. } => format!("stepped {by:.6}"),
            Deviation::Moved(v) => format!("hole moved {:.6}", v.norm()),
        })
}

/// The closed form of a size check's sizes (mating, minimum material, least squares: the
/// nominal, for a feature nominal or moved whole), or `None` for a stepped one.
fn size_form(z: &SizeSpec, dev: &BTreeMap<String, Deviation>) -> Option<f64> {
    z.faces
        .iter()
        .all(|f| !matches!(dev.get(f), Some(Deviation::Stepped { .. })))
        .then_some(z.size.nominal)
}

/// Writes the example of one part: its points, and its expected values into `expected`.
fn part(
    root: &Path,
    file: &str,
    name: &str,
    expected: &mut serde_json::Map<String, serde_json::Value>,
    readme: &mut String,
) -> Result<(), String> {
    let path = root.join("surfaces/tests/pmi").join(file);
    let text =
        String::from_utf8_lossy(&std::fs::read(&path).map_err(|e| e.to_string())?).into_owned();
    let x = parse(&text).map_err(|e| e.to_string())?;
    let imp = import(&x, file, &ImportOptions::default()).map_err(|e| e.to_string())?;
    let model = &imp.model;
    let (spec, _) = Spec::from_pmi(&imp.pmi, model);
    // Datum faces stay nominal, and so do the faces of controls whose datums may shift (a
    // shift within MMB/LMB could absorb a deviation).
    let mut protected: BTreeSet<String> = spec
        .datums
        .values()
        .flat_map(|d| d.faces.iter().cloned())
        .collect();
    for c in &spec.controls {
        if c.datums.iter().any(|d| d.contains('|')) {
            protected.extend(c.faces.iter().cloned());
        }
    }
    // The deviations, control by control: each kept only when every control on the faces it
    // changes still has a closed form.
    let mut dev: BTreeMap<String, Deviation> = BTreeMap::new();
    let mut k = 0;
    for c in &spec.controls {
        if c.faces
            .iter()
            .any(|f| protected.contains(f) || dev.contains_key(f))
        {
            continue;
        }
        let factor = FACTORS[k % FACTORS.len()];
        let face = model.face(&c.faces[0]).map_err(|e| e.to_string())?;
        let nominal = Nominal::of(face);
        let change = match (c.characteristic, nominal) {
            (Characteristic::Position, Nominal::Axis { direction, .. }) => {
                let across = direction.cross(&Vector3::x());
                let across = if across.norm() > 0.5 {
                    across
                } else {
                    direction.cross(&Vector3::y())
                };
                Deviation::Moved(across.normalize() * (0.5 * factor * c.tolerance))
            }
            (Characteristic::Profile, _) => Deviation::Stepped {
                by: 0.5 * factor * c.tolerance,
                plane: matches!(nominal, Nominal::Plane { .. }),
            },
            (
                Characteristic::Flatness
                | Characteristic::Perpendicularity
                | Characteristic::Parallelism
                | Characteristic::Angularity,
                Nominal::Plane { .. },
            ) => Deviation::Stepped {
                by: factor * c.tolerance,
                plane: true,
            },
            _ => continue,
        };
        let mut trial = dev.clone();
        for f in &c.faces {
            trial.insert(f.clone(), change);
        }
        let all = spec
            .controls
            .iter()
            .filter(|o| o.faces.iter().any(|f| c.faces.contains(f)))
            .all(|o| closed_form(o, &trial).is_some())
            && spec
                .sizes
                .iter()
                .filter(|z| z.faces.iter().any(|f| c.faces.contains(f)))
                .all(|z| size_form(z, &trial).is_some());
        if all {
            dev = trial;
            k += 1;
        }
    }
    // The points.
    let mut csv = String::from("x,y,z,face\n");
    let mut parity: BTreeMap<String, usize> = BTreeMap::new();
    // The faces the datums, controls and size checks name, but for a profile all over the part (FTC 07's
    // 300 faces of planes, spheres and free forms: not evaluated, a zone of several kinds).
    let half = model.faces().len() / 2;
    let named: BTreeSet<&str> = spec
        .datums
        .values()
        .flat_map(|d| d.faces.iter())
        .chain(
            spec.controls
                .iter()
                .filter(|c| c.faces.len() <= half)
                .flat_map(|c| c.faces.iter()),
        )
        .chain(spec.sizes.iter().flat_map(|z| z.faces.iter()))
        .map(String::as_str)
        .collect();
    for (p, n, f) in grid(model, &named) {
        let q = match dev.get(&f) {
            Some(Deviation::Stepped { by, .. }) => {
                let k = parity.entry(f.clone()).or_default();
                *k += 1;
                if *k % 2 == 0 {
                    p + n * *by
                } else {
                    p
                }
            }
            Some(Deviation::Moved(v)) => p + v,
            None => p,
        };
        let _ = writeln!(csv, "{:.12},{:.12},{:.12},{f}", q.x, q.y, q.z);
    }
    let out = root.join("docs/gdt");
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    let points = out.join(format!("{name}.csv"));
    std::fs::write(&points, &csv).map_err(|e| e.to_string())?;
    // cas gdt on them.
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = cli::run(
        [
            "cas",
            "gdt",
            "--model",
            path.to_str().unwrap_or_default(),
            "--points",
            points.to_str().unwrap_or_default(),
            "--json",
        ],
        &mut stdout,
        &mut stderr,
    );
    let result: serde_json::Value = serde_json::from_slice(&stdout).map_err(|e| {
        format!(
            "cas gdt on {name}: {e} (exit {code}): {}",
            String::from_utf8_lossy(&stderr)
        )
    })?;
    let mut want = serde_json::Map::new();
    let _ = writeln!(
        readme,
        "\n### {name}: `cas gdt --model surfaces/tests/pmi/{file} --points docs/gdt/{name}.csv`\n\nExit status {code}.\n\n| control | characteristic | tolerance | deviation built | expected | computed | verdict |\n|---|---|---|---|---|---|---|"
    );
    for c in result["controls"].as_array().into_iter().flatten() {
        let id = c["id"].as_str().unwrap_or_default();
        let Some(spec_c) = spec.controls.iter().find(|s| s.id == id) else {
            return Err(format!("{name}: cas gdt evaluated {id}, not in the spec"));
        };
        let built = built(&spec_c.faces, &dev);
        let value = closed_form(spec_c, &dev)
            .ok_or_else(|| format!("{name}: {id} has no closed form for its deviations"))?;
        want.insert(id.to_string(), serde_json::json!(value));
        let computed = c["value"].as_f64().unwrap_or(f64::NAN);
        let tol = c["tolerance"].as_f64().unwrap_or(0.0) + c["bonus"].as_f64().unwrap_or(0.0);
        let _ = writeln!(
            readme,
            "| {id} | {} | {tol:.6} | {built} | {value:.6} | {computed:.6} | {} |",
            c["characteristic"].as_str().unwrap_or_default(),
            if c["pass"] == true { "pass" } else { "FAIL" }
        );
    }
    let mut sizes = serde_json::Map::new();
    let checks = result["sizes"].as_array().cloned().unwrap_or_default();
    if !checks.is_empty() {
        let _ = writeln!(
            readme,
            "\n| size check | limits | deviation built | expected | mating | minimum material | least squares | verdict |\n|---|---|---|---|---|---|---|---|"
        );
    }
    for z in &checks {
        let id = z["id"].as_str().unwrap_or_default();
        let Some(spec_z) = spec.sizes.iter().find(|s| s.id == id) else {
            return Err(format!("{name}: cas gdt checked {id}, not in the spec"));
        };
        let value = size_form(spec_z, &dev)
            .ok_or_else(|| format!("{name}: {id} has no closed form for its deviations"))?;
        sizes.insert(id.to_string(), serde_json::json!(value));
        let built = built(&spec_z.faces, &dev);
        let f = |k: &str| z[k].as_f64().unwrap_or(f64::NAN);
        let _ = writeln!(
            readme,
            "| {id} | [{:.6}, {:.6}] | {built} | {value:.6} | {:.6} | {:.6} | {:.6} | {} |",
            f("lower"),
            f("upper"),
            f("mating"),
            f("minimum_material"),
            f("least_squares"),
            if z["pass"] == true { "pass" } else { "FAIL" }
        );
    }
    let skipped = result["not_evaluated"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    let _ = writeln!(
        readme,
        "\nNot evaluated ({}), as `cas gdt` lists them:\n",
        skipped.len()
    );
    for n in &skipped {
        let _ = writeln!(
            readme,
            "- {}: {}",
            n["id"].as_str().unwrap_or_default(),
            n["reason"].as_str().unwrap_or_default()
        );
    }
    expected.insert(
        name.to_string(),
        serde_json::json!({"controls": want, "sizes": sizes}),
    );
    Ok(())
}

/// Writes docs/gdt/: the points, the expected values and the README.
pub fn run(root: &Path) -> Result<(), String> {
    let mut expected = serde_json::Map::new();
    let mut readme = String::from(
        "# The drawing's own GD&T, worked on NIST's seven PMI test parts\n\n\
Regenerate with `cargo xtask reproduce gdt` (`xtask/src/gdt_example.rs`); \
`machine/tests/cli_gdt_example.rs` checks every computed value against `expected.json`.\n\n\
NIST's CTC 01-05 and FTC 06, 07 (some in mm, some in inches; values here in mm) carry their GD&T as AP242 semantic PMI. \
Each is \"measured\" by points on a 9 × 9 grid of every exact face a datum or tolerance \
names (those inside its loops), and some faces are given deviations whose effect is known in \
closed form: a face *stepped* (every other point raised δ along its normal: a plane's \
flatness and orientation δ, any face's profile to datums 2δ, a point so raised being δ from \
the face) and a hole *moved* d across its axis (position 2d; orientation, form and size \
unchanged, so an MMC bonus stays the hole's lower deviation). A deviation is kept only where \
every control on its faces has such a closed form; datum faces, and the faces of controls \
whose datums may shift at MMB/LMB, stay nominal and expect 0. `cas gdt` reads the PMI \
itself: no specification is written.\n",
    );
    for (file, name) in PARTS {
        part(root, file, name, &mut expected, &mut readme)?;
    }
    let out = root.join("docs/gdt");
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(expected))
        .map_err(|e| e.to_string())?;
    std::fs::write(out.join("expected.json"), format!("{text}\n")).map_err(|e| e.to_string())?;
    std::fs::write(out.join("README.md"), readme).map_err(|e| e.to_string())?;
    Ok(())
}
