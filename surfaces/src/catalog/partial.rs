//! The partially machined workpieces of thesis Examples 4.3.1 and 4.3.2.

use super::parts::{finished, plane_patch, unfinished};
use crate::any::AnySurface;
use crate::error::Result;
use crate::face::{Face, Model};
use crate::nurbs::interpolate_grid;
use lie::SE3;
use nalgebra::Vector3;

/// Example 4.3.1 (Fig. 4.4): a block 100 × 80 × 50 whose bottom S1 (the CAD xy-plane, material
/// above it) is finished; the top and two sides are unfinished, with allowances 1.8, 1.9, 1.6.
pub(super) fn one_finished_plane() -> Result<Model> {
    let faces = vec![
        finished(
            plane_patch("s1", [0.0, 0.0, 0.0], [0.0, 80.0, 0.0], [100.0, 0.0, 0.0])?,
            0.03,
        )?,
        unfinished(
            plane_patch("u1", [0.0, 0.0, 50.0], [100.0, 0.0, 0.0], [0.0, 80.0, 0.0])?,
            1.8,
        )?,
        unfinished(
            plane_patch("u2", [100.0, 0.0, 0.0], [0.0, 80.0, 0.0], [0.0, 0.0, 50.0])?,
            1.9,
        )?,
        unfinished(
            plane_patch("u3", [0.0, 80.0, 0.0], [0.0, 0.0, 50.0], [100.0, 0.0, 0.0])?,
            1.6,
        )?,
    ];
    Model::new("one-finished-plane", "mm", faces)
}

/// Example 4.3.2 (Fig. 4.6): a block with two finished planes meeting along the y-axis, S1 the
/// bottom z = 0 and S2 the side x = 0 (G0: translation along y), and an unfinished sculptured
/// top, a bicubic B-spline through a wavy grid around z = 40 (allowance 1.5), plus an
/// unfinished end face y = 80 (allowance 1.5).
pub(super) fn two_finished_planes() -> Result<Model> {
    let grid: Vec<Vec<Vector3<f64>>> = (0..7)
        .map(|i| {
            let x = 100.0 * i as f64 / 6.0;
            (0..6)
                .map(|j| {
                    let y = 80.0 * j as f64 / 5.0;
                    let z = 40.0
                        + 4.0 * (x / 100.0 * core::f64::consts::PI).sin() * (y / 40.0).cos()
                        + 2.0 * (y / 80.0);
                    Vector3::new(x, y, z)
                })
                .collect()
        })
        .collect();
    let top = Face::new(
        "sculptured-top",
        AnySurface::Nurbs(interpolate_grid(&grid, 3, 3)?),
        SE3::identity(),
    );
    let faces = vec![
        finished(
            plane_patch("s1", [0.0, 0.0, 0.0], [0.0, 80.0, 0.0], [100.0, 0.0, 0.0])?,
            0.03,
        )?,
        finished(
            plane_patch("s2", [0.0, 0.0, 0.0], [0.0, 0.0, 40.0], [0.0, 80.0, 0.0])?,
            0.03,
        )?,
        unfinished(top, 1.5)?,
        unfinished(
            plane_patch(
                "u-end",
                [0.0, 80.0, 0.0],
                [0.0, 0.0, 40.0],
                [100.0, 0.0, 0.0],
            )?,
            1.5,
        )?,
    ];
    Model::new("two-finished-planes", "mm", faces)
}
