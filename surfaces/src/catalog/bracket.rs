//! The bracket (thesis Fig. 6.10): an L-shaped part, base plate 100 × 60 × 12 with an upright
//! 15 × 60 × 58 at x ∈ [0, 15], and a bore of radius 8 through the base at (65, 30).

use super::parts::{finished, plane_patch};
use crate::analytic::Cylinder;
use crate::any::AnySurface;
use crate::error::Result;
use crate::face::{frame_from_axes, Face, Model};
use crate::surface::Interval;
use nalgebra::Vector3;

pub(super) fn bracket() -> Result<Model> {
    let t = 0.02;
    let mut faces = vec![
        // Base plate.
        finished(
            plane_patch(
                "base-bottom",
                [0.0, 0.0, 0.0],
                [0.0, 60.0, 0.0],
                [100.0, 0.0, 0.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "base-top",
                [15.0, 0.0, 12.0],
                [85.0, 0.0, 0.0],
                [0.0, 60.0, 0.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "base-end",
                [100.0, 0.0, 0.0],
                [0.0, 60.0, 0.0],
                [0.0, 0.0, 12.0],
            )?,
            t,
        )?,
        // Upright.
        finished(
            plane_patch(
                "upright-back",
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 70.0],
                [0.0, 60.0, 0.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "upright-front",
                [15.0, 0.0, 12.0],
                [0.0, 60.0, 0.0],
                [0.0, 0.0, 58.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "upright-top",
                [0.0, 0.0, 70.0],
                [15.0, 0.0, 0.0],
                [0.0, 60.0, 0.0],
            )?,
            t,
        )?,
        // Sides (each L-shaped side as two rectangles).
        finished(
            plane_patch(
                "left-base",
                [0.0, 0.0, 0.0],
                [100.0, 0.0, 0.0],
                [0.0, 0.0, 12.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "left-upright",
                [0.0, 0.0, 12.0],
                [15.0, 0.0, 0.0],
                [0.0, 0.0, 58.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "right-base",
                [0.0, 60.0, 0.0],
                [0.0, 0.0, 12.0],
                [100.0, 0.0, 0.0],
            )?,
            t,
        )?,
        finished(
            plane_patch(
                "right-upright",
                [0.0, 60.0, 12.0],
                [0.0, 0.0, 58.0],
                [15.0, 0.0, 0.0],
            )?,
            t,
        )?,
    ];
    // The bore: material outside the cylinder, so the outward normal points to the axis.
    let g = frame_from_axes(
        &Vector3::new(65.0, 30.0, 0.0),
        &Vector3::z(),
        Some(&Vector3::x()),
    )?;
    let bore = Face::new("bore", AnySurface::Cylinder(Cylinder::new(8.0)?), g)
        .reversed(true)
        .trimmed(
            Interval::new(0.0, core::f64::consts::TAU),
            Interval::new(0.0, 12.0),
        )?;
    faces.push(finished(bore, 0.01)?);
    Model::new("bracket", "mm", faces)
}
