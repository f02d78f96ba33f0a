//! `cas gdt --model M --points P.csv [--spec SPEC.json|PART.qif] [--json] [--qif OUT.qif]`: the
//! datum reference frame and a result per control of a GD&T specification ([`tolerance::gdt`]);
//! the specification is `SPEC.json`, a QIF document's characteristics
//! ([`crate::qif::read_drawing`]), or the `gdt` section of the model file, or, for a STEP model without either,
//! the drawing's own GD&T: its AP242 semantic PMI (`Spec::from_pmi`), evaluated for the faces
//! measured, with the tolerances not evaluated listed and why (JSON `not_evaluated`). Exit status (after printing): 3 when a
//! control fails, 4 when a feature's fit did not converge (its control fails closed), 2 for a
//! bad specification (the message names the datum or control and what to do).

use super::streams::{print, print_json, Failure, Streams};
use crate::io::files::{import_options, load_model, load_points, load_step, read_file};
use lie::{Twist, SE3};
use serde::Serialize;
use std::fmt::Write as _;
use tolerance::gdt::{evaluate, ControlResult, DatumResult, NotEvaluated, SizeResult, Spec};

/// The arguments of `cas gdt`.
#[derive(clap::Args)]
pub struct Args {
    /// The model and the points (a model file's `gdt` section is read by `cas gdt` when
    /// --spec is not given).
    #[command(flatten)]
    input: super::args::Inputs,
    /// The specification, a JSON file: {"datums": {...}, "controls": [...]} (the format in the
    /// tolerance crate's gdt docs), or a QIF 3.0 document (.qif: its datums and
    /// characteristics); without it, the model JSON's (or the STEP sidecar's) "gdt" section,
    /// or a STEP file's own GD&T (its AP242 semantic PMI).
    #[arg(long)]
    spec: Option<String>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Also write the inspection report (the deviation map in the datum frame, and the GD&T
    /// table) to this HTML file.
    #[arg(long)]
    report: Option<String>,
    /// Also write the results as a QIF 3.0 document (features, characteristics with their
    /// values and verdicts, datums, the datum reference frame, the measured points).
    #[arg(long, value_name = "FILE")]
    qif: Option<String>,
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
    /// The size checks (when the specification has any).
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    sizes: &'a [SizeResult],
    /// The drawing's tolerances not evaluated (PMI only).
    #[serde(skip_serializing_if = "Option::is_none")]
    not_evaluated: Option<&'a [NotEvaluated]>,
}

/// Where the specification comes from.
enum Source {
    /// `--spec`, or a model file's (or STEP sidecar's) `gdt` section.
    Written(Spec),
    /// The STEP file's own semantic PMI, with what of it is not evaluated.
    Drawing(Spec, Vec<NotEvaluated>),
}

/// Whether a STEP model's sidecar has a `gdt` section.
fn sidecar_has_gdt(model: &str) -> bool {
    let side = format!("{model}.json");
    std::fs::read_to_string(&side)
        .ok()
        .and_then(|t| {
            serde_json::from_str::<serde_json::Value>(t.trim_start_matches('\u{feff}')).ok()
        })
        .is_some_and(|v| v.get("gdt").is_some())
}

/// Whether a specification file is a QIF document (by its extension, or its first element).
fn is_qif(path: &str) -> bool {
    let ext = std::path::Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    ext.as_deref() == Some("qif")
        || std::fs::read(path).is_ok_and(|b| {
            let head = String::from_utf8_lossy(&b[..b.len().min(512)]).to_string();
            head.contains("<QIFDocument")
        })
}

/// A QIF document's datums and characteristics as the drawing ([`crate::qif::read_drawing`]):
/// the specification of what is evaluated, with what is not (and why).
fn qif_spec(path: &str, model: &surfaces::Model, names: &[String]) -> Result<Source, Failure> {
    let text = read_file(path)?;
    let pmi = crate::qif::read_drawing(&text, path, &crate::qif::FaceNames::new(model, names))
        .map_err(|e| Failure::input(format!("{path}: {e}")))?;
    if pmi.tolerances.is_empty() && pmi.dimensions.is_empty() {
        return Err(Failure::input(format!(
            "{path}: the QIF document has no characteristic on a face of the model{}",
            pmi.unmapped
                .first()
                .map(|u| format!(
                    " ({} of them not mapped, e.g. {})",
                    pmi.unmapped.len(),
                    u.reason
                ))
                .unwrap_or_default()
        )));
    }
    let (spec, mut skipped) = Spec::from_pmi(&pmi, model);
    skipped.extend(pmi.unmapped.iter().map(|u| {
        NotEvaluated::new(
            u.reason.split(':').next().unwrap_or(""),
            format!("{} (QIF line {})", u.reason, u.line),
        )
    }));
    Ok(Source::Drawing(spec, skipped))
}

/// Reads the specification: a file, or the model file's `gdt` section, or (a STEP model
/// without either) the file's PMI.
fn load_spec(
    a: &Args,
    pmi: Option<&surfaces::step::Pmi>,
    model: &surfaces::Model,
    names: &[String],
) -> Result<Source, Failure> {
    if let Some(p) = &a.spec {
        if is_qif(p) {
            return qif_spec(p, model, names);
        }
        return Ok(Source::Written(crate::io::parse_spec(
            &read_file(p)?,
            p,
            false,
        )?));
    }
    if !std::path::Path::new(&a.input.model).exists() {
        return Err(Failure::input(format!(
            "no --spec, and {} is not a model file with a \"gdt\" section: give --spec SPEC.json",
            a.input.model
        )));
    }
    if let Some(pmi) = pmi {
        if pmi.tolerances.is_empty() {
            return Err(Failure::input(format!(
                "no --spec, and {} is a STEP file with no geometric tolerances in its PMI (AP242 semantic PMI) and no sidecar {}.json with a \"gdt\" section: give --spec SPEC.json",
                a.input.model, a.input.model
            )));
        }
        let (spec, skipped) = Spec::from_pmi(pmi, model);
        return Ok(Source::Drawing(spec, skipped));
    }
    let (path, section) = if crate::io::step::is_step(&a.input.model) {
        (format!("{}.json", a.input.model), true)
    } else {
        (a.input.model.clone(), true)
    };
    Ok(Source::Written(crate::io::parse_spec(
        &read_file(&path)?,
        &path,
        section,
    )?))
}

/// Runs `cas gdt`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let options = import_options(a.input.solid.as_deref(), a.input.skip_unsupported);
    // A STEP model without a written specification: its own PMI.
    let step =
        crate::io::step::is_step(&a.input.model) && std::path::Path::new(&a.input.model).exists();
    let drawing = a.spec.is_none() && step && !sidecar_has_gdt(&a.input.model);
    // A QIF specification finds its faces by the STEP file's face names.
    let qif = a.spec.as_deref().is_some_and(is_qif);
    let mut names = Vec::new();
    let (model, pmi) = if drawing || (qif && step) {
        let imported = load_step(&a.input.model, &options)?;
        for k in &imported.skipped {
            eprintln!("cas: skipped: {k}");
        }
        for w in &imported.warnings {
            eprintln!("cas: warning: {}: {w}", a.input.model);
        }
        names = imported.names.clone();
        if qif {
            (imported.model, None)
        } else {
            crate::io::step::valid_pmi(&a.input.model, &imported.pmi)?;
            (imported.model, Some(imported.pmi))
        }
    } else {
        (load_model(&a.input.model, &options)?, None)
    };
    let source = load_spec(&a, pmi.as_ref(), &model, &names)?;
    let points = load_points(&a.input.points)?;
    let mut not_evaluated = Vec::new();
    let r = match &source {
        Source::Written(spec) => {
            evaluate(&model, &points, spec).map_err(|e| Failure::input(e.to_string()))?
        }
        Source::Drawing(spec, skipped) => {
            let (r, left) = spec
                .evaluate_available(&model, &points)
                .map_err(|e| Failure::input(e.to_string()))?;
            not_evaluated.extend(skipped.iter().cloned());
            not_evaluated.extend(left);
            if !not_evaluated.is_empty() {
                eprintln!(
                    "cas: warning: {} of the drawing's tolerances and dimensions were not evaluated (listed as not_evaluated, with why): the verdict covers the rest only",
                    not_evaluated.len()
                );
            }
            r
        }
    };
    let failed = r.controls.iter().any(|c| !c.pass) || r.sizes.iter().any(|z| !z.pass);
    if let Some(out) = &a.report {
        let problem = localize::Problem::new(model.clone(), &points)
            .map_err(|e| Failure::input(format!("{}: {e}", a.input.points)))?;
        let options = [
            ("command", "cas gdt".to_string()),
            ("model", a.input.model.clone()),
            ("points", a.input.points.clone()),
            (
                "spec",
                a.spec.clone().unwrap_or_else(|| {
                    if matches!(source, Source::Drawing(..)) {
                        "the STEP file's PMI".into()
                    } else {
                        "the model's gdt section".into()
                    }
                }),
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
            (&r.controls, &r.sizes),
            Vec::new(),
            io,
        )?;
    }
    if let Some(out) = &a.qif {
        let spec = match &source {
            Source::Written(s) | Source::Drawing(s, _) => s,
        };
        let ins = crate::qif::Inspection::new("cas gdt")
            .with_model(&model, &a.input.model)
            .with_points(
                points.iter().map(|m| m.point).collect(),
                super::qif::face_indices(&model, &points),
            )
            .with_pose(r.transform)
            .with_gdt(spec, &r);
        super::qif::write_file(out, &ins)?;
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
                sizes: &r.sizes,
                not_evaluated: matches!(source, Source::Drawing(..)).then_some(&not_evaluated[..]),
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
        for z in &r.sizes {
            let _ = writeln!(
                s,
                "size {:<13} ⌀{} [{}, {}]  mating {:.6}  minimum material {:.6}  least squares {:.6}  {}{}",
                z.id,
                surfaces::limits::short(z.nominal),
                surfaces::limits::short(z.lower),
                surfaces::limits::short(z.upper),
                z.mating,
                z.minimum_material,
                z.least_squares,
                if z.pass { "pass" } else { "FAIL" },
                z.note.as_ref().map(|n| format!("  ({n})")).unwrap_or_default()
            );
        }
        for n in &not_evaluated {
            let _ = writeln!(s, "not evaluated {}: {}", n.id, n.reason);
        }
        print(io, &s)?;
    }
    Ok(super::verdict::exit_status(
        r.controls.iter().all(|c| super::verdict::settled(c.status)),
        !failed,
    ))
}
