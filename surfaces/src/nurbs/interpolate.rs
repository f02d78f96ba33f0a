//! Global interpolation of points by B-spline curves and of point grids by B-spline surfaces
//! (The NURBS Book §9.2.1 and §9.2.5: chord-length parameters, knots by averaging eq. 9.8, and
//! the collocation system solved by LU with partial pivoting).

use super::basis::{basis_functions_with_derivatives, find_span, BasisRow, MAX_DEGREE};
use super::curve::NurbsCurve;
use super::surface::NurbsSurface;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, Vector3};

/// Chord-length parameters of a polyline, normalized to [0, 1].
fn chord_parameters(points: &[Vector3<f64>]) -> Option<Vec<f64>> {
    let d: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let total: f64 = d.iter().sum();
    if !(total > 0.0) || d.iter().any(|x| *x <= 1e-14 * total) {
        return None;
    }
    let mut t = vec![0.0];
    let mut acc = 0.0;
    for x in &d {
        acc += x;
        t.push(acc / total);
    }
    *t.last_mut()? = 1.0;
    Some(t)
}

/// Knots by averaging the parameters (eq. 9.8).
fn averaged_knots(params: &[f64], p: usize) -> Vec<f64> {
    let n = params.len();
    let mut k = vec![0.0; p + 1];
    for j in 1..n - p {
        k.push(params[j..j + p].iter().sum::<f64>() / p as f64);
    }
    k.extend(vec![1.0; p + 1]);
    k
}

/// Solves N c = q for the control points of a curve through `rows` at `params`.
fn solve_collocation(
    params: &[f64],
    knots: &[f64],
    p: usize,
    rows: &[Vector3<f64>],
) -> Result<Vec<Vector3<f64>>> {
    let n = params.len();
    let mut m = DMatrix::<f64>::zeros(n, n);
    let mut b: [BasisRow; 1] = [[0.0; MAX_DEGREE + 1]];
    for (r, &t) in params.iter().enumerate() {
        let span = find_span(n, p, t, knots);
        basis_functions_with_derivatives(span, t, p, knots, &mut b);
        for j in 0..=p {
            m[(r, span - p + j)] = b[0][j];
        }
    }
    let lu = m.lu();
    let mut out = vec![Vector3::zeros(); n];
    for c in 0..3 {
        let rhs = nalgebra::DVector::from_iterator(n, rows.iter().map(|q| q[c]));
        let x = lu.solve(&rhs).ok_or_else(|| Error::Invalid {
            what: "interpolation",
            message: "singular collocation matrix".into(),
        })?;
        for (o, xi) in out.iter_mut().zip(x.iter()) {
            o[c] = *xi;
        }
    }
    Ok(out)
}

/// The degree-`p` B-spline curve through `points` (at least p + 1 distinct points).
pub fn interpolate_curve(points: &[Vector3<f64>], p: usize) -> Result<NurbsCurve> {
    if points.len() < p + 1 {
        return Err(Error::Invalid {
            what: "interpolation",
            message: format!("{} points cannot define degree {p}", points.len()),
        });
    }
    let params = chord_parameters(points).ok_or_else(|| Error::Invalid {
        what: "interpolation",
        message: "consecutive points coincide".into(),
    })?;
    let knots = averaged_knots(&params, p);
    let ctrl = solve_collocation(&params, &knots, p, points)?;
    NurbsCurve::new(p, knots, ctrl, None)
}

/// The B-spline surface of degrees (pu, pv) through a grid `grid[i][j]` (rows along u):
/// parameters are the chord-length parameters averaged over rows and columns (§9.2.5).
pub fn interpolate_grid(grid: &[Vec<Vector3<f64>>], pu: usize, pv: usize) -> Result<NurbsSurface> {
    let nu = grid.len();
    let nv = grid.first().map_or(0, |r| r.len());
    if nu < pu + 1 || nv < pv + 1 || grid.iter().any(|r| r.len() != nv) {
        return Err(Error::Invalid {
            what: "interpolation",
            message: format!("a {nu}×{nv} grid cannot define degrees ({pu}, {pv})"),
        });
    }
    let bad = || Error::Invalid {
        what: "interpolation",
        message: "grid points coincide along a row or column".into(),
    };
    let mut uk = vec![0.0; nu];
    for j in 0..nv {
        let col: Vec<_> = grid.iter().map(|r| r[j]).collect();
        for (a, b) in uk.iter_mut().zip(chord_parameters(&col).ok_or_else(bad)?) {
            *a += b / nv as f64;
        }
    }
    let mut vk = vec![0.0; nv];
    for row in grid {
        for (a, b) in vk.iter_mut().zip(chord_parameters(row).ok_or_else(bad)?) {
            *a += b / nu as f64;
        }
    }
    // Averages of values that each run from exactly 0 to 1 may round at the ends.
    (uk[0], vk[0], uk[nu - 1], vk[nv - 1]) = (0.0, 0.0, 1.0, 1.0);
    interpolate_grid_at(grid, pu, pv, &uk, &vk)
}

/// As [`interpolate_grid`], with given parameters `uk` (rows) and `vk` (columns), each strictly
/// increasing from 0 to 1. Patches interpolated with the same parameters along a shared boundary
/// meet exactly there.
pub fn interpolate_grid_at(
    grid: &[Vec<Vector3<f64>>],
    pu: usize,
    pv: usize,
    uk: &[f64],
    vk: &[f64],
) -> Result<NurbsSurface> {
    let nu = grid.len();
    let nv = grid.first().map_or(0, |r| r.len());
    let ok = |t: &[f64], n: usize| {
        t.len() == n
            && t.first() == Some(&0.0)
            && t.last() == Some(&1.0)
            && t.windows(2).all(|w| w[1] > w[0])
    };
    if nu < pu + 1
        || nv < pv + 1
        || grid.iter().any(|r| r.len() != nv)
        || !ok(uk, nu)
        || !ok(vk, nv)
    {
        return Err(Error::Invalid {
            what: "interpolation",
            message: format!(
                "a {nu}×{nv} grid with these parameters cannot define degrees ({pu}, {pv})"
            ),
        });
    }
    let ku = averaged_knots(uk, pu);
    let kv = averaged_knots(vk, pv);
    // Curves along u through each column, then along v through each row of the result.
    let mut r = vec![vec![Vector3::zeros(); nv]; nu];
    for j in 0..nv {
        let col: Vec<_> = grid.iter().map(|row| row[j]).collect();
        for (i, c) in solve_collocation(uk, &ku, pu, &col)?
            .into_iter()
            .enumerate()
        {
            r[i][j] = c;
        }
    }
    let ctrl = r
        .iter()
        .map(|row| solve_collocation(vk, &kv, pv, row))
        .collect::<Result<Vec<_>>>()?;
    NurbsSurface::new(pu, pv, ku, kv, ctrl, None)
}
