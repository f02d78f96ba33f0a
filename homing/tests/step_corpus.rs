//! STEP parts written by OpenCASCADE (`surfaces/tests/step/make_corpus.py`): every face imports
//! with its exact surface type, and the foot points on the trimmed faces agree with OCCT's exact
//! distances (`BRepExtrema_DistShapeShape`) at 600 points per part — to each face and to the
//! nearest face — around the part, beyond its edges and inside its holes and the material.

use homing::HomeSurface;
use nalgebra::Vector3;
use surfaces::step::{import, parse, ImportOptions};

fn corpus(name: &str) -> (surfaces::step::Imported, serde_json::Value) {
    corpus_with(name, &ImportOptions::default())
}

fn step_text(name: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    std::fs::read_to_string(dir.join(format!("{name}.step"))).unwrap()
}

fn corpus_with(
    name: &str,
    options: &ImportOptions,
) -> (surfaces::step::Imported, serde_json::Value) {
    corpus_text(name, &step_text(name), options)
}

/// `text` imported, with the reference values of the corpus part `name`.
fn corpus_text(
    name: &str,
    text: &str,
    options: &ImportOptions,
) -> (surfaces::step::Imported, serde_json::Value) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    let x = parse(text).unwrap();
    let imported = import(&x, name, options).unwrap();
    let r: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join(format!("{name}.ref.json"))).unwrap(),
    )
    .unwrap();
    (imported, r)
}

/// The point of a reference row, `{"point": [x, y, z], …}`.
fn point_of(row: &serde_json::Value) -> Vector3<f64> {
    let p: Vec<f64> = row["point"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    Vector3::new(p[0], p[1], p[2])
}

fn check(name: &str) {
    check_with(name, &ImportOptions::default());
}

/// The reference's faces that were imported: all, or with `skip_unsupported` those of a
/// supported type (the order of the shell is kept by both).
fn check_with(name: &str, options: &ImportOptions) {
    check_text(name, &step_text(name), options, false);
}

/// The checks of [`check_with`] on `text`, a variant of the part `name` with the same geometry;
/// `swept`: its analytic surfaces written as sweeps (other STEP types, the same faces).
fn check_text(name: &str, text: &str, options: &ImportOptions, swept: bool) {
    let (imp, r) = corpus_text(name, text, options);
    let faces = imp.model.faces();
    let kept: Vec<usize> = r["faces"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, f)| f["type"] != "SURFACE_OF_LINEAR_EXTRUSION" || !options.skip_unsupported)
        .map(|(i, _)| i)
        .collect();
    let want: Vec<&str> = kept
        .iter()
        .map(|&i| r["faces"][i]["type"].as_str().unwrap())
        .collect();
    if !swept {
        assert_eq!(
            imp.surface_types, want,
            "{name}: the faces and their types, in order"
        );
    }
    let mut worst_area = 0.0f64;
    for (i, &k) in kept.iter().enumerate() {
        let occt = r["faces"][k]["area"].as_f64().unwrap();
        let rel = (imp.areas[i] - occt).abs() / occt;
        worst_area = worst_area.max(rel);
        assert!(
            rel <= 1e-6,
            "{name}: face {} ({}) area {} vs OCCT's {occt}",
            faces[i].id(),
            want[i],
            imp.areas[i]
        );
    }
    eprintln!("{name}: areas within {worst_area:.1e} relative of OCCT's");
    let solvers: Vec<HomeSurface> = faces.iter().map(HomeSurface::new).collect();
    // The same faces through the model JSON (`boundary` carries the loops): the same distances.
    let text = imp.model.to_json_string();
    let back = surfaces::Model::from_json_str(&text).unwrap();
    // (Written again, the text is the same; a rewritten file's frames made of cross products
    // may differ in the last digit, renormalized when read: the distances are compared.)
    if !swept {
        assert_eq!(back.to_json_string(), text, "{name}: the JSON round trip");
    }
    let from_json: Vec<HomeSurface> = back.faces().iter().map(HomeSurface::new).collect();
    let mut worst_json = 0.0f64;
    let mut worst_at = String::new();
    let (mut worst_face, mut worst_shape, mut nearer) = (0.0f64, 0.0f64, 0usize);
    let mut farther: Vec<f64> = Vec::new();
    for row in r["points"].as_array().unwrap() {
        let q = point_of(row);
        let mut best = f64::INFINITY;
        for (i, s) in solvers.iter().enumerate() {
            let ours = s.foot_point(&q, None).unwrap().signed_distance.abs();
            let json = from_json[i]
                .foot_point(&q, None)
                .unwrap()
                .signed_distance
                .abs();
            worst_json = worst_json.max((json - ours).abs());
            let occt = row["faces"][kept[i]].as_f64().unwrap();
            best = best.min(ours);
            if ours > occt + 1e-9 {
                farther.push(ours - occt);
            }
            assert!(
                ours <= occt + 1e-9,
                "{name}: face {} ({}) at {q}: ours {ours} farther than OCCT's {occt}",
                faces[i].id(),
                want[i]
            );
            if ours < occt - 1e-6 {
                nearer += 1;
            }
            if (ours - occt).abs() > worst_face {
                worst_face = (ours - occt).abs();
                worst_at = format!(
                    "face {} ({}) at {:?}, ours {ours:.9} OCCT {occt:.9}",
                    faces[i].id(),
                    want[i],
                    q.as_slice()
                );
            }
        }
        // OCCT's distance to the solid is 0 inside it; to its boundary it is the nearest face's.
        let all = row["faces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let occt = kept
            .iter()
            .map(|&k| row["faces"][k].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        let solid = row["shape"].as_f64().unwrap();
        assert!(
            solid == 0.0 || (solid - all).abs() < 1e-9,
            "{name}: the reference itself at {q}: solid {solid}, faces {all}"
        );
        assert!(
            best <= occt + 1e-9,
            "{name}: nearest face at {q}: ours {best}, OCCT {occt}"
        );
        worst_shape = worst_shape.max((best - occt).abs());
    }
    eprintln!("{name}: {} faces; worst |ours − OCCT| per face {worst_face:.1e} mm, nearest face {worst_shape:.1e} mm; {nearer} face distances nearer than OCCT's by > 1e-6; {} farther by > 1e-9 (worst {:.1e})", faces.len(), farther.len(), farther.iter().copied().fold(0.0, f64::max));
    eprintln!("{name}: the largest difference: {worst_at}");
    assert!(farther.is_empty());
    assert!(
        worst_json <= 1e-12,
        "{name}: read back from the model JSON, distances differ by {worst_json:e}"
    );
    // The acceptance asks for 1e-6; every part agrees to 6e-12, and 1e-9 catches what 1e-6
    // let through (B-spline edge ends found on 400 samples only: 5.9e-7 mm on freeform-holed).
    assert!(worst_face <= 1e-9, "{name}: {worst_face}");
    assert!(worst_shape <= 1e-9, "{name}: {worst_shape}");
}

#[test]
fn block_with_a_bore_and_a_counterbore() {
    check("block-bore");
}

#[test]
fn block_with_fillets_and_a_chamfered_bore() {
    check("block-blends");
}

#[test]
fn the_block_written_in_inches_reads_in_millimetres() {
    let (imp, _) = corpus("block-bore-inch");
    assert_eq!(imp.unit.0, "INCH");
    assert_eq!(imp.unit.1, 25.4);
    check("block-bore-inch");
}

#[test]
fn turned_shaft_with_cone_ball_end_and_groove() {
    check("shaft");
}

#[test]
fn inclined_hole_with_elliptic_edges() {
    check("inclined-hole");
}

#[test]
fn flange_with_a_bolt_hole_pattern() {
    check("flange");
}

#[test]
fn an_ap242_file() {
    let (imp, _) = corpus("block-bore-ap242");
    assert_eq!(imp.model.faces().len(), 9);
    check("block-bore-ap242");
}

/// The freeform part: a B-spline top and bottom (natural boundaries) and four sides that are
/// extrusions of B-spline curves; and the same file with the sides made a surface this reader
/// does not support (CURVE_BOUNDED_SURFACE): an error naming the face, or skipped and listed.
#[test]
fn freeform_part_with_b_spline_faces_and_extruded_sides() {
    let (imp, _) = corpus("freeform");
    assert_eq!(imp.model.faces().len(), 6);
    check("freeform");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../surfaces/tests/step");
    let text = std::fs::read_to_string(dir.join("freeform.step"))
        .unwrap()
        .replace("SURFACE_OF_LINEAR_EXTRUSION", "CURVE_BOUNDED_SURFACE");
    let x = parse(&text).unwrap();
    let e = import(&x, "freeform", &ImportOptions::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("CURVE_BOUNDED_SURFACE is not supported yet"),
        "{e}"
    );
    assert!(e.face.is_some(), "{e}");
    let skipped = import(
        &x,
        "freeform",
        &ImportOptions::default().skipping_unsupported(),
    )
    .unwrap();
    assert_eq!(skipped.skipped.len(), 4, "{:?}", skipped.skipped);
    assert_eq!(skipped.model.faces().len(), 2);
}

/// The surface types of this crate of a model's faces, in order.
fn types(m: &surfaces::Model) -> Vec<&'static str> {
    m.faces().iter().map(|f| f.surface().type_name()).collect()
}

/// The surface types of the faces of a corpus part, in file order.
fn kinds(name: &str) -> Vec<&'static str> {
    types(&corpus(name).0.model)
}

/// A knob turned from a B-spline profile: its side a SURFACE_OF_REVOLUTION (kept a surface of
/// revolution of that profile, seam on the curve), holed by a cross bore whose edges are
/// B-spline intersection curves.
#[test]
fn knob_with_a_surface_of_revolution_and_a_cross_hole() {
    assert_eq!(kinds("knob"), ["plane", "revolution", "plane", "cylinder"]);
    check("knob");
}

/// Five faces on OFFSET_SURFACEs of a plane, a cylinder, a sphere, a cone and a torus, some
/// moved outwards and some inwards: each becomes the analytic surface of its basis type, and
/// the distances agree with OCCT's.
#[test]
fn offsets_of_analytic_surfaces_stay_analytic() {
    assert_eq!(
        kinds("offsets"),
        ["plane", "cylinder", "sphere", "cone", "torus"]
    );
    check("offsets");
}

/// The freeform part drilled through and with a corner cut away: its B-spline top and bottom
/// are trimmed inside their parameter box (outer loops crossing the box, a hole each), bounded
/// by B-spline intersection curves.
#[test]
fn b_spline_faces_trimmed_inside_their_box() {
    let (imp, _) = corpus("freeform-holed");
    let holed: Vec<usize> = imp
        .model
        .faces()
        .iter()
        .filter(|f| f.surface().type_name() == "nurbs")
        .map(|f| f.boundary().unwrap().loops.len())
        .collect();
    assert_eq!(
        holed,
        [2, 2],
        "two B-spline faces, each an outer loop and a hole"
    );
    check("freeform-holed");
}

/// The file with its seam edges removed, as writers that keep periodic faces whole give them: a
/// loop that uses an edge twice loses it, and the closed edges left become one loop each (a
/// cylinder between two circles, a spherical cap inside one circle). The number of seams
/// removed.
fn without_seams(text: &str) -> (String, usize) {
    let params = |l: &str, ty: &str| -> Option<(String, String)> {
        let (id, rest) = l.split_once(" = ")?;
        let inner = rest.strip_prefix(&format!("{ty}("))?.strip_suffix(");")?;
        Some((id.to_string(), inner.to_string()))
    };
    let refs = |s: &str| -> Vec<String> {
        s.split('#')
            .skip(1)
            .map(|r| {
                format!(
                    "#{}",
                    r.split(|c: char| !c.is_ascii_digit()).next().unwrap()
                )
            })
            .collect()
    };
    let mut curve_of = std::collections::HashMap::new();
    let mut closed = std::collections::HashSet::new();
    for l in text.lines() {
        if let Some((id, p)) = params(l, "ORIENTED_EDGE") {
            curve_of.insert(id, refs(&p)[0].clone());
        }
        if let Some((id, p)) = params(l, "EDGE_CURVE") {
            let r = refs(&p);
            if r[0] == r[1] {
                closed.insert(id);
            }
        }
    }
    let mut out = text.to_string();
    let (mut seams, mut next) = (0, 9_000_000u64);
    for l in text.lines() {
        let Some((loop_id, p)) = params(l, "EDGE_LOOP") else {
            continue;
        };
        let edges = refs(&p);
        let count = |e: &String| edges.iter().filter(|x| curve_of[*x] == curve_of[e]).count();
        let kept: Vec<&String> = edges.iter().filter(|e| count(e) == 1).collect();
        if kept.len() == edges.len()
            || kept.is_empty()
            || !kept.iter().all(|e| closed.contains(&curve_of[*e]))
        {
            continue;
        }
        seams += (edges.len() - kept.len()) / 2;
        let bound = text
            .lines()
            .find(|b| b.contains("FACE_BOUND(") && b.contains(&format!(",{loop_id},")))
            .unwrap();
        let (bound_id, _) = bound.split_once(" = ").unwrap();
        let sense = if bound.contains(".F.") { ".F." } else { ".T." };
        let mut extra = String::new();
        let mut new_bounds = String::new();
        for e in &kept[1..] {
            let (nl, nb) = (format!("#{next}"), format!("#{}", next + 1));
            next += 2;
            extra.push_str(&format!(
                "{nl} = EDGE_LOOP('',({e}));\n{nb} = FACE_BOUND('',{nl},{sense});\n"
            ));
            new_bounds.push_str(&format!(",{nb}"));
        }
        out = out.replacen(
            l,
            &format!("{loop_id} = EDGE_LOOP('',({}));\n{extra}", kept[0]),
            1,
        );
        let face = out
            .lines()
            .find(|f| {
                f.contains("ADVANCED_FACE(")
                    && (f.contains(&format!("({bound_id},"))
                        || f.contains(&format!(",{bound_id},"))
                        || f.contains(&format!("({bound_id})"))
                        || f.contains(&format!(",{bound_id})")))
            })
            .unwrap()
            .to_string();
        let patched = face
            .replacen(
                &format!("{bound_id},"),
                &format!("{bound_id}{new_bounds},"),
                1,
            )
            .replacen(
                &format!("{bound_id})"),
                &format!("{bound_id}{new_bounds})"),
                1,
            );
        out = out.replacen(&face, &patched, 1);
    }
    (out, seams)
}

/// Periodic faces without seam edges (two circles round a cylinder, cone or torus band, one
/// round a spherical cap, B-spline intersection curves round the knob's side): the same faces,
/// areas and distances as with the seams.
#[test]
fn periodic_faces_without_seam_edges() {
    for (name, want) in [
        ("block-bore", 2),
        ("shaft", 6),
        ("inclined-hole", 1),
        ("flange", 8),
        ("knob", 1),
    ] {
        let (text, seams) = without_seams(&step_text(name));
        assert_eq!(seams, want, "{name}: seams removed");
        check_text(name, &text, &ImportOptions::default(), false);
    }
}

/// The three numbers of the CARTESIAN_POINT or DIRECTION #n.
fn coordinates(x: &surfaces::step::Exchange, n: u64) -> Vector3<f64> {
    let c: Vec<f64> = x.instances[&n].parts[0].params[1]
        .as_list()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    Vector3::new(c[0], c[1], c[2])
}

/// The file with each analytic surface written as a swept surface of the same points: a plane
/// as a line extruded, a cylinder as a circle extruded along its axis or a line revolved, a
/// cone as a line revolved, a sphere and a torus as a circle revolved. With `reverse` every
/// sweep runs the other way, so that the file's ψ_u × ψ_v is the opposite normal, and each
/// face's same_sense (and an offset's distance) is flipped to keep the same solid. The number
/// of surfaces rewritten.
fn as_sweeps(text: &str, reverse: bool) -> (String, usize) {
    as_sweeps_with(text, reverse, false, false)
}

/// [`as_sweeps`], with `conics`: a cylinder as an ellipse in a plane tilted by 40° about its x
/// (semi-axes R / cos 40° and R, so that its projection is the circle) extruded along its axis,
/// a torus as a meridian ellipse of equal semi-axes revolved: B-spline sweeps of this crate
/// (rational quadratic conics), the same points. With `trimmed`, each swept curve is a
/// TRIMMED_CURVE of it from parameter 1.5 to −1.5 against its sense (the file's normals flip:
/// so do the faces).
fn as_sweeps_with(text: &str, reverse: bool, conics: bool, trimmed: bool) -> (String, usize) {
    use surfaces::step::Value;
    let x = parse(text).unwrap();
    let params = |n: u64| -> &[Value] { &x.instances[&n].parts[0].params };
    let reference = |v: &Value| v.as_ref_id().unwrap();
    let triple = |n: u64| coordinates(&x, n);
    let placement = |n: u64| {
        let p = params(n);
        let (z, x) = (triple(reference(&p[2])), triple(reference(&p[3])));
        let x = (x - z * x.dot(&z)).normalize();
        (triple(reference(&p[1])), z, x, z.cross(&x))
    };
    let mut next = 8_000_000u64;
    let mut extra = String::new();
    let mut add = |entity: String| -> String {
        let id = format!("#{next}");
        next += 1;
        extra.push_str(&format!("{id} = {entity};\n"));
        id
    };
    let f = |v: f64| format!("{v:.17E}");
    let v3 = |v: Vector3<f64>| format!("({},{},{})", f(v.x), f(v.y), f(v.z));
    let sign = if reverse { -1.0 } else { 1.0 };
    let mut out = text.to_string();
    let mut flipped = Vec::new();
    let mut count = 0;
    for (&n, inst) in &x.instances {
        let e = &inst.parts[0];
        let kind = e.name.as_str();
        if ![
            "PLANE",
            "CYLINDRICAL_SURFACE",
            "CONICAL_SURFACE",
            "SPHERICAL_SURFACE",
            "TOROIDAL_SURFACE",
        ]
        .contains(&kind)
        {
            continue;
        }
        let (o, z, xd, y) = placement(reference(&e.params[1]));
        let num = |k: usize| e.params[k].as_f64().unwrap();
        let pt = |add: &mut dyn FnMut(String) -> String, v: Vector3<f64>| {
            add(format!("CARTESIAN_POINT('',{})", v3(v)))
        };
        let dir = |add: &mut dyn FnMut(String) -> String, v: Vector3<f64>| {
            add(format!("DIRECTION('',{})", v3(v)))
        };
        let vector = |add: &mut dyn FnMut(String) -> String, v: Vector3<f64>| {
            let d = dir(add, v);
            add(format!("VECTOR('',{d},1.)"))
        };
        let line = |add: &mut dyn FnMut(String) -> String, p: Vector3<f64>, d: Vector3<f64>| {
            let (p, v) = (pt(add, p), vector(add, d));
            add(format!("LINE('',{p},{v})"))
        };
        let circle =
            |add: &mut dyn FnMut(String) -> String, c: Vector3<f64>, axis: Vector3<f64>, r: f64| {
                let (c, a, x) = (pt(add, c), dir(add, axis), dir(add, xd));
                let g = add(format!("AXIS2_PLACEMENT_3D('',{c},{a},{x})"));
                add(format!("CIRCLE('',{g},{})", f(r)))
            };
        let ellipse = |add: &mut dyn FnMut(String) -> String,
                       c: Vector3<f64>,
                       axis: Vector3<f64>,
                       x: Vector3<f64>,
                       a: f64,
                       b: f64| {
            let (c, n, x) = (pt(add, c), dir(add, axis), dir(add, x));
            let g = add(format!("AXIS2_PLACEMENT_3D('',{c},{n},{x})"));
            add(format!("ELLIPSE('',{g},{},{})", f(a), f(b)))
        };
        let revolve = |add: &mut dyn FnMut(String) -> String, curve: String| {
            let (p, a) = (pt(add, o), dir(add, z));
            let axis = add(format!("AXIS1_PLACEMENT('',{p},{a})"));
            format!("SURFACE_OF_REVOLUTION('',{curve},{axis})")
        };
        let sweep = match kind {
            // ψ = o + u x + v y: the line along x extruded along ±y.
            "PLANE" => {
                let (l, v) = (line(&mut add, o, xd), vector(&mut add, y * sign));
                format!("SURFACE_OF_LINEAR_EXTRUSION('',{l},{v})")
            }
            // The circle extruded along ±z; reversed, the line at radius R along −z revolved.
            "CYLINDRICAL_SURFACE" if conics => {
                // Tilted about y by 40°: its x-axis climbs, its semi-axis along x is R / cos 40°.
                let t = 40f64.to_radians();
                let (tx, tn) = (xd * t.cos() + z * t.sin(), z * t.cos() - xd * t.sin());
                let e = ellipse(&mut add, o, tn, tx, num(2) / t.cos(), num(2));
                let v = vector(&mut add, z * sign);
                format!("SURFACE_OF_LINEAR_EXTRUSION('',{e},{v})")
            }
            "TOROIDAL_SURFACE" if conics => {
                let e = ellipse(&mut add, o + xd * num(2), -y * sign, xd, num(3), num(3));
                revolve(&mut add, e)
            }
            "CYLINDRICAL_SURFACE" if !reverse => {
                let (c, v) = (circle(&mut add, o, z, num(2)), vector(&mut add, z));
                format!("SURFACE_OF_LINEAR_EXTRUSION('',{c},{v})")
            }
            "CYLINDRICAL_SURFACE" => {
                let l = line(&mut add, o + xd * num(2), -z);
                revolve(&mut add, l)
            }
            // The generator at u = 0: through o + R x along ±(x sin α + z cos α).
            "CONICAL_SURFACE" => {
                let a = num(3);
                let l = line(
                    &mut add,
                    o + xd * num(2),
                    (xd * a.sin() + z * a.cos()) * sign,
                );
                revolve(&mut add, l)
            }
            // The meridian circle in the xz-plane: axis −y runs it from x up to z (+y: down).
            "SPHERICAL_SURFACE" => {
                let c = circle(&mut add, o, -y * sign, num(2));
                revolve(&mut add, c)
            }
            _ => {
                let c = circle(&mut add, o + xd * num(2), -y * sign, num(3));
                revolve(&mut add, c)
            }
        };
        let sweep = if trimmed {
            let (head, rest) = sweep.split_once("('',").unwrap();
            let (curve, tail) = rest.split_once(',').unwrap();
            let t = add(format!(
                "TRIMMED_CURVE('',{curve},(PARAMETER_VALUE(1.5)),(PARAMETER_VALUE(-1.5)),.F.,.PARAMETER.)"
            ));
            format!("{head}('',{t},{tail}")
        } else {
            sweep
        };
        let old = format!("#{n} = {kind}(");
        let start = out.find(&old).unwrap();
        let end = start + out[start..].find(";\n").unwrap();
        out.replace_range(start..end, &format!("#{n} = {sweep}"));
        count += 1;
        if reverse != trimmed {
            flipped.push(n);
        }
    }
    // Keep the solid: flip the faces on reversed surfaces; an offset of a reversed basis moves
    // the other way (its distance negated), its normal is the basis's, so its face flips too.
    let mut faces_to_flip = Vec::new();
    for n in flipped {
        let offset = x.instances.iter().find(|(_, i)| {
            i.parts[0].name == "OFFSET_SURFACE" && i.parts[0].params[1].as_ref_id() == Some(n)
        });
        match offset {
            Some((&m, i)) => {
                let d = i.parts[0].params[2].as_f64().unwrap();
                let start = out.find(&format!("#{m} = OFFSET_SURFACE(")).unwrap();
                let end = start + out[start..].find(";\n").unwrap();
                out.replace_range(
                    start..end,
                    &format!("#{m} = OFFSET_SURFACE('',#{n},{},.F.)", f(-d)),
                );
                faces_to_flip.push(m);
            }
            None => faces_to_flip.push(n),
        }
    }
    // The face's flag: after ",#n," (and perhaps a line break), the last parameter.
    for n in faces_to_flip {
        let key = format!(",#{n},");
        let at = out
            .match_indices(&key)
            .map(|(i, _)| i + key.len())
            .find(|&i| {
                let rest = out[i..].trim_start();
                rest.starts_with(".T.);") || rest.starts_with(".F.);")
            })
            .unwrap_or_else(|| panic!("the face on #{n}"));
        let flag = at + (out[at..].len() - out[at..].trim_start().len());
        let new = if &out[flag..flag + 3] == ".T." {
            ".F."
        } else {
            ".T."
        };
        out.replace_range(flag..flag + 3, new);
    }
    let data = out.find("DATA;").unwrap();
    let end = data + out[data..].find("ENDSEC;").unwrap();
    out.insert_str(end, &extra);
    (out, count)
}

/// The checks of [`check_text`] on the part `name` with its analytic surfaces written as sweeps
/// ([`as_sweeps_with`]), `want` of them, and the same signed distances (outward normals) as the
/// file that gives them as such; the surface types of this crate, face by face.
fn check_sweeps(
    name: &str,
    want: usize,
    reverse: bool,
    conics: bool,
    trimmed: bool,
) -> Vec<&'static str> {
    let (original, r) = corpus(name);
    let (text, n) = as_sweeps_with(&step_text(name), reverse, conics, trimmed);
    assert_eq!(n, want, "{name}: surfaces rewritten");
    let (imp, _) = corpus_text(name, &text, &ImportOptions::default());
    assert!(
        imp.surface_types
            .iter()
            .all(|t| t.starts_with("SURFACE_OF_") || t == "OFFSET_SURFACE"),
        "{name}: {:?}",
        imp.surface_types
    );
    check_text(name, &text, &ImportOptions::default(), true);
    let (a, b): (Vec<HomeSurface>, Vec<HomeSurface>) = (
        original
            .model
            .faces()
            .iter()
            .map(HomeSurface::new)
            .collect(),
        imp.model.faces().iter().map(HomeSurface::new).collect(),
    );
    for row in r["points"].as_array().unwrap() {
        let q = point_of(row);
        for (k, (s, t)) in a.iter().zip(&b).enumerate() {
            let (d0, d1) = (
                s.foot_point(&q, None).unwrap().signed_distance,
                t.foot_point(&q, None).unwrap().signed_distance,
            );
            assert!(
                (d0 - d1).abs() <= 1e-9,
                "{name} (reversed {reverse}, conics {conics}, trimmed {trimmed}) face {} ({}) at {q}: {d0} vs {d1}",
                original.model.faces()[k].id(),
                original.model.faces()[k].surface().type_name()
            );
        }
    }
    types(&imp.model)
}

/// Analytic surfaces written as sweeps (SURFACE_OF_LINEAR_EXTRUSION of a line or a circle,
/// SURFACE_OF_REVOLUTION of a line or a circle, bare or as TRIMMED_CURVEs), both ways round: each face becomes the same
/// analytic surface (a cylinder stays a cylinder), with the same outward normal, areas and
/// distances as the file that gives them as such (checked against OCCT's as there).
#[test]
fn sweeps_of_lines_and_circles_stay_analytic() {
    for (name, want) in [
        ("block-bore", 9),
        ("block-blends", 12),
        ("shaft", 7),
        ("flange", 10),
        ("inclined-hole", 7),
        ("offsets", 5),
    ] {
        for (reverse, trimmed) in [(false, false), (true, false), (false, true), (true, true)] {
            assert_eq!(
                check_sweeps(name, want, reverse, false, trimmed),
                kinds(name),
                "{name}"
            );
        }
    }
}

/// Cylinders as tilted ellipses extruded and tori as meridian ellipses revolved: B-spline sweeps
/// (exact rational conics) with OCCT's areas and distances.
#[test]
fn sweeps_of_ellipses_are_b_spline_sweeps() {
    for (name, want) in [
        ("block-bore", 9),
        ("block-blends", 12),
        ("shaft", 7),
        ("inclined-hole", 7),
    ] {
        for reverse in [false, true] {
            let got = check_sweeps(name, want, reverse, true, reverse);
            let expected: Vec<&str> = kinds(name)
                .iter()
                .map(|k| match *k {
                    "cylinder" => "extrusion",
                    "torus" => "revolution",
                    other => other,
                })
                .collect();
            assert_eq!(got, expected, "{name}");
        }
    }
}

/// Sweeps this reader does not take name the face and what is missing: a line skew to the axis
/// of revolution (a hyperboloid), and a swept curve of another type.
#[test]
fn sweeps_this_reader_cannot_take_are_named() {
    use surfaces::step::Value;
    // Reversed: the cylinders are lines revolved about their axes.
    let (text, _) = as_sweeps(&step_text("block-bore"), true);
    let x = parse(&text).unwrap();
    let p = |n: u64| -> &[Value] { &x.instances[&n].parts[0].params };
    let r = |v: &Value| v.as_ref_id().unwrap();
    let coords = |n: u64| coordinates(&x, n);
    let (&rev, _) = x
        .instances
        .iter()
        .find(|(_, i)| i.parts[0].name == "SURFACE_OF_REVOLUTION")
        .unwrap();
    let (line, axis) = (r(&p(rev)[1]), r(&p(rev)[2]));
    let (o, a) = (coords(r(&p(axis)[1])), coords(r(&p(axis)[2])));
    let q = coords(r(&p(line)[1]));
    let direction = r(&p(r(&p(line)[2]))[1]);
    // Tilted towards the tangent of the circle it sweeps: off the plane through the axis.
    let tangent = a.cross(&(q - o)).normalize();
    let d = -a + tangent * 0.2;
    let skew = text.replacen(
        &format!("#{direction} = DIRECTION("),
        &format!(
            "#{direction} = DIRECTION('',({},{},{}));\n#7999999 = DIRECTION(",
            d.x, d.y, d.z
        ),
        1,
    );
    // The swept curve made a point.
    let point = r(&p(line)[1]);
    let not_a_curve = text.replacen(
        &format!("SURFACE_OF_REVOLUTION('',#{line},"),
        &format!("SURFACE_OF_REVOLUTION('',#{point},"),
        1,
    );
    for (bad, reason) in [
        (
            skew,
            "a line skew to the axis (a hyperboloid) is not supported yet",
        ),
        (
            not_a_curve,
            "a surface of revolution of a CARTESIAN_POINT is not supported yet",
        ),
    ] {
        let e = import(&parse(&bad).unwrap(), "part", &ImportOptions::default()).unwrap_err();
        assert!(e.to_string().contains(reason), "{e}");
        assert!(e.face.is_some(), "{e}");
    }
}

/// The file with every edge's curve given as a TRIMMED_CURVE of it against its sense, the
/// edge's same_sense flipped to match: the same edges. The number of edges rewritten.
fn with_trimmed_edges(text: &str) -> (String, usize) {
    let mut out = String::new();
    let mut extra = String::new();
    let mut count = 0;
    for l in text.lines() {
        let parts = l
            .strip_suffix(");")
            .and_then(|x| x.split_once(" = EDGE_CURVE('',"));
        if let Some((id, rest)) = parts {
            let p: Vec<&str> = rest.split(',').collect();
            let t = format!("#{}", 7_000_000 + count);
            extra.push_str(&format!(
                "{t} = TRIMMED_CURVE('',{},(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(1.)),.F.,.PARAMETER.);\n",
                p[2]
            ));
            let flag = if p[3] == ".T." { ".F." } else { ".T." };
            out.push_str(&format!(
                "{id} = EDGE_CURVE('',{},{},{t},{flag});\n",
                p[0], p[1]
            ));
            count += 1;
        } else {
            out.push_str(l);
            out.push('\n');
        }
    }
    let data = out.find("DATA;").unwrap();
    let end = data + out[data..].find("ENDSEC;").unwrap();
    out.insert_str(end, &extra);
    (out, count)
}

/// Edges whose curves are TRIMMED_CURVEs running against their basis (lines, circles,
/// ellipses, B-spline intersection curves): the same faces, areas and distances as OCCT's.
#[test]
fn trimmed_edge_curves_are_their_basis_curves() {
    for name in [
        "block-blends",
        "flange",
        "inclined-hole",
        "knob",
        "freeform-holed",
    ] {
        let (text, n) = with_trimmed_edges(&step_text(name));
        assert!(n >= 8, "{name}: {n} edges");
        check_text(name, &text, &ImportOptions::default(), false);
    }
}

/// The file with its PCURVEs emptied (`strip`: every SURFACE_CURVE and SEAM_CURVE without
/// them) or moved (every 2-D point shifted by 0.37 in u: the pcurves then lie off their edges).
fn with_pcurves(text: &str, strip: bool) -> String {
    text.lines()
        .map(|l| {
            if strip && (l.contains("= SURFACE_CURVE('',") || l.contains("= SEAM_CURVE('',")) {
                let (head, _) = l.split_once(",(").unwrap();
                let kind = l.rsplit_once(',').unwrap().1;
                format!("{head},(),{kind}\n")
            } else if let Some((head, rest)) = l.split_once(" = CARTESIAN_POINT('',(") {
                let coords: Vec<&str> = rest.trim_end_matches("));").split(',').collect();
                if !strip && coords.len() == 2 {
                    let u: f64 = coords[0].parse().unwrap();
                    format!(
                        "{head} = CARTESIAN_POINT('',({:?},{}));\n",
                        u + 0.37,
                        coords[1]
                    )
                } else {
                    format!("{l}\n")
                }
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}

/// The loops' (u, v) polygons come from the PCURVEs where they agree with the 3-D edges: every
/// edge of the block, the flange, the knob and the AP242 file. Where they do not (OCCT gives the
/// inch file's lines 2-D vectors of 1 inch per 3-D millimetre, a cone's seam line a 2-D rate
/// other than the 3-D line's, an inclined ellipse its own parameter; offsets and extrusions
/// have parameters not mapped here) the 3-D edges are projected. Without pcurves, or with
/// pcurves moved off their edges (or out of the B-spline box), the same areas and distances.
#[test]
fn loops_from_pcurves_where_they_agree_with_the_edges() {
    for (name, all) in [
        ("block-bore", true),
        ("block-bore-ap242", true),
        ("flange", true),
        ("knob", true),
        ("block-blends", false),
        ("block-bore-inch", false),
        ("shaft", false),
        ("inclined-hole", false),
        ("freeform-holed", false),
    ] {
        let (imp, _) = corpus(name);
        let (from, uses) = (imp.edges_from_pcurves, imp.edge_uses);
        eprintln!("{name}: {from} of {uses} edge uses from their pcurves");
        if all {
            assert_eq!(from, uses, "{name}");
        } else {
            assert!(from > 0 && from < uses, "{name}: {from} of {uses}");
        }
        for strip in [true, false] {
            let text = with_pcurves(&step_text(name), strip);
            let (other, _) = corpus_text(name, &text, &ImportOptions::default());
            assert_eq!(other.edges_from_pcurves, 0, "{name} (stripped {strip})");
            check_text(name, &text, &ImportOptions::default(), false);
        }
    }
    let (imp, _) = corpus("offsets");
    assert_eq!(imp.edges_from_pcurves, 0);
}
