//! `cargo xtask reproduce symmetric`: the simulation of `symmetric-localization-convergence.txt`
//! Section 4 beside its Table 1, the sensitivity of the stabilized algorithms to the ball radius
//! and the line search, and thesis §4.3.5 (the FSL stage of Examples 4.3.1 and 4.3.2 and the
//! robustness study from −100° to +100°). Writes docs/symmetric/.

use lie::random::Rng;
use lie::{CosetSpace, Subalgebra, Twist, SE3};
use localize::simulate::sample;
use localize::{Problem, Status};
use machine::svg::{line_plot, Series};
use nalgebra::{Matrix3, Matrix3x4, Vector3};
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;
use surfaces::{Model, Role};
use symmetric::paper::{section4_problem, section4_truth, SECTION4_DELTA, TABLE_1};
use symmetric::{symmetric_localize, Algorithm, LineSearch, SymmetricOptions, SymmetricResult};

type Res<T> = Result<T, Box<dyn Error>>;

/// A Table 1 run: the paper's row name, our label, the algorithm, α and the line search.
type Run = (
    &'static str,
    &'static str,
    Algorithm,
    Option<f64>,
    Option<LineSearch>,
);

fn run4(alg: Algorithm, ball: Option<f64>, search: Option<LineSearch>) -> Res<SymmetricResult> {
    let problem = section4_problem()?;
    let mut o = SymmetricOptions::default();
    o.local.relative_decrease = SECTION4_DELTA;
    o.ball_radius = ball;
    o.line_search = search;
    Ok(symmetric_localize(
        &problem,
        alg,
        &SE3::identity(),
        &o,
        None,
    )?)
}

fn matrix_md(m: &Matrix3x4<f64>) -> String {
    (0..3)
        .map(|i| {
            (0..4)
                .map(|j| format!("{:.4}", m[(i, j)] + 0.0))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("<br>")
}

fn top(g: &SE3<f64>) -> Matrix3x4<f64> {
    g.to_homogeneous().fixed_view::<3, 4>(0, 0).into_owned()
}

/// max |Δ| of the third column of R and of p.
fn modulo_g0(a: &Matrix3x4<f64>, b: &Matrix3x4<f64>) -> (f64, f64) {
    let axis = (0..3)
        .map(|i| (a[(i, 2)] - b[(i, 2)]).abs())
        .fold(0.0, f64::max);
    let p = (0..3)
        .map(|i| (a[(i, 3)] - b[(i, 3)]).abs())
        .fold(0.0, f64::max);
    (axis, p)
}

fn status(s: &Status) -> &'static str {
    s.as_str()
}

fn table1(out: &Path, md: &mut String) -> Res<()> {
    writeln!(md, "## Table 1: the paraboloid experiment\n").ok();
    writeln!(md, "Catalog model `paraboloid` (x² + y² = 2pz, p = 1000, untrimmed), the 25 points x, y ∈ {{−20, −10, 0, 10, 20}}, moved by the rotation of 80° about (1, 1, 0); initial pose the identity; δ = 1e-6 with the paper's test |1 − ε_{{k+1}}/ε_k| ≤ δ. Our configuration is the representative of the coset that keeps the identity's G0 component (for this truth, the truth itself). Δ columns: largest difference from the printed matrix in the third column of R (the axis, which G0 does not move) and in p.\n").ok();
    writeln!(md, "| algorithm | paper: configuration | paper: it. | ours: configuration | ours: status, it. | Δ axis | Δ p |\n|---|---|---|---|---|---|---|").ok();
    let runs: [Run; 6] = [
        ("TSL", "TSL", Algorithm::Tsl, None, None),
        ("FSL", "FSL", Algorithm::Fsl, None, None),
        (
            "STSL",
            "STSL (Wolfe search, the default)",
            Algorithm::Stsl,
            None,
            None,
        ),
        (
            "STSL",
            "STSL (exact line search)",
            Algorithm::Stsl,
            None,
            Some(LineSearch::Exact),
        ),
        (
            "FSL with bound constraints",
            "FSL with bound constraints (α = 10)",
            Algorithm::Fsl,
            Some(10.0),
            None,
        ),
        (
            "SFSL",
            "SFSL (default α = ρ/2 = 10)",
            Algorithm::Sfsl,
            None,
            None,
        ),
    ];
    let mut series = Vec::new();
    for (paper_name, label, alg, ball, search) in runs {
        let row = TABLE_1
            .iter()
            .find(|r| r.algorithm == paper_name)
            .ok_or("row")?;
        let r = run4(alg, ball, search)?;
        let ours = top(&r.representative);
        let (paper_cfg, d) = match row.matrix() {
            Some(m) => {
                let (a, p) = modulo_g0(&ours, &m);
                (matrix_md(&m), format!("{a:.1e} | {p:.1e}"))
            }
            None => ("diverge".into(), "— | —".into()),
        };
        let ours_cfg = if r.run.status == Status::Diverged {
            format!(
                "diverged (‖p‖ = {:.0} at the stop)",
                r.run.pose.translation().norm()
            )
        } else {
            matrix_md(&ours)
        };
        writeln!(
            md,
            "| {label} | {paper_cfg} | {} | {ours_cfg} | {}, {} | {d} |",
            row.iterations.map_or("—".into(), |i| i.to_string()),
            status(&r.run.status),
            r.run.iterations
        )
        .ok();
        series.push(Series::new(
            label.split(" (").next().unwrap_or(label).to_string()
                + if search == Some(LineSearch::Exact) {
                    " exact"
                } else {
                    ""
                },
            r.run
                .objective_history
                .iter()
                .enumerate()
                .map(|(k, e)| (k as f64, *e))
                .collect(),
        ));
    }
    std::fs::write(
        out.join("table1-objective.svg"),
        line_plot(
            "Section 4: objective per iteration",
            "iteration",
            "ε (mm²)",
            &series,
            true,
        ),
    )?;
    writeln!(md, "\n![](table1-objective.svg)\n").ok();
    let truth = section4_truth();
    let printed = |name: &str| -> Res<Matrix3x4<f64>> {
        Ok(TABLE_1
            .iter()
            .find(|r| r.algorithm == name)
            .and_then(|r| r.matrix())
            .ok_or("row")?)
    };
    let max_all = |a: &Matrix3x4<f64>, b: &Matrix3x4<f64>| (a - b).abs().max();
    writeln!(
        md,
        "What the numbers say (every number below is from the runs above or computed here):\n"
    )
    .ok();
    // TSL: every digit, on the untrimmed paraboloid, and on the trimmed patch.
    let tsl = run4(Algorithm::Tsl, None, None)?;
    let tsl_digits = max_all(&top(&tsl.representative), &printed("TSL")?);
    let trimmed = {
        let model = Model::catalog("paraboloid")?;
        let face = model.faces()[0].clone().trimmed(
            surfaces::Interval::new(-20.0, 20.0),
            surfaces::Interval::new(-20.0, 20.0),
        )?;
        let m = Model::new("paraboloid patch", "mm", vec![face])?;
        let p = section4_problem()?.with_model(m)?;
        let mut o = SymmetricOptions::default().with_untrimmed_symmetric_faces(false);
        o.local.relative_decrease = SECTION4_DELTA;
        symmetric_localize(&p, Algorithm::Tsl, &SE3::identity(), &o, None)?
    };
    let (_, trimmed_p) = modulo_g0(&top(&trimmed.run.pose), &printed("TSL")?);
    writeln!(md, "- **TSL** converges falsely: every entry of its matrix within {tsl_digits:.1e} of the printed one ({} iterations; printed 6); its axis is the true axis reversed (coset distance to the truth {:.4} rad) with ε = {:.3} mm². The run is reproduced on the *untrimmed* paraboloid only: on the square patch x, y ∈ [−20, 20] (which breaks the rotational symmetry, so the catalog model is untrimmed) TSL ends {trimmed_p:.3} mm from the printed p after {} iterations ({}).", tsl.run.iterations, tsl.distance_to(&truth).rotation, tsl.run.objective(), trimmed.run.iterations, trimmed.run.status.as_str()).ok();
    let fsl = run4(Algorithm::Fsl, None, None)?;
    let peak = fsl
        .run
        .objective_history
        .iter()
        .fold(0.0f64, |a, b| a.max(*b));
    writeln!(md, "- **FSL** ends `{}`: the points run away along the unbounded paraboloid (ε peaks at {:.0e}, {:.0e} times its start; the centroid of the points ends {:.0} mm from where it started, beyond the driver's 10 L = {:.0}); it stopped after {} iterations.", fsl.run.status.as_str(), peak, peak / fsl.run.objective_history[0], {
        let c = section4_problem()?.centroid();
        (fsl.run.pose.inverse_act_point(&c) - c).norm()
    }, 10.0 * section4_problem()?.length_scale(), fsl.run.iterations).ok();
    let stsl_wolfe = run4(Algorithm::Stsl, None, None)?;
    let stsl = run4(Algorithm::Stsl, None, Some(LineSearch::Exact))?;
    let off = |r: &SymmetricResult| -> Res<f64> {
        Ok(max_all(&top(&r.representative), &printed("STSL")?))
    };
    let h = &stsl.run.objective_history;
    let second = if h.len() > 2 {
        (1.0 - h[2] / h[1]).abs()
    } else {
        f64::NAN
    };
    writeln!(md, "- **STSL** stops near the paper's configuration: the axis is right, but p is {:.3} mm from the truth along the weakly determined motion (a rotation about the paraboloid's center of curvature, 1000 mm away: over a ±20 mm patch the surface is nearly a sphere), where ε is already {:.1e} mm². Where it stops along that motion depends on the first step length: the exact line search lands within {:.1e} of every printed entry, the default strong-Wolfe search within {:.1e}. The paper counts 2 iterations; after our second the relative change |1 − ε₂/ε₁| is {second:.2} (ε from {:.1e} to {:.1e}), far above δ = 1e-6, and ours take {} (exact) and {} (Wolfe).", stsl.distance_to(&truth).translation, stsl.run.objective(), off(&stsl)?, off(&stsl_wolfe)?, h.get(1).copied().unwrap_or(f64::NAN), h.get(2).copied().unwrap_or(f64::NAN), stsl.run.iterations, stsl_wolfe.run.iterations).ok();
    let bounded = run4(Algorithm::Fsl, Some(10.0), None)?;
    let sfsl = run4(Algorithm::Sfsl, None, None)?;
    let rho = {
        let p = section4_problem()?;
        let c = p.centroid();
        (p.points()
            .iter()
            .map(|y| (y - c).norm_squared())
            .sum::<f64>()
            / p.len() as f64)
            .sqrt()
    };
    let apart = bounded.representative.error_to(&sfsl.representative);
    writeln!(md, "- **FSL with bound constraints** and **SFSL** recover the truth (coset distances {:.1e} and {:.1e} rad); the paper does not give α, we use α = ρ/2 = {:.2} mm (ρ the RMS distance of the points from their centroid; a step then rotates by at most about half a radian). The paper prints identical results and iteration counts for the two; ours take {} and {} iterations and end {:.1e} rad, {:.1e} mm apart (SFSL guards the step with the true objective).\n", bounded.distance_to(&truth).rotation, sfsl.distance_to(&truth).rotation, rho / 2.0, bounded.run.iterations, sfsl.run.iterations, apart.rotation, apart.translation).ok();
    Ok(())
}

fn sensitivity(md: &mut String) -> Res<()> {
    let truth = section4_truth();
    writeln!(md, "## Ball radius and SFSL's line search\n\nSame experiment, each entry: status, iterations, coset distance to the truth (rotation rad / translation mm). \"eq. 13\" searches minimize the printed line-search objective Σ⟨e^{{−λm̂}}g⁻¹y_i − x_i, n_i⟩² with the foot points and normals fixed; \"true objective\" is the default (the driver's monotone safeguard, foot points recomputed).\n").ok();
    let variants: [(&str, Algorithm, Option<LineSearch>); 5] = [
        ("FSL, bound constraints", Algorithm::Fsl, None),
        ("SFSL, true objective (default)", Algorithm::Sfsl, None),
        (
            "SFSL, eq. 13 Armijo",
            Algorithm::Sfsl,
            Some(LineSearch::Armijo),
        ),
        (
            "SFSL, eq. 13 Wolfe",
            Algorithm::Sfsl,
            Some(LineSearch::Wolfe),
        ),
        (
            "SFSL, eq. 13 exact",
            Algorithm::Sfsl,
            Some(LineSearch::Exact),
        ),
    ];
    let radii = [5.0, 10.0, 15.0, 20.0, 30.0, 40.0];
    write!(md, "| variant |").ok();
    for a in radii {
        write!(md, " α = {a} |").ok();
    }
    writeln!(md, "\n|---|{}", "---|".repeat(radii.len())).ok();
    for (name, alg, search) in variants {
        write!(md, "| {name} |").ok();
        for a in radii {
            let r = run4(alg, Some(a), search)?;
            let d = r.distance_to(&truth);
            write!(
                md,
                " {} {} ({:.0e} / {:.0e}) |",
                status(&r.run.status),
                r.run.iterations,
                d.rotation,
                d.translation
            )
            .ok();
        }
        writeln!(md).ok();
    }
    writeln!(md, "\nWhy eq. 13 hurts here: along the weak motion the step is a rotation of a few milliradians about a point 1000 mm away, so the second-order term of e^{{−λm̂}} (|ω||v| ≈ 0.02 mm) is as large as the residuals; eq. 13 then prefers λ ≈ 0.01 although the full step reduces the true objective, and SFSL with an Armijo search on eq. 13 stalls.\n").ok();
    Ok(())
}

/// Points on the finished faces only, with N(μ, σ²) along the normals.
fn finished_points(model: &Model, truth: &SE3<f64>, n: usize, rng: &mut Rng) -> Res<Problem> {
    let faces: Vec<_> = model
        .faces()
        .iter()
        .filter(|f| f.role() == Role::Finished)
        .cloned()
        .collect();
    let sub = Model::new(model.name(), model.units(), faces)?;
    let m = sample(&sub, truth, n, rng, 0.02, 0.01);
    Ok(Problem::new(model.clone(), &m)?)
}

fn thesis_pose(r: [[f64; 3]; 3], p: [f64; 3]) -> Res<SE3<f64>> {
    let m = Matrix3::from_fn(|i, j| r[i][j]);
    Ok(SE3::from_parts(
        lie::SO3::from_matrix_nearest(&m)?,
        Vector3::from(p),
    ))
}

fn examples(md: &mut String) -> Res<()> {
    writeln!(md, "## Thesis §4.3.5: the FSL stage of Examples 4.3.1 and 4.3.2\n\nNoise N(0.02, 0.01²) along the normals (the thesis's setting), exact transformation R = Rz(30°), p = (20, 10, 20), the thesis's initial condition (R0 of Table 4.1, p0 = (−40, 50, 80)). The thesis's noise sample is unknown, so the comparison is of errors, not digits: the coset distance to the exact transformation (modulo G0), for the thesis's printed FSL solution and for ours (10 noise samples: median and largest).\n").ok();
    let exact = SE3::from_parts(
        lie::SO3::from_matrix_nearest(&Matrix3::new(
            0.866025, -0.5, 0.0, 0.5, 0.866025, 0.0, 0.0, 0.0, 1.0,
        ))?,
        Vector3::new(20.0, 10.0, 20.0),
    );
    let start = thesis_pose(
        [
            [0.749825, 0.124110, 0.649892],
            [0.433698, 0.649600, -0.624441],
            [-0.499669, 0.750078, 0.433260],
        ],
        [-40.0, 50.0, 80.0],
    )?;
    writeln!(md, "| example | points | G0 | thesis FSL: rotation / translation error | ours FSL: median | ours FSL: worst | ours SFSL: worst | iterations (ours, thesis) |\n|---|---|---|---|---|---|---|---|").ok();
    let cases = [
        (
            "4.3.1 (one-finished-plane)",
            "one-finished-plane",
            30usize,
            thesis_pose(
                [
                    [0.173684, -0.984808, 0.000156],
                    [0.984808, 0.173648, 0.000122],
                    [-0.000147, 0.000133, 1.0],
                ],
                [-40.251901, 50.040353, 20.00971],
            )?,
            8usize,
            // The thesis's G0: the xy-plane.
            Subalgebra::plane(&Vector3::zeros(), &Vector3::z(), 100.0)?,
        ),
        (
            "4.3.2 (two-finished-planes)",
            "two-finished-planes",
            40,
            thesis_pose(
                [
                    [0.866133, -0.499813, 0.000657],
                    [0.499813, 0.866133, 0.000594],
                    [-0.000866, -0.000186, 1.0],
                ],
                [20.1529, 9.96403, 80.0],
            )?,
            9,
            // The thesis's G0: translation along its intersection line, the model z-axis.
            Subalgebra::span(&[Twist::new(Vector3::z(), Vector3::zeros())], 100.0)?,
        ),
    ];
    for (label, name, n, thesis, thesis_it, thesis_g0) in cases {
        let model = Model::catalog(name)?;
        let tcoset = CosetSpace::new(thesis_g0);
        let td = tcoset.distance(&thesis, &exact);
        let mut rng = Rng::new(431);
        let mut fsl = Vec::new();
        let mut sfsl = Vec::new();
        let mut its = Vec::new();
        let mut dim = 0;
        for _ in 0..10 {
            let problem = finished_points(&model, &exact, n, &mut rng)?;
            dim = problem.symmetry().dim();
            let o = SymmetricOptions::default();
            let r = symmetric_localize(&problem, Algorithm::Fsl, &start, &o, None)?;
            let d = r.distance_to(&exact);
            fsl.push((d.rotation, d.translation));
            its.push(r.run.iterations);
            let s = symmetric_localize(&problem, Algorithm::Sfsl, &start, &o, None)?;
            let d = s.distance_to(&exact);
            sfsl.push((d.rotation, d.translation));
        }
        fsl.sort_by(|a, b| a.0.total_cmp(&b.0));
        let worst = |v: &[(f64, f64)]| {
            v.iter()
                .fold((0.0f64, 0.0f64), |a, b| (a.0.max(b.0), a.1.max(b.1)))
        };
        let (w, ws) = (worst(&fsl), worst(&sfsl));
        its.sort_unstable();
        writeln!(
            md,
            "| {label} | {n} | dim {dim} | {:.1e} rad / {:.3} mm | {:.1e} rad / {:.3} mm | {:.1e} rad / {:.3} mm | {:.1e} rad / {:.3} mm | {}-{}, {thesis_it} |",
            td.rotation, td.translation, fsl[5].0, fsl[5].1, w.0, w.1, ws.0, ws.1, its[0], its[9]
        )
        .ok();
    }
    writeln!(md, "\nThe translation errors are dominated by the noise mean μ = 0.02 along the normals, which no fit of these faces can remove (it shifts every finished plane outward by 0.02 mm). The thesis's Example 4.3.2 model has its intersection line along z, ours (catalog `two-finished-planes`) along y; the G0 used for each error is the model's own.\n").ok();
    Ok(())
}

fn robustness(md: &mut String) -> Res<()> {
    writeln!(md, "## Robustness (thesis §4.3.5): initial orientation from −100° to +100°\n\nAs the thesis: initial translation from the centroid of the data, orientation the exact one turned by θ about a fixed axis; noise N(0.02, 0.01²), one point set per example. A run counts as recovered when its coset is within 1e-3 rad and 0.1 mm of the best coset found from the exact pose.\n").ok();
    let exact =
        SE3::from_yaw_pitch_roll(30f64.to_radians(), 0.0, 0.0, Vector3::new(20.0, 10.0, 20.0));
    let angles: Vec<i32> = (-10..=10).map(|k| 10 * k).collect();
    writeln!(
        md,
        "| example | axis | algorithm | recovered | failed at θ (°) |\n|---|---|---|---|---|"
    )
    .ok();
    for name in ["one-finished-plane", "two-finished-planes"] {
        let model = Model::catalog(name)?;
        let mut rng = Rng::new(99);
        let problem = finished_points(&model, &exact, 40, &mut rng)?;
        let o = SymmetricOptions::default();
        let reference = symmetric_localize(&problem, Algorithm::Sfsl, &exact, &o, None)?;
        for axis in [
            Vector3::new(1.0, 1.0, 1.0).normalize(),
            Vector3::new(1.0, -0.5, 0.0).normalize(),
        ] {
            for alg in [
                Algorithm::Tsl,
                Algorithm::Fsl,
                Algorithm::Stsl,
                Algorithm::Sfsl,
            ] {
                let mut ok = 0;
                let mut failed = Vec::new();
                for &a in &angles {
                    let r0 = *exact.rotation() * lie::SO3::exp(&(axis * (a as f64).to_radians()));
                    let start = SE3::from_parts(r0, problem.centroid());
                    let mut oo = o.clone();
                    oo.local.max_iterations = 2000;
                    let r = symmetric_localize(&problem, alg, &start, &oo, None)?;
                    let d = reference.distance_to(&r.run.pose);
                    if d.rotation < 1e-3 && d.translation < 0.1 && r.run.status != Status::Diverged
                    {
                        ok += 1;
                    } else if (r.run.objective() - reference.run.objective()).abs()
                        <= 1e-6 * reference.run.objective()
                    {
                        // An equally good fit in another coset: a discrete symmetry of the
                        // faces (the plane turned over), told apart only by the material side.
                        failed.push(format!("{a}*"));
                    } else {
                        failed.push(a.to_string());
                    }
                }
                writeln!(
                    md,
                    "| {name} | ({:.2}, {:.2}, {:.2}) | {} | {ok}/{} | {} |",
                    axis.x,
                    axis.y,
                    axis.z,
                    alg.as_str(),
                    angles.len(),
                    if failed.is_empty() {
                        "—".into()
                    } else {
                        failed.join(", ")
                    }
                )
                .ok();
            }
        }
    }
    writeln!(md, "\n\\* an equally good fit (the same objective to 1e-6) in another coset: a discrete symmetry of the faces that G0 does not contain. A plane turned over by 180° about a line in it is the same point set, so beyond ±90° a single plane fits equally well with its normal reversed (the material on the wrong side); nothing in the least-squares objective tells the two apart, and the thesis's claim of convergence from every start in −100°…100° can only hold up to this flip. A caller who knows the material side can reject the flipped coset by the sign of the normal.\n").ok();
    Ok(())
}

/// Writes docs/symmetric/README.md and its plot.
pub fn run(root: &Path) -> Res<()> {
    let out = root.join("docs/symmetric");
    std::fs::create_dir_all(&out)?;
    let mut md = String::from("# Symmetric localization: reproduction\n\nGenerated by `cargo xtask reproduce symmetric` (the `symmetric` crate; algorithms of `symmetric-localization-convergence.txt` and thesis §4.3). Everything below is computed; the paper's and thesis's numbers are quoted from their tables.\n\n");
    table1(&out, &mut md)?;
    sensitivity(&mut md)?;
    examples(&mut md)?;
    robustness(&mut md)?;
    std::fs::write(out.join("README.md"), md)?;
    Ok(())
}
