//! Starting estimates that work from any data: principal axes, algebraic (Kåsa) circle and
//! sphere fits, and for cylinders, cones and tori a few candidate axes, each screened by a short
//! Gauss–Newton run.

use super::element::{tangents, Element};
use super::gauss::solve_least_squares;
use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};

/// At most `n` of the points, evenly strided (all of them when there are fewer).
pub(crate) fn subsample(pts: &[Vector3<f64>], n: usize) -> Vec<Vector3<f64>> {
    if pts.len() <= n {
        return pts.to_vec();
    }
    (0..n).map(|i| pts[i * pts.len() / n]).collect()
}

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

/// Candidate axis directions for surfaces of revolution: the principal axes (near-equal
/// variances leave them arbitrary: a cylinder as long as its diameter ·0.8) and the axes of
/// [`revolution_axes`].
fn candidate_axes(pts: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    principal_axes(pts)
        .iter()
        .map(|(_, a)| *a)
        .chain(revolution_axes(pts).into_iter().map(|(_, a)| a))
        .collect()
}

/// Candidate starts for a cylinder: about each of [`candidate_axes`].
pub(crate) fn cylinder_starts(pts: &[Vector3<f64>]) -> Vec<Element> {
    candidate_axes(pts)
        .iter()
        .filter_map(|a| cylinder_about(pts, a))
        .collect()
}

/// Candidate starts for a cone, the 16 best by their sum of squares: about each of
/// [`candidate_axes`] (both senses), half-angles from 0°
/// to 70°, the radius at the point from the axis's algebraic circle.
pub(crate) fn cone_starts(pts: &[Vector3<f64>]) -> Vec<Element> {
    let mut out = Vec::new();
    for a0 in candidate_axes(pts) {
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
    // Up to 72 candidates: the 16 of least sum of squares (on at most 256 of the points) go on
    // to the screen.
    let few = subsample(pts, 256);
    let mut scored: Vec<(f64, Element)> = out
        .into_iter()
        .map(|e| (few.iter().map(|p| e.residual(p).powi(2)).sum::<f64>(), e))
        .filter(|(f, _)| f.is_finite())
        .collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    scored.into_iter().take(16).map(|(_, e)| e).collect()
}

/// A torus with axis direction `n` (through `point`, or by default through the algebraic
/// circle of the points projected on n⊥): the algebraic circle of the points in the meridian
/// half-plane (distance from the axis, height along it) gives the tube's circle: R, the
/// center's height and r.
pub(crate) fn torus_about(
    pts: &[Vector3<f64>],
    n: &Vector3<f64>,
    point: Option<Vector3<f64>>,
) -> Option<Element> {
    let point = match point {
        Some(p) => p,
        None => match cylinder_about(pts, n)? {
            Element::Cylinder { point, .. } => point,
            _ => return None,
        },
    };
    let meridian: Vec<Vector2<f64>> = pts
        .iter()
        .map(|p| {
            let x = p - point;
            let h = n.dot(&x);
            Vector2::new((x - n * h).norm(), h)
        })
        .collect();
    let (c, r) = kasa_circle(&meridian)?;
    (c.x > 0.0).then(|| Element::Torus {
        center: point + n * c.y,
        normal: *n,
        major_radius: c.x,
        minor_radius: r,
    })
}

/// Unit normals of the surface through the points: at each, its `k` nearest neighbours
/// (brute force, O(m²)) in the frame of their principal axes, the height over the best plane
/// fitted by a quadratic z = a + bx + cy + dx² + exy + fy² (a plane's normal is off by about
/// the curvature times the neighbourhood's radius; the quadratic's is not), the normal that of
/// the quadratic at the point. Falls back to the plane's normal when the quadratic is
/// undetermined.
fn local_normals(pts: &[Vector3<f64>], k: usize) -> Vec<Vector3<f64>> {
    let mut order: Vec<(f64, usize)> = Vec::with_capacity(pts.len());
    pts.iter()
        .map(|p| {
            order.clear();
            order.extend(
                pts.iter()
                    .enumerate()
                    .map(|(j, q)| ((q - p).norm_squared(), j)),
            );
            let k = k.min(order.len() - 1);
            order.select_nth_unstable_by(k, |a, b| a.0.total_cmp(&b.0));
            let near: Vec<Vector3<f64>> = order[..=k].iter().map(|(_, j)| pts[*j] - p).collect();
            let c = near.iter().sum::<Vector3<f64>>() / near.len() as f64;
            let centered: Vec<Vector3<f64>> = near.iter().map(|q| q - c).collect();
            let ax = principal_axes(&centered);
            let (u, v, w) = (ax[0].1, ax[1].1, ax[2].1);
            if near.len() < 6 {
                return w;
            }
            let a = DMatrix::from_fn(near.len(), 6, |i, col| {
                let (x, y) = (near[i].dot(&u), near[i].dot(&v));
                [1.0, x, y, x * x, x * y, y * y][col]
            });
            let b = DVector::from_fn(near.len(), |i, _| near[i].dot(&w));
            match solve_least_squares(a, b) {
                // The point itself is the origin of the local frame: the gradient is (b, c).
                Some(q) => (w - u * q[1] - v * q[2]).normalize(),
                None => w,
            }
        })
        .collect()
}

/// Candidate axes of a surface of revolution through the points: its normal lines all meet
/// the axis, (xᵢ × nᵢ)·a + nᵢ·c̄ = 0 with (a, c̄ = q × a) the axis's Plücker coordinates
/// (Pottmann and Randrup's linear line complex of pitch 0), solved in the least-squares sense
/// with |a| = 1: c̄ = −C⁻¹Bᵀa eliminated, a an eigenvector of the Schur complement A − BC⁻¹Bᵀ.
/// All three eigenvectors are returned, smallest eigenvalue first: on a patch of a thin tube
/// the normals nearly meet the tube's own axis too, and estimated normals may rank it first.
/// Each is (the axis point nearest the origin, a); empty when the normals do not fix an axis
/// (a plane or a sphere) or there are fewer than 8 points.
pub(crate) fn revolution_axes(pts: &[Vector3<f64>]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    if pts.len() < 8 {
        return Vec::new();
    }
    // The normals' neighbour search is O(m²): a start needs no more than 256 points.
    let sub = subsample(pts, 256);
    let pts = &sub[..];
    let normals = local_normals(pts, 12);
    let (mut a, mut b, mut c) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
    for (x, n) in pts.iter().zip(&normals) {
        let l = x.cross(n);
        a += l * l.transpose();
        b += l * n.transpose();
        c += n * n.transpose();
    }
    let Some(cinv) = c.try_inverse() else {
        return Vec::new();
    };
    let schur = a - b * cinv * b.transpose();
    let Some(e) = schur.try_symmetric_eigen(f64::EPSILON, lie::MAX_SWEEPS) else {
        return Vec::new();
    };
    let mut order = [0, 1, 2];
    order.sort_by(|i, j| e.eigenvalues[*i].total_cmp(&e.eigenvalues[*j]));
    order
        .iter()
        .filter_map(|&i| {
            let dir = e.eigenvectors.column(i).normalize();
            let moment = -cinv * b.transpose() * dir;
            let point = dir.cross(&moment);
            dir.iter()
                .chain(point.iter())
                .all(|v| v.is_finite())
                .then_some((point, dir))
        })
        .collect()
}

/// Directions spread evenly over a hemisphere (a Fibonacci lattice).
fn hemisphere(count: usize) -> impl Iterator<Item = Vector3<f64>> {
    let golden = core::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..count).map(move |i| {
        let z = (i as f64 + 0.5) / count as f64;
        let rho = (1.0 - z * z).sqrt();
        let w = golden * i as f64;
        Vector3::new(rho * w.cos(), rho * w.sin(), z)
    })
}

/// Candidate starts for a torus: [`torus_about`] the axes of [`revolution_axes`] (from local
/// normals; a partial torus's principal axes need not be near its axis), each principal axis
/// and 48 directions over the hemisphere, ordered by the sum of squares of the algebraic
/// estimate (all are screened). Measured on 1000 reference sets of 40 points on a 90° × 180°
/// patch: the least-squares sets all converge; of the Chebyshev sets 1 starts in a wrong basin.
/// Keeping only the best 6 by that sum missed more (9 of 1000), and so did ranking directions
/// by the profile of the sum of squares with the direction held (it favours degenerate tori,
/// R → 0 or r ≈ R, that mimic a sphere).
pub(crate) fn torus_starts(pts: &[Vector3<f64>]) -> Vec<Element> {
    let revolution = revolution_axes(pts)
        .into_iter()
        .filter_map(|(q, a)| torus_about(pts, &a, Some(q)));
    let mut scored: Vec<(f64, Element)> = principal_axes(pts)
        .iter()
        .map(|(_, n)| *n)
        .chain(hemisphere(48))
        .filter_map(|n| torus_about(pts, &n, None))
        .map(|e| (pts.iter().map(|p| e.residual(p).powi(2)).sum::<f64>(), e))
        .filter(|(f, e)| f.is_finite() && e.is_finite())
        .collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    revolution
        .chain(scored.into_iter().map(|(_, e)| e))
        .collect()
}
