//! `cas demo`, `cas probe-plan` and `cas toolpath` from the command line.

mod common;
use common::cas;

use serde_json::Value;

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cas-setup-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn demo_writes_its_files_and_the_report_fields() {
    for workpiece in ["turbine-blade", "bracket"] {
        let out = dir(workpiece);
        let o = cas(&[
            "demo",
            "--workpiece",
            workpiece,
            "--seed",
            "11",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        for k in [
            "true_transform",
            "transform",
            "rotation_error_deg",
            "translation_error",
            "points",
            "reliability",
        ] {
            assert!(v.get(k).is_some(), "{workpiece}: no {k}");
        }
        assert!(v["translation_error"].as_f64().unwrap() < 0.005);
        assert!(v["rotation_error_deg"].as_f64().unwrap() < 0.005);
        for f in [
            "report.json",
            "deviations.svg",
            "convergence.svg",
            "part_machine.nc",
        ] {
            let p = out.join(f);
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|_| panic!("{workpiece}: {f} missing"));
            if f.ends_with(".svg") {
                assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
                let marks = if f == "deviations.svg" {
                    "<circle"
                } else {
                    "<polyline"
                };
                assert!(
                    text.matches(marks).count() >= if marks == "<circle" { 20 } else { 2 },
                    "{f}"
                );
            }
        }
        // The written report is the one printed.
        let written: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        assert_eq!(written["transform"], v["transform"]);
    }
    let o = cas(&["demo", "--workpiece", "no-such-part"]);
    assert_eq!(o.status.code(), Some(2));
    let o = cas(&["demo", "--noise", "-1"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn probe_plan_and_toolpath() {
    let o = cas(&[
        "probe-plan",
        "--model",
        "bracket",
        "--face",
        "base-top",
        "--grid",
        "4x3",
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,y,z,nx,ny,nz,start_x,start_y,start_z,face");
    assert_eq!(lines.len(), 13);
    for l in &lines[1..] {
        let v: Vec<f64> = l.split(',').take(9).map(|x| x.parse().unwrap()).collect();
        // The start lies on the outward normal at the clearance (5, halved near other faces).
        let d = ((v[6] - v[0]).powi(2) + (v[7] - v[1]).powi(2) + (v[8] - v[2]).powi(2)).sqrt();
        assert!(
            [5.0, 2.5, 1.25, 0.625].iter().any(|c| (d - c).abs() < 1e-6),
            "{l}: {d}"
        );
        let along = ((v[6] - v[0]) * v[3] + (v[7] - v[1]) * v[4] + (v[8] - v[2]) * v[5]) / d;
        assert!((along - 1.0).abs() < 1e-9, "{l}");
    }
    for bad in [
        vec![
            "probe-plan",
            "--model",
            "bracket",
            "--face",
            "nope",
            "--grid",
            "2x2",
        ],
        vec![
            "probe-plan",
            "--model",
            "bracket",
            "--face",
            "base-top",
            "--grid",
            "0x2",
        ],
        vec![
            "probe-plan",
            "--model",
            "bracket",
            "--face",
            "base-top",
            "--grid",
            "ab",
        ],
    ] {
        let o = cas(&bad);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
        assert_eq!(String::from_utf8_lossy(&o.stderr).trim().lines().count(), 1);
    }
    // Toolpath: the demo's transform applied to the bracket's sample program.
    let d = dir("toolpath");
    let result = d.join("result.json");
    std::fs::write(
        &result,
        r#"{"transform": [[0,-1,0,100],[1,0,0,50],[0,0,1,5],[0,0,0,1]]}"#,
    )
    .unwrap();
    let input = d.join("part.nc");
    std::fs::write(&input, machine::toolpath::samples::BRACKET).unwrap();
    let output = d.join("part_machine.nc");
    let o = cas(&[
        "toolpath",
        "--transform",
        result.to_str().unwrap(),
        "--in",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
        "--decimals",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let moved =
        machine::toolpath::gcode::moves(&std::fs::read_to_string(&output).unwrap()).unwrap();
    let orig = machine::toolpath::gcode::moves(machine::toolpath::samples::BRACKET).unwrap();
    assert_eq!(
        moved.len(),
        orig.len(),
        "a quarter turn about z keeps every XY arc"
    );
    let (m, o2) = (moved[2].end, orig[2].end);
    assert!(
        (m.x - (100.0 - o2.y)).abs() < 1e-3
            && (m.y - (50.0 + o2.x)).abs() < 1e-3
            && (m.z - (o2.z + 5.0)).abs() < 1e-3
    );
    std::fs::write(&input, "G1 X1 A5\n").unwrap();
    let o = cas(&[
        "toolpath",
        "--transform",
        result.to_str().unwrap(),
        "--in",
        input.to_str().unwrap(),
        "--out",
        output.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("line 1") && err.contains("rotary"), "{err}");
}
