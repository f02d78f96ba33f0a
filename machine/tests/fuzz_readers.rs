//! Mutation fuzzing of every reader through `cas` itself (in-process, `machine::cli::run`): the
//! model JSON, the points CSV, the pose JSON, the G-code and CL programs, the GD&T specification
//! (JSON and QIF) and the QIF results reader. Each target starts
//! from valid files, mutates them (bytes flipped, inserted or deleted, lines repeated, dropped or
//! swapped, numbers replaced by extreme values: 1e308, 01e308, -0, 1e-320, NaN, inf, 20 nines,
//! tokens cut), runs the subcommand, and requires: no panic, an exit status of 0, 2 or 3, and for
//! 2 a one-line message on stderr.
//!
//! The budget is `FUZZ_ITERATIONS` mutations per target (default 400, what CI runs in about ten
//! seconds); `FUZZ_SEED` changes the sequence. A longer run:
//! `FUZZ_ITERATIONS=20000 cargo test --release -p machine --test fuzz_readers -- --nocapture`.

use lie::random::Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

fn budget() -> usize {
    std::env::var("FUZZ_ITERATIONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400)
}

fn seed() -> u64 {
    std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2026)
}

const EXTREMES: [&str; 14] = [
    "1e308",
    "01e308",
    "-1e308",
    "-0",
    "1e-320",
    "NaN",
    "inf",
    "-inf",
    "99999999999999999999",
    "",
    "-",
    "1e",
    "0x10",
    "1.7976931348623157e309",
];

/// One mutation of `text`.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let pick = |rng: &mut Rng, n: usize| (rng.next_u64() % n.max(1) as u64) as usize;
    let mut b = text.as_bytes().to_vec();
    match pick(rng, 8) {
        0 if !b.is_empty() => {
            let i = pick(rng, b.len());
            b[i] ^= 1 << pick(rng, 8);
        }
        1 => {
            let i = pick(rng, b.len() + 1);
            let c = b",.-e0123456789\"[]{}:#\n\r \t\xef\xbb\xbf"[pick(rng, 27)];
            b.insert(i, c);
        }
        2 if !b.is_empty() => {
            let i = pick(rng, b.len());
            let n = 1 + pick(rng, 8).min(b.len() - i - 1);
            b.drain(i..i + n);
        }
        3 => {
            // A number replaced by an extreme.
            let s = String::from_utf8_lossy(&b).into_owned();
            let spans: Vec<(usize, usize)> = number_spans(&s);
            if !spans.is_empty() {
                let (i, j) = spans[pick(rng, spans.len())];
                let e = EXTREMES[pick(rng, EXTREMES.len())];
                return format!("{}{e}{}", &s[..i], &s[j..]);
            }
        }
        4 | 5 => {
            let s = String::from_utf8_lossy(&b).into_owned();
            let mut lines: Vec<&str> = s.split('\n').collect();
            if lines.len() > 1 {
                let i = pick(rng, lines.len());
                match pick(rng, 3) {
                    0 => {
                        let l = lines[i];
                        lines.insert(i, l);
                    }
                    1 => {
                        lines.remove(i);
                    }
                    _ => {
                        let j = pick(rng, lines.len());
                        lines.swap(i, j);
                    }
                }
                return lines.join("\n");
            }
        }
        6 => {
            let n = pick(rng, b.len() + 1);
            b.truncate(n);
        }
        _ => {
            // Several numbers at once.
            let mut s = String::from_utf8_lossy(&b).into_owned();
            for _ in 0..3 {
                let spans = number_spans(&s);
                if spans.is_empty() {
                    break;
                }
                let (i, j) = spans[pick(rng, spans.len())];
                let e = EXTREMES[pick(rng, EXTREMES.len())];
                s = format!("{}{e}{}", &s[..i], &s[j..]);
            }
            return s;
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Byte spans of the numbers in `s`.
fn number_spans(s: &str) -> Vec<(usize, usize)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit()) {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b".eE-+".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cas-fuzz-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `cas` in-process; a panic or an exit status other than 0, 2, 3 is a finding.
fn run_cas(args: &[String]) -> Result<(), String> {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let code = catch_unwind(AssertUnwindSafe(|| {
        machine::cli::run(args.iter().cloned(), &mut out, &mut err)
    }))
    .map_err(|p| {
        let m = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        format!("panic: {m}")
    })?;
    let err = String::from_utf8_lossy(&err);
    match code {
        0 => Ok(()),
        // Out of tolerance, or no answer to trust: after the result is printed.
        3 | 4 if !out.is_empty() => Ok(()),
        3 | 4 => Err(format!("exit {code} with nothing printed: {err}")),
        2 if err.trim_end().lines().count() == 1 => Ok(()),
        2 => Err(format!("exit 2 without a one-line message: {err:?}")),
        c => Err(format!("exit {c}: {err}")),
    }
}

/// Mutates `seed_text` `budget()` times into `path` and runs `args` each time.
fn campaign(name: &str, seed_text: &str, path: &Path, args: &[String], rng: &mut Rng) {
    let mut findings = Vec::new();
    // The hook's report is the finding; keep the test output short.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for k in 0..budget() {
        let mut text = mutate(seed_text, rng);
        if k % 3 == 0 {
            text = mutate(&text, rng);
        }
        std::fs::write(path, &text).unwrap();
        if let Err(f) = run_cas(args) {
            let keep = path.with_extension(format!("finding-{k}"));
            let _ = std::fs::write(&keep, &text);
            findings.push(format!(
                "{name} #{k}: {f} (input kept in {})",
                keep.display()
            ));
        }
    }
    std::panic::set_hook(hook);
    assert!(findings.is_empty(), "{}", findings.join("\n"));
}

fn s(v: &[&str]) -> Vec<String> {
    std::iter::once("cas")
        .chain(v.iter().copied())
        .map(String::from)
        .collect()
}

/// Valid inputs: the bracket model, 30 points on it, a pose.
fn seeds() -> (String, String, String) {
    let model = surfaces::Model::catalog("bracket").unwrap();
    let truth =
        lie::SE3::from_yaw_pitch_roll(0.3, -0.1, 0.2, nalgebra::Vector3::new(40.0, 10.0, 5.0));
    let pts = localize::simulate::sample(&model, &truth, 30, &mut Rng::new(3), 0.0, 0.005);
    let mut csv = String::from("# probed\nx,y,z,face,weight\n");
    for p in &pts {
        csv.push_str(&format!(
            "{:.6},{:.6},{:.6},{},1\n",
            p.point.x, p.point.y, p.point.z, p.face
        ));
    }
    let pose = format!(
        "{{\"transform\": {}}}",
        serde_json::to_string(&truth).unwrap()
    );
    (model.to_json_string(), csv, pose)
}

#[test]
fn model_json_reader() {
    let d = dir("model");
    let (model, csv, _) = seeds();
    let (m, p) = (d.join("m.json"), d.join("p.csv"));
    std::fs::write(&p, csv).unwrap();
    let args = s(&[
        "localize",
        "--model",
        m.to_str().unwrap(),
        "--points",
        p.to_str().unwrap(),
        "--max-iterations",
        "20",
        "--json",
    ]);
    campaign("model", &model, &m, &args, &mut Rng::new(seed()));
}

#[test]
fn points_reader() {
    let d = dir("points");
    let (_, csv, _) = seeds();
    let p = d.join("p.csv");
    for (k, extra) in [&[][..], &["--confidence", "0.99"][..]]
        .into_iter()
        .enumerate()
    {
        let mut a = vec![
            "localize",
            "--model",
            "bracket",
            "--points",
            p.to_str().unwrap(),
            "--max-iterations",
            "30",
        ];
        a.extend(extra);
        campaign("points", &csv, &p, &s(&a), &mut Rng::new(seed() + k as u64));
    }
}

#[test]
fn pose_reader() {
    let d = dir("pose");
    let (_, csv, pose) = seeds();
    let (p, g) = (d.join("p.csv"), d.join("g.json"));
    std::fs::write(&p, csv).unwrap();
    let args = s(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        p.to_str().unwrap(),
        "--init",
        g.to_str().unwrap(),
        "--max-iterations",
        "20",
    ]);
    campaign("pose", &pose, &g, &args, &mut Rng::new(seed() + 7));
}

#[test]
fn gcode_and_cl_readers() {
    let d = dir("gcode");
    let (_, _, pose) = seeds();
    let (g, nc, out) = (d.join("g.json"), d.join("part.nc"), d.join("out.nc"));
    std::fs::write(&g, pose).unwrap();
    let args = s(&[
        "toolpath",
        "--transform",
        g.to_str().unwrap(),
        "--in",
        nc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let program = machine::toolpath::samples::sample_program("bracket").unwrap();
    campaign("gcode", program, &nc, &args, &mut Rng::new(seed() + 11));
    let cl = d.join("part.csv");
    let args = s(&[
        "toolpath",
        "--transform",
        g.to_str().unwrap(),
        "--in",
        cl.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let data = "# cl\nx,y,z,i,j,k\n1,2,3,0,0,1\n4.5,6,7,0,0.6,0.8\n-1,0,2,1,0,0\n";
    campaign("cl", data, &cl, &args, &mut Rng::new(seed() + 13));
}

#[test]
fn element_fit_readers() {
    // A NIST-style .ds file and a CSV of the same points near a cylinder, far from the origin;
    // every element and method on mutated copies (a mutation may make any input: degenerate,
    // coplanar, a handful of points, huge coordinates).
    let d = dir("fit");
    let mut rng = Rng::new(seed() + 11);
    let mut ds = String::from("24\n");
    let mut csv = String::from("x,y,z,face\n");
    for k in 0..24 {
        let w = k as f64 * 0.7;
        let (x, y, z) = (
            500.0 + 8.0 * w.cos() + 0.01 * rng.normal(),
            -300.0 + 8.0 * w.sin(),
            (k % 4) as f64 * 5.0,
        );
        ds.push_str(&format!("{x:.6} {y:.6} {z:.6}\n"));
        csv.push_str(&format!("{x:.6},{y:.6},{z:.6},bore\n"));
    }
    let elements = [
        "line", "plane", "circle", "sphere", "cylinder", "cone", "torus",
    ];
    let methods = ["ls", "minimax", "inscribed", "circumscribed"];
    for (k, (seed_text, name)) in [(&ds, "p.ds"), (&csv, "p.csv")].into_iter().enumerate() {
        let p = d.join(name);
        let element = elements[(k * 3 + 1) % elements.len()];
        for (i, e) in [element, "cylinder", "torus"].into_iter().enumerate() {
            let method = methods[(i + k) % methods.len()];
            let args = s(&[
                "fit",
                "--element",
                e,
                "--method",
                method,
                "--points",
                p.to_str().unwrap(),
                "--json",
            ]);
            campaign("fit", seed_text, &p, &args, &mut rng);
        }
    }
}

#[test]
fn gdt_spec_and_points_readers() {
    // A GD&T specification on the bracket (datums on its base and upright, position of the
    // bore with MMC, flatness, profile, runout about the bore) and its points, each mutated:
    // unknown or misspelled fields, wrong types, missing datums, broken numbers must be exit 2
    // with a one-line message, never a panic.
    let d = dir("gdt");
    let (model, _, _) = seeds();
    // 16 exact points per face used, the part placed off the origin.
    let bracket = surfaces::Model::catalog("bracket").unwrap();
    let g = lie::SE3::from_yaw_pitch_roll(0.2, 0.1, -0.1, nalgebra::Vector3::new(30.0, 20.0, 5.0));
    let mut csv = String::from("x,y,z,face\n");
    for f in [
        "base-bottom",
        "upright-back",
        "left-base",
        "base-top",
        "upright-front",
        "bore",
    ] {
        let face = bracket.face(f).unwrap();
        let dm = face.domain();
        for k in 0..16 {
            let u = dm.u.min + dm.u.length() * (0.1 + 0.8 * (k % 4) as f64 / 3.0);
            let v = dm.v.min + dm.v.length() * (0.1 + 0.8 * (k / 4) as f64 / 3.0);
            let y = g.act_point(&face.point(u, v));
            csv.push_str(&format!("{:.9},{:.9},{:.9},{f}\n", y.x, y.y, y.z));
        }
    }
    let (m, p, sp) = (d.join("m.json"), d.join("p.csv"), d.join("spec.json"));
    std::fs::write(&m, model).unwrap();
    let spec = serde_json::json!({
        "datums": {
            "A": {"faces": ["base-bottom"], "method": "minmax"},
            "B": {"faces": ["upright-back"], "method": "ls"},
            "C": {"faces": ["left-base"], "method": "l1"},
            "D": {"faces": ["bore"], "method": "minmax", "size": {"nominal": 16.0, "plus": 0.05, "minus": 0.0}}
        },
        "controls": [
            {"id": "pos", "characteristic": "position", "faces": ["bore"], "tolerance": 0.1, "modifier": "mmc", "datums": ["A", "B", "C"], "size": {"nominal": 16.0, "plus": 0.05, "minus": 0.0}},
            {"id": "flat", "characteristic": "flatness", "faces": ["base-top"], "tolerance": 0.01},
            {"id": "prof", "characteristic": "profile", "faces": ["upright-front"], "tolerance": 0.02, "datums": ["A", "B"], "zone": {"outside": 0.015}},
            {"id": "run", "characteristic": "total_runout", "faces": ["bore"], "tolerance": 0.02, "datums": ["D"]}
        ]
    })
    .to_string();
    let args = s(&[
        "gdt",
        "--model",
        m.to_str().unwrap(),
        "--points",
        p.to_str().unwrap(),
        "--spec",
        sp.to_str().unwrap(),
        "--json",
    ]);
    let mut rng = Rng::new(seed() + 17);
    std::fs::write(&p, &csv).unwrap();
    std::fs::write(&sp, &spec).unwrap();
    // The seed itself is a result (exit 0 or 3), so the mutations start from a working case.
    let mut out = Vec::new();
    let code = machine::cli::run(args.iter().cloned(), &mut out, &mut Vec::new());
    assert!(
        code == 0 || code == 3,
        "the seed specification runs: exit {code}"
    );
    campaign("gdt spec", &spec, &sp, &args, &mut rng);
    std::fs::write(&sp, &spec).unwrap();
    campaign("gdt points", &csv, &p, &args, &mut rng);
    // The QIF document of the seed run, mutated, as the specification (`--spec X.qif`).
    std::fs::write(&p, &csv).unwrap();
    let q = d.join("spec.qif");
    let mut with_qif = args.clone();
    with_qif.extend(["--qif".to_string(), q.to_str().unwrap().to_string()]);
    let code = machine::cli::run(with_qif, &mut Vec::new(), &mut Vec::new());
    assert!(
        code == 0 || code == 3,
        "the seed writes its QIF: exit {code}"
    );
    let qif = std::fs::read_to_string(&q).unwrap();
    let mut qif_args = args.clone();
    let at = qif_args.iter().position(|a| a == "--spec").unwrap() + 1;
    qif_args[at] = q.to_str().unwrap().to_string();
    let code = machine::cli::run(qif_args.iter().cloned(), &mut Vec::new(), &mut Vec::new());
    assert!(
        code == 0 || code == 3,
        "the seed QIF runs as the specification: exit {code}"
    );
    campaign("gdt qif spec", &qif, &q, &qif_args, &mut rng);
}

#[test]
fn ply_and_xyz_scan_readers() {
    // An ASCII PLY (normals, a colour, a face element) and an XYZ file with probe directions,
    // mutated, through cas fit and cas localize: never a panic, exit 2 with one line.
    let d = dir("scan");
    let mut rng = Rng::new(seed() + 23);
    let mut ply = String::from("ply\nformat ascii 1.0\nelement vertex 24\nproperty double x\nproperty double y\nproperty double z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
    let mut xyz = String::new();
    for k in 0..24 {
        let w = k as f64 * 0.7;
        let (x, y, z) = (
            40.0 + 8.0 * w.cos(),
            20.0 + 8.0 * w.sin(),
            (k % 4) as f64 * 3.0,
        );
        ply.push_str(&format!("{x:.6} {y:.6} {z:.6} 0 0 1 200\n"));
        xyz.push_str(&format!("{x:.6} {y:.6} {z:.6} 0 0 1\n"));
    }
    ply.push_str("3 0 1 2\n");
    for (seed_text, name) in [(&ply, "p.ply"), (&xyz, "p.xyz")] {
        let p = d.join(name);
        for args in [
            s(&[
                "fit",
                "--element",
                "cylinder",
                "--points",
                p.to_str().unwrap(),
                "--json",
            ]),
            s(&[
                "localize",
                "--model",
                "bracket",
                "--points",
                p.to_str().unwrap(),
                "--max-iterations",
                "10",
                "--json",
            ]),
        ] {
            campaign("scan", seed_text, &p, &args, &mut rng);
        }
    }
}

/// Binary PLY: the header's numbers changed, bytes of the data flipped, the data truncated or
/// extended, through `cas localize`: never a panic or a hang, exit 2 with one line.
#[test]
fn binary_ply_reader() {
    let d = dir("binary-ply");
    let p = d.join("scan.ply");
    let pts: Vec<nalgebra::Vector3<f64>> = (0..30)
        .map(|k| {
            let w = k as f64 * 0.7;
            nalgebra::Vector3::new(40.0 + 8.0 * w.cos(), 20.0 + 8.0 * w.sin(), (k % 4) as f64)
        })
        .collect();
    let good = machine::io::write_ply(&pts);
    let header_end = good.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let args = s(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        p.to_str().unwrap(),
        "--max-iterations",
        "5",
    ]);
    let mut rng = Rng::new(seed() + 29);
    let mut findings = Vec::new();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for k in 0..budget() {
        let mut bytes = good.clone();
        match k % 4 {
            // The header as text, mutated (counts, types, names, versions).
            0 => {
                let head = String::from_utf8_lossy(&good[..header_end]).into_owned();
                let mut b = mutate(&head, &mut rng).into_bytes();
                b.extend_from_slice(&good[header_end..]);
                bytes = b;
            }
            // Bytes of the data flipped (NaN, infinities, huge coordinates).
            1 => {
                for _ in 0..1 + (rng.range(0.0, 4.0) as usize) {
                    let i = header_end + rng.range(0.0, (good.len() - header_end) as f64) as usize;
                    bytes[i.min(good.len() - 1)] ^= 1 << (rng.range(0.0, 8.0) as u32);
                }
            }
            // Truncated.
            2 => bytes
                .truncate(header_end + rng.range(0.0, (good.len() - header_end) as f64) as usize),
            // Extended.
            _ => bytes.extend(std::iter::repeat_n(0x7f, 1 + rng.range(0.0, 40.0) as usize)),
        }
        std::fs::write(&p, &bytes).unwrap();
        if let Err(f) = run_cas(&args) {
            let keep = p.with_extension(format!("finding-{k}"));
            let _ = std::fs::write(&keep, &bytes);
            findings.push(format!(
                "binary ply #{k}: {f} (input kept in {})",
                keep.display()
            ));
        }
    }
    std::panic::set_hook(hook);
    assert!(findings.is_empty(), "{}", findings.join("\n"));
}

#[test]
fn step_reader() {
    // OCCT corpus parts, mutated, through cas model info and cas deviations (import, loops,
    // areas, foot points on the bounded faces): the block with fillets and a chamfered bore,
    // the knob (a surface of revolution, B-spline intersection edges), the drilled freeform
    // part (B-spline faces trimmed inside their box), the offset faces and an assembly placing
    // one box twice (relationships, transformations, occurrence names).
    let d = dir("step");
    let mut rng = Rng::new(seed() + 29);
    let p = d.join("part.step");
    let pts = d.join("pts.xyz");
    std::fs::write(&pts, "30 20 25\n-5 -5 10\n30 20 10\n61 41 21\n0 0 12\n").unwrap();
    for part in [
        "block-blends",
        "knob",
        "freeform-holed",
        "offsets",
        "two-boxes-reversed",
    ] {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("../surfaces/tests/step/{part}.step")),
        )
        .unwrap();
        let mut runs = vec![s(&["model", "info", p.to_str().unwrap()])];
        if part == "block-blends" || part == "knob" {
            runs.push(s(&[
                "deviations",
                "--model",
                p.to_str().unwrap(),
                "--points",
                pts.to_str().unwrap(),
                "--json",
            ]));
        }
        for args in runs {
            campaign(&format!("step {part}"), &text, &p, &args, &mut rng);
        }
    }
}

/// The QIF results reader (`machine::qif::read_results`, a library function): mutations of a
/// document `cas` writes read back or fail with a message, never a panic.
#[test]
fn qif_results_reader() {
    use tolerance::elements::{fit, ElementKind, FitMethod};
    let pts: Vec<nalgebra::Vector3<f64>> = (0..12)
        .map(|i| {
            let a = i as f64 * 0.5;
            nalgebra::Vector3::new(a.cos() * 5.0, a.sin() * 5.0, 1e-3 * (3.0 * a).sin())
        })
        .collect();
    let f = fit(ElementKind::Plane, &pts, FitMethod::LeastSquares).unwrap();
    let ins = machine::qif::Inspection::new("cas fit")
        .with_attribute("status", f.status.as_str())
        .with_pose(lie::SE3::from_translation(nalgebra::Vector3::new(
            1.0, 2.0, 3.0,
        )))
        .with_element(ElementKind::Plane, &f, pts.clone());
    let seed_text = machine::qif::write(&ins).unwrap();
    assert!(machine::qif::read_results(&seed_text, "seed").is_ok());
    let mut rng = Rng::new(seed());
    let mut findings = Vec::new();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for k in 0..budget() {
        let text = mutate(&seed_text, &mut rng);
        match catch_unwind(|| machine::qif::read_results(&text, "fuzz.qif")) {
            Err(_) => findings.push(format!("qif #{k}: panic")),
            Ok(Err(e)) if e.message.is_empty() => findings.push(format!("qif #{k}: no message")),
            Ok(_) => {}
        }
    }
    std::panic::set_hook(hook);
    assert!(findings.is_empty(), "{}", findings.join("\n"));
}
