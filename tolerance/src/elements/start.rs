//! Starting estimates that work from any data: principal axes, algebraic (Kåsa) circle and
//! sphere fits, and for cylinders, cones and tori a few candidate axes, each screened by a short
//! Gauss–Newton run.

use super::gauss::solve_least_squares;
use super::geometry::{tangents, Element};
use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};

/// The principal axes of centered points: (variance, unit direction), largest first.
pub(crate) fn principal_axes(pts: &[Vector3<f64>]) -> [(f64, Vector3<f64>); 3] {
    let mut m = Matrix3::zeros();
    for p in pts {
        m += p * p.transpose();
    }
    m /= pts.len().max(1) as f64;
    let fallback = [
        (0.0, Vector3::x()),
        (0.0, Vector3::y()),
        (0.0, Vector3::z()),
    ];
    let Some(e) = m.try_symmetric_eigen(f64::EPSILON, lie::MAX_SWEEPS) else {
        return fallback;
    };
    let mut v: Vec<(f64, Vector3<f64>)> = (0..3)
        .map(|i| {
            (
                e.eigenvalues[i].max(0.0),
                e.eigenvectors.column(i).into_owned(),
            )
        })
        .collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    [v[0], v[1], v[2]]
}

/// The algebraic circle through 2-D points: |x|² = 2c·x + (r² − |c|²) in the least-squares
/// sense.
pub(crate) fn kasa_circle(pts: &[Vector2<f64>]) -> Option<(Vector2<f64>, f64)> {
    let a = DMatrix::from_fn(pts.len(), 3, |i, j| match j {
        0 => 2.0 * pts[i].x,
        1 => 2.0 * pts[i].y,
        _ => 1.0,
    });
    let b = DVector::from_fn(pts.len(), |i, _| pts[i].norm_squared());
    let x = solve_least_squares(a, b)?;
    let c = Vector2::new(x[0], x[1]);
    let r2 = x[2] + c.norm_squared();
    (r2 > 0.0).then(|| (c, r2.sqrt()))
}

/// The algebraic sphere.
pub(crate) fn kasa_sphere(pts: &[Vector3<f64>]) -> Option<(Vector3<f64>, f64)> {
    let a = DMatrix::from_fn(pts.len(), 4, |i, j| match j {
        0..=2 => 2.0 * pts[i][j],
        _ => 1.0,
    });
    let b = DVector::from_fn(pts.len(), |i, _| pts[i].norm_squared());
    let x = solve_least_squares(a, b)?;
    let c = Vector3::new(x[0], x[1], x[2]);
    let r2 = x[3] + c.norm_squared();
    (r2 > 0.0).then(|| (c, r2.sqrt()))
}

/// A cylinder with axis direction `a`: the algebraic circle of the points projected on a⊥.
pub(crate) fn cylinder_about(pts: &[Vector3<f64>], a: &Vector3<f64>) -> Option<Element> {
    let (t1, t2) = tangents(a);
    let flat: Vec<Vector2<f64>> = pts
        .iter()
        .map(|p| Vector2::new(p.dot(&t1), p.dot(&t2)))
        .collect();
    let (c, r) = kasa_circle(&flat)?;
    Some(Element::Cylinder {
        point: t1 * c.x + t2 * c.y,
        direction: *a,
        radius: r,
    })
}

/// Candidate starts for a cylinder: about each principal axis.
pub(crate) fn cylinder_starts(pts: &[Vector3<f64>]) -> Vec<Element> {
    principal_axes(pts)
        .iter()
        .filter_map(|(_, a)| cylinder_about(pts, a))
        .collect()
}

/// Candidate starts for a cone: about each principal axis (both senses), half-angles from 0°
/// to 70°, the radius at the point from the axis's algebraic circle.
pub(crate) fn cone_starts(pts: &[Vector3<f64>]) -> Vec<Element> {
    let mut out = Vec::new();
    for (_, a0) in principal_axes(pts) {
        for a in [a0, -a0] {
            let Some(Element::Cylinder { point, radius, .. }) = cylinder_about(pts, &a) else {
                continue;
            };
            for deg in [0.0f64, 10.0, 25.0, 40.0, 55.0, 70.0] {
                let phi = deg.to_radians();
                out.push(Element::Cone {
                    point,
                    direction: a,
                    half_angle: phi,
                    distance: radius * phi.cos(),
                });
            }
        }
    }
    out
}

/// Candidate starts for a torus: the axis along each principal axis, the center at the
/// centroid, R the mean distance from the axis, r the RMS distance from the tube's circle.
pub(crate) fn torus_starts(pts: &[Vector3<f64>]) -> Vec<Element> {
    principal_axes(pts)
        .iter()
        .filter_map(|(_, n)| {
            let rho: Vec<f64> = pts.iter().map(|p| (p - n * n.dot(p)).norm()).collect();
            let big = rho.iter().sum::<f64>() / rho.len().max(1) as f64;
            let small = (pts
                .iter()
                .zip(&rho)
                .map(|(p, r)| (r - big).powi(2) + n.dot(p).powi(2))
                .sum::<f64>()
                / pts.len().max(1) as f64)
                .sqrt();
            (big > 0.0 && small > 0.0).then_some(Element::Torus {
                center: Vector3::zeros(),
                normal: *n,
                major_radius: big,
                minor_radius: small,
            })
        })
        .collect()
}
