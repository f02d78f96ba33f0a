//! The interpreter: the modal state of a program (units, distance mode, plane, motion) and the
//! moves it makes, arcs included.

use super::lexer::err;
use super::lexer::{parse_line, Block, Word};
use super::moves::{Move, MoveKind, Plane};
use crate::toolpath::ToolpathError;
use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// The interpreter state.
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub(crate) absolute: bool,
    pub(crate) inches: bool,
    pub(crate) plane: Plane,
    pub(crate) motion: Option<u8>,
    pub(crate) position: Vector3<f64>,
}

impl State {
    /// The state at the start of a program: absolute millimetres in the XY plane at the origin.
    pub(crate) fn new() -> Self {
        Self {
            absolute: true,
            inches: false,
            plane: Plane::Xy,
            motion: None,
            position: Vector3::zeros(),
        }
    }
}

/// What a block does: its move (if any) and its non-geometric words.
pub(crate) struct Step {
    pub(crate) mv: Option<Move>,
    pub(crate) other: Vec<Word>,
    pub(crate) modal: Vec<Word>,
}

pub(crate) fn step(state: &mut State, b: &Block, line: usize) -> Result<Step, ToolpathError> {
    let mut axes: [Option<f64>; 3] = [None; 3];
    let mut ijk: [Option<f64>; 3] = [None; 3];
    let mut r: Option<f64> = None;
    let mut other = Vec::new();
    let mut modal = Vec::new();
    let mut motion_given = false;
    for w in &b.words {
        match w.letter {
            'G' => match w.value as u32 {
                0..=3 => {
                    state.motion = Some(w.value as u8);
                    motion_given = true;
                }
                17 => state.plane = Plane::Xy,
                18 => state.plane = Plane::Zx,
                19 => state.plane = Plane::Yz,
                20 => {
                    state.inches = true;
                    modal.push(w.clone())
                }
                21 => {
                    state.inches = false;
                    modal.push(w.clone())
                }
                90 => {
                    state.absolute = true;
                    modal.push(w.clone())
                }
                91 => {
                    state.absolute = false;
                    modal.push(w.clone())
                }
                _ => {}
            },
            'X' => axes[0] = Some(w.value),
            'Y' => axes[1] = Some(w.value),
            'Z' => axes[2] = Some(w.value),
            'I' => ijk[0] = Some(w.value),
            'J' => ijk[1] = Some(w.value),
            'K' => ijk[2] = Some(w.value),
            'R' => r = Some(w.value),
            _ => other.push(w.clone()),
        }
    }
    let plane_word = b
        .words
        .iter()
        .find(|w| w.letter == 'G' && [17.0, 18.0, 19.0].contains(&w.value));
    if let Some(w) = plane_word {
        modal.push(w.clone());
    }
    let has_axes = axes.iter().any(|a| a.is_some());
    let has_arc_words = ijk.iter().any(|a| a.is_some()) || r.is_some();
    if !has_axes && !has_arc_words {
        if motion_given && state.motion.is_some() {
            // A bare motion word changes the modal state only.
        }
        return Ok(Step {
            mv: None,
            other,
            modal,
        });
    }
    let Some(motion) = state.motion else {
        return Err(err(
            line,
            "a move without a motion mode: give G0, G1, G2 or G3 first",
        ));
    };
    let start = state.position;
    let mut end = start;
    for k in 0..3 {
        if let Some(v) = axes[k] {
            end[k] = if state.absolute { v } else { start[k] + v };
        }
    }
    let kind = match motion {
        0 | 1 if has_arc_words => {
            return Err(err(
                line,
                "I, J, K or R on a G0/G1 move: they belong to G2/G3 arcs",
            ))
        }
        0 => MoveKind::Rapid,
        1 => MoveKind::Linear,
        _ => {
            let (e1, e2, n) = state.plane.frame();
            let clockwise = motion == 2;
            let center = if let Some(radius) = r {
                if ijk.iter().any(|a| a.is_some()) {
                    return Err(err(line, "an arc with both R and I/J/K: give one form"));
                }
                arc_center_from_radius(start, end, radius, clockwise, (e1, e2, n)).ok_or_else(
                    || {
                        err(
                            line,
                            format!("arc radius R{radius} is smaller than half the chord"),
                        )
                    },
                )?
            } else {
                let off = Vector3::new(
                    ijk[0].unwrap_or(0.0),
                    ijk[1].unwrap_or(0.0),
                    ijk[2].unwrap_or(0.0),
                );
                if off.dot(&n).abs() > 1e-12 {
                    return Err(err(
                        line,
                        format!(
                            "arc center offset along the plane normal: use {} for this arc's plane",
                            state.plane.code()
                        ),
                    ));
                }
                start + off
            };
            let (rs, re) = (
                in_plane(start - center, n).norm(),
                in_plane(end - center, n).norm(),
            );
            if rs <= 0.0 || (rs - re).abs() > 1e-3 * rs.max(1.0) {
                return Err(err(
                    line,
                    format!("arc end is not on the arc's circle (radii {rs:.4} and {re:.4})"),
                ));
            }
            MoveKind::Arc {
                clockwise,
                center,
                normal: n,
            }
        }
    };
    state.position = end;
    Ok(Step {
        mv: Some(Move {
            line,
            kind,
            start,
            end,
            incremental: !state.absolute,
        }),
        other,
        modal,
    })
}

pub(crate) fn in_plane(v: Vector3<f64>, n: Vector3<f64>) -> Vector3<f64> {
    v - n * n.dot(&v)
}

/// The center of an R-form arc: R > 0 the shorter arc (≤ 180°), R < 0 the longer one.
fn arc_center_from_radius(
    s: Vector3<f64>,
    e: Vector3<f64>,
    radius: f64,
    clockwise: bool,
    (e1, e2, n): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
) -> Option<Vector3<f64>> {
    let chord = in_plane(e - s, n);
    let d = chord.norm();
    let r = radius.abs();
    if d <= 0.0 || r < 0.5 * d * (1.0 - 1e-9) {
        return None;
    }
    let h = (r * r - 0.25 * d * d).max(0.0).sqrt();
    let mid = s + chord * 0.5;
    let perp = n.cross(&(chord / d));
    for c in [mid + perp * h, mid - perp * h] {
        let sweep = sweep_angle(s, e, c, clockwise, (e1, e2, n));
        if (radius > 0.0) == (sweep.abs() <= PI + 1e-12) {
            return Some(c);
        }
    }
    None
}

/// The signed sweep from s to e about c: positive counterclockwise about n, in (0, 2π] for G3
/// and [−2π, 0) for G2 (a full circle when s = e).
fn sweep_angle(
    s: Vector3<f64>,
    e: Vector3<f64>,
    c: Vector3<f64>,
    clockwise: bool,
    (e1, e2, _n): (Vector3<f64>, Vector3<f64>, Vector3<f64>),
) -> f64 {
    let a = |p: Vector3<f64>| (p - c).dot(&e2).atan2((p - c).dot(&e1));
    let mut d = a(e) - a(s);
    if clockwise {
        while d >= -1e-12 {
            d -= TAU;
        }
        while d < -TAU - 1e-12 {
            d += TAU;
        }
    } else {
        while d <= 1e-12 {
            d += TAU;
        }
        while d > TAU + 1e-12 {
            d -= TAU;
        }
    }
    d
}

/// The moves of a program (absolute program coordinates).
pub fn moves(text: &str) -> Result<Vec<Move>, ToolpathError> {
    let mut state = State::new();
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let b = parse_line(raw, k + 1)?;
        if b.passthrough {
            continue;
        }
        if let Some(m) = step(&mut state, &b, k + 1)?.mv {
            out.push(m);
        }
    }
    Ok(out)
}

/// The most chords an arc is linearized into.
pub const MAX_CHORDS: usize = 1_000_000;

/// Points along an arc move at most `tolerance` from the arc (chordal deviation), end included,
/// start excluded (program coordinates). An arc that needs more than [`MAX_CHORDS`] chords for
/// the tolerance is refused: `Err` holds the smallest tolerance that [`MAX_CHORDS`] chords meet.
pub fn linearize(m: &Move, tolerance: f64) -> Result<Vec<Vector3<f64>>, f64> {
    let MoveKind::Arc {
        clockwise,
        center,
        normal,
    } = m.kind
    else {
        return Ok(vec![m.end]);
    };
    let (e1, e2) = match normal {
        n if n == Vector3::z() => (Vector3::x(), Vector3::y()),
        n if n == Vector3::y() => (Vector3::z(), Vector3::x()),
        _ => (Vector3::y(), Vector3::z()),
    };
    let frame = (e1, e2, normal);
    let sweep = sweep_angle(m.start, m.end, center, clockwise, frame);
    let rs = in_plane(m.start - center, normal).norm();
    let max_step = if tolerance >= rs {
        PI / 2.0
    } else {
        2.0 * (1.0 - tolerance / rs).acos()
    };
    let n = (sweep.abs() / max_step).ceil();
    if !(n <= MAX_CHORDS as f64) {
        // The tolerance at which MAX_CHORDS chords suffice: each spans sweep / MAX_CHORDS.
        let step = sweep.abs() / MAX_CHORDS as f64;
        return Err(rs * (1.0 - (0.5 * step).cos()) * (1.0 + 1e-9));
    }
    let n = (n as usize).max(1);
    let a0 = (m.start - center)
        .dot(&e2)
        .atan2((m.start - center).dot(&e1));
    let (h0, h1) = (
        normal.dot(&(m.start - center)),
        normal.dot(&(m.end - center)),
    );
    Ok((1..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            if i == n {
                return m.end;
            }
            let a = a0 + sweep * t;
            center + (e1 * a.cos() + e2 * a.sin()) * rs + normal * (h0 + (h1 - h0) * t)
        })
        .collect())
}
