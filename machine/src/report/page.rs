//! The HTML of the report page.

use super::content::{verdict, Report};
use super::figures::{convergence, data_json, histogram, num, row};
use crate::svg::escape;
use std::fmt::Write as _;

const STYLE: &str = include_str!("report.css");
const SCRIPT: &str = include_str!("viewer.js");

/// The whole page.
pub(super) fn render(r: &Report) -> String {
    let mut s = String::with_capacity(1 << 20);
    let title = escape(&r.title);
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{title}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n"
    );
    let (badge, class) = match verdict(&r.zones, &r.gdt, &r.sizes) {
        Some(true) => ("PASS", "pass"),
        Some(false) => ("FAIL", "fail"),
        None => ("no tolerances", "none"),
    };
    let _ = writeln!(
        s,
        "<header><h1>{title}</h1><span id=\"verdict\" class=\"verdict {class}\">{badge}</span></header>"
    );
    summary(&mut s, r);
    view(&mut s, r);
    s.push_str("<div class=\"columns\">\n");
    pose(&mut s, r);
    reliability(&mut s, r);
    s.push_str("</div>\n");
    faces(&mut s, r);
    gdt(&mut s, r);
    s.push_str("<section><h2>Charts</h2><div class=\"charts\">\n");
    for svg in [convergence(r), histogram(r)].into_iter().flatten() {
        let _ = writeln!(s, "<figure>{svg}</figure>");
    }
    s.push_str("</div></section>\n");
    options(&mut s, r);
    let _ = write!(
        s,
        "<pre id=\"selftest\" hidden></pre>\n<script type=\"application/json\" id=\"report-data\">{}</script>\n<script>\n{SCRIPT}</script>\n</body>\n</html>\n",
        data_json(r)
    );
    s
}

fn summary(s: &mut String, r: &Report) {
    s.push_str("<section><h2>Part and measurement</h2><table class=\"kv\">\n");
    row(s, "model", &r.model);
    row(s, "units", &r.units);
    row(s, "points", &r.points.len().to_string());
    if !r.outliers.is_empty() {
        row(
            s,
            "outliers",
            &format!(
                "{} left out by the robust fit (grey in the map; not in the statistics)",
                r.outliers.len()
            ),
        );
    }
    let measured = {
        let mut f: Vec<usize> = r.points.iter().map(|p| p.face).collect();
        f.sort_unstable();
        f.dedup();
        f.len()
    };
    row(
        s,
        "faces",
        &format!("{} in the model, {measured} measured", r.face_ids.len()),
    );
    match &r.run {
        Some((algorithm, iterations, status)) => {
            row(s, "algorithm", algorithm);
            row(s, "iterations", &iterations.to_string());
            row(s, "status", status);
        }
        None => row(s, "algorithm", "not given (pose read from a file)"),
    }
    s.push_str("</table></section>\n");
}

fn view(s: &mut String, r: &Report) {
    let shown = r.displayed().len();
    let _ = writeln!(
        s,
        "<section><h2>Deviation map</h2>\n<div class=\"controls\"><button data-view=\"iso\">Isometric</button><button data-view=\"top\">Top</button><button data-view=\"front\">Front</button><label class=\"hint\"><input type=\"checkbox\" id=\"hide-occluded\" checked> hide points behind the part ·</label> <span class=\"hint\">drag: rotate · shift-drag or right-drag: pan · wheel: zoom · hover a point for its face and deviation</span></div>\n<div class=\"viewport\"><canvas id=\"view\" width=\"960\" height=\"600\"></canvas><div id=\"tooltip\" hidden></div></div>\n<img id=\"view-print\" class=\"print-only\" alt=\"deviation map\">\n<div class=\"legend\"><canvas id=\"legend\" width=\"960\" height=\"64\"></canvas></div>\n<p class=\"note\">{} of {} points drawn{}{}; faces tessellated from the exact surfaces for display, deviations computed on the exact surfaces. Points behind the part are hidden unless the box is cleared (#hidden=show); the faces' edges are drawn.</p></section>",
        shown,
        r.points.len(),
        if shown < r.points.len() {
            " (display decimated; the table and charts use every point)"
        } else {
            ""
        },
        if r.outliers.is_empty() {
            String::new()
        } else {
            format!(
                ", and {} outliers in grey (left out of the statistics)",
                r.outliers.len()
            )
        }
    );
}

fn pose(s: &mut String, r: &Report) {
    let m = r.pose.to_homogeneous();
    s.push_str("<section><h2>Pose (model → machine)</h2><table class=\"matrix\">\n");
    for i in 0..4 {
        s.push_str("<tr>");
        for j in 0..4 {
            let _ = write!(s, "<td>{:.6}</td>", m[(i, j)]);
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table><table class=\"kv\">\n");
    let (yaw, pitch, roll) = r.pose.rotation().yaw_pitch_roll();
    row(
        s,
        "yaw, pitch, roll (°)",
        &format!(
            "{:.6}, {:.6}, {:.6}",
            yaw.to_degrees(),
            pitch.to_degrees(),
            roll.to_degrees()
        ),
    );
    let t = r.pose.translation();
    row(
        s,
        &format!("translation ({})", r.units),
        &format!("{:.6}, {:.6}, {:.6}", t.x, t.y, t.z),
    );
    s.push_str("</table></section>\n");
}

fn reliability(s: &mut String, r: &Report) {
    s.push_str("<section><h2>Reliability</h2>");
    match &r.reliability {
        Some(rel) => {
            let _ = writeln!(
                s,
                "<table class=\"grid\"><tr><th>bound at {:.1}% confidence</th><th>translation ({})</th><th>rotation (°)</th></tr>",
                rel.confidence * 100.0,
                escape(&r.units)
            );
            for (name, b) in [
                ("covariance region (calibrated)", &rel.covariance.bounds),
                ("F-test (thesis Prop. 3.3.1-3.3.2)", &rel.f_test),
            ] {
                let _ = writeln!(
                    s,
                    "<tr><td>{name}</td><td>{}</td><td>{}</td></tr>",
                    num(b.translation_bound),
                    num(b.rotation_bound.to_degrees())
                );
            }
            let _ = writeln!(
                s,
                "</table><p class=\"note\">{} degrees of freedom{}; random probing error of zero mean only.</p>",
                rel.dof,
                if rel.determined_only {
                    ", determined directions only (symmetric part)"
                } else {
                    ""
                }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "<p class=\"note\">{}</p>",
                escape(r.reliability_note.as_deref().unwrap_or("not computed"))
            );
        }
    }
    s.push_str("</section>\n");
}

fn faces(s: &mut String, r: &Report) {
    let u = escape(&r.units);
    let _ = writeln!(
        s,
        "<section><h2>Faces</h2><table class=\"grid\" id=\"faces\"><tr><th>face</th><th>points</th><th>min ({u})</th><th>max ({u})</th><th>mean ({u})</th><th>RMS ({u})</th><th>5 % ({u})</th><th>median ({u})</th><th>95 % ({u})</th><th>form zone ({u})</th><th>profile zone ({u})</th><th>tolerance ({u})</th><th>result</th></tr>"
    );
    for z in &r.zones {
        let [p5, p50, p95] = r
            .face_ids
            .iter()
            .position(|id| *id == z.id)
            .and_then(|f| r.percentiles(f))
            .map_or(
                ["—".to_string(), "—".to_string(), "—".to_string()],
                |q| q.map(num),
            );
        let (result, class) = match z.within_tolerance {
            Some(true) => ("pass", "pass"),
            Some(false) => ("fail", "fail"),
            None => ("—", "none"),
        };
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{p5}</td><td>{p50}</td><td>{p95}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"{class}\">{result}</td></tr>",
            escape(&z.id),
            z.points,
            num(z.min),
            num(z.max),
            num(z.mean),
            num(z.rms),
            num(z.form_zone),
            num(z.profile_zone),
            z.tolerance.map(num).unwrap_or_else(|| "—".into()),
        );
    }
    s.push_str("</table><p class=\"note\">Finished faces with points; 5 %, median and 95 %: percentiles of the signed deviations (robust to a few stray points, where min and max are not); form zone = max − min, profile zone = 2·max |d| (least-squares pose).</p></section>\n");
}

fn options(s: &mut String, r: &Report) {
    s.push_str("<section><h2>Run</h2><table class=\"kv\">\n");
    row(
        s,
        "software",
        &format!("cas {} (workpiece-localization)", env!("CARGO_PKG_VERSION")),
    );
    for (k, v) in &r.options {
        row(s, k, v);
    }
    s.push_str("</table></section>\n");
}

fn gdt(s: &mut String, r: &Report) {
    sizes(s, r);
    if r.gdt.is_empty() {
        return;
    }
    let u = escape(&r.units);
    let _ = writeln!(
        s,
        "<section><h2>GD&amp;T</h2><table class=\"grid\" id=\"gdt\"><tr><th>control</th><th>characteristic</th><th>value ({u})</th><th>tolerance ({u})</th><th>bonus ({u})</th><th>worst point</th><th>datum shift</th><th>result</th></tr>"
    );
    for c in &r.gdt {
        let shift = c
            .shift
            .map(|v| format!("({}, {}, {})", num(v.x), num(v.y), num(v.z)))
            .unwrap_or_else(|| "—".into());
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>#{} ({})</td><td>{}</td>{}</tr>",
            escape(&c.id),
            escape(c.characteristic),
            num(c.value),
            num(c.tolerance),
            num(c.bonus),
            c.worst.index,
            num(c.worst.deviation),
            shift,
            result_cell(c.pass, c.note.as_deref()),
        );
    }
    s.push_str("</table></section>\n");
}

/// A table's result cell: pass or fail (styled), and why when there is a note.
fn result_cell(pass: bool, note: Option<&str>) -> String {
    let (result, class) = if pass {
        ("pass", "pass")
    } else {
        ("fail", "fail")
    };
    let note = note
        .map(|n| format!(" ({})", escape(n)))
        .unwrap_or_default();
    format!("<td class=\"{class}\">{result}{note}</td>")
}

/// The size checks: limits, the envelopes' sizes, the verdict.
fn sizes(s: &mut String, r: &Report) {
    if r.sizes.is_empty() {
        return;
    }
    let u = escape(&r.units);
    let _ = writeln!(
        s,
        "<section><h2>Sizes</h2><table class=\"grid\" id=\"sizes\"><tr><th>check</th><th>lower ({u})</th><th>upper ({u})</th><th>mating ({u})</th><th>minimum material ({u})</th><th>least squares ({u})</th><th>result</th></tr>"
    );
    for z in &r.sizes {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{}</tr>",
            escape(&z.id),
            num(z.lower),
            num(z.upper),
            num(z.mating),
            num(z.minimum_material),
            num(z.least_squares),
            result_cell(z.pass, z.note.as_deref()),
        );
    }
    s.push_str("</table></section>\n");
}

impl Report {
    /// The page.
    pub fn to_html(&self) -> String {
        render(self)
    }
}
