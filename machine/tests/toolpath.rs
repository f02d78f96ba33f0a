//! Toolpath transformation: endpoints map by g within the output resolution, linearized arcs stay
//! within the chordal tolerance, round trips, and an error (naming the line) for each unsupported
//! input.

use lie::random::Rng;
use lie::SE3;
use machine::toolpath::cl::transform_cl;
use machine::toolpath::gcode::{moves, transform_gcode, MoveKind};
use machine::toolpath::samples::{BRACKET, TURBINE_BLADE};
use machine::toolpath::ToolpathOptions;
use nalgebra::Vector3;

fn resolution(o: &ToolpathOptions) -> f64 {
    // Each coordinate is rounded to ±½·10^-d; the point to √3 times that.
    0.5 * 10f64.powi(-(o.decimals as i32)) * 3f64.sqrt() * 1.0001
}

fn random_pose(rng: &mut Rng) -> SE3<f64> {
    SE3::from_parts(rng.rotation(), rng.unit_vector() * rng.range(0.0, 400.0))
}

#[test]
fn every_endpoint_maps_by_g_and_arcs_stay_within_the_chordal_tolerance() {
    let mut rng = Rng::new(77);
    let o = ToolpathOptions::default();
    for program in [BRACKET, TURBINE_BLADE] {
        let original = moves(program).unwrap();
        for _ in 0..20 {
            let g = random_pose(&mut rng);
            let out = transform_gcode(program, &g, &o).unwrap();
            let mapped = moves(&out).unwrap();
            // Walk the output: each original endpoint appears, in order; the output moves between
            // two matches are the chords of a linearized arc.
            let mut k = 0;
            for m in &original {
                let target = g.act_point(&m.end);
                let first = k;
                // An incremental move is written as R·Δ, rounded: its delta is within the
                // resolution (the absolute position accumulates the rounding of both ends).
                let close = |t: &machine::toolpath::gcode::Move| {
                    if m.incremental {
                        (t.end - t.start - g.rotation().act(&(m.end - m.start))).norm()
                            <= resolution(&o)
                    } else {
                        (t.end - target).norm() <= resolution(&o)
                    }
                };
                while k < mapped.len() && !close(&mapped[k]) {
                    k += 1;
                }
                assert!(k < mapped.len(), "endpoint of line {} not found", m.line);
                if let MoveKind::Arc { center, normal, .. } = m.kind {
                    let c = g.act_point(&center);
                    let n = g.rotation().act(&normal);
                    let radius =
                        ((m.start - center) - normal * normal.dot(&(m.start - center))).norm();
                    for chord in &mapped[first..=k] {
                        // The chord's midpoint is within the tolerance of the arc's cylinder.
                        let mid = 0.5 * (chord.start + chord.end) - c;
                        let rho = (mid - n * n.dot(&mid)).norm();
                        assert!(
                            radius - rho <= o.chord_tolerance + 2.0 * resolution(&o),
                            "line {}: chord {:.2e} from the arc",
                            m.line,
                            radius - rho
                        );
                    }
                } else {
                    assert_eq!(k, first, "a straight move became several (line {})", m.line);
                }
                k += 1;
            }
        }
    }
}

#[test]
fn arcs_stay_arcs_when_the_plane_normal_maps_to_itself_and_round_trips_return() {
    let mut rng = Rng::new(5);
    let o = ToolpathOptions::default();
    for flip in [false, true] {
        // Rotation about z (XY arcs kept), or a half turn about x (normal reversed: G2 ↔ G3).
        let rot = if flip {
            lie::SO3::exp(&(Vector3::x() * std::f64::consts::PI))
        } else {
            lie::SO3::exp(&(Vector3::z() * rng.range(-3.0, 3.0)))
        };
        let g = SE3::from_parts(rot, Vector3::new(120.0, -35.5, 7.25));
        let out = transform_gcode(BRACKET, &g, &o).unwrap();
        let a = moves(BRACKET).unwrap();
        let b = moves(&out).unwrap();
        assert_eq!(a.len(), b.len(), "no arc was linearized");
        for (m, t) in a.iter().zip(&b) {
            let tol = if m.incremental { 2.0 } else { 1.0 } * resolution(&o);
            assert!(
                (g.act_point(&m.end) - t.end).norm() <= tol,
                "line {}",
                m.line
            );
            if let (MoveKind::Arc { clockwise: c1, .. }, MoveKind::Arc { clockwise: c2, .. }) =
                (m.kind, t.kind)
            {
                assert_eq!(c1 != c2, flip, "line {}", m.line);
            }
        }
        // And back.
        let back = transform_gcode(&out, &g.inverse(), &o).unwrap();
        for (m, t) in a.iter().zip(&moves(&back).unwrap()) {
            let tol = if m.incremental { 4.0 } else { 2.0 } * resolution(&o);
            assert!((m.end - t.end).norm() <= tol, "line {}", m.line);
        }
    }
    // The identity changes no endpoint and parses back to the same moves.
    let same = transform_gcode(TURBINE_BLADE, &SE3::identity(), &o).unwrap();
    for (m, t) in moves(TURBINE_BLADE)
        .unwrap()
        .iter()
        .zip(&moves(&same).unwrap())
    {
        assert!((m.end - t.end).norm() <= resolution(&o));
    }
}

#[test]
fn incremental_moves_rotate_only_and_inches_convert_the_translation() {
    let g = SE3::from_parts(
        lie::SO3::exp(&(Vector3::z() * 0.5)),
        Vector3::new(25.4, 50.8, 0.0),
    );
    let o = ToolpathOptions::default();
    let out = transform_gcode("G20 G90 G0 X1 Y0 Z0\nG91 G1 X1 Y0 Z0\n", &g, &o).unwrap();
    let m = moves(&out).unwrap();
    let r = g.rotation().act(&Vector3::x());
    // Absolute: g in inches; incremental: R·Δ.
    assert!((m[0].end - (r + Vector3::new(1.0, 2.0, 0.0))).norm() < 1e-4);
    assert!((m[1].end - m[0].end - r).norm() < 1e-4);
    assert!(out.contains("G91"));
}

#[test]
fn each_unsupported_input_is_an_error_naming_the_line() {
    let o = ToolpathOptions::default();
    let g = SE3::identity();
    for (program, line, needle) in [
        ("G90\nG1 X1 A30\n", 2, "rotary"),
        ("G1 X1 B2\n", 1, "rotary"),
        ("G0 X0\nG1 X1 P5\n", 2, "not supported"),
        ("G54\n", 1, "G54"),
        ("G1 X1 (open comment\n", 1, "not closed"),
        ("G0 X0 Y0\nG2 X10 Y0 I3 J0\n", 2, "not on the arc"),
        ("G0 X0 Y0\nG2 X10 Y0 R2\n", 2, "radius"),
        ("G1 X1.2.3\n", 1, "number"),
        ("X5 Y5\n", 1, "motion mode"),
        ("G1 X1 I2\n", 1, "G2/G3"),
        ("G0 X0 Y0\nG2 X0 Y0 I1 K1\n", 2, "normal"),
        ("G1 X1 #5\n", 1, "unexpected"),
    ] {
        let e = transform_gcode(program, &g, &o).unwrap_err();
        assert_eq!(e.line, line, "{program:?}: {e}");
        assert!(e.to_string().contains(needle), "{program:?}: {e}");
    }
}

#[test]
fn cl_data_map_points_and_rotate_axes() {
    let g = SE3::from_yaw_pitch_roll(0.3, 0.2, -0.1, Vector3::new(10.0, 20.0, 30.0));
    let o = ToolpathOptions::default();
    let out = transform_cl("# cl\nx,y,z,i,j,k\n1,2,3,0,0,1\n", &g, &o).unwrap();
    let row: Vec<f64> = out
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let p = g.act_point(&Vector3::new(1.0, 2.0, 3.0));
    let a = g.rotation().act(&Vector3::z());
    assert!((Vector3::new(row[0], row[1], row[2]) - p).norm() < 1e-4);
    assert!((Vector3::new(row[3], row[4], row[5]) - a).norm() < 1e-6);
    assert!(transform_cl("x,y\n1,2\n", &g, &o).unwrap_err().line == 1);
    assert!(transform_cl("x,y,z\n1,2,nan\n", &g, &o).unwrap_err().line == 2);
}
