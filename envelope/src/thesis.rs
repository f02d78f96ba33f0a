//! The setups of the thesis's examples that the catalog does not hold as such.

use crate::error::{Error, Result};
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};
use surfaces::{Model, Role};

/// Example 4.3.3: the catalog turbine blade with its three root planes finished, each within a
/// profile tolerance zone of half-width `t` (|d| ≤ t, the thesis's convention; the model holds
/// the ISO zone width 2t), and its suction-side patches unfinished with 0.5 of allowance. The
/// pressure-side patches (the second unfinished blade surface) must merely stay outside the
/// model (allowance 0).
pub fn blade_example_4_3_3(t: f64) -> Result<Model> {
    let blade = Model::catalog("turbine-blade").map_err(Error::Model)?;
    let faces = blade
        .faces()
        .iter()
        .map(|f| {
            let f = f.clone();
            let bad = Error::Model;
            if f.id().starts_with("root-") {
                f.with_role(Role::Finished)
                    .with_tolerance(2.0 * t)
                    .map_err(bad)
            } else if f.id().starts_with("suction-") {
                f.with_role(Role::Unfinished)
                    .with_allowance(0.5)
                    .map_err(bad)
            } else {
                f.with_role(Role::Unfinished)
                    .with_allowance(0.0)
                    .map_err(bad)
            }
        })
        .collect::<Result<Vec<_>>>()?;
    Model::new("turbine-blade-4.3.3", "mm", faces).map_err(Error::Model)
}

/// The exact transformation of Examples 4.3.1-4.4.2: 30° about z, p = (20, 10, 20).
pub fn exact_pose() -> SE3<f64> {
    SE3::from_parts(
        SO3::exp(&(Vector3::z() * 30f64.to_radians())),
        Vector3::new(20.0, 10.0, 20.0),
    )
}

/// The initial condition of Table 4.1: R0 as printed (re-orthonormalized: it is printed to six
/// digits), p0 = (−40, 50, 80).
pub fn initial_pose() -> Result<SE3<f64>> {
    let r = Matrix3::new(
        0.749825, 0.124110, 0.649892, 0.433698, 0.649600, -0.624441, -0.499669, 0.750078, 0.433260,
    );
    Ok(SE3::from_parts(
        SO3::from_matrix_nearest(&r)?,
        Vector3::new(-40.0, 50.0, 80.0),
    ))
}
