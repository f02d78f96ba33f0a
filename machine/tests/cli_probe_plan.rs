//! `cas probe-plan` on a trimmed face (issue 29, item 1): the plate of
//! `surfaces/tests/step/make_corpus.py` (120 × 80 × 15, a 40 × 30 × 6 pocket, four ⌀8 through
//! holes, a ⌀20 × 10 boss with a ⌀8 × 8 blind bore; OpenCASCADE wrote the STEP file). Its
//! top face carries the pocket's opening, the holes and the boss. Every planned point must lie
//! on the part's surface with material under it, away from the face's edges, and every
//! approach path (start → touch) must lie outside the material: checked with a point-in-solid
//! classifier of the plate's own construction (the boxes and cylinders the script cut and
//! fused), independent of the model the planner reads. The old planner put 10 of 25 points of
//! the top face over the pocket and the boss.

mod common;
use common::{cas, corpus};
use nalgebra::Vector3;

/// The plate's solid: its construction in closed form.
fn inside(p: &Vector3<f64>) -> bool {
    let r_xy = |cx: f64, cy: f64| ((p.x - cx).powi(2) + (p.y - cy).powi(2)).sqrt();
    let in_box = p.x > 0.0 && p.x < 120.0 && p.y > 0.0 && p.y < 80.0 && p.z > 0.0 && p.z < 15.0;
    let in_pocket = p.x > 15.0 && p.x < 55.0 && p.y > 15.0 && p.y < 45.0 && p.z > 9.0;
    let in_hole = [(70.0, 12.0), (70.0, 68.0), (108.0, 12.0), (108.0, 68.0)]
        .iter()
        .any(|&(x, y)| r_xy(x, y) < 4.0);
    let in_boss = r_xy(92.0, 40.0) < 10.0 && p.z >= 15.0 && p.z < 25.0;
    let in_bore = r_xy(92.0, 40.0) < 4.0 && p.z > 17.0;
    ((in_box && !in_pocket && !in_hole) || in_boss) && !in_bore
}

/// The distance of (x, y) on the top face (z = 15) from its edges: the plate's outline, the
/// pocket's rectangle, the holes' and the boss's circles.
fn top_edge_distance(x: f64, y: f64) -> f64 {
    let rect = |x0: f64, x1: f64, y0: f64, y1: f64| {
        // Distance to the rectangle's outline from a point outside or inside.
        let dx = (x0 - x).max(x - x1).max(0.0);
        let dy = (y0 - y).max(y - y1).max(0.0);
        if dx > 0.0 || dy > 0.0 {
            (dx * dx + dy * dy).sqrt()
        } else {
            (x - x0).min(x1 - x).min(y - y0).min(y1 - y)
        }
    };
    let circle =
        |cx: f64, cy: f64, r: f64| (((x - cx).powi(2) + (y - cy).powi(2)).sqrt() - r).abs();
    let mut d = rect(0.0, 120.0, 0.0, 80.0).min(rect(15.0, 55.0, 15.0, 45.0));
    for (cx, cy) in [(70.0, 12.0), (70.0, 68.0), (108.0, 12.0), (108.0, 68.0)] {
        d = d.min(circle(cx, cy, 4.0));
    }
    d.min(circle(92.0, 40.0, 10.0))
}

/// The rows of a plan: (point, normal, start).
fn plan(args: &[&str]) -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let path = corpus("plate");
    let mut all = vec!["probe-plan", "--model", path.as_str()];
    all.extend(args);
    let out = cas(&all);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .take(9)
                .map(|x| x.parse::<f64>().unwrap())
                .collect();
            (
                Vector3::new(v[0], v[1], v[2]),
                Vector3::new(v[3], v[4], v[5]),
                Vector3::new(v[6], v[7], v[8]),
            )
        })
        .collect()
}

/// Every point on the part's surface (material just under it, none just above) and every
/// approach outside the material.
fn check_on_surface_and_clear(face: &str, rows: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)]) {
    for (x, n, start) in rows {
        assert!(
            inside(&(x - n * 1e-4)) && !inside(&(x + n * 1e-4)),
            "{face}: {x:?} is not on the part's surface (normal {n:?})"
        );
        let travel = (start - x).norm();
        assert!(travel > 1e-3, "{face}: no approach at {x:?}");
        assert!(
            ((start - x) / travel - n).norm() < 1e-6,
            "{face}: the approach is along the normal"
        );
        for k in 0..=400 {
            let q = x + (start - x) * (k as f64 / 400.0).max(1e-4 / travel);
            assert!(
                !inside(&q),
                "{face}: the approach from {start:?} to {x:?} passes through material at {q:?}"
            );
        }
    }
}

#[test]
fn a_plan_of_the_plates_top_lies_on_the_trimmed_face_and_approaches_in_the_clear() {
    for (grid, wanted) in [("5x5", 25), ("8x6", 48)] {
        let rows = plan(&["--face", "f213", "--grid", grid]);
        assert_eq!(rows.len(), wanted, "{grid}");
        for (x, _, _) in &rows {
            assert!((x.z - 15.0).abs() < 1e-9, "{x:?}");
            let d = top_edge_distance(x.x, x.y);
            // The default margin: 5 % of the face's size, at most 2.
            assert!(d >= 2.0 - 1e-6, "{grid}: {x:?} is {d} from an edge");
        }
        check_on_surface_and_clear("f213", &rows);
        // Distinct points.
        for (i, a) in rows.iter().enumerate() {
            for b in &rows[i + 1..] {
                assert!((a.0 - b.0).norm() > 1.0, "{grid}: {:?} twice", a.0);
            }
        }
    }
    // A larger margin keeps the points farther from the edges.
    let rows = plan(&["--face", "f213", "--grid", "3x3", "--edge-margin", "6"]);
    assert_eq!(rows.len(), 9);
    for (x, _, _) in &rows {
        assert!(top_edge_distance(x.x, x.y) >= 6.0 - 1e-6, "{x:?}");
    }
}

#[test]
fn plans_inside_the_pocket_the_holes_and_the_blind_bore_start_outside_the_material() {
    // The pocket's floor and a wall, a through hole, the boss's side, the blind bore's wall and
    // floor: starts inside the hole or the bore must stay in its air.
    for face in ["f1074", "f710", "f911", "f965", "f1116", "f1171"] {
        let rows = plan(&["--face", face, "--grid", "4x3"]);
        assert_eq!(rows.len(), 12, "{face}");
        check_on_surface_and_clear(face, &rows);
    }
}

#[test]
fn a_face_too_small_for_the_plan_says_so() {
    // The blind bore's floor is a disc of radius 4: nothing lies 3.9 from its edge.
    let path = corpus("plate");
    let out = cas(&[
        "probe-plan",
        "--model",
        &path,
        "--face",
        "f1171",
        "--grid",
        "5x5",
        "--edge-margin",
        "3.9",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("f1171") && err.contains("room for") && err.contains("--edge-margin"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}
