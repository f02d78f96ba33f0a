//! G-code: parsing, the moves a program makes, and its transformation to the machine frame.

use super::{ToolpathError, ToolpathOptions};
use lie::SE3;
use nalgebra::Vector3;
use std::f64::consts::{PI, TAU};

/// The kind of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MoveKind {
    /// G0.
    Rapid,
    /// G1.
    Linear,
    /// G2 (clockwise, `clockwise` true) or G3 about `center` in the plane with unit `normal`.
    Arc {
        /// G2.
        clockwise: bool,
        /// The center (absolute program coordinates).
        center: Vector3<f64>,
        /// The plane's normal: +Z (G17), +Y (G18) or +X (G19).
        normal: Vector3<f64>,
    },
}

/// One move of a program, with absolute endpoints in program coordinates and units.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Move {
    /// 1-based line number.
    pub line: usize,
    /// The kind.
    pub kind: MoveKind,
    /// The start point.
    pub start: Vector3<f64>,
    /// The end point.
    pub end: Vector3<f64>,
    /// Whether the program gave it incrementally (G91).
    pub incremental: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Plane {
    Xy,
    Zx,
    Yz,
}

impl Plane {
    /// (e1, e2, n), right-handed: the in-plane axes and the normal.
    fn frame(&self) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        match self {
            Plane::Xy => (Vector3::x(), Vector3::y(), Vector3::z()),
            Plane::Zx => (Vector3::z(), Vector3::x(), Vector3::y()),
            Plane::Yz => (Vector3::y(), Vector3::z(), Vector3::x()),
        }
    }
    fn code(&self) -> &'static str {
        match self {
            Plane::Xy => "G17",
            Plane::Zx => "G18",
            Plane::Yz => "G19",
        }
    }
}

/// One word: a letter and its value as written.
#[derive(Debug, Clone, PartialEq)]
struct Word {
    letter: char,
    value: f64,
    text: String,
}

/// A parsed line.
#[derive(Debug, Clone, PartialEq)]
struct Block {
    words: Vec<Word>,
    comment: String,
    passthrough: bool,
}

fn err(line: usize, message: impl Into<String>) -> ToolpathError {
    ToolpathError {
        line,
        message: message.into(),
    }
}

fn parse_line(raw: &str, line: usize) -> Result<Block, ToolpathError> {
    let t = raw.trim();
    if t.is_empty() || t == "%" || t.starts_with('%') {
        return Ok(Block {
            words: Vec::new(),
            comment: t.to_string(),
            passthrough: true,
        });
    }
    let mut code = String::new();
    let mut comment = String::new();
    let mut chars = t.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '(' => {
                let mut inner = String::new();
                let mut closed = false;
                for d in chars.by_ref() {
                    if d == ')' {
                        closed = true;
                        break;
                    }
                    inner.push(d);
                }
                if !closed {
                    return Err(err(line, "a '(' comment is not closed"));
                }
                comment.push_str(&format!("({inner})"));
            }
            ';' => {
                let rest: String = chars.by_ref().collect();
                comment.push_str(&format!(";{rest}"));
            }
            _ => code.push(c),
        }
    }
    let mut words = Vec::new();
    let bytes: Vec<char> = code.chars().filter(|c| !c.is_whitespace()).collect();
    let mut i = 0;
    while i < bytes.len() {
        let letter = bytes[i].to_ascii_uppercase();
        if !letter.is_ascii_alphabetic() {
            return Err(err(
                line,
                format!("unexpected '{}': a word is a letter and a number", bytes[i]),
            ));
        }
        i += 1;
        let start = i;
        while i < bytes.len()
            && (bytes[i].is_ascii_digit() || bytes[i] == '.' || bytes[i] == '-' || bytes[i] == '+')
        {
            i += 1;
        }
        let text: String = bytes[start..i].iter().collect();
        let value: f64 = text.parse().map_err(|_| {
            err(
                line,
                format!("word '{letter}' has no valid number ('{text}')"),
            )
        })?;
        if !value.is_finite() {
            return Err(err(
                line,
                format!("word '{letter}{text}' is not a finite number"),
            ));
        }
        if matches!(letter, 'X' | 'Y' | 'Z' | 'I' | 'J' | 'K' | 'R') {
            crate::io::check_coordinate(value)
                .map_err(|m| err(line, format!("word '{letter}{text}': {m}")))?;
        }
        match letter {
            'A' | 'B' | 'C' => {
                return Err(err(line, format!("rotary axis word '{letter}{text}': only 3-axis programs (X, Y, Z) can be transformed")))
            }
            'N' | 'G' | 'M' | 'X' | 'Y' | 'Z' | 'I' | 'J' | 'K' | 'R' | 'F' | 'S' | 'T' => {}
            other => return Err(err(line, format!("word '{other}{text}' is not supported (supported: N G M X Y Z I J K R F S T)"))),
        }
        if letter == 'G'
            && ![0.0, 1.0, 2.0, 3.0, 17.0, 18.0, 19.0, 20.0, 21.0, 90.0, 91.0].contains(&value)
        {
            return Err(err(
                line,
                format!(
                    "G{text} is not supported (supported: G0 G1 G2 G3 G17 G18 G19 G20 G21 G90 G91)"
                ),
            ));
        }
        words.push(Word {
            letter,
            value,
            text,
        });
    }
    Ok(Block {
        words,
        comment,
        passthrough: false,
    })
}

/// The interpreter state.
#[derive(Debug, Clone)]
struct State {
    absolute: bool,
    inches: bool,
    plane: Plane,
    motion: Option<u8>,
    position: Vector3<f64>,
}

/// What a block does: its move (if any) and its non-geometric words.
struct Step {
    mv: Option<Move>,
    other: Vec<Word>,
    modal: Vec<Word>,
}

fn step(state: &mut State, b: &Block, line: usize) -> Result<Step, ToolpathError> {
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

fn in_plane(v: Vector3<f64>, n: Vector3<f64>) -> Vector3<f64> {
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
    let mut state = State {
        absolute: true,
        inches: false,
        plane: Plane::Xy,
        motion: None,
        position: Vector3::zeros(),
    };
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
/// start excluded (program coordinates), at most [`MAX_CHORDS`] of them (beyond that the
/// tolerance is below the rounding of the radius: the chords are as close as f64 allows).
pub fn linearize(m: &Move, tolerance: f64) -> Vec<Vector3<f64>> {
    let MoveKind::Arc {
        clockwise,
        center,
        normal,
    } = m.kind
    else {
        return vec![m.end];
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
    let n = if n.is_finite() {
        (n as usize).clamp(1, MAX_CHORDS)
    } else {
        MAX_CHORDS
    };
    let a0 = (m.start - center)
        .dot(&e2)
        .atan2((m.start - center).dot(&e1));
    let (h0, h1) = (
        normal.dot(&(m.start - center)),
        normal.dot(&(m.end - center)),
    );
    (1..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            if i == n {
                return m.end;
            }
            let a = a0 + sweep * t;
            center + (e1 * a.cos() + e2 * a.sin()) * rs + normal * (h0 + (h1 - h0) * t)
        })
        .collect()
}

fn fmt(x: f64, d: usize) -> String {
    let s = format!("{:.d$}", x);
    if s.starts_with("-") && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// The program in the machine frame for the pose g (model → machine; translation in mm, converted
/// for G20 programs).
pub fn transform_gcode(
    text: &str,
    pose: &SE3<f64>,
    options: &ToolpathOptions,
) -> Result<String, ToolpathError> {
    if !(options.chord_tolerance > 0.0 && options.chord_tolerance.is_finite()) {
        return Err(err(0, "the chordal tolerance must be a positive number"));
    }
    let d = options.decimals.min(12);
    let rot = *pose.rotation();
    let mut state = State {
        absolute: true,
        inches: false,
        plane: Plane::Xy,
        motion: None,
        position: Vector3::zeros(),
    };
    let mut out = String::new();
    let map = |p: &Vector3<f64>, inches: bool| -> Vector3<f64> {
        let t = pose.translation() / if inches { 25.4 } else { 1.0 };
        rot.act(p) + t
    };
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let b = parse_line(raw, line)?;
        if b.passthrough {
            out.push_str(raw.trim());
            out.push('\n');
            continue;
        }
        let st = step(&mut state, &b, line)?;
        let number: Vec<String> = b
            .words
            .iter()
            .filter(|w| w.letter == 'N')
            .map(|w| format!("N{}", w.text))
            .collect();
        let modal: Vec<String> = st.modal.iter().map(|w| format!("G{}", w.text)).collect();
        let rest: Vec<String> = st
            .other
            .iter()
            .filter(|w| w.letter != 'N')
            .map(|w| format!("{}{}", w.letter, w.text))
            .collect();
        let mut head: Vec<String> = number;
        head.extend(modal);
        let comment = if b.comment.is_empty() {
            String::new()
        } else {
            format!(" {}", b.comment)
        };
        let Some(m) = st.mv else {
            // A block without a move: modal codes, F S T M, motion words.
            let motion: Vec<String> = b
                .words
                .iter()
                .filter(|w| w.letter == 'G' && w.value <= 3.0)
                .map(|w| format!("G{}", w.text))
                .collect();
            head.extend(motion);
            head.extend(rest);
            let l = head.join(" ") + &comment;
            out.push_str(l.trim());
            out.push('\n');
            continue;
        };
        let abs = state.absolute;
        let xyz = |p: Vector3<f64>| format!("X{} Y{} Z{}", fmt(p.x, d), fmt(p.y, d), fmt(p.z, d));
        let target = |from: Vector3<f64>, to: Vector3<f64>| -> Vector3<f64> {
            if abs {
                map(&to, state.inches)
            } else {
                rot.act(&(to - from))
            }
        };
        match m.kind {
            MoveKind::Rapid | MoveKind::Linear => {
                let g = if m.kind == MoveKind::Rapid {
                    "G0"
                } else {
                    "G1"
                };
                let mut w = head.clone();
                w.push(g.into());
                w.push(xyz(target(m.start, m.end)));
                w.extend(rest);
                out.push_str(&w.join(" "));
                out.push_str(&comment);
                out.push('\n');
            }
            MoveKind::Arc {
                clockwise,
                center,
                normal,
            } => {
                let n2 = rot.act(&normal);
                let keep = (n2 - normal).norm() < 1e-9 || (n2 + normal).norm() < 1e-9;
                if keep {
                    let same = (n2 - normal).norm() < 1e-9;
                    let cw = if same { clockwise } else { !clockwise };
                    let off = rot.act(&(center - m.start));
                    let (i, j, kk) = (off.x, off.y, off.z);
                    let mut w = head.clone();
                    w.push(state.plane.code().into());
                    w.push(if cw { "G2".into() } else { "G3".into() });
                    w.push(xyz(target(m.start, m.end)));
                    let ijk = match state.plane {
                        Plane::Xy => format!("I{} J{}", fmt(i, d), fmt(j, d)),
                        Plane::Zx => format!("I{} K{}", fmt(i, d), fmt(kk, d)),
                        Plane::Yz => format!("J{} K{}", fmt(j, d), fmt(kk, d)),
                    };
                    w.push(ijk);
                    w.extend(rest);
                    out.push_str(&w.join(" "));
                    out.push_str(&comment);
                    out.push('\n');
                } else {
                    let pts = linearize(&m, options.chord_tolerance);
                    let mut prev = m.start;
                    for (idx, p) in pts.iter().enumerate() {
                        let mut w = if idx == 0 { head.clone() } else { Vec::new() };
                        w.push("G1".into());
                        w.push(xyz(target(prev, *p)));
                        if idx == 0 {
                            w.extend(rest.iter().cloned());
                        }
                        out.push_str(&w.join(" "));
                        if idx == 0 {
                            out.push_str(&format!(" (arc of line {line} linearized){comment}"));
                        }
                        out.push('\n');
                        prev = *p;
                    }
                }
            }
        }
    }
    Ok(out)
}
