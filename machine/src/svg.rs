//! A minimal SVG plot writer for reports and studies (no plotting dependency): line plots and
//! scatter plots with a linear x axis and a linear or log10 y axis.

/// One series of a plot.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
}

const COLORS: [&str; 14] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf", "#000080", "#808000", "#00a86b", "#ff1493",
];

fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect()
}

/// A line plot with a linear x axis and a linear or log10 y axis.
pub fn line_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> String {
    plot(title, x_label, y_label, series, log_y, true)
}

/// A scatter plot (markers only) with a linear x axis and a linear or log10 y axis.
pub fn scatter_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
) -> String {
    plot(title, x_label, y_label, series, log_y, false)
}

fn plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_y: bool,
    lines: bool,
) -> String {
    // The legend's width follows its longest label (about 6.5 px per character at 12 px).
    let longest = series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0) as f64;
    let mr = (50.0 + 6.5 * longest).max(180.0);
    let (w, h, ml, mt, mb) = (540.0 + mr, 450.0, 80.0, 50.0, 60.0);
    let ty = |y: f64| if log_y { y.max(1e-300).log10() } else { y };
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|(x, y)| (*x, ty(*y))))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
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
    if log_y {
        (y0, y1) = (y0.floor(), y1.ceil());
    }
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
    for t in ticks(x0, x1, 6) {
        s += &format!("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n", sx(t), mt, h - mb, h - mb + 16.0, fmt(t));
    }
    let ny = if log_y {
        (y1 - y0).round().clamp(1.0, 12.0) as usize
    } else {
        6
    };
    for t in ticks(y0, y1, ny) {
        let label = if log_y {
            format!("1e{}", t.round())
        } else {
            fmt(t)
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
        if !path.is_empty() {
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
        s += &format!("<line x1=\"{0}\" y1=\"{ly}\" x2=\"{1}\" y2=\"{ly}\" stroke=\"{c}\" stroke-width=\"3\"/><text x=\"{2}\" y=\"{3}\">{4}</text>\n", w - mr + 12.0, w - mr + 36.0, w - mr + 42.0, ly + 4.0, se.label);
    }
    s + "</svg>\n"
}

fn fmt(t: f64) -> String {
    if t.abs() >= 1000.0 || (t != 0.0 && t.abs() < 0.01) {
        format!("{t:.1e}")
    } else {
        format!("{:.2}", t)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}
