//! `cargo xtask reproduce reliability`: does each error bound of `tolerance` hold as often as it
//! claims? Monte Carlo on the catalog `bracket` and `turbine-blade` (thesis §3.3.4 settings and
//! unbiased noise), and the thesis Fig. 3.2 curves (bounds against the number of points, spread
//! out and clustered). Writes docs/reliability/.

use lie::random::Rng;
use lie::{Subalgebra, SE3};
use localize::simulate::sample_clustered;
use localize::{localize, HongTan, LocalizeOptions, Problem};
use machine::svg::{line_plot, Series};
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;
use surfaces::Model;
use tolerance::reliability;

type Res<T> = Result<T, Box<dyn Error>>;

const CONFIDENCE: f64 = 0.99;

/// One trial: the true errors and the four bounds.
struct Trial {
    err_t: f64,
    err_r_deg: f64,
    f_t: f64,
    f_r: f64,
    c_t: f64,
    c_r: f64,
}

fn trial(model: &Model, n: usize, mu: f64, sigma: f64, fraction: f64, rng: &mut Rng) -> Res<Trial> {
    let truth = SE3::from_parts(rng.rotation(), rng.unit_vector() * rng.range(0.0, 500.0));
    let m = sample_clustered(model, &truth, n, rng, mu, sigma, fraction);
    let problem = Problem::new(model.clone(), &m)?;
    let options = LocalizeOptions::new().with_max_iterations(100);
    let r = localize(&problem, &mut HongTan, &truth, &options, None)?;
    let g0 = Subalgebra::trivial(problem.length_scale())?;
    let rel = reliability(&problem, &r.pose, &g0, CONFIDENCE)?;
    let e = truth.error_to(&r.pose);
    Ok(Trial {
        err_t: (r.pose.translation() - truth.translation()).norm(),
        err_r_deg: e.rotation.to_degrees(),
        f_t: rel.f_test.translation_bound,
        f_r: rel.f_test.rotation_bound.to_degrees(),
        c_t: rel.covariance.bounds.translation_bound,
        c_r: rel.covariance.bounds.rotation_bound.to_degrees(),
    })
}

fn median(v: &[f64]) -> f64 {
    localize::robust::median(v)
}

fn calibration(md: &mut String, trials: usize) -> Res<()> {
    writeln!(md, "## Calibration at ε = 0.01\n\n{trials} trials per case: a random true pose (any orientation, up to 500 mm away), 70 points spread round robin over the faces, noise N(μ, σ²) along the normals, Hong-Tan from the true pose to the least-squares optimum, then the bounds at confidence 0.99. *Exceeded*: the fraction of trials whose true error (‖p̂ − p‖ of the model origin, and the angle of R̂ᵀR) is above the trial's bound; a calibrated 99% bound is exceeded in about 1% of the trials. *Bound / p99*: the median bound over the trials divided by the empirical 99th percentile of the true error (1 would be a perfectly tight bound; below 1 the bound is too small).\n").ok();
    writeln!(md, "| workpiece | μ | σ | method | translation exceeded | translation bound / p99 | rotation exceeded | rotation bound / p99 |\n|---|---|---|---|---|---|---|---|").ok();
    for name in ["bracket", "turbine-blade"] {
        let model = Model::catalog(name)?;
        for (mu, sigma) in [(0.0, 0.01), (0.0, 0.03), (0.02, 0.01), (0.02, 0.03)] {
            let mut rng = Rng::new(2026);
            let mut ts = Vec::with_capacity(trials);
            for _ in 0..trials {
                ts.push(trial(&model, 70, mu, sigma, 1.0, &mut rng)?);
            }
            let et: Vec<f64> = ts.iter().map(|t| t.err_t).collect();
            let er: Vec<f64> = ts.iter().map(|t| t.err_r_deg).collect();
            let p99t = localize::weighting::percentile(&et, 0.99);
            let p99r = localize::weighting::percentile(&er, 0.99);
            for (method, bt, br) in [
                (
                    "F-test (thesis)",
                    ts.iter().map(|t| t.f_t).collect::<Vec<_>>(),
                    ts.iter().map(|t| t.f_r).collect::<Vec<_>>(),
                ),
                (
                    "covariance",
                    ts.iter().map(|t| t.c_t).collect(),
                    ts.iter().map(|t| t.c_r).collect(),
                ),
            ] {
                let ex_t = ts.iter().zip(&bt).filter(|(t, b)| t.err_t > **b).count() as f64
                    / trials as f64;
                let ex_r = ts
                    .iter()
                    .zip(&br)
                    .filter(|(t, b)| t.err_r_deg > **b)
                    .count() as f64
                    / trials as f64;
                writeln!(
                    md,
                    "| {name} | {mu} | {sigma} | {method} | {:.2}% | {:.2} | {:.2}% | {:.2} |",
                    100.0 * ex_t,
                    median(&bt) / p99t,
                    100.0 * ex_r,
                    median(&br) / p99r
                )
                .ok();
            }
        }
    }
    writeln!(md).ok();
    Ok(())
}

fn curves(out: &Path, md: &mut String, trials: usize) -> Res<()> {
    writeln!(md, "## Bounds against the number of points (thesis Fig. 3.2)\n\nTurbine blade, μ = 0.02, median bound over {trials} trials per point count (the median, because with 10 points some of the 13 faces get none and a few trials are nearly degenerate, with bounds of hundreds of mm that would dominate a mean); *spread out*: parameters over each face's whole box, *clustered*: over the first 30% of each parameter range.\n").ok();
    let model = Model::catalog("turbine-blade")?;
    let counts = [10usize, 20, 30, 40, 50, 60, 70];
    let mut table = String::from("| points |");
    let mut series_t: Vec<Series> = Vec::new();
    let mut series_r: Vec<Series> = Vec::new();
    let mut rows: Vec<Vec<String>> = counts.iter().map(|n| vec![n.to_string()]).collect();
    for sigma in [0.03, 0.01] {
        for (placement, fraction) in [("spread out", 1.0), ("clustered", 0.3)] {
            for method in ["F-test", "covariance"] {
                write!(
                    table,
                    " {method}, {placement}, σ = {sigma}: translation / rotation (°) |"
                )
                .ok();
                let mut pt = Vec::new();
                let mut pr = Vec::new();
                for (i, &n) in counts.iter().enumerate() {
                    let mut rng = Rng::new(32 + n as u64);
                    let (mut st, mut sr) = (Vec::new(), Vec::new());
                    for _ in 0..trials {
                        let t = trial(&model, n, 0.02, sigma, fraction, &mut rng)?;
                        let (bt, br) = if method == "F-test" {
                            (t.f_t, t.f_r)
                        } else {
                            (t.c_t, t.c_r)
                        };
                        st.push(bt);
                        sr.push(br);
                    }
                    let (mt, mr) = (median(&st), median(&sr));
                    rows[i].push(format!("{mt:.4} / {mr:.4}"));
                    pt.push((n as f64, mt));
                    pr.push((n as f64, mr));
                }
                let label = format!("{method}, {placement}, σ={sigma}");
                series_t.push(Series::new(label.clone(), pt));
                series_r.push(Series::new(label, pr));
            }
        }
    }
    writeln!(md, "{table}\n|{}", "---|".repeat(1 + series_t.len())).ok();
    for r in rows {
        writeln!(md, "| {} |", r.join(" | ")).ok();
    }
    std::fs::write(
        out.join("bounds-translation.svg"),
        line_plot(
            "Translation bound, turbine blade, ε = 0.01",
            "number of points",
            "median bound (mm)",
            &series_t,
            true,
        ),
    )?;
    std::fs::write(
        out.join("bounds-rotation.svg"),
        line_plot(
            "Rotation bound, turbine blade, ε = 0.01",
            "number of points",
            "median bound (degrees)",
            &series_r,
            true,
        ),
    )?;
    writeln!(
        md,
        "\n![](bounds-translation.svg)\n\n![](bounds-rotation.svg)\n"
    )
    .ok();
    Ok(())
}

/// Writes docs/reliability/README.md and its plots.
pub fn run(root: &Path) -> Res<()> {
    let out = root.join("docs/reliability");
    std::fs::create_dir_all(&out)?;
    let mut md = String::from("# Reliability bounds: calibration study\n\nGenerated by `cargo xtask reproduce reliability` (the `tolerance` crate; thesis Chapter 3). Every number below is measured.\n\n");
    calibration(&mut md, 2000)?;
    curves(&out, &mut md, 100)?;
    std::fs::write(out.join("README.md"), md)?;
    Ok(())
}
