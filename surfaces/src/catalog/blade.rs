//! The turbine blade (thesis Fig. 2.9, workpiece B, a blade of 10 sculptured NURBS surfaces):
//! NACA-4412-like sections (camber 4% at 40% chord, thickness 12%) stacked at 30% chord along
//! z ∈ [20, 170], the chord tapering from 60 to 40 and the section twisting by 35° from root to
//! tip, on a root block 90 × 50 × 20. The blade is split into suction and pressure sides in
//! five span bands, each a bicubic B-spline interpolating a 9 × 4 grid of section points at
//! common parameters, so neighbouring patches meet exactly.

use super::parts::{finished, plane_patch};
use crate::any::AnySurface;
use crate::error::Result;
use crate::face::{Face, Model};
use crate::nurbs::interpolate_grid_at;
use crate::surface::Surface;
use lie::SE3;
use nalgebra::Vector3;

const ROOT_Z: f64 = 20.0;
const SPAN: f64 = 150.0;

/// A point of the section at span fraction s: chordwise parameter ξ ∈ [0, 1] (0 at the leading
/// edge, half-cosine spacing), upper (suction) or lower (pressure) side. Returns the point and the
/// camber-line point it belongs to.
fn section_point(s: f64, xi: f64, upper: bool) -> (Vector3<f64>, Vector3<f64>) {
    let (m, p, t) = (0.04, 0.4, 0.12);
    let chord = 60.0 - 20.0 * s;
    let twist = 35f64.to_radians() * s;
    // Half-cosine spacing: points cluster at the leading edge, while dx/dξ stays non-zero at the
    // trailing edge (full cosine spacing makes it vanish there and the interpolant folds back).
    let x = 1.0 - (core::f64::consts::FRAC_PI_2 * xi).cos();
    let yt = 5.0
        * t
        * (0.2969 * x.sqrt() - 0.1260 * x - 0.3516 * x * x + 0.2843 * x.powi(3)
            - 0.1015 * x.powi(4));
    let (yc, dyc) = if x < p {
        (
            m / (p * p) * (2.0 * p * x - x * x),
            2.0 * m / (p * p) * (p - x),
        )
    } else {
        (
            m / ((1.0 - p) * (1.0 - p)) * (1.0 - 2.0 * p + 2.0 * p * x - x * x),
            2.0 * m / ((1.0 - p) * (1.0 - p)) * (p - x),
        )
    };
    let phi = dyc.atan();
    let sign = if upper { 1.0 } else { -1.0 };
    let (px, py) = (x - sign * yt * phi.sin(), yc + sign * yt * phi.cos());
    let (sn, c) = twist.sin_cos();
    let place = |a: f64, b: f64| {
        let (a, b) = ((a - 0.3) * chord, b * chord);
        Vector3::new(c * a - sn * b, sn * a + c * b, ROOT_Z + SPAN * s)
    };
    (place(px, py), place(x, yc))
}

fn blade_patch(id: String, band: usize, upper: bool) -> Result<Face> {
    let (nx, ns) = (9, 4);
    let uk: Vec<f64> = (0..nx).map(|i| i as f64 / (nx - 1) as f64).collect();
    let vk: Vec<f64> = (0..ns).map(|j| j as f64 / (ns - 1) as f64).collect();
    let s_of = |j: usize| (band as f64 + vk[j]) / 5.0;
    let grid: Vec<Vec<Vector3<f64>>> = uk
        .iter()
        .map(|&xi| {
            (0..ns)
                .map(|j| section_point(s_of(j), xi, upper).0)
                .collect()
        })
        .collect();
    let surface = interpolate_grid_at(&grid, 3, 3, &uk, &vk)?;
    // Orient outward: compare the natural normal with the direction from the camber line.
    let (on, camber) = section_point(s_of(1), 0.5, upper);
    let n = surface.normal(0.5, 1.0 / 3.0).unwrap_or_else(Vector3::z);
    let reversed = n.dot(&(on - camber)) < 0.0;
    Ok(Face::new(id, AnySurface::Nurbs(surface), SE3::identity()).reversed(reversed))
}

pub(super) fn turbine_blade() -> Result<Model> {
    let mut faces = Vec::new();
    for band in 0..5 {
        faces.push(finished(
            blade_patch(format!("suction-{}", band + 1), band, true)?,
            0.03,
        )?);
        faces.push(finished(
            blade_patch(format!("pressure-{}", band + 1), band, false)?,
            0.03,
        )?);
    }
    faces.push(finished(
        plane_patch(
            "root-top",
            [-45.0, -25.0, ROOT_Z],
            [90.0, 0.0, 0.0],
            [0.0, 50.0, 0.0],
        )?,
        0.02,
    )?);
    faces.push(finished(
        plane_patch(
            "root-front",
            [-45.0, -25.0, 0.0],
            [90.0, 0.0, 0.0],
            [0.0, 0.0, ROOT_Z],
        )?,
        0.02,
    )?);
    faces.push(finished(
        plane_patch(
            "root-side",
            [-45.0, -25.0, 0.0],
            [0.0, 0.0, ROOT_Z],
            [0.0, 50.0, 0.0],
        )?,
        0.02,
    )?);
    Model::new("turbine-blade", "mm", faces)
}
