//! The writer: a program rewritten in the machine frame, arcs kept where the pose maps their
//! plane onto itself and linearized within the chordal tolerance elsewhere.

use super::super::{ToolpathError, ToolpathOptions};
use super::interpreter::{linearize, step, State, MAX_CHORDS};
use super::lexer::err;
use super::lexer::parse_line;
use super::moves::{MoveKind, Plane};
use lie::SE3;
use nalgebra::Vector3;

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
    options.validate().map_err(|e| err(0, e.to_string()))?;
    let d = options.decimals;
    let rot = *pose.rotation();
    let mut state = State::new();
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
                    // The arc's plane, unless the block names it already.
                    if !st
                        .modal
                        .iter()
                        .any(|w| [17.0, 18.0, 19.0].contains(&w.value))
                    {
                        w.push(state.plane.code().into());
                    }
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
                    let pts = linearize(&m, options.chord_tolerance).map_err(|least| {
                        err(
                            line,
                            format!(
                                "the arc needs more than {MAX_CHORDS} chords within the chordal tolerance {}: use a tolerance of at least {} (--chord-tol)",
                                surfaces::limits::short(options.chord_tolerance),
                                surfaces::limits::short(least)
                            ),
                        )
                    })?;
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
