//! QIF 3.0 results (`--qif`, `cas demo`'s results.qif): every document `cas` writes validates
//! against the QIF 3.0 schema with libxml2's `xmllint` (which enforces the schema's key and
//! keyref constraints: a reference to an id of the wrong kind fails; the test shows it on a
//! broken copy), for the demo, a labelled localization with bounds, a GD&T evaluation with
//! datums, an MMC bonus and a failed control, a face tolerance of `cas deviations`, `cas
//! report`, and element fits of each kind. The values and verdicts read back from the file equal `cas --json`'s to
//! the last bit; ids are unique and the same across runs; an inch model writes inches.
//!
//! The schema (QIF 3.0, Boost licence) is kept in `tests/qif/schema` with W3C's XML-signature
//! schema it imports (its remote location is mapped to the local copy by an XML catalog). The
//! validator: `$XMLLINT` or `xmllint` on the PATH (Debian's `libxml2-utils`, which `.ci/run`
//! installs); without one the validation is skipped with a message, unless
//! `CAS_REQUIRE_XMLLINT` is set.
//!
//! PyPI's `xmlschema` (4.3) reports `FeatureItemIdKey`/`FeatureNominalIdKey`/
//! `CharacteristicNominalIdKey` keyref errors on these documents and on both community samples
//! alike: it does not collect the keys of elements that stand in a substitution group
//! (`PlaneFeatureItem` for `FeatureItem`); xmllint collects them and catches a wrong reference.

mod common;
use common::{cas, cas_exit_json, in_repo, points_csv, temp, validates, xmllint_on};
use lie::random::Rng;
use lie::SE3;
use machine::qif::read_results;
use nalgebra::Vector3;
use serde_json::{json, Value};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

/// A value read from QIF equals the JSON's to the last bit; one below 1e-7 in magnitude is
/// written with 23 decimals (libxml2's decimals hold 24 digits), so within 5e-24.
fn same(qif: f64, json: &Value, what: &str) {
    let j = json.as_f64().unwrap();
    if j.abs() >= 1e-7 {
        assert_eq!(qif.to_bits(), j.to_bits(), "{what}: {qif} against {j}");
    } else {
        assert!((qif - j).abs() <= 5e-24, "{what}: {qif} against {j}");
    }
}

/// The pose of a QIF file equals a JSON `transform` (4×4 rows), entry by entry.
fn same_pose(r: &machine::qif::QifResults, transform: &Value) {
    let pose = r.pose.unwrap().to_homogeneous();
    for (row, jr) in transform.as_array().unwrap().iter().enumerate() {
        for (col, v) in jr.as_array().unwrap().iter().enumerate() {
            same(pose[(row, col)], v, "the pose");
        }
    }
}

fn read(path: &Path) -> (String, machine::qif::QifResults) {
    let text = std::fs::read_to_string(path).unwrap();
    let r = read_results(&text, &path.display().to_string()).unwrap();
    (text, r)
}

/// Every `id` attribute is unique and `idMax` is the largest.
fn ids_unique(text: &str) {
    let mut ids = Vec::new();
    for part in text.split(" id=\"").skip(1) {
        ids.push(part.split('"').next().unwrap().parse::<u64>().unwrap());
    }
    let n = ids.len();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), n, "ids repeat");
    let max: u64 = text
        .split("idMax=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(Some(&max), ids.last());
}

/// The plate of `common::plate_json` in `units`.
fn plate(units: &str) -> Value {
    common::plate_json(units)
}

/// The plate's points with H1 of radius 4.02 centred 0.03, 0.04 off, the top tilted by 0.016
/// over its length with one point 0.02 high.
fn plate_points() -> String {
    common::plate_csv(0.03, 0.04, 4.02, |x, i, j| {
        10.0 + 0.0002 * x + if (i, j) == (2, 1) { 0.02 } else { 0.0 }
    })
}

/// Position ⌀0.05 at MMC to A, B, C (fails: ⌀0.1 against 0.05 + bonus 0.04), flatness of the
/// top 0.01 (fails: the 0.02 bump), perpendicularity of B to A, parallelism of the top to A,
/// a size check of H1.
fn plate_spec() -> Value {
    json!({
        "datums": {"A": {"faces": ["A"], "method": "minmax"}, "B": {"faces": ["B"], "method": "minmax"}, "C": {"faces": ["C"], "method": "ls"}},
        "controls": [
            {"id": "pos-1", "characteristic": "position", "faces": ["H1"], "tolerance": 0.05, "modifier": "mmc", "datums": ["A", "B", "C"], "size": {"nominal": 8.0, "plus": 0.1, "minus": 0.0}},
            {"id": "flat-1", "characteristic": "flatness", "faces": ["top"], "tolerance": 0.01},
            {"id": "perp-1", "characteristic": "perpendicularity", "faces": ["B"], "tolerance": 0.05, "datums": ["A"]},
            {"id": "par-1", "characteristic": "parallelism", "faces": ["top"], "tolerance": 0.1, "datums": ["A"]}
        ],
        "sizes": [{"id": "d-1", "faces": ["H1"], "size": {"nominal": 8.0, "plus": 0.1, "minus": 0.0}}]
    })
}

/// `cas gdt --json --qif` on the plate in `units`: (exit status, JSON, the QIF file).
fn gdt(units: &str) -> (i32, Value, PathBuf) {
    let m = temp("plate.json", &plate(units).to_string());
    let p = m.with_file_name("points.csv");
    std::fs::write(&p, plate_points()).unwrap();
    let s = m.with_file_name("spec.json");
    std::fs::write(&s, plate_spec().to_string()).unwrap();
    let q = m.with_file_name("gdt.qif");
    let (code, j) = gdt_on(&m, &p, &s, &q);
    (code, j, q)
}

/// `cas gdt --json --qif Q` on these files.
fn gdt_on(m: &Path, p: &Path, s: &Path, q: &Path) -> (i32, Value) {
    cas_exit_json(&[
        "gdt",
        "--model",
        m.to_str().unwrap(),
        "--points",
        p.to_str().unwrap(),
        "--spec",
        s.to_str().unwrap(),
        "--json",
        "--qif",
        q.to_str().unwrap(),
    ])
}

#[test]
fn gdt_results_validate_and_read_back_to_the_last_bit() {
    let (code, j, q) = gdt("mm");
    assert_eq!(code, 3, "a control fails: {j}");
    validates(&[&q]);
    let (text, r) = read(&q);
    ids_unique(&text);
    assert_eq!(r.status, "FAIL");
    let controls = j["controls"].as_array().unwrap();
    let sizes = j["sizes"].as_array().unwrap();
    assert_eq!(r.characteristics.len(), controls.len() + sizes.len());
    let kinds = [
        ("position", "Position"),
        ("flatness", "Flatness"),
        ("perpendicularity", "Perpendicularity"),
        ("parallelism", "Parallelism"),
    ];
    let mut failed = 0;
    for c in controls {
        let id = c["id"].as_str().unwrap();
        let m = r.characteristics.iter().find(|m| m.name == id).unwrap();
        let kind = kinds.iter().find(|k| k.0 == c["characteristic"]).unwrap().1;
        assert_eq!(m.kind, kind);
        same(m.value.unwrap(), &c["value"], id);
        same(m.bonus.unwrap(), &c["bonus"], id);
        same(m.tolerance.unwrap(), &c["tolerance"], id);
        let pass = c["pass"].as_bool().unwrap();
        assert_eq!(m.status, if pass { "PASS" } else { "FAIL" }, "{id}");
        failed += usize::from(!pass);
        assert_eq!(m.texts["cas.status"], c["status"].as_str().unwrap());
        if let Some(s) = c["size"].as_f64() {
            same(m.values["cas.size"], &json!(s), "size");
        }
    }
    assert_eq!(failed, 2, "position and flatness fail");
    let pos = r
        .characteristics
        .iter()
        .find(|m| m.name == "pos-1")
        .unwrap();
    assert!((pos.bonus.unwrap() - 0.04).abs() < 1e-9, "the MMC bonus");
    for z in sizes {
        let m = r
            .characteristics
            .iter()
            .find(|m| m.name == z["id"])
            .unwrap();
        assert_eq!(m.kind, "Diameter");
        for k in ["mating", "minimum_material", "least_squares"] {
            same(m.values[&format!("cas.{k}")], &z[k], k);
        }
    }
    // The datum frame: the pose of the QIF file is the frame's transform, every bit.
    same_pose(&r, &j["frame"]["transform"]);
    // The datums and the MMC reference frame are written, the faces as the model's ids.
    assert!(
        text.contains("<DatumLabel>A</DatumLabel>")
            && text.contains("<MaterialCondition>MAXIMUM</MaterialCondition>")
    );
    for f in ["A", "B", "C", "top", "H1"] {
        assert!(text.contains(&format!("<EntityId>{f}</EntityId>")), "{f}");
    }
    // The same inputs give the same document, ids and QPId included.
    let again = q.with_file_name("again.qif");
    let dir = q.parent().unwrap();
    gdt_on(
        &dir.join("plate.json"),
        &dir.join("points.csv"),
        &dir.join("spec.json"),
        &again,
    );
    assert_eq!(std::fs::read_to_string(again).unwrap(), text);
}

#[test]
fn an_inch_model_writes_inches() {
    let (_, _, q) = gdt("inch");
    validates(&[&q]);
    let text = std::fs::read_to_string(&q).unwrap();
    assert!(text.contains("<UnitName>inch</UnitName>"), "{text}");
    assert!(text.contains("<Factor>0.0254</Factor>"));
    let (_, _, mm) = gdt("mm");
    let mm = std::fs::read_to_string(mm).unwrap();
    assert!(mm.contains("<UnitName>mm</UnitName>") && !mm.contains("inch"));
}

#[test]
fn the_validator_catches_a_wrong_reference() {
    // A check that cannot fail proves nothing: a copy whose feature measurement refers to an
    // id that is not a feature item must be refused by the same validation.
    let (_, _, q) = gdt("mm");
    let text = std::fs::read_to_string(&q).unwrap();
    let at = text.find("<FeatureItemId>").unwrap() + "<FeatureItemId>".len();
    let end = at + text[at..].find('<').unwrap();
    let broken = format!("{}999999{}", &text[..at], &text[end..]);
    let b = temp("broken.qif", &broken);
    if let Some((ok, messages)) = xmllint_on(&[&b]) {
        assert!(!ok && messages.contains("keyref"), "{messages}");
    }
    // And our reader refuses it too, naming the line.
    let e = read_results(
        &broken.replace("<CharacteristicItemId>", "<CharacteristicItemId>9"),
        "b",
    )
    .unwrap_err();
    assert!(e.line > 0 && e.message.contains("id"), "{e}");
}

#[test]
fn localization_deviations_demo_and_fits_validate() {
    // A labelled localization with bounds.
    let model = surfaces::Model::catalog("bracket").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.1, 0.2, Vector3::new(200.0, 100.0, 30.0));
    let mut rng = Rng::new(9);
    let ms = localize::simulate::sample(&model, &truth, 70, &mut rng, 0.0, 0.001);
    let p = temp("points.csv", &points_csv(&ms));
    let lq = p.with_file_name("localize.qif");
    let (_, j) = cas_exit_json(&[
        "localize",
        "--model",
        "bracket",
        "--points",
        p.to_str().unwrap(),
        "--confidence",
        "0.99",
        "--json",
        "--qif",
        lq.to_str().unwrap(),
    ]);
    let (text, r) = read(&lq);
    ids_unique(&text);
    same_pose(&r, &j["transform"]);
    assert_eq!(r.attributes["cas.status"], j["status"].as_str().unwrap());
    assert_eq!(
        r.attributes["cas.translation_bound"]
            .parse::<f64>()
            .unwrap(),
        j["reliability"]["f_test"]["translation_bound"]
            .as_f64()
            .unwrap()
    );
    // Every point is written once, in the model frame, with its residual.
    let n: usize = r.point_sets.values().map(|s| s.0.len()).sum();
    assert_eq!(n, ms.len());
    assert_eq!(
        r.status, "NOT_CALCULATED",
        "a localization has no tolerance to judge"
    );

    // cas deviations at that pose, with the bracket's face tolerances.
    let pose_file = common::pose_file(&common::pose_of(&j));
    let dq = p.with_file_name("deviations.qif");
    let (_, dj) = cas_exit_json(&[
        "deviations",
        "--model",
        "bracket",
        "--points",
        p.to_str().unwrap(),
        "--transform",
        pose_file.to_str().unwrap(),
        "--json",
        "--qif",
        dq.to_str().unwrap(),
    ]);
    let (_, dr) = read(&dq);
    let toleranced: Vec<&Value> = dj["faces"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f.get("tolerance").is_some())
        .collect();
    assert_eq!(dr.characteristics.len(), toleranced.len());
    for f in toleranced {
        let m = dr
            .characteristics
            .iter()
            .find(|m| m.name == f["id"])
            .unwrap();
        assert_eq!(m.kind, "SurfaceProfile");
        same(m.value.unwrap(), &f["profile_zone"], "profile zone");
        assert_eq!(m.status == "PASS", f["within_tolerance"].as_bool().unwrap());
    }

    // cas report at that pose.
    let rq = p.with_file_name("report.qif");
    let out = cas(&[
        "report",
        "--model",
        "bracket",
        "--points",
        p.to_str().unwrap(),
        "--transform",
        pose_file.to_str().unwrap(),
        "--out",
        p.with_file_name("report.html").to_str().unwrap(),
        "--qif",
        rq.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{out:?}");
    let (_, rr) = read(&rq);
    same(
        rr.pose.unwrap().to_homogeneous()[(0, 3)],
        &j["transform"][0][3],
        "report pose",
    );

    // The demo writes results.qif beside its report.
    let demo = p.with_file_name("demo");
    let out = cas(&["demo", "--out", demo.to_str().unwrap()]);
    assert!(out.status.success(), "{out:?}");
    let demo_qif = demo.join("results.qif");
    read(&demo_qif);

    // Element fits of each kind, on points of a known element.
    let mut fits = Vec::new();
    for kind in [
        "line", "plane", "circle", "sphere", "cylinder", "cone", "torus",
    ] {
        let pts = element_points(kind);
        let f = temp(&format!("{kind}.xyz"), &pts);
        let q = f.with_file_name(format!("{kind}.qif"));
        let (_, fj) = cas_exit_json(&[
            "fit",
            "--element",
            kind,
            "--points",
            f.to_str().unwrap(),
            "--json",
            "--qif",
            q.to_str().unwrap(),
        ]);
        let (text, fr) = read(&q);
        assert_eq!(fr.attributes["cas.status"], fj["status"].as_str().unwrap());
        let tag = match kind {
            "line" => "LineFeatureMeasurement",
            "plane" => "PlaneFeatureMeasurement",
            "circle" => "CircleFeatureMeasurement",
            "sphere" => "SphereFeatureMeasurement",
            "cylinder" => "CylinderFeatureMeasurement",
            "cone" => "ConeFeatureMeasurement",
            _ => "TorusFeatureMeasurement",
        };
        assert!(text.contains(&format!("<{tag} ")), "{kind}");
        let form = fj["form_error"].as_f64().unwrap();
        assert!(form > 1e-4, "{kind}: the ripple is measured: {form}");
        let written = text
            .split("<Form>")
            .nth(1)
            .unwrap()
            .split('<')
            .next()
            .unwrap();
        same(written.parse::<f64>().unwrap(), &json!(form), kind);
        fits.push(q);
    }
    let mut all: Vec<&Path> = vec![&lq, &dq, &rq, &demo_qif];
    all.extend(fits.iter().map(PathBuf::as_path));
    validates(&all);
}

/// 60 points of a known element with a deterministic ripple of ±1 µm.
fn element_points(kind: &str) -> String {
    let mut s = String::new();
    for i in 0..60 {
        let a = TAU * i as f64 / 60.0;
        let t = i as f64 / 59.0;
        let e = 1e-3 * (7.0 * a).sin();
        let p = match kind {
            "line" => Vector3::new(10.0 * t, 2.0 * t + e, 1.0),
            "plane" => Vector3::new(10.0 * (3.0 * a).cos() * t, 10.0 * a.sin(), e),
            "circle" => Vector3::new((5.0 + e) * a.cos(), (5.0 + e) * a.sin(), 2.0),
            "sphere" => {
                let z = -0.8 + 1.6 * t;
                let r = (1.0 - z * z).sqrt();
                (Vector3::new(r * (5.0 * a).cos(), r * (5.0 * a).sin(), z)) * (3.0 + e)
            }
            "cylinder" => Vector3::new(
                (4.0 + e) * (3.0 * a).cos(),
                (4.0 + e) * (3.0 * a).sin(),
                10.0 * t,
            ),
            "cone" => {
                let h = 2.0 + 8.0 * t;
                let r = 0.5 * h + e;
                Vector3::new(r * (3.0 * a).cos(), r * (3.0 * a).sin(), h)
            }
            _ => {
                let (u, v) = (a, 5.0 * a);
                let rr = 10.0 + (2.0 + e) * v.cos();
                Vector3::new(rr * u.cos(), rr * u.sin(), (2.0 + e) * v.sin())
            }
        };
        s += &format!("{:?} {:?} {:?}\n", p.x, p.y, p.z);
    }
    s
}

#[test]
fn the_element_list_is_the_schemas() {
    // machine/src/qif/children.txt (made by tests/qif/children.py from the schema: the
    // elements a QIF document may use, each with what it may contain) names every
    // xs:element of the schema's files, and nothing else.
    let mut names = std::collections::BTreeSet::new();
    for dir in ["QIFApplications", "QIFLibrary"] {
        let d = PathBuf::from(in_repo(&format!("machine/tests/qif/schema/{dir}")));
        for f in std::fs::read_dir(d).unwrap() {
            let f = f.unwrap().path();
            if f.extension().and_then(|e| e.to_str()) != Some("xsd")
                || f.to_string_lossy().contains("xmldsig")
            {
                continue;
            }
            let text = std::fs::read_to_string(&f).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap();
            for n in doc.descendants().filter(|n| n.has_tag_name("element")) {
                if let Some(name) = n.attribute("name") {
                    names.insert(name.to_string());
                }
            }
        }
    }
    let text = std::fs::read_to_string(in_repo("machine/src/qif/children.txt")).unwrap();
    let listed: std::collections::BTreeSet<String> = text
        .lines()
        .map(|l| l.split(' ').next().unwrap().to_string())
        .collect();
    assert_eq!(listed, names);
    // Both community samples (a results file and CTC 01's MBD file) use only what it allows.
    let sample =
        |f: &str| std::fs::read_to_string(in_repo(&format!("machine/tests/qif/{f}"))).unwrap();
    let widget = read_results(&sample("WIDGET_QIF_RESULTS.QIF"), "widget").unwrap();
    assert_eq!(
        (widget.status.as_str(), widget.characteristics.len()),
        ("FAIL", 42)
    );
    // CTC 01's MBD file has no results: refused for that reason only.
    let e = read_results(&sample("nist_ctc_01_asme1_ap242.qif"), "ctc01").unwrap_err();
    assert!(e.message.contains("no <MeasurementResults>"), "{e}");
}

#[test]
fn a_misplaced_element_is_refused_with_its_line() {
    let (_, _, q) = gdt("mm");
    let text = std::fs::read_to_string(&q).unwrap();
    // A tolerance value moved into a feature nominal.
    let bad = text.replacen(
        "<Location>",
        "<ToleranceValue>1</ToleranceValue>\n<Location>",
        1,
    );
    let line = bad
        .lines()
        .position(|l| l.contains("<ToleranceValue>1<"))
        .unwrap() as u32
        + 1;
    let e = read_results(&bad, "bad.qif").unwrap_err();
    assert_eq!(
        (e.line, e.element.as_str()),
        (line, "ToleranceValue"),
        "{e}"
    );
    assert!(e.message.contains("cannot stand inside"), "{e}");
}

#[test]
fn a_misspelled_element_is_refused_with_its_line() {
    let (_, _, q) = gdt("mm");
    let text = std::fs::read_to_string(&q).unwrap();
    let bad = text
        .replacen("<ToleranceValue>", "<ToleranceValu>", 1)
        .replacen("</ToleranceValue>", "</ToleranceValu>", 1);
    let line = bad
        .lines()
        .position(|l| l.contains("<ToleranceValu>"))
        .unwrap() as u32
        + 1;
    let e = read_results(&bad, "bad.qif").unwrap_err();
    assert_eq!((e.line, e.element.as_str()), (line, "ToleranceValu"), "{e}");
    assert!(e.message.contains("not an element of QIF"), "{e}");
}
