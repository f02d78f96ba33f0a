//! The elements, their residuals and the analytic Jacobians of the residuals with respect to
//! local parameters (a small update about the current element).
//!
//! Every update is local: a direction a moves to normalize(a + δ₁t₁ + δ₂t₂) with t₁, t₂ an
//! orthonormal basis of a⊥; a point on an axis moves by δ₃t₁ + δ₄t₂ (never along the axis, which
//! the convention of the element fixes: the projection of the data centroid); sizes move
//! additively. Residuals are signed distances, positive outside (away from the axis or center),
//! except for the 3-D line, whose distance is unsigned.

use nalgebra::{DMatrix, DVector, Vector2, Vector3};

/// The kinds of element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum ElementKind {
    /// A line in the xy-plane (z of the data ignored).
    Line2,
    /// A line in space.
    Line3,
    /// A plane.
    Plane,
    /// A circle in the xy-plane (z ignored).
    Circle2,
    /// A circle in space: the least-squares plane of the data, then a circle in it (the NIST
    /// ATS convention).
    Circle3,
    /// A sphere.
    Sphere,
    /// A cylinder.
    Cylinder,
    /// A cone.
    Cone,
    /// A torus.
    Torus,
}

impl ElementKind {
    /// Every kind.
    pub const ALL: [ElementKind; 9] = [
        Self::Line2,
        Self::Line3,
        Self::Plane,
        Self::Circle2,
        Self::Circle3,
        Self::Sphere,
        Self::Cylinder,
        Self::Cone,
        Self::Torus,
    ];

    /// The command-line name (`cas fit --element`): line (3-D), line2d, plane, circle (3-D),
    /// circle2d, sphere, cylinder, cone, torus.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Line2 => "line2d",
            Self::Line3 => "line",
            Self::Plane => "plane",
            Self::Circle2 => "circle2d",
            Self::Circle3 => "circle",
            Self::Sphere => "sphere",
            Self::Cylinder => "cylinder",
            Self::Cone => "cone",
            Self::Torus => "torus",
        }
    }

    /// The number of free parameters.
    pub const fn dof(&self) -> usize {
        match self {
            Self::Line2 => 2,
            Self::Line3 => 4,
            Self::Plane => 3,
            Self::Circle2 => 3,
            Self::Circle3 => 6,
            Self::Sphere => 4,
            Self::Cylinder => 5,
            Self::Cone => 6,
            Self::Torus => 7,
        }
    }

    /// The fewest points that determine the element (its degrees of freedom, at least 2).
    pub const fn min_points(&self) -> usize {
        match self {
            Self::Line2 | Self::Line3 => 2,
            Self::Plane | Self::Circle2 | Self::Circle3 => 3,
            Self::Sphere => 4,
            Self::Cylinder => 5,
            Self::Cone => 6,
            Self::Torus => 7,
        }
    }
}

impl core::fmt::Display for ElementKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl core::str::FromStr for ElementKind {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| {
                crate::Error::Element(crate::error::ElementError::UnknownName {
                    what: "element",
                    name: s.to_string(),
                    expected: Self::ALL.map(|k| k.as_str()).join(", "),
                })
            })
    }
}

/// A geometric element with its size (ISO 10360-6 / NIST ATS conventions: a point of an axis
/// is the projection of the data centroid onto it; a cone's direction points to its wider end).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case", tag = "element"))]
#[non_exhaustive]
pub enum Element {
    /// A line in the xy-plane: a point and a unit direction (z = 0).
    Line2 {
        /// The point (the centroid for a least-squares line).
        point: Vector3<f64>,
        /// Unit direction.
        direction: Vector3<f64>,
    },
    /// A line: a point and a unit direction.
    Line3 {
        /// The point (the centroid for a least-squares line).
        point: Vector3<f64>,
        /// Unit direction.
        direction: Vector3<f64>,
    },
    /// A plane: a point and the unit normal.
    Plane {
        /// The point (the centroid for a least-squares plane).
        point: Vector3<f64>,
        /// Unit normal.
        normal: Vector3<f64>,
    },
    /// A circle: center, unit normal of its plane (z for a 2-D circle), radius.
    Circle {
        /// Center.
        center: Vector3<f64>,
        /// Unit normal of the circle's plane.
        normal: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A sphere.
    Sphere {
        /// Center.
        center: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A cylinder: a point of the axis, the unit axis direction, the radius.
    Cylinder {
        /// A point of the axis.
        point: Vector3<f64>,
        /// Unit axis direction.
        direction: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A cone: a point of the axis, the unit axis direction (toward the wider end), the
    /// half-angle φ and s, the orthogonal distance from the point to the surface (the radius at
    /// the point is s / cos φ; NIST ATS's fit files give s and the full apex angle 2φ).
    Cone {
        /// A point of the axis.
        point: Vector3<f64>,
        /// Unit axis direction, toward the wider end.
        direction: Vector3<f64>,
        /// Half-angle φ (radians).
        half_angle: f64,
        /// Orthogonal distance from the point to the cone.
        distance: f64,
    },
    /// A torus: center, unit axis, major radius R (to the tube's center circle), minor radius r.
    Torus {
        /// Center.
        center: Vector3<f64>,
        /// Unit axis.
        normal: Vector3<f64>,
        /// Major radius R.
        major_radius: f64,
        /// Minor radius r.
        minor_radius: f64,
    },
}

pub(crate) use lie::subalgebra::tangents;

/// The component of x̃ orthogonal to a, its length and its direction (any unit vector ⊥ a at
/// the axis).
fn radial(x: &Vector3<f64>, a: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let perp = x - a * a.dot(x);
    let rho = perp.norm();
    if rho > 0.0 {
        (rho, perp / rho)
    } else {
        (0.0, tangents(a).0)
    }
}

/// The distance ρ of x from the axis through `point` along the unit `a`, with its gradient with
/// respect to the axis's local parameters written into g[0..4]: the two rotations of a about
/// the point (along the tangents t₁, t₂) and the two shifts of the point along t₁, t₂.
fn axis_distance_gradient(
    x: &Vector3<f64>,
    point: &Vector3<f64>,
    a: &Vector3<f64>,
    g: &mut [f64; 7],
) -> f64 {
    let (t1, t2) = tangents(a);
    let xt = x - point;
    let (rho, u) = radial(&xt, a);
    let t = xt.dot(a);
    g[0] = -t * u.dot(&t1);
    g[1] = -t * u.dot(&t2);
    g[2] = -u.dot(&t1);
    g[3] = -u.dot(&t2);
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
    /// Its kind (a circle is [`ElementKind::Circle3`]; a 2-D line [`ElementKind::Line2`]).
    pub fn kind(&self) -> ElementKind {
        match self {
            Element::Line2 { .. } => ElementKind::Line2,
            Element::Line3 { .. } => ElementKind::Line3,
            Element::Plane { .. } => ElementKind::Plane,
            Element::Circle { .. } => ElementKind::Circle3,
            Element::Sphere { .. } => ElementKind::Sphere,
            Element::Cylinder { .. } => ElementKind::Cylinder,
            Element::Cone { .. } => ElementKind::Cone,
            Element::Torus { .. } => ElementKind::Torus,
        }
    }

    /// The deviation of x that form is judged by: [`Element::residual`], except for a circle in
    /// space, whose roundness (ISO 12181) is judged in its plane: the in-plane deviation e,
    /// the height over the plane left out.
    pub fn form_deviation(&self, x: &Vector3<f64>) -> f64 {
        match *self {
            Element::Circle {
                center,
                normal,
                radius,
            } => radial(&(x - center), &normal).0 - radius,
            _ => self.residual(x),
        }
    }

    /// The residual of x: its signed distance to the element (positive away from the axis or
    /// center, along the normal of a plane or 2-D line; unsigned for a 3-D line; for a circle
    /// in space √(h² + e²) signed by e, with h the height over its plane and e the in-plane
    /// distance).
    pub fn residual(&self, x: &Vector3<f64>) -> f64 {
        match *self {
            Element::Line2 { point, direction } => {
                let n = Vector3::new(-direction.y, direction.x, 0.0);
                (x - point).xy().dot(&n.xy())
            }
            Element::Line3 { point, direction } => radial(&(x - point), &direction).0,
            Element::Plane { point, normal } => (x - point).dot(&normal),
            Element::Circle {
                center,
                normal,
                radius,
            } => {
                let xt = x - center;
                let h = xt.dot(&normal);
                let e = radial(&xt, &normal).0 - radius;
                e.signum() * (e * e + h * h).sqrt()
            }
            Element::Sphere { center, radius } => (x - center).norm() - radius,
            Element::Cylinder {
                point,
                direction,
                radius,
            } => radial(&(x - point), &direction).0 - radius,
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                let xt = x - point;
                let t = xt.dot(&direction);
                let rho = radial(&xt, &direction).0;
                rho * half_angle.cos() - t * half_angle.sin() - distance
            }
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => {
                let xt = x - center;
                let h = xt.dot(&normal);
                let e = radial(&xt, &normal).0 - major_radius;
                (e * e + h * h).sqrt() - minor_radius
            }
        }
    }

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
        for (i, x) in pts.iter().enumerate() {
            let (di, row) = self.row(x);
            d[i] = di;
            for c in 0..k {
                j[(i, c)] = row[c];
            }
        }
        (d, j)
    }

    /// One residual and its gradient with respect to the local parameters (≤ 7 entries).
    pub(crate) fn row(&self, x: &Vector3<f64>) -> (f64, [f64; 7]) {
        let mut g = [0.0; 7];
        match *self {
            Element::Line2 { point, direction } => {
                // Parameters: the normal's angle, the offset along the normal.
                let n = Vector3::new(-direction.y, direction.x, 0.0);
                let xt = (x - point).xy();
                g[0] = -xt.dot(&direction.xy());
                g[1] = -1.0;
                (xt.dot(&n.xy()), g)
            }
            Element::Line3 { point, direction } => {
                (axis_distance_gradient(x, &point, &direction, &mut g), g)
            }
            Element::Plane { point, normal } => {
                let (t1, t2) = tangents(&normal);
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
                let rho = axis_distance_gradient(x, &point, &direction, &mut g);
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
                let (t1, t2) = tangents(&a);
                let xt = x - point;
                let (rho, u) = radial(&xt, &a);
                let t = xt.dot(&a);
                let (s, c) = half_angle.sin_cos();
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
                let (t1, t2) = tangents(&n);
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

    /// The element with its point moved along its axis (a plane's: in the plane) to the
    /// projection of `centroid` (the NIST convention), its direction made canonical (a cone's toward the wider end), the cone's
    /// orthogonal distance adjusted to the new point.
    pub(crate) fn canonical(&self, centroid: &Vector3<f64>) -> Self {
        let along = |p: &Vector3<f64>, a: &Vector3<f64>| p + a * a.dot(&(centroid - p));
        match *self {
            Element::Line2 { point, direction } => Element::Line2 {
                point: along(&point, &direction),
                direction,
            },
            Element::Line3 { point, direction } => Element::Line3 {
                point: along(&point, &direction),
                direction,
            },
            Element::Cylinder {
                point,
                direction,
                radius,
            } => Element::Cylinder {
                point: along(&point, &direction),
                direction,
                radius,
            },
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                // The same surface: (a, φ + π, −s) (the residual negated, so reduced to
                // |φ| ≤ π/2, where it is positive away from the axis) and (−a, −φ, s) (a
                // negative half-angle is the axis reversed).
                let mut phi = (half_angle + core::f64::consts::PI)
                    .rem_euclid(core::f64::consts::TAU)
                    - core::f64::consts::PI;
                let mut distance = distance;
                if phi.abs() > core::f64::consts::FRAC_PI_2 {
                    phi -= core::f64::consts::PI.copysign(phi);
                    distance = -distance;
                }
                let (a, phi) = if phi < 0.0 {
                    (-direction, -phi)
                } else {
                    (direction, phi)
                };
                let tau = a.dot(&(centroid - point));
                Element::Cone {
                    point: point + a * tau,
                    direction: a,
                    half_angle: phi,
                    distance: distance + tau * phi.sin(),
                }
            }
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius: minor_radius.abs(),
            },
            Element::Plane { point, normal } => Element::Plane {
                point: centroid - normal * normal.dot(&(centroid - point)),
                normal,
            },
            other => other,
        }
    }

    /// The element in other coordinates: x ↦ x̄ + s·x (positions scaled and moved, sizes scaled,
    /// angles kept).
    pub(crate) fn denormalized(&self, origin: &Vector3<f64>, s: f64) -> Self {
        let p = |x: &Vector3<f64>| origin + x * s;
        match *self {
            Element::Line2 { point, direction } => Element::Line2 {
                point: p(&point),
                direction,
            },
            Element::Line3 { point, direction } => Element::Line3 {
                point: p(&point),
                direction,
            },
            Element::Plane { point, normal } => Element::Plane {
                point: p(&point),
                normal,
            },
            Element::Circle {
                center,
                normal,
                radius,
            } => Element::Circle {
                center: p(&center),
                normal,
                radius: radius * s,
            },
            Element::Sphere { center, radius } => Element::Sphere {
                center: p(&center),
                radius: radius * s,
            },
            Element::Cylinder {
                point,
                direction,
                radius,
            } => Element::Cylinder {
                point: p(&point),
                direction,
                radius: radius * s,
            },
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => Element::Cone {
                point: p(&point),
                direction,
                half_angle,
                distance: distance * s,
            },
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => Element::Torus {
                center: p(&center),
                normal,
                major_radius: major_radius * s,
                minor_radius: minor_radius * s,
            },
        }
    }

    /// True when every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.parameters().iter().all(|x| x.is_finite())
    }

    /// The parameters as one vector (point or center, direction or normal, sizes), for
    /// uncertainty propagation and comparisons.
    pub fn parameters(&self) -> Vec<f64> {
        let v = |x: &Vector3<f64>| [x.x, x.y, x.z];
        match self {
            Element::Line2 { point, direction } | Element::Line3 { point, direction } => {
                [v(point), v(direction)].concat()
            }
            Element::Plane { point, normal } => [v(point), v(normal)].concat(),
            Element::Circle {
                center,
                normal,
                radius,
            } => [&v(center)[..], &v(normal)[..], &[2.0 * radius]].concat(),
            Element::Sphere { center, radius } => [&v(center)[..], &[2.0 * radius]].concat(),
            Element::Cylinder {
                point,
                direction,
                radius,
            } => [&v(point)[..], &v(direction)[..], &[2.0 * radius]].concat(),
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => [
                &v(point)[..],
                &v(direction)[..],
                &[distance / half_angle.cos(), *half_angle],
            ]
            .concat(),
            Element::Torus {
                center,
                normal,
                major_radius,
                minor_radius,
            } => [
                &v(center)[..],
                &v(normal)[..],
                &[*major_radius, *minor_radius],
            ]
            .concat(),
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
