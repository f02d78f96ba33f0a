//! Analytic surfaces rewritten as sweeps (both ways round, bare or trimmed, as ellipses):
//! the same faces, areas and distances.

use super::reference::*;
use homing::HomeSurface;
use nalgebra::Vector3;
use surfaces::step::{import, parse, ImportOptions};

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
