//! Workpiece A (thesis Fig. 2.8): a 2.5D plate, 20 thick, whose outline (counter-clockwise)
//! runs along the line (0, 0) → (80, 0), an elliptic arc to (100, 30), a parabolic arc to
//! (50, 60), a hyperbolic arc to (0, 30), and the line back to (0, 0). The three arcs are
//! rational quadratic Bézier segments (weights 0.6, 1 and 1.5 at their middle control points:
//! exactly an ellipse, a parabola and a hyperbola) extruded along z.

use super::parts::{finished, plane_patch};
use crate::any::AnySurface;
use crate::error::Result;
use crate::face::{Face, Model};
use crate::nurbs::NurbsCurve;
use crate::surface::Interval;
use crate::swept::Extrusion;
use lie::SE3;
use nalgebra::Vector3;

fn conic(id: &str, a: [f64; 2], b: [f64; 2], c: [f64; 2], w: f64, height: f64) -> Result<Face> {
    let pts = [a, b, c]
        .iter()
        .map(|p| Vector3::new(p[0], p[1], 0.0))
        .collect();
    let curve = NurbsCurve::new(
        2,
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        pts,
        Some(vec![1.0, w, 1.0]),
    )?;
    Face::new(
        id,
        AnySurface::Extrusion(Extrusion::new(curve)?),
        SE3::identity(),
    )
    .trimmed(Interval::new(0.0, 1.0), Interval::new(0.0, height))
}

pub(super) fn workpiece_a() -> Result<Model> {
    let h = 20.0;
    let t = 0.02;
    let faces = vec![
        finished(
            plane_patch("front", [0.0, 0.0, 0.0], [80.0, 0.0, 0.0], [0.0, 0.0, h])?,
            t,
        )?,
        finished(
            conic("ellipse", [80.0, 0.0], [100.0, 0.0], [100.0, 30.0], 0.6, h)?,
            t,
        )?,
        finished(
            conic(
                "parabola",
                [100.0, 30.0],
                [90.0, 70.0],
                [50.0, 60.0],
                1.0,
                h,
            )?,
            t,
        )?,
        finished(
            conic("hyperbola", [50.0, 60.0], [0.0, 70.0], [0.0, 30.0], 1.5, h)?,
            t,
        )?,
        finished(
            plane_patch("left", [0.0, 30.0, 0.0], [0.0, -30.0, 0.0], [0.0, 0.0, h])?,
            t,
        )?,
        // Bottom and top planes, trimmed to the outline's bounding box.
        finished(
            plane_patch(
                "bottom",
                [0.0, 0.0, 0.0],
                [0.0, 70.0, 0.0],
                [100.0, 0.0, 0.0],
            )?,
            t,
        )?,
        finished(
            plane_patch("top", [0.0, 0.0, h], [100.0, 0.0, 0.0], [0.0, 70.0, 0.0])?,
            t,
        )?,
    ];
    Model::new("workpiece-a", "mm", faces)
}
