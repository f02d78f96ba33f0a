//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use localize::Measurement;
use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `cas` binary.
pub fn cas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cas"))
        .args(args)
        .output()
        .expect("run cas")
}

/// Runs `cas`, requires exit status 0, and parses its stdout as one JSON document.
pub fn cas_json(args: &[&str]) -> serde_json::Value {
    cas_json_exit(args, 0)
}

/// Runs `cas` and parses its stdout as one JSON document: (exit status, document).
pub fn cas_exit_json(args: &[&str]) -> (i32, serde_json::Value) {
    let out = cas(args);
    let text = String::from_utf8(out.stdout).expect("cas writes UTF-8");
    let doc = serde_json::from_str(&text).unwrap_or_else(|e| {
        panic!(
            "{args:?}: {e}: {text} {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code().expect("an exit status"), doc)
}

/// Runs `cas`, requires exit status `code`, and parses its stdout as one JSON document.
pub fn cas_json_exit(args: &[&str], code: i32) -> serde_json::Value {
    let out = cas(args);
    assert_eq!(
        out.status.code(),
        Some(code),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("cas writes UTF-8");
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "{args:?}: one JSON line"
    );
    serde_json::from_str(&text).expect("cas writes JSON")
}

/// The faces of the bracket that its tests probe.
pub const BRACKET_FACES: [&str; 6] = [
    "base-bottom",
    "base-top",
    "upright-back",
    "upright-front",
    "left-base",
    "bore",
];

/// Writes `content` to a file called `name` in a directory of its own (tests run in parallel
/// threads of one process, so no two calls share a directory).
pub fn temp(name: &str, content: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("cas-test-{}-{k}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name.replace(' ', "-"));
    std::fs::write(&p, content).unwrap();
    p
}

/// Measurements as a points CSV (x,y,z,face), every digit kept.
pub fn points_csv(m: &[Measurement]) -> String {
    let mut s = String::from("x,y,z,face\n");
    for p in m {
        s.push_str(&format!(
            "{:.17},{:.17},{:.17},{}\n",
            p.point.x, p.point.y, p.point.z, p.face
        ));
    }
    s
}

/// A file of the repository by its path from the root.
pub fn in_repo(path: &str) -> String {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(path)
        .to_str()
        .unwrap()
        .to_string()
}

/// A file of the STEP corpus of `surfaces/tests/step`.
pub fn corpus(name: &str) -> String {
    in_repo(&format!("surfaces/tests/step/{name}.step"))
}

/// A NIST AP242 PMI test part of `surfaces/tests/pmi` (or its OCCT reading, `NAME.occ-pmi.json`).
pub fn nist_pmi(name: &str) -> String {
    in_repo(&format!("surfaces/tests/pmi/{name}"))
}

/// The model of a STEP file.
pub fn model(path: &str) -> surfaces::Model {
    let text = std::fs::read_to_string(path).unwrap();
    let x = surfaces::step::parse(&text).unwrap();
    surfaces::step::import(&x, "part", &surfaces::step::ImportOptions::default())
        .unwrap()
        .model
}

/// `n` points on each face (inside its loops), model frame, with their faces and normals.
pub fn on_faces(
    m: &surfaces::Model,
    n: usize,
    rng: &mut lie::random::Rng,
) -> Vec<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>, String)> {
    let mut out = Vec::new();
    for f in m.faces() {
        let d = f.domain();
        let b = f.boundary().expect("STEP faces are bounded");
        let mut k = 0;
        let mut tries = 0;
        while k < n && tries < 100_000 {
            tries += 1;
            let (u, v) = (
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            );
            if b.contains(u, v) {
                out.push((
                    f.point(u, v),
                    f.outward_normal(u, v).unwrap(),
                    f.id().to_string(),
                ));
                k += 1;
            }
        }
        assert_eq!(k, n, "points on {}", f.id());
    }
    out
}

/// The `transform` of a `cas` JSON result.
pub fn pose_of(j: &serde_json::Value) -> lie::SE3<f64> {
    let t = &j["transform"];
    let m = nalgebra::Matrix4::from_fn(|r, c| t[r][c].as_f64().unwrap());
    lie::SE3::try_from_homogeneous(&m, 1e-6).unwrap()
}

/// A pose file (`--init`) of `g`.
pub fn pose_file(g: &lie::SE3<f64>) -> std::path::PathBuf {
    temp(
        "pose.json",
        &serde_json::json!({"transform": machine::io::pose_json(g)}).to_string(),
    )
}

/// The xmllint binary, or None (then the validation is skipped, unless required).
pub fn xmllint() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("XMLLINT") {
        return Some(PathBuf::from(p));
    }
    let found = std::process::Command::new("xmllint")
        .arg("--version")
        .output()
        .is_ok();
    if found {
        Some(PathBuf::from("xmllint"))
    } else {
        assert!(
            std::env::var_os("CAS_REQUIRE_XMLLINT").is_none(),
            "CAS_REQUIRE_XMLLINT is set but no xmllint was found (apt-get install libxml2-utils)"
        );
        eprintln!("SKIPPED the QIF schema validation: no xmllint (install Debian's libxml2-utils, or set XMLLINT=/path)");
        None
    }
}

/// Runs xmllint on `files` against the QIF 3.0 schema: (success, its messages).
pub fn xmllint_on(files: &[&std::path::Path]) -> Option<(bool, String)> {
    let lint = xmllint()?;
    let schema = PathBuf::from(in_repo("machine/tests/qif/schema"));
    let dsig = schema.join("xmldsig-core-schema.xsd");
    let catalog = temp(
        "catalog.xml",
        &format!(
            r#"<?xml version="1.0"?>
<catalog xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">
  <system systemId="http://www.w3.org/TR/2002/REC-xmldsig-core-20020212/xmldsig-core-schema.xsd" uri="file://{0}"/>
  <uri name="http://www.w3.org/TR/2002/REC-xmldsig-core-20020212/xmldsig-core-schema.xsd" uri="file://{0}"/>
</catalog>
"#,
            dsig.display()
        ),
    );
    let out = std::process::Command::new(lint)
        .env("XML_CATALOG_FILES", &catalog)
        .args(["--nonet", "--noout", "--schema"])
        .arg(schema.join("QIFApplications/QIFDocument.xsd"))
        .args(files)
        .output()
        .expect("run xmllint");
    Some((
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    ))
}

/// Requires every file to validate.
pub fn validates(files: &[&std::path::Path]) {
    if let Some((ok, messages)) = xmllint_on(files) {
        assert!(ok, "{messages}");
        for f in files {
            assert!(
                messages.contains(&format!("{} validates", f.display())),
                "{messages}"
            );
        }
    }
}

/// The plate of the GD&T tests in `units`: A the bottom z = 0, B the side x = 0, C the side
/// y = 0, the top z = 10, hole H1 ⌀8 at (30, 20).
pub fn plate_json(units: &str) -> serde_json::Value {
    use std::f64::consts::TAU;
    let plane = |id: &str, o: [f64; 3], n: [f64; 3], x: [f64; 3], u: [f64; 2], v: [f64; 2]| serde_json::json!({"id": id, "surface": {"type": "plane", "origin": o, "normal": n, "x_axis": x}, "trim": {"u": u, "v": v}});
    serde_json::json!({"name": "plate", "units": units, "faces": [
        plane("A", [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [-60.0, 0.0]),
        plane("B", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 60.0], [-10.0, 0.0]),
        plane("C", [0.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 10.0]),
        plane("top", [0.0, 0.0, 10.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 60.0]),
        {"id": "H1", "reversed": true, "surface": {"type": "cylinder", "origin": [30.0, 20.0, 0.0], "axis": [0.0, 0.0, 1.0], "x_axis": [1.0, 0.0, 0.0], "radius": 4.0}, "trim": {"u": [0.0, TAU], "v": [0.0, 10.0]}}
    ]})
}

/// The plate's points as a CSV: the datum planes on nominal, the top at `top(x, i, j)` over a
/// 5 × 3 grid, H1 probed on a circle of radius `r` centred (30 + dx, 20 + dy) at two heights.
pub fn plate_csv(dx: f64, dy: f64, r: f64, top: impl Fn(f64, usize, usize) -> f64) -> String {
    use std::f64::consts::TAU;
    let mut s = String::from("x,y,z,face\n");
    for i in 0..5 {
        for j in 0..3 {
            let (x, y) = (10.0 + 20.0 * i as f64, 10.0 + 20.0 * j as f64);
            s += &format!("{x},{y},0,A\n{x},{y},{:?},top\n", top(x, i, j));
        }
    }
    for i in 0..4 {
        for z in [3.0, 7.0] {
            s += &format!(
                "0,{},{z},B\n{},0,{z},C\n",
                8.0 + 15.0 * i as f64,
                8.0 + 25.0 * i as f64
            );
        }
    }
    for z in [2.0, 8.0] {
        for k in 0..10 {
            let t = TAU * k as f64 / 10.0;
            s += &format!(
                "{:?},{:?},{z},H1\n",
                30.0 + dx + r * t.cos(),
                20.0 + dy + r * t.sin()
            );
        }
    }
    s
}
