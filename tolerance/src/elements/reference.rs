//! Reference data with known exact solutions, by the null-space method (feature `fixtures`):
//! points on a chosen element, moved along their normals so that the chosen element is the
//! optimum of the fit by construction.
//!
//! - **Gaussian:** the offsets ε lie in the null space of Jᵀ (J the Jacobian of the residuals
//!   with respect to the element's local parameters, at the offset points), so Jᵀd = 0 — the
//!   first-order condition of least squares — holds at the chosen element; ε is recomputed with J
//!   at the offset points until it is consistent (cones and tori: J depends on the offsets).
//!   Lines: offsets ⊥ the line with Σ w_i = 0 and Σ t_i w_i = 0.
//! - **Chebyshev:** k + 1 critical points at deviations s_i·h whose signs are those of the null
//!   vector μ of J_cᵀ (so 0 = Σ |μ_i| s_i J_i: the chosen element is a stationary point of
//!   max |d|, strongly unique at this vertex), the other points strictly inside (|d| ≤ 0.9 h).
//!   A 3-D line's distances are unsigned: its k + 1 critical points lie at distance h and need
//!   μ > 0.
//! - **Inscribed / circumscribed:** k contact points on the element with λ = −J_c⁻ᵀ e_r > 0
//!   (the KKT conditions of max r with d_i ≥ 0 and of min r with d_i ≤ 0), the other points
//!   outside (inscribed) or inside (circumscribed).
//!
//! Elements are placed up to 10³ from the origin, and Gaussian and Chebyshev sets include
//! partial features (arcs of 10°-90°, cylinder patches of 30°, spherical caps, short cones).

use super::element::{tangents, Element};
use super::gauss::solve_least_squares;
use super::kind::ElementKind;
use super::FitMethod;
use lie::random::Rng;
use nalgebra::{DMatrix, DVector, Vector3};

/// One reference data set.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ReferenceSet {
    /// The element fitted.
    pub kind: ElementKind,
    /// The method whose optimum the set is built for.
    pub method: FitMethod,
    /// The points.
    pub points: Vec<Vector3<f64>>,
    /// The exact solution (in the conventions of the fits: the axis point is the projection of
    /// the data centroid).
    pub element: Element,
    /// Chebyshev sets: the zone's half-width h (max |d| at the solution).
    pub zone: Option<f64>,
    /// True for a partial feature.
    pub partial: bool,
    /// The scale of the tolerances: the element's size (the radius of a circle, sphere or
    /// cylinder, a cone's radius at its point, a torus's major radius) or the data's RMS radius
    /// about its centroid, whichever is larger.
    pub scale: f64,
    /// The relative change of the solution that rounding the points to f64 can cause:
    /// √m·u·max|x|/(σ_min·scale), σ_min the smallest singular value of the matrix that
    /// determines the solution (the Jacobian of all residuals for a Gaussian set, of the
    /// critical set with the zone's column for a Chebyshev set, of the contacts for a one-sided
    /// set) in coordinates centered at the centroid and scaled by `scale`. The exact solution of
    /// the stored points is the constructed one only to within this.
    pub sensitivity: f64,
}

/// A point of the element's surface with its unit normal (the direction in which the residual
/// grows at unit rate).
type Sample = (Vector3<f64>, Vector3<f64>);

fn unit_vector(rng: &mut Rng) -> Vector3<f64> {
    rng.unit_vector()
}

/// A random element of `kind` placed up to 10³ from the origin.
fn random_element(kind: ElementKind, rng: &mut Rng) -> Element {
    let far = Vector3::new(
        rng.range(-1000.0, 1000.0),
        rng.range(-1000.0, 1000.0),
        rng.range(-1000.0, 1000.0),
    );
    let a = unit_vector(rng);
    match kind {
        ElementKind::Line2 => {
            let t = rng.range(0.0, core::f64::consts::TAU);
            Element::Line2 {
                point: Vector3::new(far.x, far.y, 0.0),
                direction: Vector3::new(t.cos(), t.sin(), 0.0),
            }
        }
        ElementKind::Line3 => Element::Line3 {
            point: far,
            direction: a,
        },
        ElementKind::Plane => Element::Plane {
            point: far,
            normal: a,
        },
        ElementKind::Circle2 => Element::Circle {
            center: Vector3::new(far.x, far.y, 0.0),
            normal: Vector3::z(),
            radius: rng.range(5.0, 50.0),
        },
        ElementKind::Circle3 => Element::Circle {
            center: far,
            normal: a,
            radius: rng.range(5.0, 50.0),
        },
        ElementKind::Sphere => Element::Sphere {
            center: far,
            radius: rng.range(5.0, 50.0),
        },
        ElementKind::Cylinder => Element::Cylinder {
            point: far,
            direction: a,
            radius: rng.range(5.0, 50.0),
        },
        ElementKind::Cone => Element::Cone {
            point: far,
            direction: a,
            half_angle: rng.range(5f64.to_radians(), 60f64.to_radians()),
            distance: rng.range(5.0, 40.0),
        },
        ElementKind::Torus => {
            let big = rng.range(20.0, 60.0);
            Element::Torus {
                center: far,
                normal: a,
                major_radius: big,
                minor_radius: rng.range(2.0, 0.5 * big),
            }
        }
    }
}

/// `m` surface samples of `e` with their normals, over the whole feature or a part of it:
/// arcs of 10°, 30° or 90°, a spherical cap of half-angle 30°, a torus patch of 90° × 180°,
/// and `narrow` (the least-squares sets) a cylinder patch of 30° and a cone patch of 10°-90°
/// around and 10 long, otherwise (Chebyshev sets) 90° and 20 long. On the narrow patches the
/// minimum zone has several local optima within 1e-5 of each other (seen: a 30° cylinder patch
/// whose constructed zone a different cylinder undercuts by 3e-6), so the constructed element
/// would be a local but not the global Chebyshev optimum.
fn samples(e: &Element, m: usize, partial: bool, narrow: bool, rng: &mut Rng) -> Vec<Sample> {
    let span = |rng: &mut Rng| {
        if partial {
            [10.0f64, 30.0, 90.0][(rng.next_u64() % 3) as usize].to_radians()
        } else {
            core::f64::consts::TAU
        }
    };
    let mut out = Vec::with_capacity(m);
    match *e {
        Element::Line2 { point, direction } => {
            let n = Vector3::new(-direction.y, direction.x, 0.0);
            for _ in 0..m {
                out.push((point + direction * rng.range(-40.0, 40.0), n));
            }
        }
        Element::Line3 { point, direction } => {
            for _ in 0..m {
                let (t1, t2) = tangents(&direction);
                let w = rng.range(0.0, core::f64::consts::TAU);
                out.push((
                    point + direction * rng.range(-40.0, 40.0),
                    t1 * w.cos() + t2 * w.sin(),
                ));
            }
        }
        Element::Plane { point, normal } => {
            let (t1, t2) = tangents(&normal);
            let (a, b) = if partial { (40.0, 4.0) } else { (40.0, 40.0) };
            for _ in 0..m {
                out.push((
                    point + t1 * rng.range(-a, a) + t2 * rng.range(-b, b),
                    normal,
                ));
            }
        }
        Element::Circle {
            center,
            normal,
            radius,
        } => {
            let (t1, t2) = tangents(&normal);
            let (a0, s) = (rng.range(0.0, 6.3), span(rng));
            for _ in 0..m {
                let w = a0 + rng.range(0.0, s);
                let u = t1 * w.cos() + t2 * w.sin();
                out.push((center + u * radius, u));
            }
        }
        Element::Sphere { center, radius } => {
            // Full sphere, or a cap of half-angle 30°.
            let axis = rng.unit_vector();
            for _ in 0..m {
                let u = loop {
                    let u = rng.unit_vector();
                    if !partial || u.dot(&axis) > 30f64.to_radians().cos() {
                        break u;
                    }
                };
                out.push((center + u * radius, u));
            }
        }
        Element::Cylinder {
            point,
            direction,
            radius,
        } => {
            let (t1, t2) = tangents(&direction);
            let s = if partial {
                if narrow { 30f64 } else { 90.0 }.to_radians()
            } else {
                core::f64::consts::TAU
            };
            let a0 = rng.range(0.0, 6.3);
            for _ in 0..m {
                let w = a0 + rng.range(0.0, s);
                let u = t1 * w.cos() + t2 * w.sin();
                out.push((point + direction * rng.range(-30.0, 30.0) + u * radius, u));
            }
        }
        Element::Cone {
            point,
            direction,
            half_angle,
            distance,
        } => {
            // The radius at axial position t is (s + t sin φ)/cos φ > 0.
            let (sn, cs) = half_angle.sin_cos();
            let apex = -distance / sn;
            let (t0, t1) = match (partial, narrow) {
                (true, true) => (apex * 0.5, apex * 0.5 + 10.0),
                (true, false) => (apex * 0.5, apex * 0.5 + 20.0),
                _ => (apex * 0.8, 30.0),
            };
            let (e1, e2) = tangents(&direction);
            let s = if partial && !narrow {
                90f64.to_radians()
            } else {
                span(rng)
            };
            let a0 = rng.range(0.0, 6.3);
            for _ in 0..m {
                let t = rng.range(t0, t1);
                let rho = (distance + t * sn) / cs;
                let w = a0 + rng.range(0.0, s);
                let u = e1 * w.cos() + e2 * w.sin();
                out.push((point + direction * t + u * rho, u * cs - direction * sn));
            }
        }
        Element::Torus {
            center,
            normal,
            major_radius,
            minor_radius,
        } => {
            let (e1, e2) = tangents(&normal);
            let (s1, s2) = if partial {
                (90f64.to_radians(), core::f64::consts::PI)
            } else {
                (core::f64::consts::TAU, core::f64::consts::TAU)
            };
            let (a0, b0) = (rng.range(0.0, 6.3), rng.range(0.0, 6.3));
            for _ in 0..m {
                let w = a0 + rng.range(0.0, s1);
                let v = b0 + rng.range(0.0, s2);
                let u = e1 * w.cos() + e2 * w.sin();
                let nrm = u * v.cos() + normal * v.sin();
                out.push((center + u * major_radius + nrm * minor_radius, nrm));
            }
        }
    }
    out
}

/// z − J(JᵀJ)⁻¹Jᵀz: the component of z in the null space of Jᵀ.
fn null_component(j: &DMatrix<f64>, z: &DVector<f64>) -> Option<DVector<f64>> {
    let coef = solve_least_squares(j.clone(), z.clone())?;
    Some(z - j * coef)
}

fn place(samples: &[Sample], eps: &[f64]) -> Vec<Vector3<f64>> {
    samples
        .iter()
        .zip(eps)
        .map(|((x, n), e)| x + n * *e)
        .collect()
}

/// The RMS radius of points about their centroid.
fn spread(pts: &[Vector3<f64>]) -> (Vector3<f64>, f64) {
    let c = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
    let s = (pts.iter().map(|p| (p - c).norm_squared()).sum::<f64>() / pts.len() as f64).sqrt();
    (c, s)
}

/// The element's size: the radius of a circle, sphere or cylinder, a cone's radius at its
/// point, a torus's major radius; 0 for lines and planes.
fn element_size(e: &Element) -> f64 {
    match *e {
        Element::Circle { radius, .. }
        | Element::Sphere { radius, .. }
        | Element::Cylinder { radius, .. } => radius,
        Element::Cone {
            half_angle,
            distance,
            ..
        } => distance / half_angle.cos(),
        Element::Torus { major_radius, .. } => major_radius,
        _ => 0.0,
    }
}

/// Which rows (and whether the zone's column) determine the solution.
enum Determining<'a> {
    /// Every residual (least squares).
    All,
    /// The critical set with its signs (the zone h is a further unknown).
    Critical(&'a [usize], &'a [f64]),
    /// The contacts (one-sided fits).
    Contacts(&'a [usize]),
}

/// See [`ReferenceSet::sensitivity`]: `work` and `pts` in the frame where the element is
/// fitted (a circle in space: its plane), `stored` the points as stored.
fn sensitivity(
    work: &Element,
    pts: &[Vector3<f64>],
    stored: &[Vector3<f64>],
    rows: Determining,
    scale: f64,
) -> f64 {
    let (c, _) = spread(pts);
    let e = work.denormalized(&(-c / scale), 1.0 / scale);
    let normalized: Vec<Vector3<f64>> = pts.iter().map(|p| (p - c) / scale).collect();
    let pick = |idx: &[usize]| idx.iter().map(|&i| normalized[i]).collect::<Vec<_>>();
    let j = match rows {
        Determining::All => e.linearize(&normalized).1,
        Determining::Contacts(idx) => e.linearize(&pick(idx)).1,
        Determining::Critical(idx, signs) => {
            let jc = e.linearize(&pick(idx)).1;
            let (r, k) = jc.shape();
            DMatrix::from_fn(
                r,
                k + 1,
                |i, col| if col < k { jc[(i, col)] } else { -signs[i] },
            )
        }
    };
    let rows = j.nrows() as f64;
    let Some(svd) = j.try_svd(false, false, 5.0 * f64::EPSILON, lie::MAX_SWEEPS) else {
        return f64::INFINITY;
    };
    let smallest = svd
        .singular_values
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let far = stored.iter().map(|p| p.amax()).fold(0.0f64, f64::max);
    rows.sqrt() * 0.5 * f64::EPSILON * far / (smallest * scale)
}

#[allow(clippy::too_many_arguments)]
fn finish(
    kind: ElementKind,
    method: FitMethod,
    points: Vec<Vector3<f64>>,
    element: Element,
    zone: Option<f64>,
    partial: bool,
    frame: (&Element, &[Vector3<f64>]),
    rows: Determining,
) -> ReferenceSet {
    let (c, spread) = spread(&points);
    let scale = element_size(&element).max(spread);
    let sensitivity = sensitivity(frame.0, frame.1, &points, rows, scale);
    ReferenceSet {
        kind,
        method,
        element: super::canonical(element, &c),
        points,
        zone,
        partial,
        scale,
        sensitivity,
    }
}

/// A Gaussian reference set.
fn gaussian(kind: ElementKind, e: &Element, partial: bool, rng: &mut Rng) -> Option<ReferenceSet> {
    let m = 40;
    if kind == ElementKind::Line3 {
        let Element::Line3 { point, direction } = *e else {
            return None;
        };
        let (t1, t2) = tangents(&direction);
        let t: Vec<f64> = (0..m).map(|_| rng.range(-40.0, 40.0)).collect();
        // Offsets (w1, w2) ⊥ the line, with Σw = 0 and Σ t w = 0 (per component).
        let basis = DMatrix::from_fn(m, 2, |i, c| if c == 0 { 1.0 } else { t[i] });
        let mut pts = Vec::with_capacity(m);
        let w1 = null_component(&basis, &DVector::from_fn(m, |_, _| 0.05 * rng.normal()))?;
        let w2 = null_component(&basis, &DVector::from_fn(m, |_, _| 0.05 * rng.normal()))?;
        for i in 0..m {
            pts.push(point + direction * t[i] + t1 * w1[i] + t2 * w2[i]);
        }
        let frame = pts.clone();
        return Some(finish(
            kind,
            FitMethod::LeastSquares,
            pts,
            *e,
            None,
            partial,
            (e, &frame),
            Determining::All,
        ));
    }
    if kind == ElementKind::Circle3 {
        return circle_in_space_gaussian(e, partial, rng);
    }
    let s = samples(e, m, partial, true, rng);
    let size = spread(&s.iter().map(|p| p.0).collect::<Vec<_>>()).1;
    let z = DVector::from_fn(m, |_, _| 1e-3 * size * rng.normal());
    let mut eps = z.clone();
    for _ in 0..12 {
        let (_, j) = e.linearize(&place(&s, eps.as_slice()));
        eps = null_component(&j, &z)?;
    }
    let pts = place(&s, eps.as_slice());
    let frame = pts.clone();
    Some(finish(
        kind,
        FitMethod::LeastSquares,
        pts,
        *e,
        None,
        partial,
        (e, &frame),
        Determining::All,
    ))
}

/// A circle in space, Gaussian: out-of-plane offsets in the null space of the plane's Jᵀ and
/// in-plane radial offsets in the null space of the circle's, consistent with each other.
fn circle_in_space_gaussian(e: &Element, partial: bool, rng: &mut Rng) -> Option<ReferenceSet> {
    let Element::Circle {
        center,
        normal,
        radius,
    } = *e
    else {
        return None;
    };
    let m = 40;
    let s = samples(e, m, partial, true, rng);
    let plane = Element::Plane {
        point: center,
        normal,
    };
    let (t1, t2) = tangents(&normal);
    let circle = Element::Circle {
        center: Vector3::zeros(),
        normal: Vector3::z(),
        radius,
    };
    let zr = DVector::from_fn(m, |_, _| 1e-3 * radius * rng.normal());
    let zh = DVector::from_fn(m, |_, _| 1e-3 * radius * rng.normal());
    let (mut er, mut eh) = (zr.clone(), zh.clone());
    for _ in 0..12 {
        let pts: Vec<Vector3<f64>> = (0..m)
            .map(|i| s[i].0 + s[i].1 * er[i] + normal * eh[i])
            .collect();
        let (_, jp) = plane.linearize(&pts);
        eh = null_component(&jp, &zh)?;
        let flat: Vec<Vector3<f64>> = pts
            .iter()
            .map(|p| Vector3::new((p - center).dot(&t1), (p - center).dot(&t2), 0.0))
            .collect();
        let (_, jc) = circle.linearize(&flat);
        er = null_component(&jc, &zr)?;
    }
    let pts: Vec<Vector3<f64>> = (0..m)
        .map(|i| s[i].0 + s[i].1 * er[i] + normal * eh[i])
        .collect();
    let flat: Vec<Vector3<f64>> = pts
        .iter()
        .map(|p| Vector3::new((p - center).dot(&t1), (p - center).dot(&t2), 0.0))
        .collect();
    Some(finish(
        ElementKind::Circle3,
        FitMethod::LeastSquares,
        pts,
        *e,
        None,
        partial,
        (&circle, &flat),
        Determining::All,
    ))
}

/// The null vector of J_cᵀ ((k + 1) × k rows): Σ μ_i J_i = 0, |μ| = 1.
fn null_vector(jc: &DMatrix<f64>) -> Option<DVector<f64>> {
    let (rows, _) = jc.shape();
    // The last left singular vector of J_c.
    let svd = jc
        .clone()
        .try_svd(true, false, 5.0 * f64::EPSILON, lie::MAX_SWEEPS)?;
    let u = svd.u?;
    if u.ncols() < rows {
        // Thin SVD: complete by the residual of a random vector.
        let z = DVector::from_fn(rows, |i, _| ((i * 7919 + 13) % 101) as f64 - 50.0);
        let v = &z - &u * (u.transpose() * &z);
        let n = v.norm();
        return (n > 1e-12).then(|| v / n);
    }
    let i = (0..svd.singular_values.len())
        .min_by(|a, b| svd.singular_values[*a].total_cmp(&svd.singular_values[*b]))?;
    Some(u.column(i).into_owned())
}

/// A plane's point and normal.
type PointAndNormal = (Vector3<f64>, Vector3<f64>);

/// The element a reference set is built on: a circle in space is worked in its plane (the
/// in-plane circle about the origin, and the plane's point and normal); any other as it is.
fn in_plane(kind: ElementKind, e: &Element) -> (Element, Option<PointAndNormal>) {
    match (kind, e) {
        (
            ElementKind::Circle3,
            Element::Circle {
                center,
                normal,
                radius,
            },
        ) => (
            Element::Circle {
                center: Vector3::zeros(),
                normal: Vector3::z(),
                radius: *radius,
            },
            Some((*center, *normal)),
        ),
        _ => (*e, None),
    }
}

/// A Chebyshev reference set.
fn chebyshev(kind: ElementKind, e: &Element, partial: bool, rng: &mut Rng) -> Option<ReferenceSet> {
    let m = 40;
    // A circle in space: the plane is the least-squares one, the zone is the in-plane circle's.
    let (work, plane) = in_plane(kind, e);
    let plane = plane.map(|(point, normal)| Element::Plane { point, normal });
    let s = samples(&work, m, partial, false, rng);
    let size = spread(&s.iter().map(|p| p.0).collect::<Vec<_>>()).1;
    let h = 1e-3 * size;
    let k = work.local_dof();
    let unsigned = kind == ElementKind::Line3;
    let critical: Vec<usize> = (0..=k).collect();
    let mut signs = vec![1.0; k + 1];
    let mut eps: Vec<f64> = (0..m)
        .map(|_| {
            if unsigned {
                rng.range(0.0, 0.9 * h)
            } else {
                rng.range(-0.9 * h, 0.9 * h)
            }
        })
        .collect();
    let mut ok = false;
    for _ in 0..6 {
        for (c, &i) in critical.iter().enumerate() {
            eps[i] = signs[c] * h;
        }
        let pts = place(&s, &eps);
        let crit: Vec<Vector3<f64>> = critical.iter().map(|&i| pts[i]).collect();
        let (_, jc) = work.linearize(&crit);
        let mu = null_vector(&jc)?;
        if unsigned {
            let positive = mu.iter().all(|x| *x > 1e-3) || mu.iter().all(|x| *x < -1e-3);
            if !positive {
                return None;
            }
            ok = true;
            break;
        }
        if mu.iter().any(|x| x.abs() < 1e-3) {
            return None;
        }
        let new: Vec<f64> = mu.iter().map(|x| x.signum()).collect();
        if new == signs || new.iter().zip(&signs).all(|(a, b)| a == &-b) {
            // Either sign of μ: flipping every sign gives the same condition.
            for (c, &i) in critical.iter().enumerate() {
                eps[i] = new[c] * h;
            }
            let pts = place(&s, &eps);
            let crit: Vec<Vector3<f64>> = critical.iter().map(|&i| pts[i]).collect();
            let (_, jc) = work.linearize(&crit);
            let mu2 = null_vector(&jc)?;
            let consistent = mu2.iter().zip(&new).all(|(m2, s2)| m2.signum() == *s2)
                || mu2.iter().zip(&new).all(|(m2, s2)| m2.signum() == -*s2);
            if consistent {
                ok = true;
                break;
            }
        }
        signs = new;
    }
    if !ok {
        return None;
    }
    let mut pts = place(&s, &eps);
    let frame = pts.clone();
    let signs: Vec<f64> = critical.iter().map(|&i| eps[i].signum()).collect();
    if let Some(Element::Plane { point, normal }) = plane {
        // Into space: the in-plane points in the plane's frame, with out-of-plane offsets that
        // keep it the least-squares plane.
        let (t1, t2) = tangents(&normal);
        let flat = pts.clone();
        let zh = DVector::from_fn(m, |_, _| 1e-3 * size * rng.normal());
        let mut eh = zh.clone();
        let lift = |eh: &DVector<f64>| -> Vec<Vector3<f64>> {
            flat.iter()
                .enumerate()
                .map(|(i, p)| point + t1 * p.x + t2 * p.y + normal * eh[i])
                .collect()
        };
        for _ in 0..3 {
            let (_, jp) = Element::Plane { point, normal }.linearize(&lift(&eh));
            eh = null_component(&jp, &zh)?;
        }
        pts = lift(&eh);
    }
    Some(finish(
        kind,
        FitMethod::Minimax,
        pts,
        *e,
        Some(h),
        partial,
        (&work, &frame),
        Determining::Critical(&critical, &signs),
    ))
}

/// An inscribed or circumscribed reference set (full features only: a partial one has no
/// bounded inscribed element and its circumscribed one is not the feature's).
fn one_sided(
    kind: ElementKind,
    method: FitMethod,
    e: &Element,
    rng: &mut Rng,
) -> Option<ReferenceSet> {
    // Dense enough that no other local optimum slips between the points: a cylinder's five
    // contacts leave room for a tilted one among 30 points over its length.
    let m = match kind {
        ElementKind::Cylinder => 120,
        ElementKind::Sphere => 60,
        _ => 30,
    };
    let (work, plane) = in_plane(kind, e);
    let k = work.local_dof();
    let ri = k - 1;
    let s = samples(&work, m, false, false, rng);
    let size = spread(&s.iter().map(|p| p.0).collect::<Vec<_>>()).1;
    let h = 1e-2 * size;
    let contacts: Vec<Vector3<f64>> = s.iter().take(k).map(|p| p.0).collect();
    let (_, jc) = work.linearize(&contacts);
    let mut er = DVector::zeros(k);
    er[ri] = -1.0;
    let lambda = jc.transpose().lu().solve(&er)?;
    if lambda.iter().any(|l| !(*l > 0.05 / k as f64)) {
        return None;
    }
    let sign = if method == FitMethod::Inscribed {
        1.0
    } else {
        -1.0
    };
    let eps: Vec<f64> = (0..m)
        .map(|i| {
            if i < k {
                0.0
            } else {
                sign * rng.range(0.1 * h, h)
            }
        })
        .collect();
    let mut pts = place(&s, &eps);
    let frame = pts.clone();
    if let Some((center, normal)) = plane {
        let (t1, t2) = tangents(&normal);
        let zh = DVector::from_fn(m, |_, _| 1e-3 * size * rng.normal());
        let flat = pts.clone();
        let lift = |eh: &DVector<f64>| -> Vec<Vector3<f64>> {
            flat.iter()
                .enumerate()
                .map(|(i, p)| center + t1 * p.x + t2 * p.y + normal * eh[i])
                .collect()
        };
        let mut eh = zh.clone();
        for _ in 0..3 {
            let (_, jp) = Element::Plane {
                point: center,
                normal,
            }
            .linearize(&lift(&eh));
            eh = null_component(&jp, &zh)?;
        }
        pts = lift(&eh);
    }
    let contacts: Vec<usize> = (0..k).collect();
    Some(finish(
        kind,
        method,
        pts,
        *e,
        None,
        false,
        (&work, &frame),
        Determining::Contacts(&contacts),
    ))
}

/// The reference set of `kind` and `method` for `seed` (Gaussian and Chebyshev sets are partial
/// features for odd seeds), or `None` when the method does not apply to the element. A random
/// construction that fails its conditions is drawn again (deterministically).
pub fn reference_set(kind: ElementKind, method: FitMethod, seed: u64) -> Option<ReferenceSet> {
    let one_sided_kind = matches!(
        kind,
        ElementKind::Circle2 | ElementKind::Circle3 | ElementKind::Sphere | ElementKind::Cylinder
    );
    if matches!(method, FitMethod::Inscribed | FitMethod::Circumscribed) && !one_sided_kind {
        return None;
    }
    let partial = seed % 2 == 1 && !matches!(kind, ElementKind::Line2 | ElementKind::Line3);
    let mut rng =
        Rng::new(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (kind as u64) << 8 ^ method as u64);
    for _ in 0..200 {
        let e = random_element(kind, &mut rng);
        let set = match method {
            FitMethod::LeastSquares => gaussian(kind, &e, partial, &mut rng),
            FitMethod::Minimax => chebyshev(kind, &e, partial, &mut rng),
            other => one_sided(kind, other, &e, &mut rng),
        };
        if set.is_some() {
            return set;
        }
    }
    None
}
