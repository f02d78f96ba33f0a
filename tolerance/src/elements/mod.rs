//! Geometric elements with free size — the line, plane, circle, sphere, cylinder, cone and
//! torus of ISO 10360-6 and the NIST Algorithm Testing System — and their fits:
//!
//! - **Gaussian** ([`FitMethod::LeastSquares`]): minimize Σ d_i² over the element's parameters,
//!   d_i the orthogonal distance of point i ([`Element::residual`]). Lines and planes are closed
//!   form (centroid and principal axis); the others run Levenberg–Marquardt on the exact
//!   residuals with analytic Jacobians in coordinates centered at the centroid and scaled by the
//!   RMS radius of the data (with data 10³ mm from the origin the raw Jacobian's columns differ
//!   by 10⁶). Each iteration is one pass over the points accumulating Σ d², JᵀJ and Jᵀd; the
//!   step comes from the Cholesky factor of the damped JᵀJ when the column-scaled JᵀJ has a
//!   condition number up to 10¹⁰ (whole features, most partial ones), and otherwise (a 10° arc,
//!   a short cone patch) from Householder QR of J itself, since the normal equations square the
//!   condition number. The converged point is the same either way (the solve's error scales
//!   with the step, which vanishes); the switch keeps the contraction. Starts: principal axes,
//!   algebraic (Kåsa) circles and spheres, and for cylinders, cones and tori the axes of the
//!   linear line complex of the local surface normals (Pottmann and Randrup's revolution-axis
//!   estimate) beside the principal axes and, for tori, 51 spread directions; cones also try
//!   half-angles 0°–70°. Starts are screened by short runs on at most 256 of the points.
//! - **Chebyshev** ([`FitMethod::Minimax`]): minimize max |d_i| (the minimum zone); for a 3-D
//!   line, max d_i (the smallest cylinder about the line).
//! - **Maximum inscribed / minimum circumscribed** ([`FitMethod::Inscribed`],
//!   [`FitMethod::Circumscribed`], circles, spheres, cylinders): the sizes GX and GN of
//!   ISO 14405-1 for holes and shafts.
//!
//! The last three run a sequential LP from the Gaussian fit ([`chebyshev`]). A circle in space
//! is fitted as NIST ATS does: the least-squares plane of the data, then the circle in that plane
//! (by the method asked). Conventions of the results (those of the NIST ATS fit files, so that
//! they compare one to one): the point of a line, cylinder or cone axis is the projection of the
//! data centroid onto the axis; a plane's point is the centroid; a cone's direction points to its
//! wider end; other signs of directions are made canonical (the largest component positive).
//!
//! **Uncertainty** ([`ElementFit::uncertainty`], Gaussian fits): with m points and k parameters,
//! σ̂² = Σ d_i²/(m − k) and the covariance of the local parameters is σ̂²(JᵀJ)⁻¹ (from the QR of
//! J), propagated to the reported parameters (the point with its convention, the direction, the
//! size) by the Jacobian of that map; the standard uncertainties are the square roots of the
//! diagonal. As in [`crate::reliability()`], this accounts for random error of zero mean only.

pub mod chebyshev;
pub mod convention;
mod element;
mod gauss;
mod kind;
mod local;
#[cfg(feature = "fixtures")]
pub mod reference;
mod start;

pub use element::Element;
pub use kind::ElementKind;

use crate::error::ElementError;
use crate::error::{Error, Result};
use chebyshev::{zone_fit, Zone};
use element::tangents;
use gauss::{covariance, gauss_newton};
use localize::{ConvergedBy, Status, DEFAULT_RANK_TOLERANCE};
use nalgebra::{DMatrix, DVector, Vector2, Vector3};

/// How an element is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum FitMethod {
    /// Gaussian: least squares of the orthogonal distances.
    LeastSquares,
    /// Chebyshev: the minimum zone.
    Minimax,
    /// The maximum inscribed element (holes).
    Inscribed,
    /// The minimum circumscribed element (shafts).
    Circumscribed,
}

impl FitMethod {
    /// Every method.
    pub const ALL: [FitMethod; 4] = [
        Self::LeastSquares,
        Self::Minimax,
        Self::Inscribed,
        Self::Circumscribed,
    ];

    /// The command-line name: ls, minimax, inscribed, circumscribed.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::LeastSquares => "ls",
            Self::Minimax => "minimax",
            Self::Inscribed => "inscribed",
            Self::Circumscribed => "circumscribed",
        }
    }
}

impl core::str::FromStr for FitMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| {
                ElementError::UnknownName {
                    what: "fit method",
                    name: s.to_string(),
                    expected: "ls, minimax, inscribed, circumscribed".into(),
                }
                .into()
            })
    }
}

/// A fitted element.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct ElementFit {
    /// The element.
    pub element: Element,
    /// The method.
    pub method: FitMethod,
    /// d_i per point, input order.
    pub residuals: Vec<f64>,
    /// √(Σ d_i² / m).
    pub rms: f64,
    /// The form error: max d − min d (for a 3-D line 2·max d, the diameter of the cylinder
    /// about the line that holds the points; for a circle in space the roundness, of the
    /// in-plane deviations: [`Element::form_deviation`]).
    pub form_error: f64,
    /// The standard uncertainties of [`Element::parameters`] (Gaussian fits with more points
    /// than parameters), in the same order.
    pub uncertainty: Option<Vec<f64>>,
    /// Iterations of the solver (0 for the closed forms).
    pub iterations: usize,
    /// How the fit ended: converged (a closed form counts as `stationary`), the iteration
    /// limit or no descent of a zone fit's sequential LP, or `degenerate` when the data leave
    /// some parameters undetermined to first order (then [`ElementFit::free_parameters`] names
    /// them and there is no uncertainty).
    pub status: Status,
    /// Indices into [`Element::parameters`] of the parameters the data do not determine to
    /// first order (a 3-D line fitted to points in one plane: its position and direction out
    /// of that plane); empty otherwise.
    pub free_parameters: Vec<usize>,
}

/// The most iterations of a fit (Levenberg–Marquardt runs and sequential LPs).
const MAX_ITERATIONS: usize = 500;

/// Centroid and RMS radius of the points (the normalization).
fn normalization(pts: &[Vector3<f64>]) -> (Vector3<f64>, f64) {
    let n = pts.len() as f64;
    let c = pts.iter().sum::<Vector3<f64>>() / n;
    let s = (pts.iter().map(|p| (p - c).norm_squared()).sum::<f64>() / n).sqrt();
    (c, s)
}

/// The direction with its largest component positive.
fn canonical_sign(a: Vector3<f64>) -> Vector3<f64> {
    let i = a.iamax();
    if a[i] < 0.0 {
        -a
    } else {
        a
    }
}

fn check_geometry(kind: ElementKind, pts: &[Vector3<f64>]) -> Result<()> {
    // Principal variances of the normalized points (they sum to 1).
    let ax = start::principal_axes(pts);
    let flat = |what: &str, why: &str| {
        Err(ElementError::Degenerate(format!(
            "the points are {what}: {} (principal variances {:.1e}, {:.1e}, {:.1e} of the normalized data)",
            why, ax[0].0, ax[1].0, ax[2].0
        ))
        .into())
    };
    // Variances below 1e-14 of the total: a width under 1e-7 of the extent, rounding only.
    let collinear = ax[1].0 < 1e-14;
    let coplanar = ax[2].0 < 1e-14;
    // The kinds that need points off one line, and those that need points off one plane.
    let needs = match kind {
        ElementKind::Plane => Some((collinear, "collinear", "a plane", "on one line")),
        ElementKind::Circle3 => Some((collinear, "collinear", "a circle", "on one line")),
        // A cylinder's axis direction is not determined by points in one plane (a ring): its
        // tilt changes the section only to second order.
        ElementKind::Cylinder if collinear => {
            Some((collinear, "collinear", "a cylinder", "on one line"))
        }
        ElementKind::Cylinder => Some((coplanar, "coplanar", "a cylinder", "in one plane")),
        ElementKind::Sphere => Some((coplanar, "coplanar", "a sphere", "in one plane")),
        ElementKind::Cone | ElementKind::Torus => {
            Some((coplanar, "coplanar", "a cone or torus", "in one plane"))
        }
        _ => None,
    };
    match needs {
        Some((true, what, element, place)) => flat(
            what,
            &format!("{element} needs points that are not all {place}"),
        ),
        _ => Ok(()),
    }
}

/// Fits an element of `kind` to `points` by `method`.
///
/// Errors: fewer points than the element needs, non-finite coordinates, all points at one
/// place, collinear points for a plane, circle or cylinder, coplanar points for a cylinder,
/// sphere, cone or torus, a method that does not apply to the element, an unbounded inscribed
/// element, or data from which no start converges. Data that leave parameters undetermined to
/// first order give [`Status::Degenerate`] and [`ElementFit::free_parameters`].
pub fn fit(kind: ElementKind, points: &[Vector3<f64>], method: FitMethod) -> Result<ElementFit> {
    if points.len() < kind.min_points() {
        return Err(ElementError::TooFewPoints {
            kind: kind.to_string(),
            got: points.len(),
            needed: kind.min_points(),
        }
        .into());
    }
    if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(ElementError::NonFinite { index: i }.into());
    }
    if method != FitMethod::LeastSquares
        && method != FitMethod::Minimax
        && !matches!(
            kind,
            ElementKind::Circle2
                | ElementKind::Circle3
                | ElementKind::Sphere
                | ElementKind::Cylinder
        )
    {
        return Err(ElementError::MethodNotApplicable {
            method: method.as_str(),
            kind: kind.to_string(),
        }
        .into());
    }
    let planar = matches!(kind, ElementKind::Line2 | ElementKind::Circle2);
    let pts: Vec<Vector3<f64>> = if planar {
        points.iter().map(|p| Vector3::new(p.x, p.y, 0.0)).collect()
    } else {
        points.to_vec()
    };
    let (c, s) = normalization(&pts);
    if !(s > 1e-300) || !s.is_finite() {
        return Err(ElementError::Degenerate(
            "all points are at one place: no element can be fitted".into(),
        )
        .into());
    }
    let normalized: Vec<Vector3<f64>> = pts.iter().map(|p| (p - c) / s).collect();
    check_geometry(kind, &normalized)?;
    let (element, iterations, mut status) = match kind {
        ElementKind::Circle3 => circle_in_space(&normalized, method)?,
        _ => {
            let (ls, it, by) = least_squares(kind, &normalized)?;
            match method {
                FitMethod::LeastSquares => (ls, it, Status::Converged { by }),
                other => {
                    let zone = match other {
                        FitMethod::Minimax => Zone::Chebyshev,
                        FitMethod::Inscribed => Zone::Inscribed,
                        _ => Zone::Circumscribed,
                    };
                    let r = zone_fit(ls, &normalized, zone, MAX_ITERATIONS)?;
                    (r.element, it + r.iterations, r.status)
                }
            }
        }
    };
    let element = canonical(element.denormalized(&c, s), &c);
    if !element.is_finite() {
        return Err(ElementError::NotConverged(
            "the fit did not converge to finite parameters".into(),
        )
        .into());
    }
    let residuals: Vec<f64> = pts.iter().map(|x| element.residual(x)).collect();
    let m = residuals.len() as f64;
    let rms = (residuals.iter().map(|d| d * d).sum::<f64>() / m).sqrt();
    let deviations: Vec<f64> = if kind == ElementKind::Circle3 {
        pts.iter().map(|x| element.form_deviation(x)).collect()
    } else {
        residuals.clone()
    };
    let hi = deviations.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = deviations.iter().copied().fold(f64::INFINITY, f64::min);
    let form_error = if kind == ElementKind::Line3 {
        2.0 * hi
    } else {
        hi - lo
    };
    let (uncertainty, free_parameters) = if method == FitMethod::LeastSquares {
        match standard_uncertainties(&element, &pts, &c) {
            Uncertainty::Determined(u) => (Some(u), Vec::new()),
            Uncertainty::Undetermined(free) => {
                status = Status::Degenerate;
                (None, free)
            }
            Uncertainty::NoDegreesOfFreedom => (None, Vec::new()),
        }
    } else {
        (None, Vec::new())
    };
    Ok(ElementFit {
        element,
        method,
        residuals,
        rms,
        form_error,
        uncertainty,
        iterations,
        status,
        free_parameters,
    })
}

/// The canonical form of a result: the point convention, a cone toward its wider end, other
/// directions with their largest component positive.
pub(crate) fn canonical(e: Element, centroid: &Vector3<f64>) -> Element {
    let mut e = e.canonical(centroid);
    match &mut e {
        Element::Line2 { direction, .. }
        | Element::Line3 { direction, .. }
        | Element::Cylinder { direction, .. } => *direction = canonical_sign(*direction),
        Element::Plane { normal, .. }
        | Element::Circle { normal, .. }
        | Element::Torus { normal, .. } => *normal = canonical_sign(*normal),
        Element::Sphere { .. } | Element::Cone { .. } => {}
    }
    e
}

/// The Gaussian fit in normalized coordinates.
fn least_squares(kind: ElementKind, pts: &[Vector3<f64>]) -> Result<(Element, usize, ConvergedBy)> {
    let axes = start::principal_axes(pts);
    let best_of =
        |starts: Vec<Element>, always: Vec<Element>| -> Result<(Element, usize, ConvergedBy)> {
            // Screen every start by a short run, converge the best two (a torus's valleys are
            // slower: 25 iterations, the best four) and every one of `always`.
            let (screen, keep) = if kind == ElementKind::Torus {
                (25, 4)
            } else {
                (12, 2)
            };
            // A single start needs no screen.
            let screen = if starts.len() + always.len() == 1 {
                0
            } else {
                screen
            };
            // The screen ranks starts; 256 of the points do that as well as all of them.
            let few = start::subsample(pts, 256);
            let mut screened: Vec<gauss::Run> = starts
                .into_iter()
                .map(|s| gauss_newton(s, &few, screen))
                .filter(|r| r.sum_of_squares.is_finite() && r.element.is_finite())
                .collect();
            screened.sort_by(|a, b| a.sum_of_squares.total_cmp(&b.sum_of_squares));
            let mut total = screened.iter().map(|r| r.iterations).sum::<usize>();
            let mut best: Option<gauss::Run> = None;
            let chosen = screened.into_iter().take(keep).map(|r| r.element);
            for start in always.into_iter().chain(chosen) {
                let full = gauss_newton(start, pts, MAX_ITERATIONS);
                total += full.iterations;
                if best
                    .as_ref()
                    .is_none_or(|b| full.sum_of_squares < b.sum_of_squares)
                {
                    best = Some(full);
                }
            }
            let best = best.ok_or_else(|| {
                ElementError::NotConverged(format!("no start of the {kind} fit converged"))
            })?;
            let Some(by) = best.converged else {
                return Err(ElementError::NotConverged(format!(
                    "the {kind} fit did not converge in {MAX_ITERATIONS} iterations"
                ))
                .into());
            };
            Ok((best.element, total, by))
        };
    match kind {
        ElementKind::Line2 => {
            let a = axes[0].1;
            let dir = Vector3::new(a.x, a.y, 0.0).normalize();
            Ok((
                Element::Line2 {
                    point: Vector3::zeros(),
                    direction: dir,
                },
                0,
                ConvergedBy::Stationary,
            ))
        }
        ElementKind::Line3 => Ok((
            Element::Line3 {
                point: Vector3::zeros(),
                direction: axes[0].1,
            },
            0,
            ConvergedBy::Stationary,
        )),
        ElementKind::Plane => Ok((
            Element::Plane {
                point: Vector3::zeros(),
                normal: axes[2].1,
            },
            0,
            ConvergedBy::Stationary,
        )),
        ElementKind::Circle2 => {
            let flat: Vec<Vector2<f64>> = pts.iter().map(|p| p.xy()).collect();
            let (c, r) = start::kasa_circle(&flat).ok_or_else(|| {
                ElementError::Degenerate(
                    "the points are collinear: a circle needs three that are not".into(),
                )
            })?;
            best_of(
                vec![Element::Circle {
                    center: Vector3::new(c.x, c.y, 0.0),
                    normal: Vector3::z(),
                    radius: r,
                }],
                Vec::new(),
            )
        }
        ElementKind::Sphere => {
            let (c, r) = start::kasa_sphere(pts).ok_or_else(|| {
                ElementError::Degenerate(
                    "the points are coplanar: a sphere needs four that are not".into(),
                )
            })?;
            best_of(
                vec![Element::Sphere {
                    center: c,
                    radius: r,
                }],
                Vec::new(),
            )
        }
        ElementKind::Cylinder => best_of(start::cylinder_starts(pts), Vec::new()),
        ElementKind::Cone => best_of(start::cone_starts(pts), Vec::new()),
        ElementKind::Torus => best_of(start::torus_starts(pts), Vec::new()),
        ElementKind::Circle3 => {
            Err(ElementError::Internal("a circle in space is fitted in its plane").into())
        }
    }
}

/// A circle in space, as NIST ATS fits it: the least-squares plane, then the circle of the
/// points' projections in that plane by `method`.
fn circle_in_space(pts: &[Vector3<f64>], method: FitMethod) -> Result<(Element, usize, Status)> {
    let n = start::principal_axes(pts)[2].1;
    let (t1, t2) = tangents(&n);
    let flat: Vec<Vector3<f64>> = pts
        .iter()
        .map(|p| Vector3::new(p.dot(&t1), p.dot(&t2), 0.0))
        .collect();
    let (ls, mut it, by) = least_squares(ElementKind::Circle2, &flat)?;
    let (e, status) = match method {
        FitMethod::LeastSquares => (ls, Status::Converged { by }),
        other => {
            let zone = match other {
                FitMethod::Minimax => Zone::Chebyshev,
                FitMethod::Inscribed => Zone::Inscribed,
                _ => Zone::Circumscribed,
            };
            let r = zone_fit(ls, &flat, zone, MAX_ITERATIONS)?;
            it += r.iterations;
            (r.element, r.status)
        }
    };
    let Element::Circle { center, radius, .. } = e else {
        return Err(ElementError::Internal("the in-plane fit is a circle").into());
    };
    Ok((
        Element::Circle {
            center: t1 * center.x + t2 * center.y,
            normal: n,
            radius,
        },
        it,
        status,
    ))
}

/// The standard uncertainties of a Gaussian fit, or why it has none.
enum Uncertainty {
    /// The standard uncertainties of [`Element::parameters`].
    Determined(Vec<f64>),
    /// The indices of the parameters the data do not determine to first order.
    Undetermined(Vec<usize>),
    /// No degrees of freedom (no more points than parameters) or no finite covariance.
    NoDegreesOfFreedom,
}

/// The standard uncertainties of the reported parameters of a Gaussian fit (original
/// coordinates); the parameters they cannot bound when the Jacobian is rank-deficient.
fn standard_uncertainties(
    e: &Element,
    pts: &[Vector3<f64>],
    centroid: &Vector3<f64>,
) -> Uncertainty {
    let determined =
        |u: Option<Vec<f64>>| u.map_or(Uncertainty::NoDegreesOfFreedom, Uncertainty::Determined);
    match *e {
        Element::Circle {
            center,
            normal,
            radius,
        } => determined((|| {
            // Two stages: the plane (its normal and offset), then the circle in it.
            let plane = Element::Plane {
                point: center,
                normal,
            };
            let (t1, t2) = tangents(&normal);
            let flat: Vec<Vector3<f64>> = pts
                .iter()
                .map(|p| Vector3::new((p - center).dot(&t1), (p - center).dot(&t2), 0.0))
                .collect();
            let circle = Element::Circle {
                center: Vector3::zeros(),
                normal: Vector3::z(),
                radius,
            };
            let cp = propagate(&plane, pts, centroid, |p| p.parameters())?;
            let cc = propagate(&circle, &flat, &Vector3::zeros(), |c| c.parameters())?;
            // center: in-plane from the circle, along the normal from the plane's offset.
            let mut out = vec![0.0; 7];
            for i in 0..3 {
                let in_plane = (t1[i] * cc[0]).hypot(t2[i] * cc[1]);
                let along = normal[i] * plane_offset_sigma(&plane, pts)?;
                out[i] = in_plane.hypot(along);
                out[3 + i] = cp[3 + i];
            }
            out[6] = cc[6];
            Some(out)
        })()),
        _ => {
            let free = undetermined(e, pts, centroid);
            if free.is_empty() {
                determined(propagate(e, pts, centroid, |x| x.parameters()))
            } else {
                Uncertainty::Undetermined(free)
            }
        }
    }
}

/// The reported parameters that move along the directions the residuals' Jacobian does not
/// see: the right singular vectors of the column-scaled J (through its R factor) whose singular
/// value is below [`DEFAULT_RANK_TOLERANCE`] of the largest, mapped to [`Element::parameters`]
/// by the Jacobian of that map (a parameter counts when it moves by more than 10⁻⁶ of the
/// largest change). A 3-D line fitted to points in one plane: the distances change only to
/// second order when the line leaves the plane.
fn undetermined(e: &Element, pts: &[Vector3<f64>], centroid: &Vector3<f64>) -> Vec<usize> {
    let k = e.local_dof();
    if pts.len() <= k {
        return Vec::new();
    }
    let (_, j) = e.linearize(pts);
    let norms: Vec<f64> = (0..k).map(|c| j.column(c).norm()).collect();
    let scale = norms.iter().copied().fold(0.0, f64::max);
    if !(scale > 0.0) || !scale.is_finite() {
        return Vec::new();
    }
    let mut scaled = j;
    for (c, n) in norms.iter().enumerate() {
        if *n > 1e-300 * scale {
            scaled.column_mut(c).scale_mut(1.0 / n);
        }
    }
    let svd = scaled.qr().r().svd(false, true);
    let Some(vt) = svd.v_t else {
        return Vec::new();
    };
    let largest = svd.singular_values.max();
    let g = output_jacobian(e, pts, centroid, |x| x.parameters());
    let mut free = vec![false; g.nrows()];
    for (i, s) in svd.singular_values.iter().enumerate() {
        if *s > DEFAULT_RANK_TOLERANCE * largest {
            continue;
        }
        // The null direction in the local parameters (undoing the column scaling).
        let u = DVector::from_fn(k, |c, _| {
            let n = norms[c];
            vt[(i, c)] / if n > 1e-300 * scale { n } else { scale }
        });
        let w = &g * u;
        let top = w.amax();
        for (p, x) in w.iter().enumerate() {
            if top > 0.0 && x.abs() > 1e-6 * top {
                free[p] = true;
            }
        }
    }
    free.iter()
        .enumerate()
        .filter_map(|(p, f)| f.then_some(p))
        .collect()
}

/// σ of a plane's offset along its normal.
fn plane_offset_sigma(plane: &Element, pts: &[Vector3<f64>]) -> Option<f64> {
    let cov = covariance(plane, pts)?;
    Some(cov[(2, 2)].max(0.0).sqrt())
}

/// The Jacobian G of `output` (of the canonical element) in the local parameters, by central
/// differences (steps 10⁻⁶ rad for angles, 10⁻⁶ of the data's extent for lengths).
fn output_jacobian(
    e: &Element,
    pts: &[Vector3<f64>],
    centroid: &Vector3<f64>,
    output: impl Fn(&Element) -> Vec<f64>,
) -> DMatrix<f64> {
    let k = e.local_dof();
    let base = output(&e.canonical(centroid));
    let scale = pts
        .iter()
        .map(|p| (p - centroid).norm())
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut g = DMatrix::zeros(base.len(), k);
    for j in 0..k {
        let h = 1e-6 * if is_angle(e, j) { 1.0 } else { scale };
        let mut dp = vec![0.0; k];
        dp[j] = h;
        let mut dm = vec![0.0; k];
        dm[j] = -h;
        let fp = output(&e.updated(&dp).canonical(centroid));
        let fm = output(&e.updated(&dm).canonical(centroid));
        for i in 0..base.len() {
            g[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    g
}

/// √diag(G C Gᵀ): C the covariance of the local parameters, G the Jacobian of `output`
/// ([`output_jacobian`]).
fn propagate(
    e: &Element,
    pts: &[Vector3<f64>],
    centroid: &Vector3<f64>,
    output: impl Fn(&Element) -> Vec<f64>,
) -> Option<Vec<f64>> {
    let cov = covariance(e, pts)?;
    let g = output_jacobian(e, pts, centroid, output);
    let c = &g * cov * g.transpose();
    Some((0..g.nrows()).map(|i| c[(i, i)].max(0.0).sqrt()).collect())
}

/// Whether local parameter `j` of `e` is an angle (directions, a cone's half-angle).
fn is_angle(e: &Element, j: usize) -> bool {
    match e {
        Element::Line2 { .. } => j == 0,
        Element::Line3 { .. }
        | Element::Plane { .. }
        | Element::Cylinder { .. }
        | Element::Torus { .. } => j < 2,
        Element::Cone { .. } => j < 2 || j == 4,
        _ => false,
    }
}
