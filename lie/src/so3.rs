//! SO(3): rotations of R³ (thesis §2.2, Theorem 2.2.1, eq. 2.1-2.2).

use crate::error::{check_finite, to_f64, Error, Result};
use crate::scalar::{lit, Real};
use crate::series::{one_minus_cos_over_sq, sinc};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

/// The hat map R³ → so(3): ω̂ x = ω × x (thesis eq. 2.1).
pub fn hat<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -w.z, w.y, w.z, z, -w.x, -w.y, w.x, z)
}

/// The vee map so(3) → R³, inverse of [`hat`] (uses the skew part of the input).
pub fn vee<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
    let h: T = lit(0.5);
    Vector3::new(
        (m[(2, 1)] - m[(1, 2)]) * h,
        (m[(0, 2)] - m[(2, 0)]) * h,
        (m[(1, 0)] - m[(0, 1)]) * h,
    )
}

/// ‖v‖ without underflow for tiny vectors (scaled by the largest component).
fn robust_norm<T: Real>(v: &Vector3<T>) -> T {
    let m = v.amax();
    if m == T::zero() {
        T::zero()
    } else {
        (v / m).norm() * m
    }
}

/// A rotation R ∈ SO(3), stored as its 3×3 matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SO3<T: Real> {
    m: Matrix3<T>,
}

impl<T: Real> Default for SO3<T> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<T: Real> SO3<T> {
    /// The identity rotation.
    pub fn identity() -> Self {
        Self {
            m: Matrix3::identity(),
        }
    }

    /// Wraps a matrix that the caller guarantees to be a rotation (no check).
    pub fn from_matrix_unchecked(m: Matrix3<T>) -> Self {
        Self { m }
    }

    /// Accepts `m` if it is a rotation within `tolerance` (‖RᵀR − I‖_F ≤ tolerance, det > 0);
    /// the matrix is then re-orthonormalized so that the stored rotation is exact.
    pub fn try_from_matrix(m: &Matrix3<T>, tolerance: T) -> Result<Self> {
        check_finite("rotation matrix", m.as_slice())?;
        let orth = (m.transpose() * m - Matrix3::identity()).norm();
        let det = m.determinant();
        if !orth.is_finite() || orth > tolerance || det <= T::zero() {
            return Err(Error::NotARotation {
                orthogonality_error: to_f64(orth),
                determinant: to_f64(det),
                tolerance: to_f64(tolerance),
            });
        }
        Ok(Self::from_matrix_nearest(m).unwrap_or(Self { m: *m }))
    }

    /// The rotation nearest to `m` in the Frobenius norm (polar decomposition by SVD,
    /// R = U diag(1, 1, det(UVᵀ)) Vᵀ). Re-orthonormalizes a drifted rotation matrix.
    pub fn from_matrix_nearest(m: &Matrix3<T>) -> Result<Self> {
        check_finite("matrix", m.as_slice())?;
        let failed = Error::NonFinite {
            what: "matrix (SVD failed)",
        };
        let svd = m
            .try_svd(
                true,
                true,
                T::default_epsilon() * nalgebra::convert(5.0),
                crate::scalar::MAX_SWEEPS,
            )
            .ok_or(failed.clone())?;
        let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
            return Err(Error::NonFinite {
                what: "matrix (SVD failed)",
            });
        };
        let mut d = Matrix3::identity();
        if (u * vt).determinant() < T::zero() {
            d[(2, 2)] = -T::one();
        }
        Ok(Self { m: u * d * vt })
    }

    /// The rotation about the unit direction of `axis` by `angle` radians.
    pub fn from_axis_angle(axis: &Vector3<T>, angle: T) -> Result<Self> {
        check_finite("rotation axis", axis.as_slice())?;
        check_finite("rotation angle", &[angle])?;
        let n = axis.norm();
        if n == T::zero() {
            return Err(Error::ZeroDirection {
                what: "rotation axis",
            });
        }
        Ok(Self::exp(&(axis * (angle / n))))
    }

    /// Yaw-pitch-roll angles (the thesis's (α, β, γ) of Table 2.1):
    /// R = R_z(yaw) · R_y(pitch) · R_x(roll).
    pub fn from_yaw_pitch_roll(yaw: T, pitch: T, roll: T) -> Self {
        let (sa, ca) = yaw.sin_cos();
        let (sb, cb) = pitch.sin_cos();
        let (sg, cg) = roll.sin_cos();
        Self {
            m: Matrix3::new(
                ca * cb,
                ca * sb * sg - sa * cg,
                ca * sb * cg + sa * sg,
                sa * cb,
                sa * sb * sg + ca * cg,
                sa * sb * cg - ca * sg,
                -sb,
                cb * sg,
                cb * cg,
            ),
        }
    }

    /// The yaw-pitch-roll angles of this rotation, pitch in [−π/2, π/2]. At gimbal lock
    /// (|pitch| = π/2) the yaw is reported as 0 and the roll carries the whole rotation about z.
    pub fn yaw_pitch_roll(&self) -> (T, T, T) {
        let m = &self.m;
        let cb = (m[(0, 0)] * m[(0, 0)] + m[(1, 0)] * m[(1, 0)]).sqrt();
        let pitch = (-m[(2, 0)]).atan2(cb);
        if cb > lit::<T>(1e3) * T::default_epsilon() {
            let yaw = m[(1, 0)].atan2(m[(0, 0)]);
            let roll = m[(2, 1)].atan2(m[(2, 2)]);
            (yaw, pitch, roll)
        } else if m[(2, 0)] < T::zero() {
            (T::zero(), pitch, m[(0, 1)].atan2(m[(1, 1)]))
        } else {
            (T::zero(), pitch, (-m[(0, 1)]).atan2(m[(1, 1)]))
        }
    }

    /// The exponential map so(3) → SO(3) (Rodrigues, thesis eq. 2.2):
    /// R = I + (sin θ/θ) ω̂ + ((1 − cos θ)/θ²) ω̂², θ = ‖ω‖.
    pub fn exp(w: &Vector3<T>) -> Self {
        let theta = w.norm();
        let wh = hat(w);
        Self {
            m: Matrix3::identity() + wh * sinc(theta) + wh * wh * one_minus_cos_over_sq(theta),
        }
    }

    /// A unit quaternion (w, x, y, z) of this rotation by Shepperd's method (the largest of
    /// the four squared components is taken from the diagonal, the others from off-diagonal
    /// sums), with w ≥ 0.
    pub fn quaternion_components(&self) -> [T; 4] {
        let m = &self.m;
        let (m00, m11, m22) = (m[(0, 0)], m[(1, 1)], m[(2, 2)]);
        let tr = m00 + m11 + m22;
        let one = T::one();
        let quarter: T = lit(0.25);
        let half: T = lit(0.5);
        let mut q = if tr >= m00 && tr >= m11 && tr >= m22 {
            let w = half * (one + tr).sqrt();
            let f = quarter / w;
            [
                w,
                (m[(2, 1)] - m[(1, 2)]) * f,
                (m[(0, 2)] - m[(2, 0)]) * f,
                (m[(1, 0)] - m[(0, 1)]) * f,
            ]
        } else if m00 >= m11 && m00 >= m22 {
            let x = half * (one + m00 - m11 - m22).sqrt();
            let f = quarter / x;
            [
                (m[(2, 1)] - m[(1, 2)]) * f,
                x,
                (m[(0, 1)] + m[(1, 0)]) * f,
                (m[(0, 2)] + m[(2, 0)]) * f,
            ]
        } else if m11 >= m22 {
            let y = half * (one - m00 + m11 - m22).sqrt();
            let f = quarter / y;
            [
                (m[(0, 2)] - m[(2, 0)]) * f,
                (m[(0, 1)] + m[(1, 0)]) * f,
                y,
                (m[(1, 2)] + m[(2, 1)]) * f,
            ]
        } else {
            let z = half * (one - m00 - m11 + m22).sqrt();
            let f = quarter / z;
            [
                (m[(1, 0)] - m[(0, 1)]) * f,
                (m[(0, 2)] + m[(2, 0)]) * f,
                (m[(1, 2)] + m[(2, 1)]) * f,
                z,
            ]
        };
        if q[0] < T::zero() {
            for c in q.iter_mut() {
                *c = -*c;
            }
        }
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        q.map(|c| c / n)
    }

    /// Builds the rotation of the quaternion (w, x, y, z), normalizing it first.
    pub fn from_quaternion_components(q: [T; 4]) -> Result<Self> {
        check_finite("quaternion", &q)?;
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if n == T::zero() {
            return Err(Error::ZeroDirection { what: "quaternion" });
        }
        let [w, x, y, z] = q.map(|c| c / n);
        let two: T = lit(2.0);
        let one = T::one();
        Ok(Self {
            m: Matrix3::new(
                one - two * (y * y + z * z),
                two * (x * y - w * z),
                two * (x * z + w * y),
                two * (x * y + w * z),
                one - two * (x * x + z * z),
                two * (y * z - w * x),
                two * (x * z - w * y),
                two * (y * z + w * x),
                one - two * (x * x + y * y),
            ),
        })
    }

    /// The logarithm SO(3) → so(3): the rotation vector ω with ‖ω‖ = θ ∈ [0, π].
    ///
    /// Computed from the Shepperd quaternion (w ≥ 0) as θ = 2·atan2(|q_v|, w), ω = θ q_v/|q_v|,
    /// which is accurate at both ends; nalgebra's `Rotation3::scaled_axis` is not (it fails for
    /// θ ≤ 1e-9 and at θ = π). At θ = π exactly either of ±ω is returned.
    pub fn log(&self) -> Vector3<T> {
        let [w, x, y, z] = self.quaternion_components();
        let v = Vector3::new(x, y, z);
        let s = robust_norm(&v);
        if s == T::zero() {
            return Vector3::zeros();
        }
        v * (lit::<T>(2.0) * s.atan2(w) / s)
    }

    /// The rotation angle θ ∈ [0, π].
    pub fn angle(&self) -> T {
        let [w, x, y, z] = self.quaternion_components();
        lit::<T>(2.0) * robust_norm(&Vector3::new(x, y, z)).atan2(w)
    }

    /// The unit axis and angle (angle in [0, π]); `None` for the identity.
    pub fn axis_angle(&self) -> Option<(Vector3<T>, T)> {
        let w = self.log();
        let theta = w.norm();
        (theta > T::zero()).then(|| (w / theta, theta))
    }

    /// The rotation matrix.
    pub fn matrix(&self) -> &Matrix3<T> {
        &self.m
    }

    /// R⁻¹ = Rᵀ.
    pub fn inverse(&self) -> Self {
        Self {
            m: self.m.transpose(),
        }
    }

    /// Rotates a vector.
    #[inline]
    pub fn act(&self, x: &Vector3<T>) -> Vector3<T> {
        self.m * x
    }

    /// The rotation angle of R₁ᵀR₂ (thesis §2.8, E_R).
    pub fn angle_to(&self, other: &Self) -> T {
        (self.inverse() * *other).angle()
    }

    /// Conversion to nalgebra's `Rotation3`.
    pub fn to_rotation3(&self) -> Rotation3<T> {
        Rotation3::from_matrix_unchecked(self.m)
    }

    /// Conversion to nalgebra's `UnitQuaternion` (w ≥ 0).
    pub fn to_unit_quaternion(&self) -> UnitQuaternion<T> {
        let [w, x, y, z] = self.quaternion_components();
        UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
    }

    /// Conversion from nalgebra's `UnitQuaternion`.
    pub fn from_unit_quaternion(q: &UnitQuaternion<T>) -> Self {
        let c = q.as_ref().coords; // (i, j, k, w)
        Self::from_quaternion_components([c[3], c[0], c[1], c[2]])
            .unwrap_or_else(|_| Self::identity())
    }

    /// Conversion from nalgebra's `Rotation3` (trusted to be a rotation).
    pub fn from_rotation3(r: &Rotation3<T>) -> Self {
        Self { m: *r.matrix() }
    }
}

impl<T: Real> core::ops::Mul for SO3<T> {
    type Output = SO3<T>;
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        Self { m: self.m * rhs.m }
    }
}

impl<T: Real> core::ops::Mul<Vector3<T>> for SO3<T> {
    type Output = Vector3<T>;
    #[inline]
    fn mul(self, rhs: Vector3<T>) -> Vector3<T> {
        self.m * rhs
    }
}
