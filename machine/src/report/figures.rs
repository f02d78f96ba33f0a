//! The pieces of the page: the data island of the 3-D view, the charts (convergence,
//! deviation histogram), numbers and table rows.

use super::content::Report;
use crate::svg::{bar_plot, escape, line_plot, nice_step, Series};
use std::fmt::Write as _;

/// `x` rounded to 10⁻⁴ (display coordinates; 0.1 µm in millimetres).
pub(crate) fn display(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// The data island of the page.
pub(crate) fn data_json(r: &Report) -> String {
    let (lo, hi) = r.deviation_range();
    let shown = r.displayed();
    let mut xyz = Vec::with_capacity(3 * shown.len());
    let mut dev = Vec::with_capacity(shown.len());
    let mut face = Vec::with_capacity(shown.len());
    for &i in &shown {
        let p = &r.points[i];
        xyz.extend(p.position.iter().map(|x| display(*x)));
        dev.push(p.deviation);
        face.push(p.face);
    }
    let meshes: Vec<serde_json::Value> = r
        .meshes
        .iter()
        .map(|m| {
            serde_json::json!({
                "vertices": m.vertices.iter().map(|x| display(*x)).collect::<Vec<_>>(),
                "triangles": m.triangles,
            })
        })
        .collect();
    let edges: Vec<Vec<f64>> = r
        .meshes
        .iter()
        .flat_map(|m| &m.edges)
        .map(|l| l.iter().map(|x| display(*x)).collect())
        .collect();
    // The outliers shown apart: every one up to a sixth of the display budget, then every k-th.
    let step = r
        .outliers
        .len()
        .div_ceil(super::content::DISPLAY_POINTS / 6)
        .max(1);
    let mut oxyz = Vec::new();
    let mut odev = Vec::new();
    let mut oface = Vec::new();
    for p in r.outliers.iter().step_by(step) {
        oxyz.extend(p.position.iter().map(|x| display(*x)));
        odev.push(p.deviation);
        oface.push(p.face);
    }
    let doc = serde_json::json!({
        "units": r.units,
        "faces": r.face_ids,
        "meshes": meshes,
        "edges": edges,
        "points": {"xyz": xyz, "deviation": dev, "face": face, "index": shown},
        "points_total": r.points.len(),
        "outliers": {"xyz": oxyz, "deviation": odev, "face": oface},
        "outliers_total": r.outliers.len(),
        "deviation_min": lo,
        "deviation_max": hi,
        "tolerance": r.tightest_tolerance(),
    });
    let text = serde_json::to_string(&doc).unwrap_or_else(|_| "{}".into());
    // Inside <script>: no "</script>", no "<!--".
    text.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// A number with 4 significant decimals in the report's tables.
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e5 || x.abs() < 1e-4 {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}

/// The histogram bins of every point's deviation: (left edge of the first bin, the round bin
/// width, the counts), about 24 bins.
pub(crate) fn histogram_bins(r: &Report) -> Option<(f64, f64, Vec<usize>)> {
    let (lo, hi) = r.deviation_range();
    if r.points.is_empty() {
        return None;
    }
    let w = nice_step(lo, hi.max(lo + 1e-12), 24);
    let first = (lo / w).floor();
    let bins = (((hi / w).floor() - first) as usize + 1).min(10_000);
    let mut counts = vec![0usize; bins];
    for p in &r.points {
        let b = ((p.deviation / w).floor() - first) as usize;
        counts[b.min(bins - 1)] += 1;
    }
    Some((first * w, w, counts))
}

/// The histogram chart.
pub(crate) fn histogram(r: &Report) -> Option<String> {
    let (edge, w, counts) = histogram_bins(r)?;
    let series = Series {
        label: "points".into(),
        points: counts
            .iter()
            .enumerate()
            .map(|(i, &c)| (edge + (i as f64 + 0.5) * w, c as f64))
            .collect(),
    };
    Some(bar_plot(
        "deviation histogram (every point)",
        &format!("signed deviation ({})", r.units),
        "points",
        &[series],
        w,
    ))
}

/// The convergence chart.
pub(crate) fn convergence(r: &Report) -> Option<String> {
    if r.convergence.iter().all(|(_, h)| h.is_empty()) {
        return None;
    }
    let mut offset = 0.0;
    let series: Vec<Series> = r
        .convergence
        .iter()
        .map(|(label, h)| {
            let pts = h
                .iter()
                .enumerate()
                .map(|(k, e)| (offset + k as f64, e.max(1e-30)))
                .collect();
            offset += h.len() as f64;
            Series::new(label.clone(), pts)
        })
        .collect();
    Some(line_plot(
        "objective per iteration",
        "iteration",
        &format!("Σ d² ({}²)", r.units),
        &series,
        true,
    ))
}

/// Appends a two-column table row with escaped text.
pub(crate) fn row(s: &mut String, name: &str, value: &str) {
    let _ = writeln!(
        s,
        "<tr><th>{}</th><td>{}</td></tr>",
        escape(name),
        escape(value)
    );
}
