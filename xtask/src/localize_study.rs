//! `cargo xtask reproduce localize`: the performance study of thesis §2.8 on the catalog
//! `workpiece-a` and `turbine-blade` — convergence profiles (Fig. 2.10), regions of convergence
//! (Fig. 2.11), accuracy against the number of points with noise N(0.002, σ²) (Fig. 2.12-2.13,
//! Table 2.2) and computation time against the number of points (Tables 2.3-2.4). Writes markdown
//! and SVG under docs/localize/.

use lie::test_utils::Rng;
use lie::{SE3, SO3};
use localize::global::{global_localize, GlobalOptions};
use localize::simulate::sample;
use localize::{localize, Iteration, LocalizeOptions, Problem};
use machine::svg::{line_plot, Series};
use nalgebra::Vector3;
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;
use surfaces::Model;

const MODELS: [(&str, &str); 2] = [
    ("workpiece-a", "Workpiece A"),
    ("turbine-blade", "Workpiece B (turbine blade)"),
];

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn opts(max: usize) -> LocalizeOptions {
    LocalizeOptions::new().with_max_iterations(max)
}

/// Fig. 2.10: E_R and E_p per iteration, 30 points, 25° initial orientation error.
fn convergence(out: &Path, md: &mut String) -> Result<(), Box<dyn Error>> {
    writeln!(md, "## Convergence profiles (thesis Fig. 2.10)\n\n30 noise-free points, actual pose yaw-pitch-roll (30°, −20°, 40°), p = (100, −100, 100); start: 25° off about a fixed axis, translation from the centroids. Iterations until E_R < 1e-9 rad:\n").ok();
    writeln!(
        md,
        "| workpiece | variational | tangent | icp | menq | hong-tan |\n|---|---|---|---|---|---|"
    )
    .ok();
    let mut orderings = Vec::new();
    for (name, title) in MODELS {
        let model = Model::catalog(name)?;
        let mut rng = Rng::new(210);
        let truth = SE3::from_yaw_pitch_roll(
            30f64.to_radians(),
            -20f64.to_radians(),
            40f64.to_radians(),
            Vector3::new(100.0, -100.0, 100.0),
        );
        let p = Problem::new(
            model.clone(),
            &sample(&model, &truth, 30, &mut rng, 0.0, 0.0),
        )?;
        let r0 = *truth.rotation()
            * SO3::exp(&(Vector3::new(1.0, -1.0, 0.5).normalize() * 25f64.to_radians()));
        let start = SE3::from_parts(r0, p.centroid() - r0.act(&crate_center(&p)));
        let mut series = Vec::new();
        let mut row = format!("| {title} |");
        let mut counts: Vec<(&str, Option<usize>)> = Vec::new();
        for s in localize::Regular::ALL.map(|r| r.as_str()) {
            let mut strat = s
                .parse::<localize::Regular>()
                .ok()
                .map(|r| r.strategy())
                .ok_or("unknown strategy")?;
            let mut hist = Vec::new();
            let mut obs = |it: &Iteration| {
                let e = truth.error_to(&it.pose);
                hist.push((it.k as f64, e.rotation.max(1e-16)));
            };
            let r = localize(&p, strat.as_mut(), &start, &opts(400), Some(&mut obs))?;
            let reached = hist.iter().position(|(_, e)| *e < 1e-9).map(|k| k + 1);
            counts.push((s, reached));
            let conv = reached.map_or(format!("> {}", r.iterations), |k| k.to_string());
            write!(row, " {conv} |").ok();
            hist.truncate(120);
            series.push(Series::new(s.to_string(), hist));
        }
        writeln!(md, "{row}").ok();
        orderings.push((title, counts));
        std::fs::write(
            out.join(format!("convergence-{name}.svg")),
            line_plot(
                &format!("Convergence, {title}"),
                "iteration",
                "rotation error E_R (rad)",
                &series,
                true,
            ),
        )?;
    }
    writeln!(
        md,
        "\n![](convergence-workpiece-a.svg)\n![](convergence-turbine-blade.svg)\n"
    )
    .ok();
    // The ordering, from the counts above (the thesis's Fig. 2.10: Hong-Tan in a few
    // iterations, the least-squares updates linearly).
    for (title, counts) in &orderings {
        let ht = counts.iter().find(|c| c.0 == "hong-tan").and_then(|c| c.1);
        let ls: Vec<usize> = counts
            .iter()
            .filter(|c| ["variational", "tangent", "icp"].contains(&c.0))
            .filter_map(|c| c.1)
            .collect();
        let (lo, hi) = (ls.iter().min(), ls.iter().max());
        let verdict = match (ht, lo) {
            (Some(h), Some(l)) if h < *l => "the ordering of the thesis's Fig. 2.10",
            _ => "not the ordering of the thesis's Fig. 2.10",
        };
        writeln!(
            md,
            "- {title}: Hong-Tan reached E_R < 1e-9 in {} iterations, the Variational, Tangent and ICP updates in {}–{} ({verdict}).",
            ht.map_or("no".to_string(), |h| h.to_string()),
            lo.map_or("-".to_string(), |x| x.to_string()),
            hi.map_or("-".to_string(), |x| x.to_string()),
        )
        .ok();
    }
    writeln!(md).ok();
    Ok(())
}

fn crate_center(p: &Problem) -> Vector3<f64> {
    // The weighted centroid of the home faces' centers, as Problem::initial_pose uses.
    let g = p.initial_pose();
    p.centroid() - g.translation()
}

/// Fig. 2.11: the largest initial orientation error (5° steps about the equivalent axis of the
/// actual orientation) from which each update still converges, over 5 actual poses.
fn regions(md: &mut String) -> Result<(), Box<dyn Error>> {
    writeln!(md, "## Regions of convergence (thesis Fig. 2.11)\n\n30 noise-free points; R0 is rotated from R_a about R_a's equivalent axis in 5° steps, p0 from the centroids (Remark 2(i)); success = E_R < 1e-5 rad within 3000 iterations (the least-squares updates converge linearly and need many). Largest successful error, minimum / median over 5 random actual poses:\n").ok();
    writeln!(
        md,
        "| workpiece | variational | tangent | icp | menq | hong-tan |\n|---|---|---|---|---|---|"
    )
    .ok();
    let mut medians: Vec<(&str, &str, f64, f64)> = Vec::new();
    for (name, title) in MODELS {
        let model = Model::catalog(name)?;
        let mut row = format!("| {title} |");
        for s in localize::Regular::ALL.map(|r| r.as_str()) {
            let mut strat = s
                .parse::<localize::Regular>()
                .ok()
                .map(|r| r.strategy())
                .ok_or("unknown strategy")?;
            let mut rng = Rng::new(211);
            let mut best = Vec::new();
            for _ in 0..5 {
                let truth = SE3::from_parts(rng.rotation(), Vector3::new(100.0, -100.0, 100.0));
                let p = Problem::new(
                    model.clone(),
                    &sample(&model, &truth, 30, &mut rng, 0.0, 0.0),
                )?;
                let axis = truth
                    .rotation()
                    .axis_angle()
                    .map_or(Vector3::z(), |(a, _)| a);
                let mut ok_up_to = 0.0;
                let mut err = 5.0f64;
                while err <= 180.0 {
                    let r0 = *truth.rotation() * SO3::exp(&(axis * (-err).to_radians()));
                    let start = SE3::from_parts(r0, p.centroid() - r0.act(&crate_center(&p)));
                    let r = localize(&p, strat.as_mut(), &start, &opts(3000), None)?;
                    if truth.error_to(&r.pose).rotation < 1e-5 {
                        ok_up_to = err;
                        err += 5.0;
                    } else {
                        break;
                    }
                }
                best.push(ok_up_to);
            }
            best.sort_by(f64::total_cmp);
            write!(row, " {:.0}° / {:.0}° |", best[0], best[2]).ok();
            medians.push((title, s, best[2], best[0]));
        }
        writeln!(md, "{row}").ok();
    }
    // Beside the thesis (60° for workpiece A and 30° for workpiece B for every algorithm), from
    // the medians above.
    writeln!(md, "\nThe thesis reports convergence up to 60° for workpiece A and 30° for workpiece B for all algorithms. Here (medians, smallest):\n").ok();
    for (name, title) in MODELS {
        let _ = name;
        let of = |s: &str| {
            medians
                .iter()
                .find(|m| m.0 == title && m.1 == s)
                .map_or((0.0, 0.0), |m| (m.2, m.3))
        };
        let ls: Vec<f64> = ["variational", "tangent", "icp"]
            .iter()
            .map(|s| of(s).0)
            .collect();
        let lo = ls.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ls.iter().copied().fold(0.0, f64::max);
        writeln!(
            md,
            "- {title}: the least-squares updates {lo:.0}°–{hi:.0}°, Hong-Tan {:.0}°, Menq as printed {:.0}° (smallest {:.0}°).",
            of("hong-tan").0,
            of("menq").0,
            of("menq").1
        )
        .ok();
    }
    writeln!(md).ok();
    Ok(())
}

/// Fig. 2.12-2.13: errors against the number of points.
fn accuracy(out: &Path, md: &mut String) -> Result<(), Box<dyn Error>> {
    writeln!(md, "## Accuracy against the number of points (thesis Fig. 2.12-2.13)\n\nNoise N(0.002, σ²) along the normals, start 10° off the actual pose, 20 trials per point count; mean E_R (degrees) and E_p (mm).\n").ok();
    let counts = [10usize, 20, 30, 40, 50, 60, 70];
    for (name, title) in MODELS {
        let model = Model::catalog(name)?;
        writeln!(
            md,
            "### {title}, σ = 0.01\n\n| points | {} |\n|---|{}",
            localize::Regular::ALL
                .map(|r| r.as_str())
                .map(|s| format!("{s} E_R / E_p"))
                .join(" | "),
            "---|".repeat(5)
        )
        .ok();
        let mut series = Vec::new();
        let mut table: Vec<Vec<(f64, f64)>> = vec![Vec::new(); counts.len()];
        for s in localize::Regular::ALL.map(|r| r.as_str()) {
            let mut strat = s
                .parse::<localize::Regular>()
                .ok()
                .map(|r| r.strategy())
                .ok_or("unknown strategy")?;
            let mut pts = Vec::new();
            for (ci, &n) in counts.iter().enumerate() {
                let (mut er, mut ep) = (0.0, 0.0);
                let mut rng = Rng::new(212 + n as u64);
                for _ in 0..20 {
                    let truth = SE3::from_parts(rng.rotation(), Vector3::new(100.0, -100.0, 100.0));
                    let p = Problem::new(
                        model.clone(),
                        &sample(&model, &truth, n, &mut rng, 0.002, 0.01),
                    )?;
                    let start = truth
                        * SE3::exp(&lie::Twist::new(
                            rng.unit_vector() * 2.0,
                            rng.unit_vector() * 10f64.to_radians(),
                        ));
                    let r = localize(&p, strat.as_mut(), &start, &opts(600), None)?;
                    let e = truth.error_to(&r.pose);
                    er += deg(e.rotation) / 20.0;
                    ep += e.translation / 20.0;
                }
                table[ci].push((er, ep));
                pts.push((n as f64, er));
            }
            series.push(Series::new(s.to_string(), pts));
        }
        for (ci, n) in counts.iter().enumerate() {
            writeln!(
                md,
                "| {n} | {} |",
                table[ci]
                    .iter()
                    .map(|(a, b)| format!("{a:.4} / {b:.4}"))
                    .collect::<Vec<_>>()
                    .join(" | ")
            )
            .ok();
        }
        std::fs::write(
            out.join(format!("accuracy-{name}.svg")),
            line_plot(
                &format!("Accuracy, {title}, σ = 0.01"),
                "number of points",
                "mean E_R (degrees)",
                &series,
                true,
            ),
        )?;
        writeln!(md, "\n![](accuracy-{name}.svg)\n").ok();
        // Fig. 2.13: Hong-Tan against the noise level.
        let mut series = Vec::new();
        for sigma in [0.01, 0.02, 0.03] {
            let mut pts = Vec::new();
            for &n in &counts {
                let mut ep = 0.0;
                let mut rng = Rng::new(300 + n as u64);
                for _ in 0..20 {
                    let truth = SE3::from_parts(rng.rotation(), Vector3::new(100.0, -100.0, 100.0));
                    let p = Problem::new(
                        model.clone(),
                        &sample(&model, &truth, n, &mut rng, 0.002, sigma),
                    )?;
                    let r = localize(&p, &mut localize::HongTan, &truth, &opts(100), None)?;
                    ep += truth.error_to(&r.pose).translation / 20.0;
                }
                pts.push((n as f64, ep));
            }
            series.push(Series::new(format!("σ = {sigma}"), pts));
        }
        std::fs::write(
            out.join(format!("noise-{name}.svg")),
            line_plot(
                &format!("Hong-Tan E_p against noise, {title}"),
                "number of points",
                "mean E_p (mm)",
                &series,
                false,
            ),
        )?;
        writeln!(md, "![](noise-{name}.svg)\n").ok();
    }
    Ok(())
}

/// Table 2.2: the thesis's eight actual transformations of workpiece B, global localization.
fn table_2_2(md: &mut String) -> Result<(), Box<dyn Error>> {
    let rows = [
        (
            50.0f64,
            -45.0f64,
            -150.0f64,
            [0.020, 0.038, 0.134, 0.204, 0.358, 0.371],
        ),
        (
            150.0,
            0.0,
            150.0,
            [0.051, 0.043, 0.292, 0.323, 0.219, 0.276],
        ),
        (
            70.0,
            -45.0,
            70.0,
            [0.043, 0.083, 0.120, 0.110, 0.304, 0.324],
        ),
        (
            -70.0,
            40.0,
            -70.0,
            [0.036, 0.091, 0.167, 0.207, 0.346, 0.417],
        ),
        (
            -30.0,
            -30.0,
            -30.0,
            [0.069, 0.033, 0.085, 0.145, 0.277, 0.370],
        ),
        (
            -150.0,
            0.0,
            150.0,
            [0.046, 0.017, 0.115, 0.171, 0.300, 0.386],
        ),
        (
            170.0,
            20.0,
            -170.0,
            [0.025, 0.049, 0.190, 0.242, 0.362, 0.403],
        ),
        (
            120.0,
            40.0,
            120.0,
            [0.018, 0.011, 0.142, 0.188, 0.362, 0.403],
        ),
    ];
    writeln!(md, "## Table 2.2: global localization of workpiece B\n\n70 points, noise N(0.002, 0.01²), p = (100, −100, 100), global localization (Table 2.1 starts, SO(3) cover) with each update. E_R in degrees, E_p in mm; ours / thesis.\n").ok();
    writeln!(md, "| α | β | γ | HTA E_R | HTA E_p | VA E_R | VA E_p | TA E_R | TA E_p |\n|---|---|---|---|---|---|---|---|---|").ok();
    let model = Model::catalog("turbine-blade")?;
    let mut rng = Rng::new(222);
    // (ours smaller than the thesis's, cells) and the largest spread between the three updates.
    let (mut smaller, mut cells, mut spread) = (0usize, 0usize, (0.0f64, 0.0f64));
    for (a, b, g, paper) in rows {
        let mut errs: Vec<(f64, f64)> = Vec::new();
        let truth = SE3::from_yaw_pitch_roll(
            a.to_radians(),
            b.to_radians(),
            g.to_radians(),
            Vector3::new(100.0, -100.0, 100.0),
        );
        let p = Problem::new(
            model.clone(),
            &sample(&model, &truth, 70, &mut rng, 0.002, 0.01),
        )?;
        let mut row = format!("| {a} | {b} | {g} |");
        for (k, s) in ["hong-tan", "variational", "tangent"].iter().enumerate() {
            let mut strat = s
                .parse::<localize::Regular>()
                .ok()
                .map(|r| r.strategy())
                .ok_or("unknown strategy")?;
            let go = {
                let mut o = GlobalOptions::default();
                o.acceptance_rms = Some(0.03);
                o.local = opts(300);
                o
            };
            let r = global_localize(&p, strat.as_mut(), &go)?;
            let e = truth.error_to(&r.best.pose);
            errs.push((deg(e.rotation), e.translation));
            cells += 2;
            smaller += usize::from(deg(e.rotation) < paper[2 * k])
                + usize::from(e.translation < paper[2 * k + 1]);
            write!(
                row,
                " {:.4} / {:.3} | {:.4} / {:.3} |",
                deg(e.rotation),
                paper[2 * k],
                e.translation,
                paper[2 * k + 1]
            )
            .ok();
        }
        writeln!(md, "{row}").ok();
        let range = |f: fn(&(f64, f64)) -> f64| {
            let v: Vec<f64> = errs.iter().map(f).collect();
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        };
        spread = (spread.0.max(range(|e| e.0)), spread.1.max(range(|e| e.1)));
    }
    writeln!(md, "\nOurs is below the thesis's error in {smaller} of {cells} cells; the three updates differ from one another by at most {:.1e}° and {:.1e} mm (with exact foot points they converge to the same least-squares optimum; the thesis's differences between HTA, VA and TA reflect its termination tolerances and home-point accuracy).\n", spread.0, spread.1).ok();
    Ok(())
}

/// Tables 2.3-2.4: computation time against the number of points.
fn timing(out: &Path, md: &mut String) -> Result<(), Box<dyn Error>> {
    let paper_a = [
        [3.35, 3.24, 3.08, 0.10, 90.4],
        [1.1, 1.1, 1.37, 0.05, 0.98],
        [1.59, 1.65, 1.70, 0.11, 1.04],
        [2.53, 2.64, 2.47, 0.17, 2.31],
        [4.01, 3.96, 4.23, 0.22, 2.86],
        [9.18, 9.06, 5.05, 0.27, 2.42],
        [9.78, 9.94, 6.97, 0.33, 3.07],
        [8.35, 8.24, 7.2, 0.39, 3.30],
    ];
    let paper_b = [
        [5.33, 5.44, 6.92, 0.22, f64::NAN],
        [23.0, 22.9, 4.56, 0.11, 2.58],
        [61.6, 62.9, 14.1, 0.22, 6.70],
        [81.1, 79.5, 50.2, 0.39, 11.9],
        [101.2, 104.5, 74.3, 0.50, 28.7],
        [127.8, 128.7, 104.9, 0.55, f64::NAN],
        [120.3, 120.1, 92.6, 0.66, 66.4],
        [137.3, 134.1, 109.7, 0.39, 3.30],
    ];
    let counts = [6usize, 10, 20, 30, 40, 50, 60, 70];
    // The thesis's column order: Variational, ICP, Tangent, Hong-Tan, Menq.
    let order = ["variational", "icp", "tangent", "hong-tan", "menq"];
    writeln!(md, "## Computation time (thesis Tables 2.3-2.4)\n\nStart (α0, β0, γ0) = (−20°, −20°, −20°) from the actual orientation (identity), p0 from the centroids; noise N(0.002, 0.01²); median of 5 runs on this machine (2-core AMD EPYC) in **milliseconds**, beside the thesis's **seconds** (Pentium 166 MHz). `**` in the thesis: no convergence.\n").ok();
    for ((name, title), paper) in MODELS.iter().zip([paper_a, paper_b]) {
        let model = Model::catalog(name)?;
        writeln!(
            md,
            "### {title}\n\n| points | {} |\n|---|{}",
            order.map(|s| format!("{s} ms (thesis s)")).join(" | "),
            "---|".repeat(5)
        )
        .ok();
        let mut ratios: Vec<f64> = Vec::new();
        let mut series: Vec<Series> = order
            .iter()
            .map(|s| Series::new(s.to_string(), Vec::new()))
            .collect();
        for (ci, &n) in counts.iter().enumerate() {
            let mut rng = Rng::new(230 + n as u64);
            let truth = SE3::from_translation(Vector3::new(100.0, -100.0, 100.0));
            let p = Problem::new(
                model.clone(),
                &sample(&model, &truth, n.max(6), &mut rng, 0.002, 0.01),
            )?;
            let r0 = SO3::from_yaw_pitch_roll(
                (-20f64).to_radians(),
                (-20f64).to_radians(),
                (-20f64).to_radians(),
            );
            let start = SE3::from_parts(r0, p.centroid() - r0.act(&crate_center(&p)));
            let mut cells = Vec::new();
            for (k, s) in order.iter().enumerate() {
                let mut strat = s
                    .parse::<localize::Regular>()
                    .ok()
                    .map(|r| r.strategy())
                    .ok_or("unknown strategy")?;
                let mut times: Vec<f64> = (0..5)
                    .map(|_| {
                        let t = Instant::now();
                        let _ = localize(&p, strat.as_mut(), &start, &opts(3000), None);
                        t.elapsed().as_secs_f64() * 1e3
                    })
                    .collect();
                times.sort_by(f64::total_cmp);
                let pv = paper[ci][k];
                cells.push(format!(
                    "{:.2} ({})",
                    times[2],
                    if pv.is_nan() {
                        "**".to_string()
                    } else {
                        pv.to_string()
                    }
                ));
                series[k].points.push((n as f64, times[2]));
            }
            writeln!(md, "| {n} | {} |", cells.join(" | ")).ok();
            // Hong-Tan against the fastest of the least-squares updates (Variational, ICP,
            // Tangent) at this point count.
            let ls = (0..3)
                .map(|k| series[k].points[ci].1)
                .fold(f64::INFINITY, f64::min);
            ratios.push(ls / series[3].points[ci].1);
        }
        std::fs::write(
            out.join(format!("timing-{name}.svg")),
            line_plot(
                &format!("Computation time, {title}"),
                "number of points",
                "time (ms)",
                &series,
                true,
            ),
        )?;
        writeln!(md, "\n![](timing-{name}.svg)\n").ok();
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(0.0, f64::max);
        writeln!(md, "On {title}, Hong-Tan takes {lo:.1}–{hi:.1} times less time than the fastest least-squares update (the thesis: Hong-Tan faster by more than an order of magnitude; it converges quadratically, they linearly).\n").ok();
    }
    Ok(())
}

/// Runs every study and writes docs/localize/.
pub fn run(root: &Path) -> Result<(), Box<dyn Error>> {
    let out = root.join("docs").join("localize");
    std::fs::create_dir_all(&out)?;
    let t = Instant::now();
    let mut md = String::from("# Localization study (thesis §2.8)\n\nGenerated by `cargo xtask reproduce localize` (seeded; regenerate to refresh). Catalog models `workpiece-a` and `turbine-blade`; errors E_R, E_p as defined in thesis §2.8.\n\n");
    convergence(&out, &mut md)?;
    eprintln!(
        "xtask: convergence profiles done ({:.0} s)",
        t.elapsed().as_secs_f64()
    );
    regions(&mut md)?;
    eprintln!("xtask: regions done ({:.0} s)", t.elapsed().as_secs_f64());
    accuracy(&out, &mut md)?;
    eprintln!("xtask: accuracy done ({:.0} s)", t.elapsed().as_secs_f64());
    table_2_2(&mut md)?;
    eprintln!("xtask: table 2.2 done ({:.0} s)", t.elapsed().as_secs_f64());
    timing(&out, &mut md)?;
    eprintln!("xtask: timing done ({:.0} s)", t.elapsed().as_secs_f64());
    std::fs::write(out.join("README.md"), md)?;
    Ok(())
}
