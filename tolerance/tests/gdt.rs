//! GD&T evaluation against constructions with closed-form answers: a plate with a known warp
//! (flatness), a hole offset by known amounts from datums A, B, C (position, with and without
//! the MMC bonus), a tilted face (perpendicularity), a profile with a known bump, runout; the
//! material-side minmax datum plane against a brute-force search, the constrained least-squares
//! datums against a direct solve; datum shift that rescues a part and one it cannot; and the
//! bad specifications.

use lie::random::Rng;
use localize::Measurement;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;
use surfaces::Model;
use tolerance::gdt::{
    evaluate, Characteristic, ControlSpec, DatumMethod, DatumSpec, Modifier, Size, SizeSpec, Spec,
    Zone,
};

/// A plate 100 × 60 × 10: A the bottom (z = 0), B the side x = 0, C the side y = 0, the top
/// z = 10, hole H1 (⌀8 at (30, 20)) and hole H2 (⌀10 at (70, 40)), both through.
fn plate() -> Model {
    let plane = |id: &str, o: [f64; 3], n: [f64; 3], x: [f64; 3], u: [f64; 2], v: [f64; 2]| serde_json::json!({"id": id, "surface": {"type": "plane", "origin": o, "normal": n, "x_axis": x}, "trim": {"u": u, "v": v}});
    let hole = |id: &str, c: [f64; 2], r: f64| serde_json::json!({"id": id, "reversed": true, "surface": {"type": "cylinder", "origin": [c[0], c[1], 0.0], "axis": [0.0, 0.0, 1.0], "x_axis": [1.0, 0.0, 0.0], "radius": r}, "trim": {"u": [0.0, TAU], "v": [0.0, 10.0]}});
    let j = serde_json::json!({"name": "plate", "units": "mm", "faces": [
        plane("A", [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [-60.0, 0.0]),
        plane("B", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 60.0], [-10.0, 0.0]),
        plane("C", [0.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 10.0]),
        plane("top", [0.0, 0.0, 10.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 60.0]),
        hole("H1", [30.0, 20.0], 4.0),
        hole("H2", [70.0, 40.0], 5.0),
    ]});
    Model::from_json_str(&j.to_string()).unwrap()
}

/// Points on the nominal datum planes A, B, C (grids).
fn datum_points() -> Vec<Measurement> {
    let mut m = Vec::new();
    for i in 0..6 {
        for j in 0..4 {
            let (x, y) = (5.0 + 18.0 * i as f64, 5.0 + 16.0 * j as f64);
            m.push(Measurement::new(Vector3::new(x, y, 0.0), "A"));
        }
    }
    for i in 0..4 {
        for j in 0..3 {
            m.push(Measurement::new(
                Vector3::new(0.0, 5.0 + 16.0 * i as f64, 2.0 + 3.0 * j as f64),
                "B",
            ));
            m.push(Measurement::new(
                Vector3::new(5.0 + 30.0 * i as f64, 0.0, 2.0 + 3.0 * j as f64),
                "C",
            ));
        }
    }
    m
}

/// Points on a hole of radius r centred at (cx, cy), at 3 heights × 12 angles.
fn hole_points(face: &str, cx: f64, cy: f64, r: f64) -> Vec<Measurement> {
    let mut m = Vec::new();
    for h in [1.0, 5.0, 9.0] {
        for k in 0..12 {
            let t = TAU * k as f64 / 12.0 + 0.1;
            m.push(Measurement::new(
                Vector3::new(cx + r * t.cos(), cy + r * t.sin(), h),
                face,
            ));
        }
    }
    m
}

fn abc() -> std::collections::BTreeMap<String, DatumSpec> {
    [("A", "A"), ("B", "B"), ("C", "C")]
        .iter()
        .map(|(l, f)| (l.to_string(), DatumSpec::new(&[f], DatumMethod::Minmax)))
        .collect()
}

/// The part placed anywhere on the machine: every point moved by one rigid motion.
fn placed(m: &[Measurement]) -> Vec<Measurement> {
    let g = lie::SE3::from_yaw_pitch_roll(0.7, -0.2, 0.3, Vector3::new(310.0, -120.0, 45.0));
    m.iter()
        .map(|p| Measurement::new(g.act_point(&p.point), p.face.clone()))
        .collect()
}

/// The result, once every control's fit is checked to have converged (these cases have known
/// values: a fit that reached them says so).
fn certified(r: tolerance::gdt::GdtResult) -> tolerance::gdt::GdtResult {
    for c in &r.controls {
        assert!(
            c.status.is_converged(),
            "control {}: {}",
            c.id,
            c.status.reason()
        );
    }
    r
}

#[test]
fn flatness_of_a_plate_with_a_known_warp() {
    // z = 10 + c (x − 50)²: a cylindrical warp whose minimum zone is the 0.012 between its
    // crest line and its edges.
    let c = 0.012 / 2500.0;
    let mut m = datum_points();
    for i in 0..11 {
        for j in 0..5 {
            let (x, y) = (10.0 * i as f64, 5.0 + 12.5 * j as f64);
            m.push(Measurement::new(
                Vector3::new(x, y, 10.0 + c * (x - 50.0).powi(2)),
                "top",
            ));
        }
    }
    let spec = Spec::new(
        Default::default(),
        vec![ControlSpec::new(
            "flat",
            Characteristic::Flatness,
            &["top"],
            0.01,
        )],
    );
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    let f = &r.controls[0];
    assert!((f.value - 0.012).abs() < 1e-9, "{}", f.value);
    assert!(!f.pass);
}

#[test]
fn position_of_an_offset_hole_with_and_without_the_mmc_bonus() {
    // H1 probed on a true cylinder of radius 4.03 (⌀8.06) centred 0.03, −0.04 off its true
    // position: the derived axis is 0.05 away, the position zone ⌀0.1.
    let mut m = datum_points();
    m.extend(hole_points("H1", 30.03, 19.96, 4.03));
    let rfs = ControlSpec::new("pos", Characteristic::Position, &["H1"], 0.08)
        .with_datums(&["A", "B", "C"]);
    let size = Size::new(8.0, 0.1, 0.0);
    let mmc = rfs.clone().with_modifier(Modifier::Mmc, size);
    let lmc = rfs.clone().with_modifier(Modifier::Lmc, size);
    let spec = Spec::new(abc(), vec![rfs, mmc, lmc]);
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    for c in &r.controls {
        assert!((c.value - 0.1).abs() < 1e-9, "{}: {}", c.id, c.value);
        assert!((c.size.unwrap() - 8.06).abs() < 1e-9);
    }
    // RFS: 0.1 > 0.08 fails. MMC: bonus 8.06 − 8.0 = 0.06, 0.1 ≤ 0.14 passes. LMC: bonus
    // 8.1 − 8.06 = 0.04, 0.1 ≤ 0.12 passes.
    assert!(!r.controls[0].pass && r.controls[0].bonus == 0.0);
    assert!((r.controls[1].bonus - 0.06).abs() < 1e-9 && r.controls[1].pass);
    assert!((r.controls[2].bonus - 0.04).abs() < 1e-9 && r.controls[2].pass);
    // The frame: A fixed 3 motions, B 2, C 1; nothing is free.
    let fixed: Vec<usize> = r.datums.iter().map(|d| d.fixed.len()).collect();
    assert_eq!(fixed, vec![3, 2, 1]);
    assert!(r.free.is_empty());
}

#[test]
fn perpendicularity_of_a_tilted_face() {
    // B tilted by α about y: x = z tan α over z ∈ [2, 8]: the zone of two planes ⟂ A holding
    // it is 6 tan α wide (the rotation about A's normal that A leaves free does not help).
    let alpha: f64 = 0.002;
    let mut m: Vec<Measurement> = datum_points()
        .into_iter()
        .filter(|p| p.face != "B")
        .collect();
    for i in 0..5 {
        for j in 0..3 {
            let z = 2.0 + 3.0 * j as f64;
            m.push(Measurement::new(
                Vector3::new(z * alpha.tan(), 5.0 + 12.0 * i as f64, z),
                "B",
            ));
        }
    }
    let mut datums = abc();
    datums.retain(|l, _| l == "A");
    let spec = Spec::new(
        datums,
        vec![
            ControlSpec::new("perp", Characteristic::Perpendicularity, &["B"], 0.02)
                .with_datums(&["A"]),
        ],
    );
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    let want = 6.0 * alpha.tan();
    assert!(
        (r.controls[0].value - want).abs() < 1e-9,
        "{} vs {want}",
        r.controls[0].value
    );
    assert!(r.controls[0].pass);
}

#[test]
fn profile_with_a_known_bump() {
    // The top exactly at z = 10 but one point 0.006 high: profile to A, B, C is 2 × 0.006;
    // with the zone disposed 0.008 outside / 0.002 inside the points fit, at 0.0075 scaled.
    let mut m = datum_points();
    for i in 0..6 {
        for j in 0..4 {
            let bump = if (i, j) == (2, 1) { 0.006 } else { 0.0 };
            m.push(Measurement::new(
                Vector3::new(8.0 + 16.0 * i as f64, 6.0 + 15.0 * j as f64, 10.0 + bump),
                "top",
            ));
        }
    }
    let bilateral = ControlSpec::new("prof", Characteristic::Profile, &["top"], 0.01)
        .with_datums(&["A", "B", "C"]);
    let disposed = bilateral.clone().with_zone(Zone::new(0.008));
    let r = evaluate(
        &plate(),
        &placed(&m),
        &Spec::new(abc(), vec![bilateral, disposed]),
    )
    .unwrap();
    assert!(
        (r.controls[0].value - 0.012).abs() < 1e-9,
        "{}",
        r.controls[0].value
    );
    assert!(!r.controls[0].pass);
    assert!((r.controls[0].worst.deviation - 0.006).abs() < 1e-9);
    assert_eq!(m[r.controls[0].worst.index].face, "top");
    assert!(
        (r.controls[1].value - 0.0075).abs() < 1e-9,
        "{}",
        r.controls[1].value
    );
    assert!(r.controls[1].pass);
}

#[test]
fn axial_runout_of_a_tilted_face_about_a_datum_bore() {
    // Datum D: the bore H2 (axis z through (70, 40)). The top face tilted by β about x,
    // z = 10 + (y − 40) tan β (+0.004 on the inner ring), probed on circles of radius 8 and 12
    // about the axis: circular
    // runout is the largest spread of z on one circle, total runout the spread of all.
    let beta: f64 = 0.0005;
    let mut m = datum_points();
    m.extend(hole_points("H2", 70.0, 40.0, 5.0));
    let mut z_of = Vec::new();
    for rho in [8.0, 12.0] {
        let mut zs = Vec::new();
        for k in 0..12 {
            let t = 0.1 + TAU * k as f64 / 12.0;
            let (x, y) = (70.0 + rho * t.cos(), 40.0 + rho * t.sin());
            // The inner ring stands 0.004 proud: total runout then exceeds circular.
            let z = 10.0 + (y - 40.0) * beta.tan() + if rho == 8.0 { 0.004 } else { 0.0 };
            zs.push(z);
            m.push(Measurement::new(Vector3::new(x, y, z), "top"));
        }
        z_of.push(zs);
    }
    let spread = |z: &[f64]| {
        z.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - z.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let circular = z_of.iter().map(|z| spread(z)).fold(0.0, f64::max);
    let total = spread(&z_of.concat());
    let mut datums = std::collections::BTreeMap::new();
    datums.insert("D".to_string(), DatumSpec::new(&["H2"], DatumMethod::Ls));
    let spec = Spec::new(
        datums,
        vec![
            ControlSpec::new("circ", Characteristic::CircularRunout, &["top"], 0.01)
                .with_datums(&["D"]),
            ControlSpec::new("total", Characteristic::TotalRunout, &["top"], 0.01)
                .with_datums(&["D"]),
        ],
    );
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    assert!(
        (r.controls[0].value - circular).abs() < 1e-9,
        "{} vs {circular}",
        r.controls[0].value
    );
    assert!(
        (r.controls[1].value - total).abs() < 1e-9,
        "{} vs {total}",
        r.controls[1].value
    );
    assert!(total > circular);
}

/// The material-side minmax plane by brute force: every candidate normal of a support plane
/// configuration (facets through 3 points, either side, and edge–edge pairs), the plane on the
/// material side, the largest gap minimized.
fn brute_force_minmax(points: &[Vector3<f64>], outward: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let n = points.len();
    let mut cands = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                cands.push((points[j] - points[i]).cross(&(points[k] - points[i])));
            }
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            for k in 0..n {
                for l in k + 1..n {
                    cands.push((points[j] - points[i]).cross(&(points[l] - points[k])));
                }
            }
        }
    }
    let mut best = (Vector3::zeros(), f64::INFINITY);
    for c in cands {
        if c.norm() < 1e-12 {
            continue;
        }
        let mut u = c.normalize();
        if u.dot(outward) < 0.0 {
            u = -u;
        }
        if u.dot(outward) < 0.9 {
            continue;
        }
        let h: Vec<f64> = points.iter().map(|p| u.dot(p)).collect();
        let hi = h.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = h.iter().copied().fold(f64::INFINITY, f64::min);
        if hi - lo < best.1 {
            best = (u, hi - lo);
        }
    }
    best
}

#[test]
fn minmax_datum_plane_equals_the_brute_force_support_plane() {
    let model = plate();
    let mut rng = Rng::new(11);
    for trial in 0..20 {
        let mut m = Vec::new();
        for _ in 0..12 {
            let (x, y) = (rng.range(5.0, 95.0), rng.range(5.0, 55.0));
            m.push(Measurement::new(
                Vector3::new(x, y, rng.range(-0.01, 0.01)),
                "A",
            ));
        }
        let pts: Vec<Vector3<f64>> = m.iter().map(|p| p.point).collect();
        // Flatness of A by the datum's own method needs the frame only through A.
        let mut datums = std::collections::BTreeMap::new();
        datums.insert("A".to_string(), DatumSpec::new(&["A"], DatumMethod::Minmax));
        let spec = Spec::new(
            datums,
            vec![ControlSpec::new("pA", Characteristic::Profile, &["A"], 1.0).with_datums(&["A"])],
        );
        let r = certified(evaluate(&model, &m, &spec).unwrap());
        // In the datum frame the simulated plane is A's nominal: z = 0, outward −z, every
        // point at or above it (inside the material), the largest gap the brute-force width.
        let (n, w) = brute_force_minmax(&pts, &Vector3::new(0.0, 0.0, -1.0));
        let g = r.transform;
        let normal = g.rotation().matrix() * Vector3::new(0.0, 0.0, -1.0);
        assert!(
            normal.cross(&n).norm() < 1e-9,
            "trial {trial}: normal {normal} vs {n}"
        );
        let q: Vec<f64> = pts.iter().map(|p| g.inverse_act_point(p).z).collect();
        let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            lo.abs() < 1e-9,
            "trial {trial}: the datum plane touches the material at {lo}"
        );
        assert!(
            (hi - w).abs() < 1e-9,
            "trial {trial}: gap {hi} vs brute force {w}"
        );
    }
}

#[test]
fn least_squares_datums_equal_a_direct_solve() {
    // A primary (least squares) and B secondary (least squares, ⟂ A) on noisy points: the
    // frame's A is the plane of the smallest singular vector of the centred points; B's normal
    // the least-squares line normal of B's points projected into A's plane.
    let model = plate();
    let mut rng = Rng::new(5);
    let mut m = Vec::new();
    for _ in 0..30 {
        let (x, y) = (rng.range(5.0, 95.0), rng.range(5.0, 55.0));
        m.push(Measurement::new(
            Vector3::new(x, y, 0.002 * x / 100.0 + rng.normal() * 0.003),
            "A",
        ));
    }
    for _ in 0..20 {
        let (y, z) = (rng.range(5.0, 55.0), rng.range(1.0, 9.0));
        m.push(Measurement::new(
            Vector3::new(0.001 * y / 60.0 + rng.normal() * 0.003, y, z),
            "B",
        ));
    }
    let mut datums = std::collections::BTreeMap::new();
    datums.insert("A".to_string(), DatumSpec::new(&["A"], DatumMethod::Ls));
    datums.insert("B".to_string(), DatumSpec::new(&["B"], DatumMethod::Ls));
    let spec = Spec::new(
        datums,
        vec![ControlSpec::new("pB", Characteristic::Profile, &["B"], 1.0).with_datums(&["A", "B"])],
    );
    let r = certified(evaluate(&model, &m, &spec).unwrap());
    let pa: Vec<Vector3<f64>> = m
        .iter()
        .filter(|p| p.face == "A")
        .map(|p| p.point)
        .collect();
    let pb: Vec<Vector3<f64>> = m
        .iter()
        .filter(|p| p.face == "B")
        .map(|p| p.point)
        .collect();
    let centred = |p: &[Vector3<f64>]| {
        let c = p.iter().sum::<Vector3<f64>>() / p.len() as f64;
        let mut s = Matrix3::zeros();
        for x in p {
            s += (x - c) * (x - c).transpose();
        }
        (c, s)
    };
    let (ca, sa) = centred(&pa);
    let ea = sa.symmetric_eigen();
    let k = ea.eigenvalues.imin();
    let mut na: Vector3<f64> = ea.eigenvectors.column(k).into();
    if na.z > 0.0 {
        na = -na;
    }
    let g = r.transform;
    let a_frame = g.rotation().matrix() * Vector3::new(0.0, 0.0, -1.0);
    assert!(
        a_frame.cross(&na).norm() < 1e-10,
        "A normal {a_frame} vs {na}"
    );
    // A's offset: the plane through the centroid.
    assert!((g.inverse_act_point(&ca).z).abs() < 1e-10);
    // B: project into A's plane, least-squares line.
    let proj: Vec<Vector3<f64>> = pb.iter().map(|p| p - na * na.dot(p)).collect();
    let (cb, sb) = centred(&proj);
    let mut sb2 = sb;
    // Remove the A-normal direction (zero variance) before taking the smallest in-plane one.
    sb2 += na * na.transpose() * 1e9;
    let eb = sb2.symmetric_eigen();
    let mut nb: Vector3<f64> = eb.eigenvectors.column(eb.eigenvalues.imin()).into();
    if nb.x > 0.0 {
        nb = -nb;
    }
    let b_frame = g.rotation().matrix() * Vector3::new(-1.0, 0.0, 0.0);
    assert!(
        b_frame.cross(&nb).norm() < 1e-9,
        "B normal {b_frame} vs {nb}"
    );
    assert!((g.inverse_act_point(&cb).x).abs() < 1e-9);
}

/// The least position value ⌀ 2|(offset, 0) − τ| over shifts τ on a grid of `step` (±0.2)
/// that H2's points admit (`admits` of each point's distance from the shifted axis at
/// (70, 40)).
fn brute_force_shift(
    h2: &[Measurement],
    offset: f64,
    admits: impl Fn(f64) -> bool,
    step: f64,
) -> f64 {
    let mut brute = f64::INFINITY;
    for i in -400..=400 {
        for j in -400..=400 {
            let (tx, ty) = (i as f64 * step, j as f64 * step);
            let ok = h2.iter().all(|p| {
                admits(((p.point.x - tx - 70.0).powi(2) + (p.point.y - ty - 40.0).powi(2)).sqrt())
            });
            if ok {
                brute = brute.min(2.0 * ((offset - tx).powi(2) + ty.powi(2)).sqrt());
            }
        }
    }
    brute
}

#[test]
fn datum_shift_rescues_one_part_and_not_another() {
    // Datums A (bottom), B = H2 at MMB (⌀10 + 0.2/−0: MMB 10; H2 made ⌀10.2, so the pin
    // simulator may shift 0.1), C (side y = 0). H1 is 0.06 off in x: ⌀0.12 without shift,
    // 0 with the shift (0.06, 0) — passes ⌀0.05. Made 0.3 off, no admissible shift reaches:
    // the best is found by a brute-force grid over the shifts (the 12-point hole admits a
    // little more than 0.1 between its points, so about ⌀0.4 is left).
    for (offset, pass) in [(0.06, true), (0.3, false)] {
        let mut m = datum_points();
        let h2 = hole_points("H2", 70.0, 40.0, 5.1);
        m.extend(h2.clone());
        m.extend(hole_points("H1", 30.0 + offset, 20.0, 4.0));
        let mut datums = abc();
        datums.insert(
            "B".to_string(),
            DatumSpec::new(&["H2"], DatumMethod::Minmax).with_size(Size::new(10.0, 0.2, 0.0)),
        );
        let spec = Spec::new(
            datums,
            vec![
                ControlSpec::new("pos", Characteristic::Position, &["H1"], 0.05)
                    .with_datums(&["A", "B|mmb", "C"]),
                ControlSpec::new("rmb", Characteristic::Position, &["H1"], 0.05)
                    .with_datums(&["A", "B", "C"]),
            ],
        );
        let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
        let (c, plain) = (&r.controls[0], &r.controls[1]);
        assert!((plain.value - 2.0 * offset).abs() < 1e-9, "{}", plain.value);
        assert!(!plain.pass && plain.shift.is_none());
        assert_eq!(c.pass, pass, "offset {offset}: {c:?}");
        assert!((c.unshifted_value.unwrap() - 2.0 * offset).abs() < 1e-9);
        assert_eq!(c.bonus, 0.0, "the shift is not a bonus");
        // Brute force: τ on a 0.0005 grid, admissible when every H2 point stays ≥ 5 from the
        // shifted axis; the value 2|(offset, 0) − τ|.
        let step = 0.0005;
        let brute = brute_force_shift(&h2, offset, |r| r >= 5.0, step);
        assert!(
            c.value <= brute + 1e-9 && c.value >= brute - 4.0 * step,
            "offset {offset}: {} vs brute force {brute}",
            c.value
        );
        let s = c.shift.unwrap();
        assert!(
            s.z.abs() < 1e-9,
            "the shift lies across the datum axis: {s}"
        );
        if pass {
            assert!(
                c.value < 1e-9 && (s - Vector3::new(offset, 0.0, 0.0)).norm() < 1e-6,
                "{s}"
            );
        } else {
            assert!(c.value > 0.39, "{}", c.value);
        }
    }
}

#[test]
fn datum_shift_at_lmb_rescues_one_part_and_not_another() {
    // B = H2 at LMB (⌀10 + 0.2/−0: a hole's LMB is its largest size, 10.2); H2 made ⌀10.0, so
    // its surface may shift 0.1 inside the LMB boundary. H1 0.06 off in x: ⌀0.12 without the
    // shift, 0 with (0.06, 0). Made 0.3 off, the best admissible shift is found by a
    // brute-force grid (H2's points stay within 5.1 of the shifted axis).
    for (offset, pass) in [(0.06, true), (0.3, false)] {
        let mut m = datum_points();
        let h2 = hole_points("H2", 70.0, 40.0, 5.0);
        m.extend(h2.clone());
        m.extend(hole_points("H1", 30.0 + offset, 20.0, 4.0));
        let mut datums = abc();
        datums.insert(
            "B".to_string(),
            DatumSpec::new(&["H2"], DatumMethod::Minmax).with_size(Size::new(10.0, 0.2, 0.0)),
        );
        let spec = Spec::new(
            datums,
            vec![
                ControlSpec::new("pos", Characteristic::Position, &["H1"], 0.05)
                    .with_datums(&["A", "B|lmb", "C"]),
            ],
        );
        let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
        let c = &r.controls[0];
        assert_eq!(c.pass, pass, "offset {offset}: {c:?}");
        assert!((c.unshifted_value.unwrap() - 2.0 * offset).abs() < 1e-9);
        let step = 0.0005;
        let brute = brute_force_shift(&h2, offset, |r| r <= 5.1, step);
        assert!(
            c.value <= brute + 1e-9 && c.value >= brute - 4.0 * step,
            "offset {offset}: {} vs brute force {brute}",
            c.value
        );
        if pass {
            assert!(c.value < 1e-9, "{}", c.value);
        } else {
            // Within 0.1 (a little more toward the gaps between the 12 points): about ⌀0.4.
            assert!(c.value > 0.39 && c.value < 0.41, "{}", c.value);
        }
    }
}

#[test]
fn bad_specifications_say_what_is_wrong() {
    let model = plate();
    let mut m = datum_points();
    m.extend(hole_points("H1", 30.0, 20.0, 4.0));
    let run = |spec: Spec| evaluate(&model, &m, &spec).unwrap_err().to_string();
    let mut unknown = abc();
    unknown.insert("D".into(), DatumSpec::new(&["f999"], DatumMethod::Ls));
    assert!(run(Spec::new(unknown, vec![])).contains("face \"f999\" is not in the model"));
    // A specification without controls evaluates nothing: an error, not an empty pass.
    let e = run(Spec::new(abc(), vec![]));
    assert!(e.contains("has no controls"), "{e}");
    // Inverted or negative size limits are not limits of a diameter.
    for size in [
        Size::new(8.0, -0.1, 0.0),
        Size::new(-8.0, 0.1, 0.0),
        Size::new(8.0, 0.0, 9.0),
    ] {
        let e = run(Spec::new(
            abc(),
            vec![
                ControlSpec::new("p", Characteristic::Position, &["H1"], 0.1)
                    .with_datums(&["A", "B", "C"])
                    .with_modifier(Modifier::Mmc, size),
            ],
        ));
        assert!(e.contains("are not limits of a diameter"), "{e}");
    }
    // Position to A alone: the translations along A are free.
    let e = run(Spec::new(
        abc(),
        vec![ControlSpec::new("p", Characteristic::Position, &["H1"], 0.1).with_datums(&["A"])],
    ));
    assert!(e.contains("leave free the translation along"), "{e}");
    // B parallel to A: the top face as a secondary datum.
    let mut par = abc();
    par.insert("T".into(), DatumSpec::new(&["A"], DatumMethod::Ls));
    m.extend(
        (0..5).map(|i| Measurement::new(Vector3::new(10.0 + 10.0 * i as f64, 30.0, 10.0), "top")),
    );
    par.insert("U".into(), DatumSpec::new(&["top"], DatumMethod::Ls));
    let e = evaluate(
        &model,
        &m,
        &Spec::new(
            par,
            vec![
                ControlSpec::new("p", Characteristic::Profile, &["top"], 0.1)
                    .with_datums(&["T", "U"]),
            ],
        ),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("parallel to the primary"), "{e}");
    // MMC on a plane.
    let e = evaluate(
        &model,
        &m,
        &Spec::new(
            abc(),
            vec![
                ControlSpec::new("f", Characteristic::Profile, &["top"], 0.1)
                    .with_datums(&["A", "B", "C"])
                    .with_modifier(Modifier::Mmc, Size::new(10.0, 0.1, 0.1)),
            ],
        ),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("feature of size"), "{e}");
}

#[test]
fn l1_datum_plane_equals_the_best_plane_through_three_points() {
    // A least-absolute-deviation plane passes through 3 of the points (a vertex of its LP):
    // brute force over every triple.
    let model = plate();
    let mut rng = Rng::new(23);
    for trial in 0..10 {
        let m: Vec<Measurement> = (0..11)
            .map(|_| {
                let (x, y) = (rng.range(5.0, 95.0), rng.range(5.0, 55.0));
                Measurement::new(
                    Vector3::new(x, y, 0.001 * x / 100.0 + rng.range(-0.01, 0.01)),
                    "A",
                )
            })
            .collect();
        let pts: Vec<Vector3<f64>> = m.iter().map(|p| p.point).collect();
        let mut best = (f64::INFINITY, Vector3::zeros());
        for i in 0..pts.len() {
            for j in i + 1..pts.len() {
                for k in j + 1..pts.len() {
                    let n = (pts[j] - pts[i]).cross(&(pts[k] - pts[i]));
                    if n.norm() < 1e-12 || n.normalize().z.abs() < 0.9 {
                        continue;
                    }
                    let n = n.normalize();
                    let sum: f64 = pts.iter().map(|p| n.dot(&(p - pts[i])).abs()).sum();
                    if sum < best.0 {
                        best = (sum, if n.z > 0.0 { -n } else { n });
                    }
                }
            }
        }
        let mut datums = std::collections::BTreeMap::new();
        datums.insert("A".to_string(), DatumSpec::new(&["A"], DatumMethod::L1));
        let spec = Spec::new(
            datums,
            vec![ControlSpec::new("pA", Characteristic::Profile, &["A"], 1.0).with_datums(&["A"])],
        );
        let r = certified(evaluate(&model, &m, &spec).unwrap());
        let g = r.transform;
        let normal = g.rotation().matrix() * Vector3::new(0.0, 0.0, -1.0);
        assert!(
            normal.cross(&best.1).norm() < 1e-8,
            "trial {trial}: {normal} vs {}",
            best.1
        );
        let sum: f64 = pts.iter().map(|p| g.inverse_act_point(p).z.abs()).sum();
        assert!(
            (sum - best.0).abs() < 1e-8,
            "trial {trial}: Σ|d| {sum} vs {}",
            best.0
        );
    }
}

#[test]
fn circularity_and_cylindricity_of_an_elliptic_bore() {
    // H1 probed as an elliptic cylinder, semi-axes 4.003 and 3.998 (at 12 angles that include
    // both axes, 3 heights): the minimum zone of each section and of the whole is a − b.
    let (a, b) = (4.003, 3.998);
    let mut m = datum_points();
    for h in [1.0, 5.0, 9.0] {
        for k in 0..12 {
            let t = TAU * k as f64 / 12.0;
            m.push(Measurement::new(
                Vector3::new(30.0 + a * t.cos(), 20.0 + b * t.sin(), h),
                "H1",
            ));
        }
    }
    let spec = Spec::new(
        Default::default(),
        vec![
            ControlSpec::new("circ", Characteristic::Circularity, &["H1"], 0.004),
            ControlSpec::new("cyl", Characteristic::Cylindricity, &["H1"], 0.006),
        ],
    );
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    for c in &r.controls {
        assert!((c.value - (a - b)).abs() < 1e-9, "{}: {}", c.id, c.value);
    }
    assert!(!r.controls[0].pass && r.controls[1].pass);
}

#[test]
fn parallelism_of_the_top_to_a() {
    // The top rising 0.01 over x ∈ [5, 95], with a 0.002 dip at its low end: two planes
    // parallel to A (their orientation fixed by A alone) hold it 0.012 apart.
    let mut m = datum_points();
    for i in 0..6 {
        for j in 0..3 {
            let x = 5.0 + 18.0 * i as f64;
            let dip = if (i, j) == (0, 1) { -0.002 } else { 0.0 };
            m.push(Measurement::new(
                Vector3::new(
                    x,
                    10.0 + 20.0 * j as f64,
                    10.0 + 0.01 * (x - 5.0) / 90.0 + dip,
                ),
                "top",
            ));
        }
    }
    let mut datums = abc();
    datums.retain(|l, _| l == "A");
    let spec = Spec::new(
        datums,
        vec![
            ControlSpec::new("par", Characteristic::Parallelism, &["top"], 0.01)
                .with_datums(&["A"]),
        ],
    );
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    let zs: Vec<f64> = m
        .iter()
        .filter(|p| p.face == "top")
        .map(|p| p.point.z)
        .collect();
    let want = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - zs.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        (r.controls[0].value - want).abs() < 1e-9,
        "{} vs {want}",
        r.controls[0].value
    );
    assert!(!r.controls[0].pass);
}

/// Points on a three-lobed section r(θ) = r₀ + ε cos 3θ about (cx, cy), 3 heights × 36 angles:
/// by its threefold symmetry the largest inscribed cylinder is r₀ − ε and the smallest
/// circumscribed r₀ + ε, both on the axis through (cx, cy).
fn lobed_points(face: &str, cx: f64, cy: f64, r0: f64, eps: f64) -> Vec<Measurement> {
    let mut m = Vec::new();
    for h in [1.0, 5.0, 9.0] {
        for k in 0..36 {
            let t = TAU * k as f64 / 36.0;
            let r = r0 + eps * (3.0 * t).cos();
            m.push(Measurement::new(
                Vector3::new(cx + r * t.cos(), cy + r * t.sin(), h),
                face,
            ));
        }
    }
    m
}

#[test]
fn the_lmc_bonus_comes_from_the_minimum_material_envelope() {
    // Issue 29, item 9. H2 (⌀10 +0.1/−0.1) probed on a three-lobed hole r = 5 + 0.02 cos 3θ,
    // its axis 0.1 off the true position along x: position 0.2. The mating envelope (largest
    // inscribed) is ⌀9.96, the minimum material envelope (smallest circumscribed, the hole seen
    // from the material) ⌀10.04. ASME Y14.5: the LMC bonus is LMC − 10.04 = 10.1 − 10.04 =
    // 0.06, and 0.2 > 0.1 + 0.06 fails; from the mating size it would be 0.14 and pass. The MMC
    // bonus stays with the mating size: 9.96 − 9.9 = 0.06.
    let mut m = datum_points();
    m.extend(lobed_points("H2", 70.1, 40.0, 5.0, 0.02));
    let size = Size::new(10.0, 0.1, 0.1);
    let base = ControlSpec::new("pos", Characteristic::Position, &["H2"], 0.1)
        .with_datums(&["A", "B", "C"]);
    let lmc = base.clone().with_modifier(Modifier::Lmc, size);
    let mmc = base.clone().with_modifier(Modifier::Mmc, size);
    let spec = Spec::new(abc(), vec![lmc, mmc]);
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    let (l, mm) = (&r.controls[0], &r.controls[1]);
    assert!((l.value - 0.2).abs() < 1e-7, "{}", l.value);
    assert!((l.size.unwrap() - 10.04).abs() < 1e-7, "{:?}", l.size);
    assert!((l.bonus - 0.06).abs() < 1e-7, "{}", l.bonus);
    assert!(!l.pass, "0.2 exceeds 0.1 + 0.06");
    assert!((mm.size.unwrap() - 9.96).abs() < 1e-7, "{:?}", mm.size);
    assert!((mm.bonus - 0.06).abs() < 1e-7 && !mm.pass);
}

#[test]
fn a_control_or_datum_on_two_features_is_refused() {
    // Two holes under one position, the bottom and the top under one flatness, two
    // holes as one datum: each named, as two features, instead of a value for one feature
    // standing for both (the first face's axis stood for the pair: 2·√(40² + 20²)).
    let mut m = datum_points();
    m.extend(hole_points("H1", 30.0, 20.0, 4.0));
    m.extend(hole_points("H2", 70.0, 40.0, 5.0));
    for i in 0..4 {
        m.push(Measurement::new(
            Vector3::new(10.0 + 20.0 * i as f64, 30.0, 10.0),
            "top",
        ));
    }
    let m = placed(&m);
    let cases = [
        (
            Spec::new(
                abc(),
                vec![
                    ControlSpec::new("pos", Characteristic::Position, &["H1", "H2"], 0.1)
                        .with_datums(&["A", "B", "C"]),
                ],
            ),
            "control pos (position): faces H1 and H2 are two features",
        ),
        (
            Spec::new(
                Default::default(),
                vec![ControlSpec::new(
                    "flat",
                    Characteristic::Flatness,
                    &["A", "top"],
                    0.1,
                )],
            ),
            "control flat (flatness): faces A and top are two features",
        ),
        (
            Spec::new(
                [(
                    "D".to_string(),
                    DatumSpec::new(&["H1", "H2"], DatumMethod::Ls),
                )]
                .into_iter()
                .collect(),
                vec![
                    ControlSpec::new("run", Characteristic::TotalRunout, &["top"], 0.1)
                        .with_datums(&["D"]),
                ],
            ),
            "datum D: faces H1 and H2 are two features",
        ),
    ];
    for (spec, want) in cases {
        let e = evaluate(&plate(), &m, &spec).unwrap_err().to_string();
        assert!(e.starts_with(want), "{e}");
    }
    // A profile spans features: the bottom and the top in one zone, 0 on the nominal.
    let spec = Spec::new(
        abc(),
        vec![
            ControlSpec::new("prof", Characteristic::Profile, &["A", "top"], 0.1)
                .with_datums(&["A", "B", "C"]),
        ],
    );
    let r = evaluate(&plate(), &m, &spec).unwrap();
    assert!(r.controls[0].value.abs() < 1e-9);
}

#[test]
fn size_checks_read_the_envelopes_against_the_limits() {
    // H1 (⌀8 drawn, 8 +0.1/−0) probed on true cylinders of ⌀8.06, ⌀8.12 and ⌀7.98: every
    // envelope is the probed diameter, so the first passes, the second passes its least
    // material limit 8.1 and the third its maximum material limit 8.
    for (d, pass) in [(8.06, true), (8.12, false), (7.98, false)] {
        let mut m = datum_points();
        m.extend(hole_points("H1", 30.0, 20.0, d / 2.0));
        let spec = Spec::default().with_sizes(vec![SizeSpec::new(
            "d1",
            &["H1"],
            Size::new(8.0, 0.1, 0.0),
        )]);
        let r = evaluate(&plate(), &placed(&m), &spec).unwrap();
        let z = &r.sizes[0];
        for v in [z.mating, z.minimum_material, z.least_squares] {
            assert!((v - d).abs() < 1e-7, "{d}: {z:?}");
        }
        assert_eq!((z.lower, z.upper), (8.0, 8.1));
        assert_eq!(z.pass, pass, "{d}: {z:?}");
    }
}

#[test]
fn position_of_a_ball_in_a_spherical_zone() {
    // A ball ⌀10 on the plate, its centre at (50, 30, 15), probed on a true sphere of radius
    // 5.02 whose centre is (0.03, −0.02, 0.06) off: the mating (smallest circumscribed) sphere
    // is that sphere, its centre 0.07 away, the spherical zone S⌀0.14. Under MMC (⌀10 +0.1/−0,
    // MMC 10.1 for a ball) the bonus is 10.1 − 10.04 = 0.06.
    let mut j: serde_json::Value = serde_json::from_str(&plate().to_json_string()).unwrap();
    j["faces"].as_array_mut().unwrap().push(serde_json::json!(
        {"id": "ball", "surface": {"type": "sphere", "center": [50.0, 30.0, 15.0], "radius": 5.0}}
    ));
    let model = Model::from_json_str(&j.to_string()).unwrap();
    let mut m = datum_points();
    let (c, r) = (Vector3::new(50.03, 29.98, 15.06), 5.02);
    for i in 0..5 {
        for k in 0..10 {
            let lat = -0.6 + 0.3 * i as f64;
            let lon = TAU * k as f64 / 10.0 + 0.2 * i as f64;
            let u = Vector3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin());
            m.push(Measurement::new(c + u * r, "ball"));
        }
    }
    let rfs = ControlSpec::new("pos", Characteristic::Position, &["ball"], 0.1)
        .with_datums(&["A", "B", "C"]);
    let mmc = rfs
        .clone()
        .with_modifier(Modifier::Mmc, Size::new(10.0, 0.1, 0.0));
    let spec = Spec::new(abc(), vec![rfs, mmc]);
    let r = certified(evaluate(&model, &placed(&m), &spec).unwrap());
    for c in &r.controls {
        assert!((c.value - 0.14).abs() < 1e-9, "{}: {}", c.id, c.value);
        assert!((c.size.unwrap() - 10.04).abs() < 1e-9, "{:?}", c.size);
    }
    assert!(!r.controls[0].pass && r.controls[0].bonus == 0.0);
    assert!((r.controls[1].bonus - 0.06).abs() < 1e-9 && r.controls[1].pass);
}

/// A drawing's position zone must fit its feature: S⌀ about a ball's centre is evaluated, S⌀
/// on a hole is listed as not evaluated with why (and ⌀ on a ball likewise).
#[cfg(feature = "step")]
#[test]
fn a_drawings_position_zone_must_fit_its_feature() {
    use surfaces::step::pmi::{PmiDatum, PmiTolerance};
    let mut j: serde_json::Value = serde_json::from_str(&plate().to_json_string()).unwrap();
    j["faces"].as_array_mut().unwrap().push(serde_json::json!(
        {"id": "ball", "surface": {"type": "sphere", "center": [50.0, 30.0, 15.0], "radius": 5.0}}
    ));
    let model = Model::from_json_str(&j.to_string()).unwrap();
    let datums = ["A", "B", "C"]
        .iter()
        .map(|l| PmiDatum::new(l, vec![l.to_string()], 0))
        .collect();
    let pos = |id: &str, face: &str, zone: &str| {
        PmiTolerance::new(
            id,
            "position",
            0.1,
            vec!["A".into(), "B".into(), "C".into()],
            vec![face.into()],
            "POSITION_TOLERANCE",
            0,
        )
        .with_zone(zone)
    };
    let pmi = surfaces::step::Pmi::new(
        datums,
        vec![
            pos("ball-s", "ball", "spherical_diameter"),
            pos("hole-s", "H1", "spherical_diameter"),
            pos("ball-d", "ball", "diameter"),
            pos("hole-d", "H1", "diameter"),
        ],
        Vec::new(),
    );
    let (spec, skipped) = Spec::from_pmi(&pmi, &model);
    let ids: Vec<&str> = spec.controls.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids, ["ball-s", "hole-d"]);
    let why: Vec<(&str, &str)> = skipped
        .iter()
        .map(|n| (n.id.as_str(), n.reason.as_str()))
        .collect();
    assert_eq!(why.len(), 2, "{why:?}");
    assert!(why[0].0 == "hole-s" && why[0].1.contains("spherical zone is about a sphere"));
    assert!(why[1].0 == "ball-d" && why[1].1.contains("cylindrical zone is about a hole"));
}

#[test]
fn position_to_a_plane_and_one_hole_turns_about_the_hole() {
    // Datums A (the bottom) and B = H2 (⌀10 at (70, 40)) leave the rotation about H2's axis
    // free: H1's zone may turn about it (ASME Y14.5: the datums do not locate the zone in that
    // freedom). H1 (true position (30, 20), 44.72 from H2) probed 0.03, −0.04 off: only the
    // change of its distance from H2's axis counts, ⌀ 2·| |c − e| − R |, where without the
    // free rotation (C fixing it) the zone is ⌀ 2·|d| = 0.1.
    let (e, t): (Vector3<f64>, Vector3<f64>) =
        (Vector3::new(70.0, 40.0, 0.0), Vector3::new(30.0, 20.0, 0.0));
    let d = Vector3::new(0.03, -0.04, 0.0);
    let c = t + d;
    let expected: f64 = 2.0 * ((c - e).norm() - (t - e).norm()).abs();
    let mut m = datum_points();
    m.extend(hole_points("H2", 70.0, 40.0, 5.0));
    m.extend(hole_points("H1", c.x, c.y, 4.0));
    let mut datums = abc();
    datums.insert(
        "E".to_string(),
        DatumSpec::new(&["H2"], DatumMethod::Minmax),
    );
    let spec = Spec::new(
        datums,
        vec![
            ControlSpec::new("free", Characteristic::Position, &["H1"], 0.05)
                .with_datums(&["A", "E"]),
            ControlSpec::new("fixed", Characteristic::Position, &["H1"], 0.05)
                .with_datums(&["A", "E", "C"]),
        ],
    );
    let r = certified(evaluate(&plate(), &placed(&m), &spec).unwrap());
    assert!(expected < 0.1 && expected > 0.0, "{expected}");
    assert!(
        (r.controls[0].value - expected).abs() < 1e-9,
        "{} vs {expected}",
        r.controls[0].value
    );
    assert!(r.controls[0].pass);
    // With C the rotation is fixed: H1 is 0.05 from its true position (the frame's origin set
    // by E's axis and C).
    assert!(
        (r.controls[1].value - 0.1).abs() < 1e-9,
        "{}",
        r.controls[1].value
    );
    assert!(!r.controls[1].pass);
    // A pattern split per feature (`pat/1`, `pat/2`, as the drawing's reader names them) would
    // turn as one: refused, naming the control and why, rather than turned feature by feature.
    let mut datums = abc();
    datums.insert(
        "E".to_string(),
        DatumSpec::new(&["H2"], DatumMethod::Minmax),
    );
    let pattern = Spec::new(
        datums,
        ["pat/1", "pat/2"]
            .iter()
            .map(|id| {
                ControlSpec::new(id, Characteristic::Position, &["H1"], 0.05)
                    .with_datums(&["A", "E"])
            })
            .collect(),
    );
    let e = evaluate(&plate(), &placed(&m), &pattern)
        .unwrap_err()
        .to_string();
    assert!(e.contains("pat/1") && e.contains("pattern pat"), "{e}");
}

#[test]
fn coaxiality_of_a_counterbore_to_its_hole() {
    // A counterbore ⌀16 coaxial with H2 (⌀10 at (70, 40)), probed on a true cylinder whose
    // axis is (0.02, 0.01) off: coaxiality to datum E = H2 is ⌀ 2·|d| = 0.0447…; H1, off E's
    // axis, is refused (position is the control for it).
    let mut j: serde_json::Value = serde_json::from_str(&plate().to_json_string()).unwrap();
    j["faces"].as_array_mut().unwrap().push(serde_json::json!(
        {"id": "cb", "reversed": true, "surface": {"type": "cylinder", "origin": [70.0, 40.0, 0.0], "axis": [0.0, 0.0, 1.0], "x_axis": [1.0, 0.0, 0.0], "radius": 8.0}, "trim": {"u": [0.0, TAU], "v": [6.0, 10.0]}}
    ));
    let model = Model::from_json_str(&j.to_string()).unwrap();
    let d = Vector3::new(0.02, 0.01, 0.0);
    let mut m = datum_points();
    m.extend(hole_points("H2", 70.0, 40.0, 5.0));
    m.extend(hole_points("H1", 30.0, 20.0, 4.0));
    for h in [6.5, 8.0, 9.5] {
        for k in 0..12 {
            let t = TAU * k as f64 / 12.0 + 0.3;
            let p = Vector3::new(70.0 + 8.0 * t.cos(), 40.0 + 8.0 * t.sin(), h) + d;
            m.push(Measurement::new(p, "cb"));
        }
    }
    let mut datums = abc();
    datums.insert(
        "E".to_string(),
        DatumSpec::new(&["H2"], DatumMethod::Minmax),
    );
    let coax = |id: &str, face: &str| {
        ControlSpec::new(id, Characteristic::Coaxiality, &[face], 0.05).with_datums(&["E"])
    };
    let spec = Spec::new(datums.clone(), vec![coax("coax", "cb")]);
    let r = certified(evaluate(&model, &placed(&m), &spec).unwrap());
    let c = &r.controls[0];
    assert_eq!(c.characteristic, "coaxiality");
    assert!((c.value - 2.0 * d.norm()).abs() < 1e-9, "{}", c.value);
    assert!(c.pass);
    let off = Spec::new(datums, vec![coax("off", "H1")]);
    let e = evaluate(&model, &placed(&m), &off).unwrap_err().to_string();
    assert!(e.contains("not coaxial"), "{e}");
}
