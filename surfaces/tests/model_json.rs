//! The model JSON format: round trips for every catalog model, and an error test (message naming
//! the face and the field) for each kind of invalid input.

use serde_json::json;
use surfaces::{catalog, Model, Surface};

#[test]
fn every_catalog_model_round_trips() {
    for name in catalog::NAMES {
        let m = Model::catalog(name).unwrap();
        let text = m.to_json_string();
        let back = Model::from_json_str(&text).unwrap();
        // The same JSON again, and the same geometry at sample parameters of every face.
        assert_eq!(back.to_json_value(), m.to_json_value(), "{name}");
        assert_eq!(back.faces().len(), m.faces().len());
        for (a, b) in m.faces().iter().zip(back.faces()) {
            assert_eq!(a.id(), b.id());
            assert_eq!(a.role(), b.role());
            assert_eq!(a.allowance(), b.allowance());
            assert_eq!(a.tolerance(), b.tolerance());
            let d = a.domain();
            for i in 0..5 {
                for j in 0..5 {
                    let fu = |t: f64, iv: surfaces::Interval| {
                        if iv.is_bounded() {
                            iv.min + iv.length() * t
                        } else {
                            10.0 * t
                        }
                    };
                    let (u, v) = (fu(i as f64 / 4.0, d.u), fu(j as f64 / 4.0, d.v));
                    assert!(
                        (a.point(u, v) - b.point(u, v)).norm() <= 1e-12 * a.size().max(1.0),
                        "{name}/{}",
                        a.id()
                    );
                    let (na, nb) = (a.outward_normal(u, v), b.outward_normal(u, v));
                    if let (Some(na), Some(nb)) = (na, nb) {
                        assert!((na - nb).norm() <= 1e-12);
                    }
                }
            }
        }
        assert_eq!(catalog::json(name).unwrap(), text);
    }
    let e = Model::catalog("nope").unwrap_err().to_string();
    assert!(e.contains("bracket") && e.contains("nope"), "{e}");
}

#[test]
fn the_issue_example_parses() {
    let text = r#"{"name": "bracket", "units": "mm", "faces": [
      {"id": "top", "role": "finished", "tolerance": 0.03,
       "surface": {"type": "plane", "origin": [0,0,10], "normal": [0,0,1]}},
      {"id": "bore", "surface": {"type": "cylinder", "origin": [0,0,0], "axis": [0,0,1], "radius": 5}},
      {"id": "stock", "role": "unfinished", "allowance": 1.5, "reversed": true,
       "surface": {"type": "sphere", "center": [0,0,0], "radius": 30}}
    ]}"#;
    let m = Model::from_json_str(text).unwrap();
    assert_eq!(m.faces().len(), 3);
    let stock = m.face("stock").unwrap();
    assert_eq!(stock.role(), surfaces::Role::Unfinished);
    assert_eq!(stock.allowance(), Some(1.5));
    // Reversed sphere: the outward normal points to the center.
    let p = stock.point(0.0, 0.0);
    let n = stock.outward_normal(0.0, 0.0).unwrap();
    assert!((n + p.normalize()).norm() < 1e-15);
    let top = m.face("top").unwrap();
    assert!((top.outward_normal(0.0, 0.0).unwrap() - nalgebra::Vector3::z()).norm() < 1e-15);
    assert!((top.point(0.0, 0.0).z - 10.0).abs() < 1e-15);
    // The paraboloid's natural normal is on the convex side, (x/p, y/p, −1) normalized.
    let par = Model::from_json_value(&json!({"faces": [{"id": "p", "surface": {"type": "paraboloid", "vertex": [0,0,0], "axis": [0,0,1], "p": 10}}]})).unwrap();
    let n = par.faces()[0].outward_normal(10.0, 0.0).unwrap();
    assert!((n - nalgebra::Vector3::new(1.0, 0.0, -1.0).normalize()).norm() < 1e-15);
    let _ = par.faces()[0].surface().size();
}

fn error_of(surface: serde_json::Value) -> String {
    let m = json!({"faces": [{"id": "F7", "surface": surface}]});
    Model::from_json_value(&m).unwrap_err().to_string()
}

#[test]
fn each_invalid_input_has_a_clear_error() {
    let cases = vec![
        (
            json!({"type": "hyperboloid"}),
            vec![
                "F7",
                "surface.type",
                "unknown surface type 'hyperboloid'",
                "plane",
            ],
        ),
        (
            json!({"type": "plane", "origin": [0, 0], "normal": [0, 0, 1]}),
            vec!["F7", "surface.origin", "expected an array of length 3"],
        ),
        (
            json!({"type": "plane", "origin": [0, 0, 0], "normal": [0, 0, "x"]}),
            vec!["F7", "surface.normal[2]", "expected f64"],
        ),
        (
            json!({"type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 0]}),
            vec!["F7", "surface.normal", "zero length"],
        ),
        (
            json!({"type": "cylinder", "origin": [0, 0, 0], "axis": [0, 0, 0], "radius": 5}),
            vec!["F7", "surface.axis", "zero length"],
        ),
        (
            json!({"type": "sphere", "center": [0, 0, 0], "radius": -3}),
            vec!["F7", "surface.radius", "positive", "-3"],
        ),
        (
            json!({"type": "cylinder", "origin": [0, 0, 0], "axis": [0, 0, 1], "radius": 0}),
            vec!["F7", "surface.radius", "positive"],
        ),
        (
            json!({"type": "torus", "center": [0, 0, 0], "axis": [0, 0, 1], "major_radius": 5, "minor_radius": -1}),
            vec!["F7", "surface.minor_radius", "positive"],
        ),
        (
            json!({"type": "cone", "apex": [0, 0, 0], "axis": [0, 0, 1], "half_angle_deg": 95}),
            vec!["F7", "surface.half_angle_deg", "between 0° and 90°"],
        ),
        (
            json!({"type": "paraboloid", "vertex": [0, 0, 0], "axis": [0, 0, 1]}),
            vec!["F7", "faces[0].surface", "missing field `p`"],
        ),
        (
            nurbs(json!([0, 0, 1, 0.5, 1, 1]), json!([0, 0, 1, 1]), None),
            vec!["F7", "surface.knots_u", "decreasing"],
        ),
        (
            nurbs(json!([0, 0, 0, 1, 1]), json!([0, 0, 1, 1]), None),
            vec![
                "F7",
                "surface.knots_u",
                "wrong count",
                "control points + degree + 1",
            ],
        ),
        (
            nurbs(json!([0, 0, 0, 1, 1]), json!([0, 0, 1, 1]), Some(1)),
            vec!["F7", "surface.knots_u", "multiplicity 3"],
        ),
        (
            nurbs_w(json!([[1, 1], [1, 1], [1, -2]])),
            vec!["F7", "surface.weights", "positive"],
        ),
        (
            nurbs_w(json!([[1, 1], [1, 1]])),
            vec!["F7", "surface.weights", "shape"],
        ),
        (
            json!({"type": "nurbs", "degree_u": 1, "degree_v": 1, "knots_u": [0, 0, 1, 1], "knots_v": [0, 0, 1, 1], "control_points": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0]]]}),
            vec!["F7", "surface.control_points", "row 1"],
        ),
        (
            json!({"type": "nurbs", "degree_u": 1, "degree_v": 1, "knots_u": [0, 0, 1, 1], "knots_v": [0, 0, 1, 1], "control_points": [[[0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]]]}),
            vec![
                "F7",
                "surface.control_points[0][0]",
                "expected an array of length 3",
            ],
        ),
    ];
    let mut failures = Vec::new();
    for (surface, needles) in cases {
        let e = error_of(surface.clone());
        for n in needles {
            if !e.contains(n) {
                failures.push(format!("error for {surface} should contain {n:?}: {e}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Face-level fields.
    let bad = |face: serde_json::Value| {
        Model::from_json_value(&json!({"faces": [face]}))
            .unwrap_err()
            .to_string()
    };
    let plane = json!({"type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1]});
    assert!(bad(json!({"surface": plane})).contains("id"));
    assert!(
        bad(json!({"id": "a", "surface": plane, "role": "half-done"}))
            .contains("'a', field 'role'")
    );
    assert!(bad(json!({"id": "a", "surface": plane, "tolerance": -0.1}))
        .contains("'a', field 'tolerance'"));
    assert!(bad(json!({"id": "a", "surface": plane, "allowance": -1}))
        .contains("'a', field 'allowance'"));
    assert!(
        bad(json!({"id": "a", "surface": plane, "trim": {"u": [1, 0], "v": [0, 1]}}))
            .contains("trim.u")
    );
    let dup = Model::from_json_value(
        &json!({"faces": [{"id": "a", "surface": plane}, {"id": "a", "surface": plane}]}),
    )
    .unwrap_err()
    .to_string();
    assert!(dup.contains("duplicate"), "{dup}");
    assert!(Model::from_json_str("{not json")
        .unwrap_err()
        .to_string()
        .contains("invalid JSON"));
    assert!(Model::from_json_value(&json!({"faces": []}))
        .unwrap_err()
        .to_string()
        .contains("at least one face"));
}

fn nurbs(
    ku: serde_json::Value,
    kv: serde_json::Value,
    degree_u: Option<usize>,
) -> serde_json::Value {
    json!({"type": "nurbs", "degree_u": degree_u.unwrap_or(2), "degree_v": 1, "knots_u": ku, "knots_v": kv,
           "control_points": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]], [[0, 2, 0], [1, 2, 1]]]})
}

fn nurbs_w(w: serde_json::Value) -> serde_json::Value {
    let mut n = nurbs(json!([0, 0, 0, 1, 1, 1]), json!([0, 0, 1, 1]), None);
    n["weights"] = w;
    n
}

#[test]
fn a_misspelled_field_is_an_error_naming_its_path_line_and_the_allowed_fields() {
    let text = r#"{
  "name": "plate",
  "faces": [
    {"id": "top", "surface": {"type": "plane", "origin": [0, 0, 10], "normal": [0, 0, 1]}},
    {"id": "bore", "tolerence": 0.03,
     "surface": {"type": "cylinder", "origin": [0, 0, 0], "axis": [0, 0, 1], "radius": 5}}
  ]
}"#;
    let e = Model::from_json_str(text).unwrap_err().to_string();
    for needle in [
        "faces[1].tolerence",
        "face 'bore'",
        "unknown field `tolerence`",
        "`tolerance`",
        "`allowance`",
        "line 5",
    ] {
        assert!(e.contains(needle), "{needle:?} missing from: {e}");
    }
    // Inside a surface: the path goes down to the field and the line is that of the field.
    let text = "{\"faces\": [\n  {\"id\": \"s\",\n   \"surface\": {\"type\": \"sphere\",\n     \"center\": [0, 0, 0], \"radus\": 3}}]}";
    let e = Model::from_json_str(text).unwrap_err().to_string();
    for needle in [
        "faces[0].surface.radus",
        "unknown field `radus`",
        "`radius`",
        "line 4",
    ] {
        assert!(e.contains(needle), "{needle:?} missing from: {e}");
    }
    // A field that belongs to another surface type is as wrong as a misspelled one.
    let e = Model::from_json_value(&json!({"faces": [{"id": "p", "surface": {"type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1], "radius": 4}}]}))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("faces[0].surface.radius") && e.contains("unknown field"),
        "{e}"
    );
    // At the top level too.
    let e = Model::from_json_value(&json!({"faces": [], "unit": "mm"}))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown field `unit`") && e.contains("`units`"),
        "{e}"
    );
}

/// A square plate 0..10 × 0..10 bounded by four segments, with `edit` applied to its boundary.
fn plate_with(edit: impl Fn(&mut serde_json::Value)) -> Result<surfaces::Model, String> {
    let corners = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let edges: Vec<serde_json::Value> = (0..4)
        .map(|k| {
            let (a, b) = (corners[k], corners[(k + 1) % 4]);
            json!({"type": "segment", "from": [a[0], a[1], 0.0], "to": [b[0], b[1], 0.0]})
        })
        .collect();
    let mut m = json!({"name": "plate", "faces": [{"id": "P1",
        "surface": {"type": "plane", "origin": [0, 0, 0], "normal": [0, 0, 1], "x_axis": [1, 0, 0]},
        "boundary": {"loops": [{"outer": true, "edges": edges, "uv": corners}]}}]});
    edit(&mut m["faces"][0]["boundary"]);
    surfaces::Model::from_json_str(&m.to_string()).map_err(|e| e.to_string())
}

/// The `boundary` of a face (edge loops, as imported from STEP): a valid one bounds the face
/// (its box becomes the trim) and writes back unchanged; each broken one is an error naming the
/// face and the field.
#[test]
fn face_boundaries_read_back_and_bad_ones_are_named() {
    let m = plate_with(|_| {}).unwrap();
    let f = &m.faces()[0];
    let b = f.boundary().expect("bounded");
    assert!(b.contains(5.0, 5.0) && !b.contains(11.0, 5.0));
    let (u, v) = f.trim().unwrap();
    assert_eq!((u.min, u.max, v.min, v.max), (0.0, 10.0, 0.0, 10.0));
    let text = m.to_json_string();
    assert_eq!(
        surfaces::Model::from_json_str(&text)
            .unwrap()
            .to_json_string(),
        text
    );
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(Edit, Vec<&str>)> = vec![
        (
            Box::new(|b| b["loops"][0]["edges"][1]["to"] = json!([10.0, 9.0, 0.0])),
            vec!["P1", "boundary.loops[0].edges[1]", "a loop must close"],
        ),
        (
            Box::new(|b| b["loops"][0]["outer"] = json!(false)),
            vec!["P1", "boundary.loops", "outer loop"],
        ),
        (
            Box::new(|b| b["loops"][0]["uv"] = json!([[0, 0], [1, 0]])),
            vec!["P1", "boundary.loops[0].uv", "at least 3"],
        ),
        (
            Box::new(|b| b["loops"] = json!([])),
            vec!["P1", "boundary.loops", "at least one loop"],
        ),
        (
            Box::new(|b| b["loops"][0]["edges"][0]["form"] = json!([0, 0, 0])),
            vec!["P1", "boundary.loops[0].edges[0]", "unknown field `form`"],
        ),
        (
            Box::new(|b| b["loops"][0]["edges"][0]["type"] = json!("spline")),
            vec!["P1", "boundary.loops[0].edges[0]", "spline"],
        ),
        (
            Box::new(
                |b| b["loops"][0]["edges"][0] = json!({"type": "arc", "center": [5, 0, 0], "x_axis": [1, 0, 0], "y_axis": [0.5, 1, 0], "radius": 5, "t0": std::f64::consts::PI, "t1": std::f64::consts::TAU}),
            ),
            vec!["P1", "boundary.loops[0].edges[0].x_axis", "orthogonal unit"],
        ),
        (
            Box::new(
                |b| b["loops"][0]["edges"][0] = json!({"type": "nurbs", "degree": 1, "knots": [0, 0, 1, 1], "control_points": [[0, 0, 0], [10, 0, 0]], "t0": 0, "t1": 2}),
            ),
            vec!["P1", "boundary.loops[0].edges[0].t0", "domain [0, 1]"],
        ),
        (
            Box::new(
                |b| b["loops"][0]["edges"][0] = json!({"type": "nurbs", "degree": 1, "knots": [0, 1, 1], "control_points": [[0, 0, 0], [10, 0, 0]], "t0": 0, "t1": 1}),
            ),
            vec!["P1", "boundary.loops[0].edges[0]", "knots"],
        ),
    ];
    let mut failures = Vec::new();
    for (edit, needles) in cases {
        match plate_with(edit) {
            Ok(_) => failures.push(format!("accepted: should fail with {needles:?}")),
            Err(e) => {
                for n in &needles {
                    if !e.contains(n) {
                        failures.push(format!("error should contain {n:?}: {e}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // A nurbs edge that is valid: the same plate with its first side a B-spline segment.
    let m = plate_with(|b| {
        b["loops"][0]["edges"][0] = json!({"type": "nurbs", "degree": 1, "knots": [0, 0, 1, 1], "control_points": [[0, 0, 0], [10, 0, 0]], "t0": 0, "t1": 1})
    })
    .unwrap();
    assert!(m.faces()[0].boundary().unwrap().contains(5.0, 0.5));
}
