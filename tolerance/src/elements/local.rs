//! The local parameters of an element and the analytic Jacobians of its residuals with
//! respect to them (a small update about the current element).
//!
//! Every update is local: a direction a moves to normalize(a + δ₁t₁ + δ₂t₂) with t₁, t₂ an
//! orthonormal basis of a⊥; a point on an axis moves by δ₃t₁ + δ₄t₂ (never along the axis, which
//! the convention of the element fixes: the projection of the data centroid); sizes move
//! additively. Residuals are signed distances, positive outside (away from the axis or center),
//! except for the 3-D line, whose distance is unsigned.

use super::element::{radial, tangents, Element};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};

/// The distance ρ of x from the axis through `point` along the unit `a`, with its gradient with
/// respect to the axis's local parameters written into g[0..4]: the two rotations of a about
/// the point (along the tangents t₁, t₂) and the two shifts of the point along t₁, t₂.
fn axis_distance_gradient(
    x: &Vector3<f64>,
    point: &Vector3<f64>,
    a: &Vector3<f64>,
    (t1, t2): (&Vector3<f64>, &Vector3<f64>),
    g: &mut [f64; 7],
) -> f64 {
    let xt = x - point;
    let (rho, u) = radial(&xt, a);
    let t = xt.dot(a);
    g[0] = -t * u.dot(t1);
    g[1] = -t * u.dot(t2);
    g[2] = -u.dot(t1);
    g[3] = -u.dot(t2);
    rho
}

fn unit(x: &Vector3<f64>) -> Vector3<f64> {
    let n = x.norm();
    if n > 0.0 {
        x / n
    } else {
        Vector3::x()
    }
}

impl Element {
    /// The local parameters' count (the element's degrees of freedom as fitted here; a circle in
    /// space is fitted in two stages, in its plane: 3).
    pub(crate) fn local_dof(&self) -> usize {
        match self {
            Element::Line2 { .. } => 2,
            Element::Line3 { .. } => 4,
            Element::Plane { .. } => 3,
            Element::Circle { .. } => 3,
            Element::Sphere { .. } => 4,
            Element::Cylinder { .. } => 5,
            Element::Cone { .. } => 6,
            Element::Torus { .. } => 7,
        }
    }

    /// The residuals and their Jacobian with respect to the local parameters at 0.
    pub(crate) fn linearize(&self, pts: &[Vector3<f64>]) -> (DVector<f64>, DMatrix<f64>) {
        let k = self.local_dof();
        let mut d = DVector::zeros(pts.len());
        let mut j = DMatrix::zeros(pts.len(), k);
        let rows = self.rows();
        for (i, x) in pts.iter().enumerate() {
            let (di, row) = rows.row(x);
            d[i] = di;
            for c in 0..k {
                j[(i, c)] = row[c];
            }
        }
        (d, j)
    }

    /// One residual and its gradient with respect to the local parameters (≤ 7 entries).
    #[cfg(test)]
    pub(crate) fn row(&self, x: &Vector3<f64>) -> (f64, [f64; 7]) {
        self.rows().row(x)
    }

    /// What every row at this element shares (the tangents of its direction, a cone's
    /// sin/cos), computed once for a pass over the points.
    pub(crate) fn rows(&self) -> Rows {
        let direction = match *self {
            Element::Line3 { direction, .. }
            | Element::Cylinder { direction, .. }
            | Element::Cone { direction, .. } => Some(direction),
            Element::Plane { normal, .. } | Element::Torus { normal, .. } => Some(normal),
            _ => None,
        };
        let (t1, t2) = direction.map_or((Vector3::x(), Vector3::y()), |a| tangents(&a));
        let (sin, cos) = match *self {
            Element::Cone { half_angle, .. } => half_angle.sin_cos(),
            _ => (0.0, 1.0),
        };
        Rows {
            element: *self,
            t1,
            t2,
            sin,
            cos,
        }
    }
}

/// The rows of one element's linearization: the element with what its rows share.
pub(crate) struct Rows {
    element: Element,
    t1: Vector3<f64>,
    t2: Vector3<f64>,
    sin: f64,
    cos: f64,
}

impl Rows {
    /// One residual and its gradient with respect to the local parameters (≤ 7 entries).
    pub(crate) fn row(&self, x: &Vector3<f64>) -> (f64, [f64; 7]) {
        let mut g = [0.0; 7];
        let (t1, t2) = (self.t1, self.t2);
        match self.element {
            Element::Line2 { point, direction } => {
                // Parameters: the normal's angle, the offset along the normal.
                let n = Vector3::new(-direction.y, direction.x, 0.0);
                let xt = (x - point).xy();
                g[0] = -xt.dot(&direction.xy());
                g[1] = -1.0;
                (xt.dot(&n.xy()), g)
            }
            Element::Line3 { point, direction } => (
                axis_distance_gradient(x, &point, &direction, (&t1, &t2), &mut g),
                g,
            ),
            Element::Plane { point, normal } => {
                let xt = x - point;
                g[0] = xt.dot(&t1);
                g[1] = xt.dot(&t2);
                g[2] = -1.0;
                (xt.dot(&normal), g)
            }
            Element::Circle { center, radius, .. } => {
                // In its plane (2-D: z ignored).
                let xt = Vector2::new(x.x - center.x, x.y - center.y);
                let r = xt.norm();
                let u = if r > 0.0 {
                    xt / r
                } else {
                    Vector2::new(1.0, 0.0)
                };
                g[0] = -u.x;
                g[1] = -u.y;
                g[2] = -1.0;
                (r - radius, g)
            }
            Element::Sphere { center, radius } => {
                let xt = x - center;
                let u = unit(&xt);
                g[0] = -u.x;
                g[1] = -u.y;
                g[2] = -u.z;
                g[3] = -1.0;
                (xt.norm() - radius, g)
            }
            Element::Cylinder {
                point,
                direction,
                radius,
            } => {
                let rho = axis_distance_gradient(x, &point, &direction, (&t1, &t2), &mut g);
                g[4] = -1.0;
                (rho - radius, g)
            }
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                let a = direction;
                let xt = x - point;
                let (rho, u) = radial(&xt, &a);
                let t = xt.dot(&a);
                let _ = half_angle;
                let (s, c) = (self.sin, self.cos);
                g[0] = c * (-t * u.dot(&t1)) - s * xt.dot(&t1);
                g[1] = c * (-t * u.dot(&t2)) - s * xt.dot(&t2);
                g[2] = -c * u.dot(&t1);
                g[3] = -c * u.dot(&t2);
                g[4] = -rho * s - t * c;
                g[5] = -1.0;
                (rho * c - t * s - distance, g)
            }
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => {
                let n = normal;
                let xt = x - center;
                let (rho, u) = radial(&xt, &n);
                let h = xt.dot(&n);
                let e = rho - major_radius;
                let dd = (e * e + h * h).sqrt();
                let (ce, ch) = if dd > 0.0 {
                    (e / dd, h / dd)
                } else {
                    (1.0, 0.0)
                };
                // Axis rotation: ∂h = x̃·t_j, ∂ρ = −h (u·t_j).
                g[0] = ce * (-h * u.dot(&t1)) + ch * xt.dot(&t1);
                g[1] = ce * (-h * u.dot(&t2)) + ch * xt.dot(&t2);
                // Center: x̃ → x̃ − δ e_j, e_j ∈ (t1, t2, n): ∂ρ = −u·e_j, ∂h = −n·e_j.
                for (c, e_j) in [t1, t2, n].iter().enumerate() {
                    g[2 + c] = ce * (-u.dot(e_j)) + ch * (-n.dot(e_j));
                }
                g[5] = -ce;
                g[6] = -1.0;
                (dd - minor_radius, g)
            }
        }
    }
}

impl Element {
    /// The element moved by the local parameters δ (scaled: positions and sizes in length units,
    /// direction changes in radians).
    pub(crate) fn updated(&self, delta: &[f64]) -> Self {
        let turn = |a: &Vector3<f64>, d0: f64, d1: f64| {
            let (t1, t2) = tangents(a);
            (a + t1 * d0 + t2 * d1).normalize()
        };
        match *self {
            Element::Line2 { point, direction } => {
                let n = Vector3::new(-direction.y, direction.x, 0.0);
                let (s, c) = delta[0].sin_cos();
                let dir = Vector3::new(
                    c * direction.x - s * direction.y,
                    s * direction.x + c * direction.y,
                    0.0,
                );
                Element::Line2 {
                    point: point + n * delta[1],
                    direction: dir,
                }
            }
            Element::Line3 { point, direction } => {
                let (t1, t2) = tangents(&direction);
                Element::Line3 {
                    point: point + t1 * delta[2] + t2 * delta[3],
                    direction: turn(&direction, delta[0], delta[1]),
                }
            }
            Element::Plane { point, normal } => Element::Plane {
                point: point + normal * delta[2],
                normal: turn(&normal, delta[0], delta[1]),
            },
            Element::Circle {
                center,
                normal,
                radius,
            } => Element::Circle {
                center: center + Vector3::new(delta[0], delta[1], 0.0),
                normal,
                radius: radius + delta[2],
            },
            Element::Sphere { center, radius } => Element::Sphere {
                center: center + Vector3::new(delta[0], delta[1], delta[2]),
                radius: radius + delta[3],
            },
            Element::Cylinder {
                point,
                direction,
                radius,
            } => {
                let (t1, t2) = tangents(&direction);
                Element::Cylinder {
                    point: point + t1 * delta[2] + t2 * delta[3],
                    direction: turn(&direction, delta[0], delta[1]),
                    radius: radius + delta[4],
                }
            }
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                let (t1, t2) = tangents(&direction);
                Element::Cone {
                    point: point + t1 * delta[2] + t2 * delta[3],
                    direction: turn(&direction, delta[0], delta[1]),
                    half_angle: half_angle + delta[4],
                    distance: distance + delta[5],
                }
            }
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => {
                let (t1, t2) = tangents(&normal);
                Element::Torus {
                    center: center + t1 * delta[2] + t2 * delta[3] + normal * delta[4],
                    normal: turn(&normal, delta[0], delta[1]),
                    major_radius: major_radius + delta[5],
                    minor_radius: minor_radius + delta[6],
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences of the residual along each local parameter.
    fn numeric(e: &Element, x: &Vector3<f64>) -> Vec<f64> {
        let h = 1e-6;
        (0..e.local_dof())
            .map(|k| {
                let mut dp = vec![0.0; e.local_dof()];
                let mut dm = dp.clone();
                dp[k] = h;
                dm[k] = -h;
                (e.updated(&dp).residual(x) - e.updated(&dm).residual(x)) / (2.0 * h)
            })
            .collect()
    }

    #[test]
    fn analytic_jacobians_equal_central_differences() {
        let a = Vector3::new(0.3, -0.5, 0.8).normalize();
        let elements = [
            Element::Line2 {
                point: Vector3::new(1.0, 2.0, 0.0),
                direction: Vector3::new(0.6, 0.8, 0.0),
            },
            Element::Line3 {
                point: Vector3::new(1.0, 2.0, 3.0),
                direction: a,
            },
            Element::Plane {
                point: Vector3::new(1.0, 2.0, 3.0),
                normal: a,
            },
            Element::Circle {
                center: Vector3::new(1.0, 2.0, 0.0),
                normal: Vector3::z(),
                radius: 4.0,
            },
            Element::Sphere {
                center: Vector3::new(1.0, 2.0, 3.0),
                radius: 4.0,
            },
            Element::Cylinder {
                point: Vector3::new(1.0, 2.0, 3.0),
                direction: a,
                radius: 4.0,
            },
            Element::Cone {
                point: Vector3::new(1.0, 2.0, 3.0),
                direction: a,
                half_angle: 0.4,
                distance: 3.0,
            },
            Element::Torus {
                center: Vector3::new(1.0, 2.0, 3.0),
                normal: a,
                major_radius: 6.0,
                minor_radius: 1.5,
            },
        ];
        for e in elements {
            for x in [
                Vector3::new(5.0, -1.0, 2.0),
                Vector3::new(-3.0, 4.0, 7.0),
                Vector3::new(2.5, 2.0, -1.0),
            ] {
                // A circle is fitted in its plane: points with z = 0.
                let x = match e {
                    Element::Circle { .. } => Vector3::new(x.x, x.y, 0.0),
                    _ => x,
                };
                let (_, row) = e.row(&x);
                for (k, n) in numeric(&e, &x).iter().enumerate() {
                    assert!(
                        (row[k] - n).abs() < 1e-7 * (1.0 + n.abs()),
                        "{:?} ∂{k}: analytic {} numeric {n}",
                        e.kind(),
                        row[k]
                    );
                }
            }
        }
    }
}
