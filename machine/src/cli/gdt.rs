//! `cas gdt --model M --points P.csv [--spec SPEC.json] [--json]`: the datum reference frame and
//! a result per control of a GD&T specification ([`tolerance::gdt`]); the specification is
//! `SPEC.json` or the `gdt` section of the model file. Exit status (after printing): 3 when a
//! control fails, 4 when a feature's fit did not converge (its control fails closed), 2 for a
//! bad specification (the message names the datum or control and what to do).

use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::{import_options, load_model, load_points, read_file};
use lie::{Twist, SE3};
use serde::Serialize;
use std::fmt::Write as _;
use tolerance::gdt::{evaluate, ControlResult, DatumResult, Spec};

/// The arguments of `cas gdt`.
#[derive(clap::Args)]
pub struct Args {
    /// The model and the points (a model file's `gdt` section is read by `cas gdt` when
    /// --spec is not given).
    #[command(flatten)]
    input: super::args::Inputs,
    /// The specification, a JSON file: {"datums": {...}, "controls": [...]} (the format in the
    /// tolerance crate's gdt docs); without it, the model JSON's (or the STEP sidecar's) "gdt"
    /// section.
    #[arg(long)]
    spec: Option<String>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the inspection report (the deviation map in the datum frame, and the GD&T
    /// table) to this HTML file.
    #[arg(long)]
    report: Option<String>,
}

#[derive(Serialize)]
struct FrameJson<'a> {
    transform: SE3<f64>,
    datums: &'a [DatumResult],
    free: &'a [Twist<f64>],
}

#[derive(Serialize)]
struct GdtJson<'a> {
    frame: FrameJson<'a>,
    controls: &'a [ControlResult],
}

/// Reads the specification: a file, or the model file's `gdt` section.
fn load_spec(a: &Args) -> Result<Spec, Failure> {
    let (text, path, section) = match &a.spec {
        Some(p) => (read_file(p)?, p.clone(), false),
        None => {
            if !std::path::Path::new(&a.input.model).exists() {
                return Err(Failure::input(format!(
                    "no --spec, and {} is not a model file with a \"gdt\" section: give --spec SPEC.json",
                    a.input.model
                )));
            }
            if crate::io::step::is_step(&a.input.model) {
                // A STEP model: its sidecar PART.step.json may hold the gdt section.
                let side = format!("{}.json", a.input.model);
                if !std::path::Path::new(&side).exists() {
                    return Err(Failure::input(format!(
                        "no --spec, and {} is a STEP file (its AP242 PMI is not read yet) with no sidecar {side}: give --spec SPEC.json",
                        a.input.model
                    )));
                }
                (read_file(&side)?, side, true)
            } else {
                (read_file(&a.input.model)?, a.input.model.clone(), true)
            }
        }
    };
    Ok(crate::io::parse_spec(&text, &path, section)?)
}

/// Runs `cas gdt`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let model = load_model(
        &a.input.model,
        &import_options(a.input.solid.as_deref(), a.input.skip_unsupported),
    )?;
    let spec = load_spec(&a)?;
    let points = load_points(&a.input.points)?;
    let r = evaluate(&model, &points, &spec).map_err(|e| Failure::input(e.to_string()))?;
    let failed = r.controls.iter().any(|c| !c.pass);
    if let Some(out) = &a.report {
        let problem = localize::Problem::new(model.clone(), &points)
            .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
        let options = [
            ("command", "cas gdt".to_string()),
            ("model", a.input.model.clone()),
            ("points", a.input.points.clone()),
            (
                "spec",
                a.spec
                    .clone()
                    .unwrap_or_else(|| "the model's gdt section".into()),
            ),
        ];
        super::report::write_page(
            out,
            &format!("GD&T report: {}", model.name()),
            &problem,
            &r.transform,
            None,
            super::report::Bounds::None(
                "not computed: the pose is the datum reference frame, not a least-squares fit",
            ),
            &options,
            &r.controls,
            Vec::new(),
            io,
        )?;
    }
    if a.json {
        print_json(
            io,
            &GdtJson {
                frame: FrameJson {
                    transform: r.transform,
                    datums: &r.datums,
                    free: &r.free,
                },
                controls: &r.controls,
            },
        )?;
    } else {
        let mut s = String::new();
        let (y, p, ro) = r.transform.rotation().yaw_pitch_roll();
        let t = r.transform.translation();
        let _ = writeln!(
            s,
            "frame       yaw {:.6}°  pitch {:.6}°  roll {:.6}°  p = ({:.6}, {:.6}, {:.6})",
            y.to_degrees(),
            p.to_degrees(),
            ro.to_degrees(),
            t.x,
            t.y,
            t.z
        );
        for d in &r.datums {
            let _ = writeln!(
                s,
                "datum {:<5} {:<7} fixes {} motion(s)",
                d.label,
                d.method,
                d.fixed.len()
            );
        }
        if !r.free.is_empty() {
            let _ = writeln!(s, "free        {} motion(s) no datum fixes", r.free.len());
        }
        for c in &r.controls {
            let _ = writeln!(
                s,
                "control {:<10} {:<17} {:.6} of {:.6}{}  {}{}{}",
                c.id,
                c.characteristic,
                c.value,
                c.tolerance + c.bonus,
                if c.bonus > 0.0 {
                    format!(" (bonus {:.6})", c.bonus)
                } else {
                    String::new()
                },
                if c.pass { "pass" } else { "FAIL" },
                c.shift
                    .map(|v| format!("  shift ({:.6}, {:.6}, {:.6})", v.x, v.y, v.z))
                    .unwrap_or_default(),
                c.note
                    .as_ref()
                    .map(|n| format!("  ({n})"))
                    .unwrap_or_default()
            );
        }
        print(io, &s)?;
    }
    Ok(super::verdict::exit_status(
        r.controls.iter().all(|c| super::verdict::settled(c.status)),
        !failed,
    ))
}
