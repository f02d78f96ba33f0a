//! The datum reference frame: the map from the model's nominal datum geometry to the simulated
//! datums (in order of precedence), and the motions each datum fixes and the frame leaves free.

use super::datum::Simulated;
use super::nominal::Nominal;
use lie::subalgebra::tangents;
use lie::{Twist, SE3, SO3};
use nalgebra::{Matrix3, Vector3};

/// The datum reference frame: the map from the model's nominal datum geometry to the simulated
/// datums, and the motions each datum fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// nominal → simulated (both in the approximate frame's coordinates).
    pub map: SE3<f64>,
    /// Per datum, the twists it fixed (model frame, (v, ω)).
    pub fixed: Vec<Vec<Twist<f64>>>,
    /// The motions no datum fixed (model frame).
    pub free: Vec<Twist<f64>>,
}

/// The rotation taking a onto a' exactly and b as close to b' as it allows.
fn rotation_from(
    a: &Vector3<f64>,
    a2: &Vector3<f64>,
    b: Option<(&Vector3<f64>, &Vector3<f64>)>,
) -> Matrix3<f64> {
    let basis = |x: &Vector3<f64>, y: Option<&Vector3<f64>>| {
        let e1 = x.normalize();
        let e2 = match y {
            Some(y) => (y - e1 * e1.dot(y)).normalize(),
            None => tangents(&e1).0,
        };
        Matrix3::from_columns(&[e1, e2, e1.cross(&e2)])
    };
    match b {
        Some((b, b2)) => basis(a2, Some(b2)) * basis(a, Some(b)).transpose(),
        None => {
            // The smallest rotation taking a onto a'.
            let (a, a2) = (a.normalize(), a2.normalize());
            let axis = a.cross(&a2);
            let s = axis.norm();
            let c = a.dot(&a2);
            if s < 1e-15 {
                if c > 0.0 {
                    Matrix3::identity()
                } else {
                    let t = tangents(&a).0;
                    Matrix3::identity() * -1.0 + t * t.transpose() * 2.0
                }
            } else {
                *SO3::exp(&(axis / s * s.atan2(c))).matrix()
            }
        }
    }
}

/// Builds the frame from the datums in order (nominal, simulated).
pub(super) fn frame(datums: &[(Nominal, Simulated)], length_scale: f64) -> Frame {
    // Directions (nominal, simulated) and located points in order.
    let mut dirs: Vec<(usize, Vector3<f64>, Vector3<f64>)> = Vec::new();
    let mut located: Vec<(usize, Vector3<f64>, Vector3<f64>)> = Vec::new();
    for (k, (n, s)) in datums.iter().enumerate() {
        match (n, s) {
            (Nominal::Plane { normal: a, .. }, Simulated::Plane { normal: b, .. }) => {
                dirs.push((k, *a, *b))
            }
            (
                Nominal::Axis {
                    direction: a,
                    point: p,
                    ..
                },
                Simulated::Axis {
                    direction: b,
                    point: q,
                    ..
                },
            ) => {
                dirs.push((k, *a, *b));
                located.push((k, *p, *q));
            }
            (Nominal::Point { center: p, .. }, Simulated::Point { center: q, .. }) => {
                located.push((k, *p, *q))
            }
            _ => {}
        }
    }
    let mut fixed: Vec<Vec<Twist<f64>>> = vec![Vec::new(); datums.len()];
    let location = |k: usize| match datums[k].0 {
        Nominal::Plane { point, .. } => point,
        Nominal::Axis { point, .. } => point,
        Nominal::Point { center, .. } => center,
        Nominal::Other => Vector3::zeros(),
    };
    let rot_twist = |w: Vector3<f64>, p: Vector3<f64>| Twist::new(p.cross(&w), w);
    let mut r = Matrix3::identity();
    let mut rot_free: Vec<Vector3<f64>> = vec![Vector3::x(), Vector3::y(), Vector3::z()];
    if let Some(&(k1, a, a2)) = dirs.first() {
        let (t1, t2) = tangents(&a);
        fixed[k1].extend([rot_twist(t1, location(k1)), rot_twist(t2, location(k1))]);
        rot_free = vec![a];
        // The second independent direction, else a clocking vector between located features.
        let second = dirs[1..]
            .iter()
            .find(|(_, b, _)| b.cross(&a).norm() > 1e-6)
            .map(|&(k, b, b2)| (k, b, b2))
            .or_else(|| {
                located.windows(2).find_map(|w| {
                    let (k, p1, q1) = w[0];
                    let (l, p2, q2) = w[1];
                    let v = p2 - p1;
                    let v2 = q2 - q1;
                    let v = v - a * a.dot(&v);
                    (v.norm() > 1e-9 * length_scale).then_some((k.max(l), v, v2))
                })
            });
        r = rotation_from(&a, &a2, second.as_ref().map(|(_, b, b2)| (b, b2)));
        if let Some((k2, _, _)) = second {
            fixed[k2].push(rot_twist(a, location(k2)));
            rot_free.clear();
        }
    }
    // Translation: the offset equations in order, each kept by the later ones.
    let mut t = Vector3::zeros();
    let mut used: Vec<Vector3<f64>> = Vec::new();
    for (k, (n, s)) in datums.iter().enumerate() {
        let rows: Vec<(Vector3<f64>, f64)> = match (n, s) {
            (Nominal::Plane { point, .. }, Simulated::Plane { point: q, normal }) => {
                vec![(*normal, normal.dot(&(q - r * point)))]
            }
            (
                Nominal::Axis { point, .. },
                Simulated::Axis {
                    point: q,
                    direction,
                    ..
                },
            ) => {
                let (e1, e2) = tangents(direction);
                vec![
                    (e1, e1.dot(&(q - r * point))),
                    (e2, e2.dot(&(q - r * point))),
                ]
            }
            (Nominal::Point { center, .. }, Simulated::Point { center: q, .. }) => {
                let w = q - r * center;
                vec![
                    (Vector3::x(), w.x),
                    (Vector3::y(), w.y),
                    (Vector3::z(), w.z),
                ]
            }
            _ => vec![],
        };
        for (a, b) in rows {
            let mut p = a;
            for u in &used {
                p -= u * u.dot(&p);
            }
            if p.norm() < 1e-6 {
                continue;
            }
            // Move t along p (orthogonal to every earlier equation) until aᵀt = b.
            t += p * ((b - a.dot(&t)) / a.dot(&p));
            let pu = p.normalize();
            used.push(pu);
            // In the model frame: translation along Rᵀp.
            fixed[k].push(Twist::new(r.transpose() * pu, Vector3::zeros()));
        }
    }
    let mut free: Vec<Twist<f64>> = Vec::new();
    let mut trans_free = vec![Vector3::x(), Vector3::y(), Vector3::z()];
    for u in &used {
        let um = r.transpose() * u;
        trans_free = trans_free
            .into_iter()
            .map(|v| v - um * um.dot(&v))
            .collect();
    }
    // An orthonormal basis of what is left of the translations.
    let mut basis: Vec<Vector3<f64>> = Vec::new();
    for v in trans_free {
        let mut w = v;
        for b in &basis {
            w -= b * b.dot(&w);
        }
        if w.norm() > 1e-6 {
            basis.push(w.normalize());
        }
    }
    free.extend(basis.into_iter().map(|v| Twist::new(v, Vector3::zeros())));
    let origin = datums
        .first()
        .map(|_| location(0))
        .unwrap_or_else(Vector3::zeros);
    free.extend(rot_free.into_iter().map(|w| rot_twist(w, origin)));
    Frame {
        map: SE3::from_parts(SO3::from_matrix_unchecked(r), t),
        fixed,
        free,
    }
}
