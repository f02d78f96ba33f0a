//! Edges rewritten: trimmed curves against their basis, pcurves stripped or displaced.

use super::reference::*;
use surfaces::step::ImportOptions;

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
