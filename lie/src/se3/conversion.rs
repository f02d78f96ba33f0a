//! Conversions between [`SE3`] and nalgebra types and 4×4 homogeneous matrices.

use super::SE3;
use crate::error::{check_finite, to_f64, Error, Result};
use crate::scalar::Real;
use crate::so3::SO3;
use nalgebra::{Isometry3, Matrix3, Matrix4, Translation3, UnitQuaternion, Vector3};

impl<T: Real> SE3<T> {
    /// The 4×4 homogeneous matrix [[R, p], [0, 1]].
    pub fn to_homogeneous(&self) -> Matrix4<T> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(self.rotation.matrix());
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// From a 4×4 homogeneous matrix, validating the last row and that the rotation block is
    /// orthonormal within `tolerance` (‖RᵀR − I‖_F); the rotation is then re-orthonormalized.
    pub fn try_from_homogeneous(m: &Matrix4<T>, tolerance: T) -> Result<Self> {
        check_finite("homogeneous matrix", m.as_slice())?;
        let row = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
        let expected = [T::zero(), T::zero(), T::zero(), T::one()];
        if row
            .iter()
            .zip(expected.iter())
            .any(|(a, b)| (*a - *b).abs() > tolerance)
        {
            return Err(Error::NotHomogeneous {
                row: row.map(to_f64),
            });
        }
        let r: Matrix3<T> = m.fixed_view::<3, 3>(0, 0).into_owned();
        let p: Vector3<T> = m.fixed_view::<3, 1>(0, 3).into_owned();
        Ok(Self {
            rotation: SO3::try_from_matrix(&r, tolerance)?,
            translation: p,
        })
    }

    /// Conversion to nalgebra's `Isometry3`.
    pub fn to_isometry(&self) -> Isometry3<T> {
        Isometry3::from_parts(
            Translation3::from(self.translation),
            self.rotation.to_unit_quaternion(),
        )
    }

    /// Conversion from nalgebra's `Isometry3`.
    pub fn from_isometry(iso: &Isometry3<T>) -> Self {
        Self {
            rotation: SO3::from_unit_quaternion(&iso.rotation),
            translation: iso.translation.vector,
        }
    }

    /// From a unit quaternion and a translation.
    pub fn from_quaternion(q: &UnitQuaternion<T>, p: Vector3<T>) -> Self {
        Self {
            rotation: SO3::from_unit_quaternion(q),
            translation: p,
        }
    }
}

impl<T: Real> From<Isometry3<T>> for SE3<T> {
    fn from(iso: Isometry3<T>) -> Self {
        Self::from_isometry(&iso)
    }
}

impl<T: Real> From<SE3<T>> for Isometry3<T> {
    fn from(g: SE3<T>) -> Self {
        g.to_isometry()
    }
}
