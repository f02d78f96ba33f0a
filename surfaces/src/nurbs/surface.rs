//! NURBS surfaces with derivatives up to second order.

use super::basis::{basis_with_derivatives, find_span, MAX_DEGREE};
use super::curve::bounding_size;
use super::knots::validate_knots;
use crate::error::{Error, Result};
use crate::surface::{Derivatives, Domain, Interval, Surface};
use lie::Subalgebra;
use nalgebra::{Vector3, Vector4};

/// A tensor-product (rational) B-spline surface. Control points are given as rows along u of
/// columns along v: `points[i][j]` multiplies N_i(u) N_j(v).
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsSurface {
    degree_u: usize,
    degree_v: usize,
    knots_u: Vec<f64>,
    knots_v: Vec<f64>,
    nu: usize,
    nv: usize,
    /// Row-major (i * nv + j).
    points: Vec<Vector3<f64>>,
    weights: Vec<f64>,
    homogeneous: Vec<Vector4<f64>>,
    closed_u: bool,
    closed_v: bool,
    size: f64,
}

fn invalid(what: &'static str, message: String) -> Error {
    Error::Invalid { what, message }
}

impl NurbsSurface {
    /// A surface from its degrees, knot vectors, control grid and optional weights (same shape
    /// as the grid, positive); every input is validated.
    pub fn new(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        points: Vec<Vec<Vector3<f64>>>,
        weights: Option<Vec<Vec<f64>>>,
    ) -> Result<Self> {
        let nu = points.len();
        let nv = points.first().map_or(0, |r| r.len());
        if nu == 0 || nv == 0 {
            return Err(invalid(
                "control_points",
                "the control grid is empty".into(),
            ));
        }
        if let Some(i) = points.iter().position(|r| r.len() != nv) {
            return Err(invalid(
                "control_points",
                format!(
                    "row {i} has {} points, row 0 has {nv}; all rows must have the same length",
                    points[i].len()
                ),
            ));
        }
        validate_knots(&knots_u, nu, degree_u).map_err(|m| invalid("knots_u", m))?;
        validate_knots(&knots_v, nv, degree_v).map_err(|m| invalid("knots_v", m))?;
        let flat: Vec<Vector3<f64>> = points.into_iter().flatten().collect();
        if let Some(k) = flat.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(invalid(
                "control_points",
                format!(
                    "point [{}][{}] has a NaN or infinite coordinate",
                    k / nv,
                    k % nv
                ),
            ));
        }
        let weights: Vec<f64> = match weights {
            None => vec![1.0; nu * nv],
            Some(w) => {
                if w.len() != nu || w.iter().any(|r| r.len() != nv) {
                    return Err(invalid(
                        "weights",
                        format!("must have the shape of control_points ({nu} rows of {nv})"),
                    ));
                }
                w.into_iter().flatten().collect()
            }
        };
        if let Some(k) = weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(invalid(
                "weights",
                format!(
                    "weight [{}][{}] is {}; weights must be positive",
                    k / nv,
                    k % nv,
                    weights[k]
                ),
            ));
        }
        let homogeneous = flat
            .iter()
            .zip(&weights)
            .map(|(p, w)| Vector4::new(p.x * w, p.y * w, p.z * w, *w))
            .collect();
        let size = bounding_size(&flat);
        let mut s = Self {
            degree_u,
            degree_v,
            knots_u,
            knots_v,
            nu,
            nv,
            points: flat,
            weights,
            homogeneous,
            closed_u: false,
            closed_v: false,
            size,
        };
        let tol = 1e-12 * size.max(1.0);
        let d = s.domain_unflagged();
        s.closed_u = (0..=8).all(|k| {
            let v = d.v.min + d.v.length() * k as f64 / 8.0;
            (s.point(d.u.min, v) - s.point(d.u.max, v)).norm() <= tol
        });
        s.closed_v = (0..=8).all(|k| {
            let u = d.u.min + d.u.length() * k as f64 / 8.0;
            (s.point(u, d.v.min) - s.point(u, d.v.max)).norm() <= tol
        });
        Ok(s)
    }

    fn domain_unflagged(&self) -> Domain {
        Domain {
            u: Interval::new(self.knots_u[self.degree_u], self.knots_u[self.nu]),
            v: Interval::new(self.knots_v[self.degree_v], self.knots_v[self.nv]),
            periodic_u: false,
            periodic_v: false,
        }
    }

    /// (degree in u, degree in v).
    pub fn degrees(&self) -> (usize, usize) {
        (self.degree_u, self.degree_v)
    }
    /// The knot vector in u.
    pub fn knots_u(&self) -> &[f64] {
        &self.knots_u
    }
    /// The knot vector in v.
    pub fn knots_v(&self) -> &[f64] {
        &self.knots_v
    }
    /// (rows along u, columns along v) of the control grid.
    pub fn grid_size(&self) -> (usize, usize) {
        (self.nu, self.nv)
    }
    /// Control point `[i][j]`.
    pub fn control_point(&self, i: usize, j: usize) -> Vector3<f64> {
        self.points[i * self.nv + j]
    }
    /// Weight `[i][j]`.
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        self.weights[i * self.nv + j]
    }
    /// True when some weight differs from 1.
    pub fn is_rational(&self) -> bool {
        self.weights.iter().any(|w| *w != 1.0)
    }
    /// The control grid as rows along u.
    pub fn control_grid(&self) -> Vec<Vec<Vector3<f64>>> {
        self.points.chunks(self.nv).map(|r| r.to_vec()).collect()
    }
    /// The weights as rows along u.
    pub fn weight_grid(&self) -> Vec<Vec<f64>> {
        self.weights.chunks(self.nv).map(|r| r.to_vec()).collect()
    }
    /// Closed in u: ψ(u_min, v) = ψ(u_max, v) (a seam).
    pub fn is_closed_u(&self) -> bool {
        self.closed_u
    }
    /// Closed in v.
    pub fn is_closed_v(&self) -> bool {
        self.closed_v
    }
}

impl Surface for NurbsSurface {
    /// S^(k,l) from the homogeneous derivatives A^(k,l), w^(k,l) by the quotient rule
    /// (The NURBS Book eq. 4.20).
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        match self.degree_u.max(self.degree_v) {
            0..=3 => self.derivatives_with::<4>(u, v),
            4..=9 => self.derivatives_with::<10>(u, v),
            _ => self.derivatives_with::<{ MAX_DEGREE + 1 }>(u, v),
        }
    }

    fn domain(&self) -> Domain {
        Domain {
            periodic_u: self.closed_u,
            periodic_v: self.closed_v,
            ..self.domain_unflagged()
        }
    }

    fn symmetry(&self, l: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::trivial(l)
    }

    fn size(&self) -> f64 {
        self.size
    }
}

/// Evaluation with work arrays sized for the degree, and the B-spline convenience constructor.
impl NurbsSurface {
    /// S^(k,l) (k + l ≤ 2) with basis work arrays of N ≥ degree + 1 entries.
    fn derivatives_with<const N: usize>(&self, u: f64, v: f64) -> Derivatives {
        let (p, q) = (self.degree_u, self.degree_v);
        let d = self.domain_unflagged();
        let (u, v) = (d.u.clamp(u), d.v.clamp(v));
        let su = find_span(self.nu, p, u, &self.knots_u);
        let sv = find_span(self.nv, q, v, &self.knots_v);
        let mut nu = [[0.0; N]; 3];
        let mut nv = [[0.0; N]; 3];
        basis_with_derivatives::<N>(su, u, p, &self.knots_u, &mut nu);
        basis_with_derivatives::<N>(sv, v, q, &self.knots_v, &mut nv);
        // a[k][l] = Σ_i Σ_j N_i^(k) N_j^(l) Pw_ij, k + l ≤ 2.
        let mut a = [[Vector4::zeros(); 3]; 3];
        for i in 0..=p {
            let row = (su - p + i) * self.nv + (sv - q);
            let mut t = [Vector4::zeros(); 3];
            for j in 0..=q {
                let pw = self.homogeneous[row + j];
                t[0] += pw * nv[0][j];
                t[1] += pw * nv[1][j];
                t[2] += pw * nv[2][j];
            }
            a[0][0] += t[0] * nu[0][i];
            a[0][1] += t[1] * nu[0][i];
            a[0][2] += t[2] * nu[0][i];
            a[1][0] += t[0] * nu[1][i];
            a[1][1] += t[1] * nu[1][i];
            a[2][0] += t[0] * nu[2][i];
        }
        let w = |k: usize, l: usize| a[k][l].w;
        let xyz = |k: usize, l: usize| a[k][l].xyz();
        let w00 = w(0, 0);
        let s00 = xyz(0, 0) / w00;
        let s10 = (xyz(1, 0) - s00 * w(1, 0)) / w00;
        let s01 = (xyz(0, 1) - s00 * w(0, 1)) / w00;
        let s20 = (xyz(2, 0) - s10 * (2.0 * w(1, 0)) - s00 * w(2, 0)) / w00;
        let s11 = (xyz(1, 1) - s01 * w(1, 0) - s10 * w(0, 1) - s00 * w(1, 1)) / w00;
        let s02 = (xyz(0, 2) - s01 * (2.0 * w(0, 1)) - s00 * w(0, 2)) / w00;
        Derivatives {
            point: s00,
            du: s10,
            dv: s01,
            duu: s20,
            duv: s11,
            dvv: s02,
        }
    }

    /// A clamped uniform B-spline surface on the unit square with the given control grid.
    pub fn clamped_uniform(
        degree_u: usize,
        degree_v: usize,
        points: Vec<Vec<Vector3<f64>>>,
    ) -> Result<Self> {
        let nu = points.len();
        let nv = points.first().map_or(0, |r| r.len());
        let knots = |n: usize, p: usize| -> Vec<f64> {
            let inner = n.saturating_sub(p).max(1);
            let mut k = vec![0.0; p + 1];
            k.extend((1..inner).map(|i| i as f64 / inner as f64));
            k.extend(vec![1.0; p + 1]);
            k
        };
        Self::new(
            degree_u,
            degree_v,
            knots(nu, degree_u),
            knots(nv, degree_v),
            points,
            None,
        )
    }
}
