//! A minimal SVG plot writer for reports and studies (no plotting dependency): line plots and
//! scatter plots with a linear x axis and a linear or log10 y axis. Axes run between round
//! numbers and are ticked at round numbers (1, 2 or 5 × 10ⁿ apart); every text (titles, labels,
//! legend entries such as face ids, which come from user files) is escaped.

// The scatter plot is drawn by `cas demo` only (feature `fixtures`).
#![cfg_attr(not(feature = "fixtures"), allow(dead_code))]

/// One series of a plot.
#[non_exhaustive]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series labelled `label` through `points`.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
        }
    }
}

const COLORS: [&str; 14] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf", "#000080", "#808000", "#00a86b", "#ff1493",
];

/// Text for SVG content and attributes: `&`, `<`, `>`, `"` and `'` escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The round step (1, 2 or 5 × 10ⁿ) that cuts [lo, hi] into about `target` intervals.
pub fn nice_step(lo: f64, hi: f64, target: usize) -> f64 {
    let raw = (hi - lo).abs() / target.max(1) as f64;
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let f = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    f * p
}

/// Round ticks covering [lo, hi]: the axis limits widened to multiples of the step, and the
/// ticks between them.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> (f64, f64, Vec<f64>) {
    let step = nice_step(lo, hi, target);
    let a = (lo / step).floor();
    let b = (hi / step).ceil();
    let n = ((b - a).round() as usize).clamp(1, 100);
    let ticks = (0..=n).map(|i| (a + i as f64) * step).collect();
    (a * step, (a + n as f64) * step, ticks)
}

/// A line plot with a linear x axis and a linear or log10 y axis.
pub fn line_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> String {
    plot(title, x_label, y_label, series, log_y, Style::Lines)
}

/// A scatter plot (markers only) with a linear x axis and a linear or log10 y axis.
pub fn scatter_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> String {
    plot(title, x_label, y_label, series, log_y, Style::Markers)
}

/// A bar chart (a histogram): each point (x, y) a bar of width `width` centred at x, from 0 to
/// y, on linear axes that include 0.
pub fn bar_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    width: f64,
) -> String {
    plot(title, x_label, y_label, series, false, Style::Bars(width))
}

/// How a series is drawn.
#[derive(Clone, Copy, PartialEq)]
enum Style {
    Lines,
    Markers,
    Bars(f64),
}

fn plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
    style: Style,
) -> String {
    let lines = style == Style::Lines;
    // The legend's width follows its longest label (about 6.5 px per character at 12 px).
    let longest = series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0) as f64;
    let mr = (50.0 + 6.5 * longest).max(180.0);
    let (w, h, ml, mt, mb) = (540.0 + mr, 450.0, 80.0, 50.0, 60.0);
    let ty = |y: f64| if log_y { y.max(1e-300).log10() } else { y };
    let mut pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|(x, y)| (*x, ty(*y))))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    if let Style::Bars(bw) = style {
        let edges: Vec<(f64, f64)> = pts
            .iter()
            .flat_map(|&(x, _)| [(x - bw / 2.0, 0.0), (x + bw / 2.0, 0.0)])
            .collect();
        pts.extend(edges);
    }
    let (mut x0, mut x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.0), a.1.max(p.0))
    });
    let (mut y0, mut y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.1), a.1.max(p.1))
    });
    if !(x1 > x0) {
        (x0, x1) = (x0 - 1.0, x0 + 1.0);
    }
    if !(y1 > y0) {
        (y0, y1) = (y0 - 1.0, y0 + 1.0);
    }
    let (x_ticks, y_ticks);
    (x0, x1, x_ticks) = nice_ticks(x0, x1, 6);
    if log_y {
        (y0, y1) = (y0.floor(), y1.ceil());
        let ny = (y1 - y0).round().clamp(1.0, 12.0) as usize;
        let step = ((y1 - y0) / ny as f64).ceil().max(1.0);
        y_ticks = (0..)
            .map(|i| y0 + step * i as f64)
            .take_while(|t| *t <= y1 + 1e-9)
            .collect::<Vec<_>>();
    } else {
        (y0, y1, y_ticks) = nice_ticks(y0, y1, 6);
    }
    let decimals = |ticks: &[f64]| -> usize {
        let step = if ticks.len() > 1 {
            ticks[1] - ticks[0]
        } else {
            1.0
        };
        (-step.log10().floor()).clamp(0.0, 12.0) as usize
    };
    let (dx, dy) = (decimals(&x_ticks), decimals(&y_ticks));
    let (title, x_label, y_label) = (escape(title), escape(x_label), escape(y_label));
    let sx = |x: f64| ml + (x - x0) / (x1 - x0) * (w - ml - mr);
    let sy = |y: f64| h - mb - (y - y0) / (y1 - y0) * (h - mt - mb);
    let mut s = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    s += &format!(
        "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{title}</text>\n",
        (ml + w - mr) / 2.0
    );
    s += &format!(
        "<rect x=\"{ml}\" y=\"{mt}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n",
        w - ml - mr,
        h - mt - mb
    );
    for &t in &x_ticks {
        s += &format!("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n", sx(t), mt, h - mb, h - mb + 16.0, fmt(t, dx));
    }
    for &t in &y_ticks {
        let label = if log_y {
            format!("1e{}", t.round())
        } else {
            fmt(t, dy)
        };
        s += &format!("<line x1=\"{ml}\" y1=\"{0}\" x2=\"{1}\" y2=\"{0}\" stroke=\"#ddd\"/><text x=\"{2}\" y=\"{3}\" text-anchor=\"end\">{label}</text>\n", sy(t), w - mr, ml - 6.0, sy(t) + 4.0);
    }
    s += &format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{x_label}</text>\n",
        (ml + w - mr) / 2.0,
        h - 18.0
    );
    // The y label above the axis, horizontal (renderers without text rotation show it too).
    s += &format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"start\" font-size=\"11\">{y_label}</text>\n",
        ml - 60.0,
        mt - 9.0
    );
    for (k, se) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let path: Vec<String> = se
            .points
            .iter()
            .map(|(x, y)| (x, ty(*y)))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| format!("{:.1},{:.1}", sx(*x), sy(y)))
            .collect();
        if let Style::Bars(bw) = style {
            for &(x, y) in se
                .points
                .iter()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
            {
                let (xa, xb, ya) = (sx(x - bw / 2.0), sx(x + bw / 2.0), sy(y.max(0.0)));
                s += &format!(
                    "<rect x=\"{xa:.1}\" y=\"{ya:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{c}\" stroke=\"white\" stroke-width=\"0.5\"/>",
                    (xb - xa).max(0.5),
                    (sy(0.0) - ya).max(0.0)
                );
            }
            s += "\n";
        } else if !path.is_empty() {
            if lines {
                s += &format!(
                    "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>\n",
                    path.join(" ")
                );
            }
            // Markers unless a line has too many points to show them apart.
            if !lines || path.len() <= 80 {
                for p in &path {
                    let (a, b) = p.split_once(',').unwrap_or(("0", "0"));
                    s += &format!("<circle cx=\"{a}\" cy=\"{b}\" r=\"2.5\" fill=\"{c}\"/>");
                }
            }
            s += "\n";
        }
        let ly = mt + 16.0 + 20.0 * k as f64;
        s += &format!("<line x1=\"{0}\" y1=\"{ly}\" x2=\"{1}\" y2=\"{ly}\" stroke=\"{c}\" stroke-width=\"3\"/><text x=\"{2}\" y=\"{3}\">{4}</text>\n", w - mr + 12.0, w - mr + 36.0, w - mr + 42.0, ly + 4.0, escape(&se.label));
    }
    s + "</svg>\n"
}

/// A tick label with `decimals` decimals (the step's), in exponent form beyond 10⁵ or for steps
/// below 10⁻⁴; never "-0".
fn fmt(t: f64, decimals: usize) -> String {
    let t = if t == 0.0 { 0.0 } else { t };
    if t.abs() >= 1e5 || decimals > 4 {
        let s = format!("{t:.2e}");
        return s;
    }
    let s = format!("{t:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_that_cover_the_data() {
        for (lo, hi) in [
            (-1.22, 33.83),
            (0.0, 1.0),
            (-0.0031, 0.0047),
            (3.0, 3.0 + 1e-9),
            (-250.0, 7.0e4),
        ] {
            let (a, b, t) = nice_ticks(lo, hi, 6);
            assert!(a <= lo && b >= hi, "{lo} {hi}: [{a}, {b}]");
            let step = nice_step(lo, hi, 6);
            assert!(
                ((t[1] - t[0]) / step - 1.0).abs() < 1e-3,
                "{lo} {hi}: ticks {t:?}"
            );
            let m = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 5.0, 10.0].iter().any(|x| (m - x).abs() < 1e-9),
                "{lo} {hi}: step {step}"
            );
            assert!((4..=13).contains(&t.len()), "{lo} {hi}: {} ticks", t.len());
        }
        // 35.05 / 6 = 5.8 rounds up to a step of 10.
        assert_eq!(
            nice_ticks(-1.22, 33.83, 6).2,
            vec![-10.0, 0.0, 10.0, 20.0, 30.0, 40.0]
        );
    }

    #[test]
    fn text_is_escaped() {
        let s = line_plot(
            "a < b & \"c\"",
            "x",
            "y",
            &[Series {
                label: "face <f&1> 'q'".into(),
                points: vec![(0.0, 1.0), (1.0, 2.0)],
            }],
            false,
        );
        assert!(s.contains("a &lt; b &amp; &quot;c&quot;"));
        assert!(s.contains("face &lt;f&amp;1&gt; &#39;q&#39;"));
        assert!(!s.contains("<f&1>"));
    }
}
