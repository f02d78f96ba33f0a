//! Pinned JSON keys: every key (with its JSON type) that each subcommand printed in the previous
//! release is still printed, with the same type. The lists were taken from the previous
//! release's `cas` on the same kinds of inputs; keys may be added, never removed or retyped.

mod common;
use common::*;
use serde_json::Value;
use std::collections::BTreeSet;

/// `loc.json` of the previous release.
const LOCALIZE: &[&str] = &[
    "algorithm:string",
    "free_twists:array",
    "iterations:number",
    "objective:number",
    "residuals:array",
    "residuals[]:number",
    "rms:number",
    "status:string",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
];
/// `loc_conf.json` of the previous release.
const LOCALIZE_CONFIDENCE: &[&str] = &[
    "algorithm:string",
    "faces:array",
    "faces[].form_zone:number",
    "faces[].id:string",
    "faces[].max:number",
    "faces[].min:number",
    "faces[].points:number",
    "faces[].profile_zone:number",
    "faces[].tolerance:number",
    "faces[].within_tolerance:bool",
    "faces[]:object",
    "free_twists:array",
    "iterations:number",
    "objective:number",
    "reliability.confidence:number",
    "reliability.covariance.matrix:array",
    "reliability.covariance.matrix[]:array",
    "reliability.covariance.matrix[][]:number",
    "reliability.covariance.rotation_bound_deg:number",
    "reliability.covariance.sigma:number",
    "reliability.covariance.translation_bound:number",
    "reliability.covariance.worst_rotation_axis:array",
    "reliability.covariance.worst_rotation_axis[]:number",
    "reliability.covariance.worst_translation_direction:array",
    "reliability.covariance.worst_translation_direction[]:number",
    "reliability.covariance:object",
    "reliability.determined:number",
    "reliability.determined_only:bool",
    "reliability.dof:number",
    "reliability.f_test.rotation_bound_deg:number",
    "reliability.f_test.translation_bound:number",
    "reliability.f_test.worst_rotation_axis:array",
    "reliability.f_test.worst_rotation_axis[]:number",
    "reliability.f_test.worst_translation_direction:array",
    "reliability.f_test.worst_translation_direction[]:number",
    "reliability.f_test:object",
    "reliability.requirements_met:bool",
    "reliability:object",
    "residuals:array",
    "residuals[]:number",
    "rms:number",
    "status:string",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
];
/// `loc_sym.json` of the previous release.
const LOCALIZE_SYMMETRIC: &[&str] = &[
    "algorithm:string",
    "faces:array",
    "faces[].form_zone:number",
    "faces[].id:string",
    "faces[].max:number",
    "faces[].min:number",
    "faces[].points:number",
    "faces[].profile_zone:number",
    "faces[].tolerance:number",
    "faces[].within_tolerance:bool",
    "faces[]:object",
    "free_twists:array",
    "free_twists[]:array",
    "free_twists[][]:number",
    "g0_dim:number",
    "iterations:number",
    "last_iterate:array",
    "last_iterate[]:array",
    "last_iterate[][]:number",
    "objective:number",
    "reliability.confidence:number",
    "reliability.covariance.matrix:array",
    "reliability.covariance.matrix[]:array",
    "reliability.covariance.matrix[][]:number",
    "reliability.covariance.rotation_bound_deg:number",
    "reliability.covariance.sigma:number",
    "reliability.covariance.translation_bound:number",
    "reliability.covariance.worst_rotation_axis:array",
    "reliability.covariance.worst_rotation_axis[]:number",
    "reliability.covariance.worst_translation_direction:array",
    "reliability.covariance.worst_translation_direction[]:number",
    "reliability.covariance:object",
    "reliability.determined:number",
    "reliability.determined_only:bool",
    "reliability.dof:number",
    "reliability.f_test.rotation_bound_deg:number",
    "reliability.f_test.translation_bound:number",
    "reliability.f_test.worst_rotation_axis:array",
    "reliability.f_test.worst_rotation_axis[]:number",
    "reliability.f_test.worst_translation_direction:array",
    "reliability.f_test.worst_translation_direction[]:number",
    "reliability.f_test:object",
    "reliability.requirements_met:bool",
    "reliability:object",
    "residuals:array",
    "residuals[]:number",
    "rms:number",
    "status:string",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
];
/// `loc_global.json` of the previous release.
const LOCALIZE_GLOBAL: &[&str] = &[
    "algorithm:string",
    "free_twists:array",
    "iterations:number",
    "objective:number",
    "residuals:array",
    "residuals[]:number",
    "rms:number",
    "status:string",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
];
/// `hybrid.json` of the previous release.
const HYBRID: &[&str] = &[
    "faces:array",
    "faces[].allowance:number",
    "faces[].id:string",
    "faces[].max:number",
    "faces[].met:bool",
    "faces[].min:number",
    "faces[].points:number",
    "faces[].role:string",
    "faces[].tolerance:number",
    "faces[].zone:number",
    "faces[]:object",
    "free_twists:array",
    "free_twists[]:array",
    "free_twists[][]:number",
    "min_clearance:number",
    "representative:array",
    "representative[]:array",
    "representative[][]:number",
    "status:string",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
    "violated:array",
    "violated[]:string",
];
/// `inspect.json` of the previous release.
const INSPECT: &[&str] = &[
    "faces:array",
    "faces[].form_zone:number",
    "faces[].id:string",
    "faces[].max:number",
    "faces[].min:number",
    "faces[].points:number",
    "faces[].profile_zone:number",
    "faces[].tolerance:number",
    "faces[].within_tolerance:bool",
    "faces[]:object",
    "method:string",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
];
/// `demo.json` of the previous release.
const DEMO: &[&str] = &[
    "guess_transform:array",
    "guess_transform[]:array",
    "guess_transform[][]:number",
    "noise_sigma:number",
    "points:number",
    "reliability.confidence:number",
    "reliability.covariance.rotation_bound_deg:number",
    "reliability.covariance.translation_bound:number",
    "reliability.covariance.worst_rotation_axis:array",
    "reliability.covariance.worst_rotation_axis[]:number",
    "reliability.covariance.worst_translation_direction:array",
    "reliability.covariance.worst_translation_direction[]:number",
    "reliability.covariance:object",
    "reliability.dof:number",
    "reliability.f_test.rotation_bound_deg:number",
    "reliability.f_test.translation_bound:number",
    "reliability.f_test.worst_rotation_axis:array",
    "reliability.f_test.worst_rotation_axis[]:number",
    "reliability.f_test.worst_translation_direction:array",
    "reliability.f_test.worst_translation_direction[]:number",
    "reliability.f_test:object",
    "reliability:object",
    "requirement.met:bool",
    "requirement.rotation_deg:number",
    "requirement.translation:number",
    "requirement:object",
    "rotation_error_deg:number",
    "seconds:number",
    "seed:number",
    "stages:array",
    "stages[].compensation_rounds:number",
    "stages[].iterations:number",
    "stages[].missed:number",
    "stages[].name:string",
    "stages[].objective_history:array",
    "stages[].objective_history[]:number",
    "stages[].points:number",
    "stages[].probed:number",
    "stages[].rejected:number",
    "stages[].seconds:number",
    "stages[]:object",
    "stylus_radius:number",
    "transform:array",
    "transform[]:array",
    "transform[][]:number",
    "translation_error:number",
    "true_transform:array",
    "true_transform[]:array",
    "true_transform[][]:number",
    "workpiece:string",
];

/// The key paths of a JSON value with their types (`a.b[]:number`), as the lists above.
fn keys(v: &Value, prefix: &str, out: &mut BTreeSet<String>) {
    let ty = |x: &Value| match x {
        Value::String(_) => "string",
        Value::Number(_) => "number",
        Value::Bool(_) => "bool",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
        Value::Null => "null",
    };
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                out.insert(format!("{p}:{}", ty(x)));
                keys(x, &p, out);
            }
        }
        Value::Array(a) => {
            for x in a {
                let p = format!("{prefix}[]");
                out.insert(format!("{p}:{}", ty(x)));
                keys(x, &p, out);
            }
        }
        _ => {}
    }
}

fn check(name: &str, v: &Value, pinned: &[&str]) {
    let mut have = BTreeSet::new();
    keys(v, "", &mut have);
    let missing: Vec<&&str> = pinned.iter().filter(|k| !have.contains(**k)).collect();
    assert!(
        missing.is_empty(),
        "{name}: keys missing or retyped: {missing:?}"
    );
}

/// The probe plans of `faces` of a catalog model (3 × 3 each), as one points CSV.
fn planned(model: &str, faces: &[&str]) -> String {
    let mut csv = String::from("x,y,z,nx,ny,nz,start_x,start_y,start_z,face\n");
    for f in faces {
        let out = cas(&["probe-plan", "--model", model, "--face", f, "--grid", "3x3"]);
        assert_eq!(out.status.code(), Some(0));
        let text = String::from_utf8(out.stdout).unwrap();
        for line in text.lines().skip(1) {
            csv.push_str(line);
            csv.push('\n');
        }
    }
    csv
}

#[test]
fn every_pinned_key_of_every_subcommand_is_still_printed() {
    let bracket = temp("bracket.csv", &planned("bracket", &BRACKET_FACES));
    let b = bracket.to_str().unwrap();
    check(
        "localize",
        &cas_json(&["localize", "--model", "bracket", "--points", b, "--json"]),
        LOCALIZE,
    );
    check(
        "localize --confidence",
        &cas_json(&[
            "localize",
            "--model",
            "bracket",
            "--points",
            b,
            "--json",
            "--confidence",
            "0.99",
        ]),
        LOCALIZE_CONFIDENCE,
    );
    check(
        "localize --global",
        &cas_json(&[
            "localize", "--model", "bracket", "--points", b, "--json", "--global",
        ]),
        LOCALIZE_GLOBAL,
    );
    let s4 = temp(
        "s4.csv",
        &points_csv(&symmetric::paper::section4_measurements()),
    );
    check(
        "localize --algorithm sfsl",
        &cas_json(&[
            "localize",
            "--model",
            "paraboloid",
            "--points",
            s4.to_str().unwrap(),
            "--algorithm",
            "sfsl",
            "--json",
            "--confidence",
            "0.99",
        ]),
        LOCALIZE_SYMMETRIC,
    );
    let partial = temp(
        "partial.csv",
        &planned("one-finished-plane", &["s1", "u1", "u2", "u3"]),
    );
    let p = partial.to_str().unwrap();
    check(
        "hybrid",
        // The keys, whatever the verdict (these points leave a face out of tolerance: 3).
        &cas_json_exit(
            &[
                "hybrid",
                "--model",
                "one-finished-plane",
                "--points",
                p,
                "--json",
            ],
            3,
        ),
        HYBRID,
    );
    check(
        "inspect",
        &cas_json(&[
            "inspect",
            "--model",
            "one-finished-plane",
            "--points",
            p,
            "--json",
        ]),
        INSPECT,
    );
    let dir = temp("demo-dir", "").with_extension("d");
    let demo = cas_json(&["demo", "--json", "--out", dir.to_str().unwrap()]);
    check("demo --json", &demo, DEMO);
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    check("demo report.json", &report, DEMO);
}
