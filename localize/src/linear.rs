//! The linear-algebra builders of the strategies, public so that third-party strategies can use
//! them: the point-to-plane and point-to-point normal equations ([`point_to_plane_equations`],
//! [`point_to_point_equations`]), their minimum-norm solution with the undetermined motions
//! ([`NormalEquations`], [`Step`]), and bases of twist subspaces in centered, scaled coordinates
//! ([`CenteredBasis`]).
//!
//! Rows J ξ ≈ r in twist coordinates are accumulated as the 6×6 normal matrix in *centered and
//! scaled* coordinates: the twist is expressed about the weighted centroid c of the points
//! (v' = v + ω × c), where translations and rotations decouple best, and rotations are scaled by
//! the characteristic length L (ω' = L ω). There the normal matrix is well conditioned (its
//! condition number is that of the point geometry, not of the coordinate origin or the units),
//! so a symmetric eigendecomposition solves it accurately and tells its rank: eigenvalues below
//! `rank_tolerance²`·λ_max belong to motions the data cannot determine, which are left out of the
//! step (minimum-norm solution) and reported.

use crate::strategy::Correspondences;
use lie::Twist;
use nalgebra::{Matrix6, Vector3, Vector6};

pub use crate::options::DEFAULT_RANK_TOLERANCE;

/// The rows ⟨d_i − v − ω × y_i, n_i⟩ of the linearized point-to-plane residuals (thesis
/// eq. 2.29, d_i = y_i^{k−1} − x_i), centered at the weighted centroid of y_i^{k−1} and scaled
/// by L: the Hong-Tan system.
pub fn point_to_plane_equations(c: &Correspondences<'_>) -> NormalEquations {
    let center = c.centroid(c.transformed);
    let mut ne = NormalEquations::new(center, c.length_scale);
    for (y, x, n, w) in c.planes() {
        ne.add(n, &(y - center).cross(n), n.dot(&(y - x)), w);
    }
    ne
}

/// The 3n rows d_i − v − ω × y_i of the linearized point-to-point residuals (thesis eq. 2.25),
/// centered and scaled as [`point_to_plane_equations`]: the Tangent system.
pub fn point_to_point_equations(c: &Correspondences<'_>) -> NormalEquations {
    let center = c.centroid(c.transformed);
    let mut ne = NormalEquations::new(center, c.length_scale);
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    for ((y, x), w) in c.transformed.iter().zip(c.feet).zip(c.weights) {
        let d = y - x;
        let yc = y - center;
        for ek in &e {
            ne.add(ek, &yc.cross(ek), ek.dot(&d), *w);
        }
    }
    ne
}

/// The iteration limit of the SVDs and symmetric eigendecompositions ([`lie::MAX_SWEEPS`]).
pub const MAX_SWEEPS: usize = lie::MAX_SWEEPS;

/// An orthonormal basis of a subspace of twists in *centered, scaled* coordinates: a twist
/// (v, ω) about the model origin is written about a center c as (v + ω × c, s ω), s a length
/// (the part size, or the RMS radius of the points), and the basis is orthonormalized there by
/// modified Gram-Schmidt with one reorthogonalization; dependent twists are dropped. Unit
/// coordinates then move the points by about one length unit, whatever the origin and units.
#[derive(Debug, Clone, PartialEq)]
pub struct CenteredBasis {
    basis: Vec<Vector6<f64>>,
    center: Vector3<f64>,
    scale: f64,
}

impl CenteredBasis {
    /// The basis of the span of `subspace` about `center` with rotations scaled by `scale`.
    pub fn new(subspace: &[Twist<f64>], center: Vector3<f64>, scale: f64) -> Self {
        let mut basis: Vec<Vector6<f64>> = Vec::new();
        for t in subspace {
            let vc = t.v + t.omega.cross(&center);
            let w = t.omega * scale;
            let mut x = Vector6::new(vc.x, vc.y, vc.z, w.x, w.y, w.z);
            let n0 = x.norm();
            for _ in 0..2 {
                for e in &basis {
                    x -= e * e.dot(&x);
                }
            }
            let n = x.norm();
            if n > 1e-10 * n0 && n > 0.0 && n.is_finite() {
                basis.push(x / n);
            }
        }
        Self {
            basis,
            center,
            scale,
        }
    }
    /// The dimension.
    pub fn dim(&self) -> usize {
        self.basis.len()
    }
    /// The center c.
    pub fn center(&self) -> &Vector3<f64> {
        &self.center
    }
    /// The rotation scale s.
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The orthonormal vectors (v + ω × c, s ω).
    pub fn vectors(&self) -> &[Vector6<f64>] {
        &self.basis
    }
    /// Basis vector j as (v_c, ω): the velocity of the center and the angular velocity.
    pub fn split(&self, j: usize) -> (Vector3<f64>, Vector3<f64>) {
        let e = &self.basis[j];
        (
            Vector3::new(e[0], e[1], e[2]),
            Vector3::new(e[3], e[4], e[5]) / self.scale,
        )
    }
    /// The velocity of the model point p under basis vector j.
    pub fn velocity(&self, j: usize, p: &Vector3<f64>) -> Vector3<f64> {
        let (v, w) = self.split(j);
        v + w.cross(&(p - self.center))
    }
    /// The twist about the model origin with coordinates m.
    pub fn twist(&self, m: &[f64]) -> Twist<f64> {
        let x = self
            .basis
            .iter()
            .zip(m)
            .fold(Vector6::zeros(), |a, (e, mi)| a + e * *mi);
        let w = Vector3::new(x[3], x[4], x[5]) / self.scale;
        Twist::new(Vector3::new(x[0], x[1], x[2]) - w.cross(&self.center), w)
    }
}

/// An accumulator of weighted rows a·ξ' ≈ r of a linearized least-squares step, as the 6×6
/// normal matrix H = Σ w aaᵀ and right-hand side g = Σ w r a in centered, scaled coordinates
/// ξ' = (v + ω × c, L ω).
#[derive(Debug, Clone)]
pub struct NormalEquations {
    h: Matrix6<f64>,
    g: Vector6<f64>,
    center: Vector3<f64>,
    length: f64,
}

/// The solution of a linearized step.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Step {
    /// The minimum-norm twist (model frame, about the model origin).
    pub twist: Twist<f64>,
    /// The twists the rows cannot determine (model frame, unit ‖·‖_L).
    pub free: Vec<Twist<f64>>,
}

impl NormalEquations {
    /// An empty system centered at `center`, with rotations scaled by `length`.
    pub fn new(center: Vector3<f64>, length: f64) -> Self {
        Self {
            h: Matrix6::zeros(),
            g: Vector6::zeros(),
            center,
            length,
        }
    }

    /// Adds a row whose coefficients are those of the translation `a_v` and of the rotation
    /// `a_w` as functions of (v, ω) *about the center*, with right-hand side r and weight w.
    #[inline]
    pub fn add(&mut self, a_v: &Vector3<f64>, a_w: &Vector3<f64>, r: f64, w: f64) {
        let l = self.length;
        let j = Vector6::new(a_v.x, a_v.y, a_v.z, a_w.x / l, a_w.y / l, a_w.z / l);
        self.h.ger(w, &j, &j, 1.0);
        self.g.axpy(w * r, &j, 1.0);
    }

    /// The centering point c.
    pub fn center(&self) -> &Vector3<f64> {
        &self.center
    }

    /// The accumulated normal matrix H (centered, scaled coordinates), e.g. to damp it
    /// (Levenberg–Marquardt) before [`NormalEquations::solve_system`].
    pub fn matrix(&self) -> &Matrix6<f64> {
        &self.h
    }

    /// The accumulated right-hand side g.
    pub fn rhs(&self) -> &Vector6<f64> {
        &self.g
    }

    /// Solves (H + D) ξ' = g for a given symmetric matrix D added to H (e.g. λ·diag(H) for a
    /// Levenberg–Marquardt step), minimum-norm over the determined subspace of H + D, and
    /// returns the twist about the model origin.
    pub fn solve_system(&self, damping: &Matrix6<f64>, rank_tolerance: f64) -> Step {
        let damped = Self {
            h: self.h + damping,
            ..self.clone()
        };
        damped.solve(rank_tolerance)
    }

    /// Solves H ξ' = g for the minimum-norm ξ' over the determined subspace.
    pub fn solve(&self, rank_tolerance: f64) -> Step {
        let identity: Vec<Vector6<f64>> = (0..6)
            .map(|i| Vector6::from_fn(|r, _| if r == i { 1.0 } else { 0.0 }))
            .collect();
        self.solve_on(&identity, rank_tolerance)
    }

    /// Solves the system restricted to the span of `basis` (twists about the model origin): the
    /// minimum-norm step inside that subspace, and the directions of it the rows cannot determine.
    /// With an empty basis the step is zero.
    pub fn solve_in(&self, basis: &[Twist<f64>], rank_tolerance: f64) -> Step {
        let q = CenteredBasis::new(basis, self.center, self.length);
        self.solve_on(q.vectors(), rank_tolerance)
    }

    /// The minimum-norm solution over the span of the orthonormal columns `q` (centered, scaled
    /// coordinates): eigendecomposition of QᵀHQ, eigenvalues below `rank_tolerance²`·λ_max left
    /// out and reported as free directions.
    fn solve_on(&self, q: &[Vector6<f64>], rank_tolerance: f64) -> Step {
        let k = q.len();
        if k == 0 || !self.h.iter().chain(self.g.iter()).all(|x| x.is_finite()) {
            // No directions, or rows that overflowed (points out of any range): no step.
            return Step {
                twist: Twist::zero(),
                free: Vec::new(),
            };
        }
        let hb = nalgebra::DMatrix::<f64>::from_fn(k, k, |i, j| q[i].dot(&(self.h * q[j])));
        let Some(eig) = hb.try_symmetric_eigen(f64::EPSILON, MAX_SWEEPS) else {
            return Step {
                twist: Twist::zero(),
                free: Vec::new(),
            };
        };
        let lmax = eig.eigenvalues.iter().fold(0.0f64, |a, b| a.max(*b));
        let cut = rank_tolerance * rank_tolerance * lmax;
        let mut x = Vector6::zeros();
        let mut free = Vec::new();
        for i in 0..k {
            let e = eig.eigenvectors.column(i);
            let dir = q
                .iter()
                .zip(e.iter())
                .fold(Vector6::zeros(), |a, (qi, ei)| a + qi * *ei);
            let lam = eig.eigenvalues[i];
            if lam > cut && lam > 0.0 {
                x += dir * (dir.dot(&self.g) / lam);
            } else {
                let t = self.to_twist(&dir);
                free.push(t.scale(1.0 / t.norm_with_length(self.length).max(f64::MIN_POSITIVE)));
            }
        }
        Step {
            twist: self.to_twist(&x),
            free,
        }
    }

    /// From centered, scaled coordinates (v', ω') to a twist about the origin.
    fn to_twist(&self, x: &Vector6<f64>) -> Twist<f64> {
        let w = Vector3::new(x[3], x[4], x[5]) / self.length;
        let vp = Vector3::new(x[0], x[1], x[2]);
        Twist::new(vp - w.cross(&self.center), w)
    }
}
