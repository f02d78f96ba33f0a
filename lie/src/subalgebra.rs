//! Subspaces of se(3): symmetry subalgebras 𝒢0 and their complements 𝓜0 (thesis §4.2).
//!
//! A [`Subalgebra`] keeps a basis that is orthonormal under the metric
//! ⟨ξ1, ξ2⟩_L = v1·v2 + L² ω1·ω2, where the characteristic length L (for instance the part size)
//! makes translations (mm) and rotations (rad) commensurate. All rank decisions (span,
//! intersection, membership) are made in these scaled coordinates against a dimensionless
//! tolerance (default [`Subalgebra::DEFAULT_TOLERANCE`]), so they do not depend on the units.

use crate::error::{check_finite, to_f64, unit_vector, Error, Result};
use crate::scalar::{lit, Real};
use crate::se3::SE3;
use crate::twist::Twist;
use nalgebra::{DVector, Matrix6, Matrix6xX, Vector3, Vector6};

/// A linear subspace of se(3) with a metric-orthonormal basis.
#[derive(Debug, Clone, PartialEq)]
pub struct Subalgebra<T: Real> {
    /// Orthonormal basis in scaled coordinates (v, L ω).
    scaled: Vec<Vector6<T>>,
    length_scale: T,
    tolerance: T,
}

fn scale_twist<T: Real>(xi: &Twist<T>, l: T) -> Vector6<T> {
    Vector6::new(
        xi.v.x,
        xi.v.y,
        xi.v.z,
        l * xi.omega.x,
        l * xi.omega.y,
        l * xi.omega.z,
    )
}

fn unscale<T: Real>(s: &Vector6<T>, l: T) -> Twist<T> {
    Twist::new(
        Vector3::new(s[0], s[1], s[2]),
        Vector3::new(s[3] / l, s[4] / l, s[5] / l),
    )
}

fn to_matrix<T: Real>(cols: &[Vector6<T>]) -> Matrix6xX<T> {
    Matrix6xX::from_columns(cols)
}

/// An orthonormal basis of the span of the given (scaled) vectors.
fn orthonormalize<T: Real>(vectors: &[Vector6<T>], tol: T) -> Vec<Vector6<T>> {
    let cols: Vec<Vector6<T>> = vectors
        .iter()
        .filter_map(|c| {
            let n = c.norm();
            (n > T::zero()).then(|| c / n)
        })
        .collect();
    if cols.is_empty() {
        return Vec::new();
    }
    let Some(svd) = to_matrix(&cols).try_svd(
        true,
        false,
        T::default_epsilon() * nalgebra::convert(5.0),
        crate::scalar::MAX_SWEEPS,
    ) else {
        return Vec::new();
    };
    let Some(u) = svd.u else { return Vec::new() };
    // Components at the rounding level (≤ 8ε of a unit vector) are set to zero, so that
    // exact directions such as a pure translation come out exact.
    let noise = lit::<T>(8.0) * T::default_epsilon();
    svd.singular_values
        .iter()
        .enumerate()
        .filter(|(_, s)| **s > tol)
        .map(|(i, _)| {
            let c = u
                .column(i)
                .map(|x| if x.abs() <= noise { T::zero() } else { x });
            let n = c.norm();
            c / n
        })
        .collect()
}

impl<T: Real> Subalgebra<T> {
    /// Default dimensionless tolerance for rank decisions (a principal angle of about 1e-9).
    pub const DEFAULT_TOLERANCE: f64 = 1e-9;

    fn check_length(length_scale: T) -> Result<()> {
        if !(length_scale.is_finite() && length_scale > T::zero()) {
            return Err(Error::NotPositive {
                what: "length scale",
                value: to_f64(length_scale),
            });
        }
        Ok(())
    }

    fn from_scaled(scaled: Vec<Vector6<T>>, length_scale: T, tolerance: T) -> Self {
        Self {
            scaled,
            length_scale,
            tolerance,
        }
    }

    /// The span of `twists`, with characteristic length `length_scale` (> 0).
    pub fn span(twists: &[Twist<T>], length_scale: T) -> Result<Self> {
        Self::check_length(length_scale)?;
        if twists.iter().any(|t| !t.is_finite()) {
            return Err(Error::NonFinite {
                what: "subalgebra basis twist",
            });
        }
        let tol = lit::<T>(Self::DEFAULT_TOLERANCE);
        let scaled: Vec<_> = twists
            .iter()
            .map(|t| scale_twist(t, length_scale))
            .collect();
        Ok(Self::from_scaled(
            orthonormalize(&scaled, tol),
            length_scale,
            tol,
        ))
    }

    /// The zero subalgebra {0} (a sculptured surface without symmetry: G0 = {I}).
    pub fn trivial(length_scale: T) -> Result<Self> {
        Self::span(&[], length_scale)
    }

    /// All of se(3).
    pub fn full(length_scale: T) -> Result<Self> {
        let basis: Vec<Twist<T>> = (0..6).map(Twist::basis).collect();
        Self::span(&basis, length_scale)
    }

    /// The same subspace with another rank tolerance (dimensionless, > 0).
    pub fn with_tolerance(mut self, tolerance: T) -> Result<Self> {
        if !(tolerance.is_finite() && tolerance > T::zero()) {
            return Err(Error::NotPositive {
                what: "subalgebra tolerance",
                value: to_f64(tolerance),
            });
        }
        self.tolerance = tolerance;
        let scaled = orthonormalize(&self.scaled, tolerance);
        self.scaled = scaled;
        Ok(self)
    }

    /// The same subspace expressed with another characteristic length.
    pub fn with_length_scale(&self, length_scale: T) -> Result<Self> {
        Self::check_length(length_scale)?;
        let twists = self.basis();
        let scaled: Vec<_> = twists
            .iter()
            .map(|t| scale_twist(t, length_scale))
            .collect();
        Ok(Self::from_scaled(
            orthonormalize(&scaled, self.tolerance),
            length_scale,
            self.tolerance,
        ))
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.scaled.len()
    }

    /// 6 − dim: the dimension of the homogeneous space SE(3)/G0 (the "Dimension" column of
    /// thesis Fig. 4.1).
    pub fn quotient_dim(&self) -> usize {
        6 - self.dim()
    }

    /// The characteristic length L of the metric.
    pub fn length_scale(&self) -> T {
        self.length_scale
    }

    /// The rank tolerance.
    pub fn tolerance(&self) -> T {
        self.tolerance
    }

    /// A basis of twists, orthonormal under ⟨·,·⟩_L.
    pub fn basis(&self) -> Vec<Twist<T>> {
        self.scaled
            .iter()
            .map(|s| unscale(s, self.length_scale))
            .collect()
    }

    /// The basis as the columns of a 6×dim matrix of twist coordinates (v, ω).
    pub fn basis_matrix(&self) -> Matrix6xX<T> {
        let cols: Vec<Vector6<T>> = self.basis().iter().map(|t| t.to_vector()).collect();
        Matrix6xX::from_columns(&cols)
    }

    fn projector_scaled(&self, s: &Vector6<T>) -> Vector6<T> {
        self.scaled
            .iter()
            .fold(Vector6::zeros(), |acc, b| acc + b * b.dot(s))
    }

    /// The orthogonal projection (under ⟨·,·⟩_L) of a twist onto this subspace.
    pub fn project(&self, xi: &Twist<T>) -> Twist<T> {
        unscale(
            &self.projector_scaled(&scale_twist(xi, self.length_scale)),
            self.length_scale,
        )
    }

    /// The coordinates of the projection of ξ in the orthonormal basis [`Self::basis`].
    pub fn coordinates(&self, xi: &Twist<T>) -> DVector<T> {
        let s = scale_twist(xi, self.length_scale);
        DVector::from_iterator(self.dim(), self.scaled.iter().map(|b| b.dot(&s)))
    }

    /// Σ c_i b_i for coordinates `c` in the orthonormal basis (extra entries are ignored).
    pub fn from_coordinates(&self, c: &[T]) -> Twist<T> {
        let s = self
            .scaled
            .iter()
            .zip(c.iter())
            .fold(Vector6::zeros(), |acc, (b, ci)| acc + b * *ci);
        unscale(&s, self.length_scale)
    }

    /// True when ξ lies in the subspace: its distance from it is at most `tolerance`·‖ξ‖_L.
    pub fn contains(&self, xi: &Twist<T>) -> bool {
        let s = scale_twist(xi, self.length_scale);
        let n = s.norm();
        n == T::zero() || (s - self.projector_scaled(&s)).norm() <= self.tolerance * n
    }

    /// True when every twist of `other` lies in this subspace.
    pub fn contains_subspace(&self, other: &Self) -> bool {
        other.basis().iter().all(|b| self.contains(b))
    }

    /// True when both subspaces are equal.
    pub fn same_subspace(&self, other: &Self) -> bool {
        self.dim() == other.dim() && self.contains_subspace(other)
    }

    /// Ad_g(𝒢): the subalgebra of the feature moved by g (thesis §4.2, G_{P'} = g0 G_P g0⁻¹).
    pub fn conjugate(&self, g: &SE3<T>) -> Self {
        let moved: Vec<Vector6<T>> = self
            .basis()
            .iter()
            .map(|b| scale_twist(&g.adjoint_act(b), self.length_scale))
            .collect();
        Self::from_scaled(
            orthonormalize(&moved, self.tolerance),
            self.length_scale,
            self.tolerance,
        )
    }

    fn scaled_in_my_metric(&self, other: &Self) -> Vec<Vector6<T>> {
        let v: Vec<Vector6<T>> = other
            .basis()
            .iter()
            .map(|b| scale_twist(b, self.length_scale))
            .collect();
        orthonormalize(&v, self.tolerance)
    }

    /// The intersection of two subspaces: the symmetry of several features together is the
    /// intersection of their symmetries (thesis §4.2). Computed from the null space of
    /// (I − P_B) A (sines of the principal angles), so it is accurate for nearly-equal subspaces;
    /// the characteristic length and tolerance of `self` are used.
    pub fn intersection(&self, other: &Self) -> Result<Self> {
        let b = self.scaled_in_my_metric(other);
        if self.dim() == 0 || b.is_empty() {
            return Ok(Self::from_scaled(
                Vec::new(),
                self.length_scale,
                self.tolerance,
            ));
        }
        let a = to_matrix(&self.scaled);
        let bm = to_matrix(&b);
        let c = &a - &bm * (bm.transpose() * &a);
        let failed = || Error::NonFinite {
            what: "subalgebra intersection (SVD failed)",
        };
        let svd = c
            .try_svd(
                false,
                true,
                T::default_epsilon() * nalgebra::convert(5.0),
                crate::scalar::MAX_SWEEPS,
            )
            .ok_or_else(failed)?;
        let Some(vt) = svd.v_t else {
            return Err(Error::NonFinite {
                what: "subalgebra intersection (SVD failed)",
            });
        };
        let vectors: Vec<Vector6<T>> = svd
            .singular_values
            .iter()
            .enumerate()
            .filter(|(_, s)| **s <= self.tolerance)
            .map(|(i, _)| &a * vt.row(i).transpose())
            .map(|col| Vector6::from_iterator(col.iter().copied()))
            .collect();
        Ok(Self::from_scaled(
            orthonormalize(&vectors, self.tolerance),
            self.length_scale,
            self.tolerance,
        ))
    }

    /// The sum of two subspaces.
    pub fn sum(&self, other: &Self) -> Self {
        let mut v = self.scaled.clone();
        v.extend(self.scaled_in_my_metric(other));
        Self::from_scaled(
            orthonormalize(&v, self.tolerance),
            self.length_scale,
            self.tolerance,
        )
    }

    /// The complement 𝓜0, orthogonal under ⟨·,·⟩_L, so that 𝓜0 ⊕ 𝒢0 = se(3) (thesis eq. 4.6).
    pub fn complement(&self) -> Self {
        let mut q = Matrix6::<T>::identity();
        for b in &self.scaled {
            q -= b * b.transpose();
        }
        let eig = q.symmetric_eigen();
        let half: T = lit(0.5);
        let vectors: Vec<Vector6<T>> = eig
            .eigenvalues
            .iter()
            .enumerate()
            .filter(|(_, e)| **e > half)
            .map(|(i, _)| eig.eigenvectors.column(i).into_owned())
            .collect();
        Self::from_scaled(
            orthonormalize(&vectors, self.tolerance),
            self.length_scale,
            self.tolerance,
        )
    }

    /// A complement 𝓜0 that Ad(G0) maps onto itself, [𝒢0, 𝓜0] ⊆ 𝓜0 (a reductive complement),
    /// when one of the metric-orthogonal kind exists: the complement orthogonal under ⟨·,·⟩_L
    /// about a point c instead of the origin, with c the point nearest `near` on the symmetry's
    /// axes, i.e. where every motion of 𝒢0 moves c only along its own axis or along 𝒢0's
    /// translations (the center of a sphere, any point of a plane's axis of rotation, the axis of
    /// a cylinder, cone or helicoid; for translation groups c = `near`). Steps taken in such a
    /// complement commute with the symmetry: starting from g·exp(λ̂), λ ∈ 𝒢0, gives the iterates
    /// g_k·exp(λ̂). Returns `None` when no such point makes the complement reductive (a 𝒢0 that is
    /// not the symmetry of a feature), or `near` is not finite.
    pub fn reductive_complement(&self, near: &Vector3<T>) -> Option<Self> {
        if !near.iter().all(|x| x.is_finite()) {
            return None;
        }
        let basis = self.basis();
        // The pure translations of 𝒢0.
        let translations: Vec<Twist<T>> = (0..3)
            .map(|i| {
                let mut e = Vector3::zeros();
                e[i] = T::one();
                Twist::new(e, Vector3::zeros())
            })
            .collect();
        let t_alg = Self::span(&translations, self.length_scale).ok()?;
        let t_dirs: Vec<Vector3<T>> = self
            .intersection(&t_alg)
            .ok()?
            .basis()
            .iter()
            .map(|b| b.v.normalize())
            .collect();
        // Rows P_j [ω_j]× δ = −P_j (v_j + ω_j × near), P_j the projector off span(ω_j, T).
        let mut rows: Vec<(nalgebra::Matrix3<T>, Vector3<T>)> = Vec::new();
        for b in &basis {
            let wn = b.omega.norm();
            if wn <= self.tolerance / self.length_scale {
                continue;
            }
            let mut dirs: Vec<Vector3<T>> = vec![b.omega / wn];
            for t in &t_dirs {
                let mut x = *t;
                for d in &dirs {
                    x -= d * d.dot(&x);
                }
                let n = x.norm();
                if n > lit(1e-9) {
                    dirs.push(x / n);
                }
            }
            let mut p = nalgebra::Matrix3::<T>::identity();
            for d in &dirs {
                p -= d * d.transpose();
            }
            let a = p * b.omega.cross_matrix();
            let r = -(p * (b.v + b.omega.cross(near)));
            rows.push((a, r));
        }
        let center = if rows.is_empty() {
            *near
        } else {
            let m = nalgebra::DMatrix::<T>::from_fn(3 * rows.len(), 3, |i, j| {
                rows[i / 3].0[(i % 3, j)]
            });
            let r = nalgebra::DVector::<T>::from_fn(3 * rows.len(), |i, _| rows[i / 3].1[i % 3]);
            let delta = m
                .try_svd(
                    true,
                    true,
                    T::default_epsilon() * nalgebra::convert(5.0),
                    crate::scalar::MAX_SWEEPS,
                )?
                .solve(&r, self.tolerance)
                .ok()?;
            near + Vector3::new(delta[0], delta[1], delta[2])
        };
        let to = SE3::from_translation(-center);
        let back = SE3::from_translation(center);
        let m0 = self.conjugate(&to).complement().conjugate(&back);
        // Accept only a reductive result: every [x, y], x ∈ 𝒢0, y ∈ 𝓜0, lies in 𝓜0.
        let l = self.length_scale;
        let reductive = basis.iter().all(|x| {
            m0.basis().iter().all(|y| {
                let s = scale_twist(&x.bracket(y), l);
                let residual = (s - m0.projector_scaled(&s)).norm();
                residual
                    <= lit::<T>(1e3)
                        * self.tolerance
                        * x.norm_with_length(l)
                        * y.norm_with_length(l)
                        / l
            })
        });
        reductive.then_some(m0)
    }

    /// True when the subspace is closed under the Lie bracket (a true Lie subalgebra, as every
    /// symmetry subalgebra is; a complement 𝓜0 usually is not). The bracket of two basis twists
    /// must lie in the span up to `tolerance`·‖x‖‖y‖/L (the bracket is bilinear, so its rounding
    /// scales with both factors, not with its own, possibly vanishing, size).
    pub fn is_closed_under_bracket(&self) -> bool {
        let l = self.length_scale;
        let b = self.basis();
        b.iter().all(|x| {
            b.iter().all(|y| {
                let s = scale_twist(&x.bracket(y), l);
                let residual = (s - self.projector_scaled(&s)).norm();
                residual <= self.tolerance * x.norm_with_length(l) * y.norm_with_length(l) / l
            })
        })
    }

    // ---- placed features (model frame) -------------------------------------------------

    /// The plane through `origin` with normal `normal`: translations in the plane and the
    /// rotation about the normal (thesis eq. 4.1, 4.7).
    pub fn plane(origin: &Vector3<T>, normal: &Vector3<T>, length_scale: T) -> Result<Self> {
        let n = unit_vector("plane normal", normal)?;
        check_finite("plane origin", origin.as_slice())?;
        let (t1, t2) = tangents(&n);
        Self::span(
            &[
                Twist::new(t1, Vector3::zeros()),
                Twist::new(t2, Vector3::zeros()),
                Twist::new(-n.cross(origin), n),
            ],
            length_scale,
        )
    }

    /// A sphere (or a point feature): the rotations about its center.
    pub fn sphere(center: &Vector3<T>, length_scale: T) -> Result<Self> {
        check_finite("sphere center", center.as_slice())?;
        let e = [Vector3::x(), Vector3::y(), Vector3::z()];
        let b: Vec<Twist<T>> = e.iter().map(|w| Twist::new(-w.cross(center), *w)).collect();
        Self::span(&b, length_scale)
    }

    /// A cylinder: rotation about and translation along its axis (thesis eq. 4.5).
    pub fn cylinder(point: &Vector3<T>, axis: &Vector3<T>, length_scale: T) -> Result<Self> {
        let a = unit_vector("cylinder axis", axis)?;
        check_finite("cylinder axis point", point.as_slice())?;
        Self::span(
            &[
                Twist::new(a, Vector3::zeros()),
                Twist::new(-a.cross(point), a),
            ],
            length_scale,
        )
    }

    /// A surface of revolution (cone, torus, paraboloid, asphere): rotation about the axis.
    pub fn revolution(point: &Vector3<T>, axis: &Vector3<T>, length_scale: T) -> Result<Self> {
        Self::helicoid(point, axis, T::zero(), length_scale)
    }

    /// An extrusion (tabulated surface) or two intersecting planes: translation along `direction`
    /// (thesis eq. 4.4).
    pub fn extrusion(direction: &Vector3<T>, length_scale: T) -> Result<Self> {
        let d = unit_vector("extrusion direction", direction)?;
        Self::span(&[Twist::new(d, Vector3::zeros())], length_scale)
    }

    /// A helicoid: the screw about the axis with pitch `pitch` (advance per radian).
    pub fn helicoid(
        point: &Vector3<T>,
        axis: &Vector3<T>,
        pitch: T,
        length_scale: T,
    ) -> Result<Self> {
        let a = unit_vector("helicoid axis", axis)?;
        check_finite("helicoid axis point", point.as_slice())?;
        check_finite("helicoid pitch", &[pitch])?;
        Self::span(&[Twist::new(-a.cross(point) + a * pitch, a)], length_scale)
    }
}

/// Two unit vectors completing `n` (unit) to a right-handed orthonormal frame (t1, t2, n).
pub fn tangents<T: Real>(n: &Vector3<T>) -> (Vector3<T>, Vector3<T>) {
    let pick = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vector3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t1 = (pick - n * n.dot(&pick)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}
