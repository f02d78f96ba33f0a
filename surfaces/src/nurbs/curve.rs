//! NURBS curves with first and second derivatives (profiles, sections, extrusion curves).

use super::basis::{basis_with_derivatives, find_span, MAX_DEGREE};
use super::knots::validate_knots;
use crate::error::{Error, Result};
use crate::surface::Interval;
use nalgebra::{Vector3, Vector4};

/// A point of a curve with its first two derivatives.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// C(t).
    pub point: Vector3<f64>,
    /// C'(t).
    pub d1: Vector3<f64>,
    /// C''(t).
    pub d2: Vector3<f64>,
}

/// A (rational) B-spline curve in R³.
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsCurve {
    degree: usize,
    knots: Vec<f64>,
    points: Vec<Vector3<f64>>,
    weights: Vec<f64>,
    homogeneous: Vec<Vector4<f64>>,
}

impl NurbsCurve {
    /// A curve of the given degree; `weights` default to 1 (a non-rational B-spline).
    pub fn new(
        degree: usize,
        knots: Vec<f64>,
        points: Vec<Vector3<f64>>,
        weights: Option<Vec<f64>>,
    ) -> Result<Self> {
        validate_knots(&knots, points.len(), degree).map_err(|message| Error::Invalid {
            what: "curve knots",
            message,
        })?;
        if points.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(Error::Invalid {
                what: "curve control points",
                message: "contain a NaN or infinite coordinate".into(),
            });
        }
        let weights = weights.unwrap_or_else(|| vec![1.0; points.len()]);
        if weights.len() != points.len() {
            return Err(Error::Invalid {
                what: "curve weights",
                message: format!(
                    "{} weights for {} control points",
                    weights.len(),
                    points.len()
                ),
            });
        }
        if let Some(i) = weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(Error::Invalid {
                what: "curve weights",
                message: format!("weight {i} is {}, weights must be positive", weights[i]),
            });
        }
        let homogeneous = points
            .iter()
            .zip(&weights)
            .map(|(p, w)| Vector4::new(p.x * w, p.y * w, p.z * w, *w))
            .collect();
        Ok(Self {
            degree,
            knots,
            points,
            weights,
            homogeneous,
        })
    }

    /// A non-rational B-spline with the given control points and a clamped, uniform knot vector
    /// on [0, 1] (it starts and ends at the first and last control points).
    pub fn clamped_uniform(degree: usize, points: Vec<Vector3<f64>>) -> Result<Self> {
        let n = points.len();
        if n < degree + 1 || degree == 0 || degree > MAX_DEGREE {
            return Err(Error::Invalid {
                what: "curve",
                message: format!("{n} control points cannot carry degree {degree}"),
            });
        }
        let inner = n - degree;
        let mut knots = vec![0.0; degree + 1];
        knots.extend((1..inner).map(|i| i as f64 / inner as f64));
        knots.extend(vec![1.0; degree + 1]);
        Self::new(degree, knots, points, None)
    }

    /// The degree.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// The knot vector.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
    /// The control points.
    pub fn control_points(&self) -> &[Vector3<f64>] {
        &self.points
    }
    /// The weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The parameter range [U_p, U_n].
    pub fn domain(&self) -> Interval {
        Interval::new(self.knots[self.degree], self.knots[self.points.len()])
    }

    /// C(t) and its first two derivatives (rational quotient rule, The NURBS Book eq. 4.8).
    pub fn eval(&self, t: f64) -> CurvePoint {
        // Work arrays sized to the degree: small degrees stay cheap.
        match self.degree {
            0..=3 => self.eval_with::<4>(t),
            4..=9 => self.eval_with::<10>(t),
            _ => self.eval_with::<{ MAX_DEGREE + 1 }>(t),
        }
    }

    /// [`Self::eval`] with work arrays of N ≥ p + 1 entries.
    fn eval_with<const N: usize>(&self, t: f64) -> CurvePoint {
        let p = self.degree;
        let t = self.domain().clamp(t);
        let span = find_span(self.points.len(), p, t, &self.knots);
        let mut n = [[0.0; N]; 3];
        basis_with_derivatives::<N>(span, t, p, &self.knots, &mut n);
        let mut a = [Vector4::zeros(); 3];
        for j in 0..=p {
            let pw = self.homogeneous[span - p + j];
            for (k, ak) in a.iter_mut().enumerate() {
                *ak += pw * n[k][j];
            }
        }
        let (w0, w1, w2) = (a[0].w, a[1].w, a[2].w);
        let c0 = a[0].xyz() / w0;
        let c1 = (a[1].xyz() - c0 * w1) / w0;
        let c2 = (a[2].xyz() - c1 * (2.0 * w1) - c0 * w2) / w0;
        CurvePoint {
            point: c0,
            d1: c1,
            d2: c2,
        }
    }

    /// True when the end points coincide (within 1e-12 of the control polygon's size).
    pub fn is_closed(&self) -> bool {
        let size = bounding_size(&self.points);
        let (a, b) = (
            self.eval(self.domain().min).point,
            self.eval(self.domain().max).point,
        );
        (a - b).norm() <= 1e-12 * size.max(1.0)
    }
}

/// The diagonal of the bounding box of a set of points.
pub(crate) fn bounding_size(points: &[Vector3<f64>]) -> f64 {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if points.is_empty() {
        0.0
    } else {
        (hi - lo).norm()
    }
}
