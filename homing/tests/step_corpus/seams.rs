//! Periodic faces without seam edges: the corpus with every seam removed.

use super::reference::*;
use surfaces::step::ImportOptions;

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
