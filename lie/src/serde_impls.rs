//! `serde` support (feature `serde`): poses as the 4×4 homogeneous matrix in rows, the format
//! of the `transform` field of every `cas` JSON output; rotations as 3×3 rows; twists as the six
//! numbers (v, ω). Deserialization validates: a pose whose rotation block is not orthonormal
//! within 10⁻⁶ or whose last row is not (0, 0, 0, 1) is an error naming what is wrong.

use crate::scalar::Real;
use crate::se3::PoseError;
use crate::se3::SE3;
use crate::so3::SO3;
use crate::subalgebra::Subalgebra;
use crate::twist::Twist;
use nalgebra::{Matrix3, Matrix4, Vector3};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

fn rows<T: Real, const R: usize, const C: usize>(m: &nalgebra::SMatrix<T, R, C>) -> [[T; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

impl<T: Real + Serialize> Serialize for SE3<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        rows(&self.to_homogeneous()).serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for SE3<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let r: [[T; 4]; 4] = Deserialize::deserialize(d)?;
        let m = Matrix4::from_fn(|i, j| r[i][j]);
        SE3::try_from_homogeneous(&m, nalgebra::convert(1e-6))
            .map_err(|e| D::Error::custom(format!("not a rigid motion: {e}")))
    }
}

impl<T: Real + Serialize> Serialize for SO3<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        rows(self.matrix()).serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for SO3<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let r: [[T; 3]; 3] = Deserialize::deserialize(d)?;
        let m = Matrix3::from_fn(|i, j| r[i][j]);
        SO3::try_from_matrix(&m, nalgebra::convert(1e-6))
            .map_err(|e| D::Error::custom(format!("not a rotation: {e}")))
    }
}

impl<T: Real + Serialize> Serialize for Twist<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.to_vector();
        [x[0], x[1], x[2], x[3], x[4], x[5]].serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Twist<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let x: [T; 6] = Deserialize::deserialize(d)?;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(D::Error::custom("a twist needs six finite numbers (v, ω)"));
        }
        Ok(Twist::new(
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        ))
    }
}

/// The field names of [`PoseError`] in JSON.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseErrorFields<T> {
    rotation: T,
    translation: T,
}

impl<T: Real + Serialize> Serialize for PoseError<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        PoseErrorFields {
            rotation: self.rotation,
            translation: self.translation,
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for PoseError<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = PoseErrorFields::<T>::deserialize(d)?;
        Ok(PoseError {
            rotation: f.rotation,
            translation: f.translation,
        })
    }
}

/// The fields of a [`Subalgebra`] in JSON: its length scale and a basis.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SubalgebraFields<T: Real> {
    length_scale: T,
    basis: Vec<Twist<T>>,
}

impl<T: Real + Serialize> Serialize for Subalgebra<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        SubalgebraFields {
            length_scale: self.length_scale(),
            basis: self.basis(),
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Subalgebra<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = SubalgebraFields::<T>::deserialize(d)?;
        Subalgebra::span(&f.basis, f.length_scale)
            .map_err(|e| D::Error::custom(format!("not a subspace of se(3): {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_round_trip_and_bad_matrices_are_refused() {
        let g = SE3::from_yaw_pitch_roll(0.3, -0.2, 1.1, Vector3::new(1.0, -2.0, 3.5));
        let text = serde_json::to_string(&g).unwrap();
        let back: SE3<f64> = serde_json::from_str(&text).unwrap();
        assert!(g.error_to(&back).rotation < 1e-15 && g.error_to(&back).translation < 1e-15);
        let sheared = "[[1,0.1,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
        let e = serde_json::from_str::<SE3<f64>>(sheared).unwrap_err();
        assert!(e.to_string().contains("not a rigid motion"), "{e}");
        let t = Twist::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
        assert_eq!(
            serde_json::to_string(&t).unwrap(),
            "[1.0,2.0,3.0,0.1,0.2,0.3]"
        );
    }
}
