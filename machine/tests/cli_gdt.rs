//! `cas gdt`: a hole offset by known amounts from datums A, B, C through the command line (the
//! pinned JSON keys, exit status 3 when a control fails, 0 when all pass, the specification as
//! a file or as the model's `gdt` section), and each bad specification of issue 16 as exit
//! status 2 with the reason.

mod common;
use common::{cas, temp};
use serde_json::{json, Value};
use std::f64::consts::TAU;

/// The plate of `common::plate_json`.
fn model() -> Value {
    common::plate_json("mm")
}

/// Datum planes on nominal, the top at z = 10, H1 of radius r centred (30 + dx, 20 + dy).
fn points(dx: f64, dy: f64, r: f64) -> String {
    common::plate_csv(dx, dy, r, |_, _, _| 10.0)
}

fn spec(tolerance: f64) -> Value {
    json!({
        "datums": {"A": {"faces": ["A"], "method": "minmax"}, "B": {"faces": ["B"], "method": "minmax"}, "C": {"faces": ["C"], "method": "ls"}},
        "controls": [
            {"id": "pos-1", "characteristic": "position", "faces": ["H1"], "tolerance": tolerance, "modifier": "mmc", "datums": ["A", "B", "C"], "size": {"nominal": 8.0, "plus": 0.1, "minus": 0.0}},
            {"id": "flat-1", "characteristic": "flatness", "faces": ["top"], "tolerance": 0.01}
        ]
    })
}

fn run(model: &Value, pts: &str, spec: Option<&Value>) -> (Option<i32>, String, String) {
    let m = temp("plate.json", &model.to_string());
    let p = temp("points.csv", pts);
    let mut args = vec![
        "gdt".to_string(),
        "--model".into(),
        m.to_str().unwrap().into(),
        "--points".into(),
        p.to_str().unwrap().into(),
        "--json".into(),
    ];
    if let Some(s) = spec {
        args.extend([
            "--spec".into(),
            temp("spec.json", &s.to_string()).to_str().unwrap().into(),
        ]);
    }
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = cas(&a);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn position_through_the_command_line() {
    // ⌀8.04 hole 0.03, 0.04 off: position ⌀0.1, bonus 0.04. Tolerance 0.05 + 0.04 fails (exit
    // 3), 0.07 + 0.04 passes (exit 0).
    let pts = points(0.03, 0.04, 4.02);
    for (tol, code, pass) in [(0.05, 3, false), (0.07, 0, true)] {
        let (c, out, err) = run(&model(), &pts, Some(&spec(tol)));
        assert_eq!(c, Some(code), "{err}");
        let j: Value = serde_json::from_str(&out).unwrap();
        let frame = &j["frame"];
        assert_eq!(frame["transform"].as_array().unwrap().len(), 4);
        let datums = frame["datums"].as_array().unwrap();
        let labels: Vec<&str> = datums
            .iter()
            .map(|d| d["label"].as_str().unwrap())
            .collect();
        assert_eq!(labels, ["A", "B", "C"]);
        let fixed: Vec<usize> = datums
            .iter()
            .map(|d| d["fixed"].as_array().unwrap().len())
            .collect();
        assert_eq!(fixed, [3, 2, 1]);
        assert_eq!(datums[0]["method"], "minmax");
        let pos = &j["controls"][0];
        for k in [
            "id",
            "characteristic",
            "value",
            "tolerance",
            "bonus",
            "pass",
            "worst",
        ] {
            assert!(pos.get(k).is_some(), "{k}");
        }
        assert!(pos["worst"].get("index").is_some() && pos["worst"].get("deviation").is_some());
        assert_eq!(pos["id"], "pos-1");
        assert!((pos["value"].as_f64().unwrap() - 0.1).abs() < 1e-9, "{pos}");
        assert!((pos["bonus"].as_f64().unwrap() - 0.04).abs() < 1e-9);
        assert_eq!(pos["pass"], pass);
        let flat = &j["controls"][1];
        assert!(flat["value"].as_f64().unwrap() < 1e-9 && flat["pass"] == true);
        // Each control says how its fit ended (issue 24): the mating envelope and the minimum
        // zone reached the values above, and say converged.
        for c in j["controls"].as_array().unwrap() {
            assert_eq!(c["status"], "converged", "{c}");
        }
    }
    // The same specification as the model's gdt section.
    let mut m = model();
    m["gdt"] = spec(0.07);
    let (c, _, err) = run(&m, &pts, None);
    assert_eq!(c, Some(0), "{err}");
}

#[test]
fn bad_specifications_exit_2_with_the_reason() {
    let pts = points(0.0, 0.0, 4.0);
    let mut cases: Vec<(Value, &str)> = Vec::new();
    let mut s = spec(0.1);
    s["datums"]["A"]["faces"] = json!(["f217"]);
    cases.push((s, "face \"f217\" is not in the model"));
    let mut s = spec(0.1);
    s["controls"][0]["datums"] = json!(["A"]);
    cases.push((s, "leave free the translation along"));
    let mut s = spec(0.1);
    s["datums"]["B"]["faces"] = json!(["top"]);
    cases.push((s, "parallel to the primary"));
    let mut s = spec(0.1);
    s["controls"][1]["modifier"] = json!("mmc");
    s["controls"][1]["size"] = json!({"nominal": 10.0, "plus": 0.1, "minus": 0.1});
    cases.push((s, "feature of size"));
    let mut s = spec(0.1);
    s["controls"][0]["tolerence"] = json!(0.1);
    cases.push((s, "unknown field `tolerence`"));
    let mut s = spec(0.1);
    s["controls"][0]["datums"] = json!(["A", "Q", "C"]);
    cases.push((s, "datum \"Q\" is not defined"));
    for (s, reason) in cases {
        let (c, _, err) = run(&model(), &pts, Some(&s));
        assert_eq!(c, Some(2), "{reason}: {err}");
        assert!(err.contains(reason), "{reason}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    }
    // No specification at all.
    let (c, _, err) = run(&model(), &pts, None);
    assert_eq!(c, Some(2));
    assert!(err.contains("no \"gdt\" section"), "{err}");
}

#[test]
fn the_report_shows_the_gdt_results() {
    // cas gdt --report and cas report --spec: the page's GD&T table has a row per control with
    // its id escaped, and the verdict fails when a control does.
    let pts = points(0.03, 0.04, 4.02);
    let mut s = spec(0.05);
    s["controls"][1]["id"] = json!("flat <1> & \"top\"");
    let m = temp("plate.json", &model().to_string());
    let p = temp("points.csv", &pts);
    let sp = temp("spec.json", &s.to_string());
    let page = sp.with_file_name("gdt.html");
    let out = cas(&[
        "gdt",
        "--model",
        m.to_str().unwrap(),
        "--points",
        p.to_str().unwrap(),
        "--spec",
        sp.to_str().unwrap(),
        "--report",
        page.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("<td>pos-1</td><td>position</td>"));
    assert!(html.contains("<td>flat &lt;1&gt; &amp; &quot;top&quot;</td><td>flatness</td>"));
    assert!(html.contains("class=\"verdict fail\">FAIL"));
    // The same table from cas report with the spec and the frame as the pose.
    let j: Value = serde_json::from_str(
        &String::from_utf8(
            cas(&[
                "gdt",
                "--model",
                m.to_str().unwrap(),
                "--points",
                p.to_str().unwrap(),
                "--spec",
                sp.to_str().unwrap(),
                "--json",
            ])
            .stdout,
        )
        .unwrap(),
    )
    .unwrap();
    let pose = temp(
        "frame.json",
        &json!({"transform": j["frame"]["transform"]}).to_string(),
    );
    let page2 = sp.with_file_name("report.html");
    let out = cas(&[
        "report",
        "--model",
        m.to_str().unwrap(),
        "--points",
        p.to_str().unwrap(),
        "--transform",
        pose.to_str().unwrap(),
        "--spec",
        sp.to_str().unwrap(),
        "--out",
        page2.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html2 = std::fs::read_to_string(&page2).unwrap();
    assert!(html2.contains("<td>pos-1</td><td>position</td>"));
    assert!(html2.contains("class=\"verdict fail\">FAIL"));
}

/// Material modifiers as drawings write them: "MMC" reads as "mmc" (the same results), and a
/// modifier that is neither is refused naming the ones there are.
#[test]
fn modifiers_in_upper_case() {
    let pts = points(0.03, 0.04, 4.02);
    let (c, lower, _) = run(&model(), &pts, Some(&spec(0.07)));
    let mut s = spec(0.07);
    s["controls"][0]["modifier"] = json!("MMC");
    let (c_upper, upper, err) = run(&model(), &pts, Some(&s));
    assert_eq!((c, c_upper), (Some(0), Some(0)), "{err}");
    assert_eq!(lower, upper);
    s["controls"][0]["modifier"] = json!("MCC");
    let (c, _, err) = run(&model(), &pts, Some(&s));
    assert_eq!(c, Some(2));
    assert!(err.contains("MCC") && err.contains("mmc"), "{err}");
}

/// Issue 29, item 9: the LMC bonus from the minimum material envelope (ASME Y14.5), not the
/// mating size. H1 (⌀8 +0.1/−0.1) probed on a three-lobed hole r = 4 + 0.02 cos 3θ whose
/// axis is 0.1 off along x: position 0.2; by its threefold symmetry the largest inscribed
/// cylinder is ⌀7.96 and the smallest circumscribed ⌀8.04. LMC bonus 8.1 − 8.04 = 0.06: with
/// tolerance 0.1 it fails (0.2 > 0.16), where the mating size's 0.14 passed it.
#[test]
fn the_lmc_bonus_is_the_minimum_material_envelopes() {
    let mut pts = points(0.0, 0.0, 4.0)
        .lines()
        .filter(|l| !l.ends_with(",H1"))
        .map(|l| format!("{l}\n"))
        .collect::<String>();
    for z in [2.0, 5.0, 8.0] {
        for k in 0..36 {
            let t = TAU * k as f64 / 36.0;
            let r = 4.0 + 0.02 * (3.0 * t).cos();
            pts += &format!("{:?},{:?},{z},H1\n", 30.1 + r * t.cos(), 20.0 + r * t.sin());
        }
    }
    let s = json!({
        "datums": {"A": {"faces": ["A"], "method": "minmax"}, "B": {"faces": ["B"], "method": "minmax"}, "C": {"faces": ["C"], "method": "ls"}},
        "controls": [
            {"id": "pos-lmc", "characteristic": "position", "faces": ["H1"], "tolerance": 0.1, "modifier": "lmc", "datums": ["A", "B", "C"], "size": {"nominal": 8.0, "plus": 0.1, "minus": 0.1}}
        ]
    });
    let (code, out, err) = run(&model(), &pts, Some(&s));
    assert_eq!(code, Some(3), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let c = &v["controls"][0];
    assert!((c["value"].as_f64().unwrap() - 0.2).abs() < 1e-7, "{c}");
    assert!((c["size"].as_f64().unwrap() - 8.04).abs() < 1e-7, "{c}");
    assert!((c["bonus"].as_f64().unwrap() - 0.06).abs() < 1e-7, "{c}");
    assert_eq!(c["pass"], false);
}
