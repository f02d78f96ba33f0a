//! `cas model --list` lists the catalog models; `cas model NAME` prints one as JSON;
//! `cas model info PART.step` lists the faces of a STEP file (id, surface type, STEP instance,
//! area, bounding box) and its semantic PMI (datums, feature control frames, dimensions, each
//! with its faces: the JSON's `pmi`); `cas model import PART.step [--out PART.json]` converts it to the model
//! JSON (every face with its exact surface, its edge loops as `boundary`, and the roles and
//! tolerances of the sidecar `PART.step.json` when there is one), ready for a user to add
//! roles and tolerances; with `--sidecar` it writes a sidecar `PART.step.json` listing the faces
//! instead (the STEP file then stays the model: `--model PART.step` reads both); with
//! `--spec-out SPEC.json` it also writes the drawing's GD&T (the PMI) as a GD&T specification.

use super::streams::{print, Failure, Streams};
use crate::io::files::load_step;
use std::fmt::Write as _;
use surfaces::catalog;
use surfaces::step::ImportOptions;

/// The arguments of `cas model`.
#[derive(clap::Args)]
pub struct Args {
    /// The catalog model to print, or `info` / `import` followed by a STEP file.
    name: Option<String>,
    /// The STEP file of `info` and `import`.
    file: Option<String>,
    /// List the catalog models.
    #[arg(long)]
    list: bool,
    /// `import`: the file to write (default: PART.json beside the STEP file; with `--sidecar`,
    /// PART.step.json).
    #[arg(long)]
    out: Option<String>,
    /// `import`: write the sidecar of the faces' roles and tolerances instead of the model.
    #[arg(long)]
    sidecar: bool,
    /// `import`: also write the drawing's GD&T (the file's AP242 semantic PMI) as a GD&T
    /// specification JSON to this file, for `cas gdt --spec` (what it cannot hold is listed).
    #[arg(long, value_name = "SPEC.json")]
    spec_out: Option<String>,
    /// Import the faces that are supported and list the others instead of failing.
    #[arg(long)]
    skip_unsupported: bool,
    /// Only these solids of an assembly: a number from `cas model info`'s list of solids, a
    /// path of placement names (a component and what is placed in it) or a solid's name.
    #[arg(long, value_name = "SELECTOR")]
    solid: Option<String>,
    /// `info` as JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `cas model`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    if a.list {
        let mut s = String::new();
        for n in catalog::NAMES {
            s.push_str(n);
            s.push('\n');
        }
        print(io, &s)?;
        return Ok(0);
    }
    let Some(name) = a.name.as_deref() else {
        return Err(Failure::input(
            "cas model: give a model name, --list, or info/import PART.step",
        ));
    };
    match name {
        "info" | "import" => {
            let Some(file) = a.file.as_deref() else {
                return Err(Failure::input(format!(
                    "cas model {name}: give the STEP file"
                )));
            };
            let mut options = ImportOptions::default();
            if a.skip_unsupported {
                options = options.skipping_unsupported();
            }
            if let Some(sel) = &a.solid {
                options = options.solid(sel.clone());
            }
            let imported = load_step(file, &options)?;
            if name != "info" {
                for w in &imported.warnings {
                    eprintln!("cas: warning: {file}: {w}");
                }
            }
            if name == "info" {
                if a.spec_out.is_some() {
                    return Err(Failure::input(
                        "--spec-out goes with cas model import PART.step, not info",
                    ));
                }
                crate::io::step::valid_pmi(file, &imported.pmi)?;
                info(&imported, file, a.json, io)
            } else {
                let out = a.out.clone();
                let code = if a.sidecar {
                    sidecar(&imported, file, out.as_deref(), io)?
                } else {
                    import(&imported, file, out.as_deref(), io)?
                };
                if let Some(path) = &a.spec_out {
                    spec_out(&imported, file, path, io)?;
                }
                Ok(code)
            }
        }
        _ => {
            if a.file.is_some() {
                return Err(Failure::input(format!(
                    "cas model {name}: unexpected second argument; use cas model info PART.step or cas model import PART.step"
                )));
            }
            let json = catalog::json(name).map_err(|e| Failure::input(e.to_string()))?;
            print(io, &format!("{json}\n"))?;
            Ok(0)
        }
    }
}

/// The box of a face's boundary (or of a grid of its parameter box when unbounded by loops).
fn bounding_box(f: &surfaces::Face) -> ([f64; 3], [f64; 3]) {
    let mut pts = Vec::new();
    if let Some(b) = f.boundary() {
        for l in &b.loops {
            for e in &l.edges {
                pts.extend(e.samples(4));
            }
        }
    }
    let d = f.domain();
    // A plane's extreme points are on its boundary; a curved face may bulge inside it.
    let planar = matches!(f.surface(), surfaces::AnySurface::Plane(_)) && f.boundary().is_some();
    if d.u.is_bounded() && d.v.is_bounded() && !planar {
        for i in 0..=16 {
            for j in 0..=16 {
                let (u, v) = (
                    d.u.min + d.u.length() * i as f64 / 16.0,
                    d.v.min + d.v.length() * j as f64 / 16.0,
                );
                if f.boundary().is_none_or(|b| b.contains(u, v)) {
                    pts.push(f.point(u, v));
                }
            }
        }
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

fn info(
    imp: &surfaces::step::Imported,
    file: &str,
    json: bool,
    io: &mut Streams<'_>,
) -> Result<u8, Failure> {
    let faces = imp.model.faces();
    if json {
        let rows: Vec<serde_json::Value> = faces
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let (lo, hi) = bounding_box(f);
                serde_json::json!({
                    "id": f.id(),
                    "type": imp.surface_types[i],
                    "instance": imp.instances[i],
                    "area": imp.areas[i],
                    "bounding_box": {"min": lo, "max": hi},
                    "loops": f.boundary().map_or(0, |b| b.loops.len()),
                })
            })
            .collect();
        let solids: Vec<serde_json::Value> = imp
            .solids
            .iter()
            .map(|s| {
                serde_json::json!({
                    "index": s.index,
                    "path": s.path,
                    "name": s.name,
                    "instance": s.instance,
                    "faces": s.faces,
                    "selected": s.selected,
                    "transform": crate::io::pose_json(&s.placement),
                })
            })
            .collect();
        let doc = serde_json::json!({
            "file": file,
            "unit": {"name": imp.unit.0, "mm": imp.unit.1},
            "faces": rows,
            "skipped": imp.skipped,
            "warnings": imp.warnings,
            "solids": solids,
            "pmi": imp.pmi,
        });
        print(io, &format!("{doc}\n"))?;
        return Ok(0);
    }
    let mut s = format!(
        "{file}: {} faces, length unit {} ({} mm)\n{:<16} {:<28} {:>9} {:>14}  bounding box (mm)\n",
        faces.len(),
        imp.unit.0,
        imp.unit.1,
        "id",
        "surface",
        "instance",
        "area (mm²)"
    );
    for (i, f) in faces.iter().enumerate() {
        let (lo, hi) = bounding_box(f);
        let _ = writeln!(
            s,
            "{:<16} {:<28} {:>9} {:>14.6}  [{:.3}, {:.3}, {:.3}] – [{:.3}, {:.3}, {:.3}]",
            f.id(),
            imp.surface_types[i],
            format!("#{}", imp.instances[i]),
            imp.areas[i],
            lo[0],
            lo[1],
            lo[2],
            hi[0],
            hi[1],
            hi[2]
        );
    }
    if imp.solids.len() > 1 {
        let _ = writeln!(
            s,
            "{} solids (--solid N or a placement path picks some):\n{:>5}  {:<32} {:<20} {:>6}  placement: translation (mm), rotation (°)",
            imp.solids.len(),
            "solid",
            "placement path",
            "name",
            "faces"
        );
        for o in &imp.solids {
            let t = o.placement.translation();
            let angle = o.placement.rotation().log().norm().to_degrees();
            let _ = writeln!(
                s,
                "{:>5}{} {:<32} {:<20} {:>6}  [{:.3}, {:.3}, {:.3}], {angle:.3}",
                o.index,
                if o.selected { " " } else { "-" },
                if o.path.is_empty() { "(root)" } else { &o.path },
                if o.name.is_empty() { "-" } else { &o.name },
                o.faces,
                t[0],
                t[1],
                t[2]
            );
        }
    }
    for k in &imp.skipped {
        let _ = writeln!(s, "skipped: {k}");
    }
    for w in &imp.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    pmi_table(&imp.pmi, &mut s);
    print(io, &s)?;
    Ok(0)
}

/// A list of faces, the first few by id.
fn face_list(faces: &[String]) -> String {
    match faces.len() {
        0 => "none".into(),
        n if n <= 4 => faces.join(", "),
        n => format!("{}, … ({n} faces)", faces[..3].join(", ")),
    }
}

/// The text form of the PMI: the datums, a feature control frame per tolerance, the
/// dimensions with their limits, and what could not be mapped.
fn pmi_table(pmi: &surfaces::step::Pmi, s: &mut String) {
    if pmi.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "PMI (AP242 semantic): {} datums, {} tolerances, {} dimensions",
        pmi.datums.len(),
        pmi.tolerances.len(),
        pmi.dimensions.len()
    );
    for d in &pmi.datums {
        let targets = match d.targets {
            0 => String::new(),
            1 => " (1 datum target)".to_string(),
            n => format!(" ({n} datum targets)"),
        };
        let _ = writeln!(s, "datum {}{targets}: {}", d.label, face_list(&d.faces));
    }
    if !pmi.tolerances.is_empty() {
        let _ = writeln!(
            s,
            "{:<28} {:<17} {:<36} faces",
            "tolerance", "characteristic", "frame"
        );
    }
    for t in &pmi.tolerances {
        let zone = match t.zone.as_str() {
            "diameter" => "⌀",
            "spherical_diameter" => "S⌀",
            _ => "",
        };
        let mut frame = format!("{zone}{}", surfaces::limits::short(t.value));
        for m in &t.modifiers {
            frame += &match m.as_str() {
                "mmc" => " (M)".to_string(),
                "lmc" => " (L)".to_string(),
                "unequally_disposed" => format!(
                    " UZ {}",
                    surfaces::limits::short(t.displacement.unwrap_or(0.0))
                ),
                "projected" => match t.projected_length {
                    Some(l) => format!(" (P) {}", surfaces::limits::short(l)),
                    None => " (P)".to_string(),
                },
                other => format!(" {other}"),
            };
        }
        if let Some(u) = t.per_unit.first() {
            frame += &format!(" / {}", surfaces::limits::short(*u));
        }
        for d in &t.datums {
            frame += &format!(" | {d}");
        }
        if let Some(up) = &t.composite_of {
            frame += &format!(" (below {up})");
        }
        let _ = writeln!(
            s,
            "{:<28} {:<17} {:<36} {}",
            t.id,
            t.characteristic,
            frame,
            face_list(&t.faces)
        );
    }
    if !pmi.dimensions.is_empty() {
        let _ = writeln!(
            s,
            "{:<28} {:<17} {:<36} faces",
            "dimension", "kind", "value"
        );
    }
    for d in &pmi.dimensions {
        let value = match d.nominal {
            None => "(no value)".to_string(),
            Some(n) => {
                let mut v = surfaces::limits::short(n);
                match (d.plus, d.minus) {
                    (Some(p), Some(m)) if (p - m).abs() <= 1e-12 * n.abs().max(1.0) => {
                        v += &format!(" ±{}", surfaces::limits::short(p));
                    }
                    (Some(p), Some(m)) => {
                        v += &format!(
                            " +{} −{}",
                            surfaces::limits::short(p),
                            surfaces::limits::short(m)
                        );
                    }
                    _ => {}
                }
                if let Some(f) = &d.fit {
                    v += &format!(" {f}");
                }
                format!("{v} {}", d.unit)
            }
        };
        let _ = writeln!(
            s,
            "{:<28} {:<17} {:<36} {}",
            d.id,
            d.kind,
            value,
            face_list(&d.faces)
        );
    }
    for u in &pmi.unmapped {
        let _ = writeln!(s, "unmapped #{} ({}): {}", u.instance, u.entity, u.reason);
    }
}

/// `cas model import`: the model JSON of the imported faces (exact surfaces, edge loops,
/// sidecar roles and tolerances), to `out` or PART.json beside the STEP file.
fn import(
    imp: &surfaces::step::Imported,
    file: &str,
    out: Option<&str>,
    io: &mut Streams<'_>,
) -> Result<u8, Failure> {
    let path = out.map_or_else(
        || {
            std::path::Path::new(file)
                .with_extension("json")
                .to_string_lossy()
                .into_owned()
        },
        str::to_string,
    );
    write_json(&path, &imp.model.to_json_value())?;
    print(
        io,
        &format!(
            "{path}: the model of {file}, {} faces with their edge loops (add roles and tolerances; read by --model {path})\n",
            imp.model.faces().len()
        ),
    )?;
    Ok(0)
}

/// `cas model import --spec-out`: the drawing's GD&T as a specification JSON, and what of it
/// the specification does not hold.
fn spec_out(
    imp: &surfaces::step::Imported,
    file: &str,
    path: &str,
    io: &mut Streams<'_>,
) -> Result<(), Failure> {
    crate::io::step::valid_pmi(file, &imp.pmi)?;
    if imp.pmi.tolerances.is_empty() {
        return Err(Failure::input(format!(
            "--spec-out: {file} has no geometric tolerances in its PMI (AP242 semantic PMI): there is no specification to write"
        )));
    }
    let (spec, skipped) = tolerance::gdt::Spec::from_pmi(&imp.pmi, &imp.model);
    let value = serde_json::to_value(&spec)
        .map_err(|e| Failure::input(format!("{path}: cannot write the specification: {e}")))?;
    write_json(path, &value)?;
    let mut s = format!(
        "{path}: the GD&T of {file}'s PMI, {} datums and {} controls (read by cas gdt --spec {path})\n",
        spec.datums.len(),
        spec.controls.len()
    );
    for n in &skipped {
        let _ = writeln!(s, "not in the specification {}: {}", n.id, n.reason);
    }
    print(io, &s)
}

/// `cas model import --sidecar`: the faces' ids with the fields a user adds (role, tolerance,
/// allowance), written as the sidecar `PART.step.json` that `--model PART.step` reads.
fn sidecar(
    imp: &surfaces::step::Imported,
    file: &str,
    out: Option<&str>,
    io: &mut Streams<'_>,
) -> Result<u8, Failure> {
    let mut faces = serde_json::Map::new();
    for f in imp.model.faces() {
        let mut o = serde_json::Map::new();
        o.insert("role".into(), f.role().as_str().into());
        if let Some(t) = f.tolerance() {
            o.insert("tolerance".into(), t.into());
        }
        if let Some(a) = f.allowance() {
            o.insert("allowance".into(), a.into());
        }
        faces.insert(f.id().to_string(), serde_json::Value::Object(o));
    }
    let doc = serde_json::json!({ "faces": faces });
    let path = out.map_or_else(|| format!("{file}.json"), str::to_string);
    write_json(&path, &doc)?;
    print(
        io,
        &format!(
            "{path}: the {} faces of {file} (roles and tolerances to edit; read by --model {file})\n",
            imp.model.faces().len()
        ),
    )?;
    Ok(0)
}

/// Writes `value` as pretty JSON with a final newline to `path`.
fn write_json(path: &str, value: &serde_json::Value) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Failure(1, format!("cannot write JSON: {e}")))?;
    std::fs::write(path, format!("{text}\n"))
        .map_err(|e| Failure::input(format!("{path}: cannot write: {e}")))
}
