//! `cas probe-plan --model M --face ID --grid NxM [--init POSE.json] [--clearance C]
//! [--edge-margin D]`: planned probe points as CSV (points, outward normals, approach starts and
//! the face), in the machine frame of the pose estimate, or the model frame without one. Every
//! point lies on the trimmed face, at least D from its edges, and its approach (start → touch)
//! is clear of every face of the model ([`crate::plan::plan_face`]); a face with room for fewer
//! points is an error (exit 2) that says how many fit.

use super::streams::{print, Failure, Streams};
use crate::io::files::{import_options, load_model, load_pose};
use crate::plan::{plan_face, PlanLimits, Sampling};
use std::fmt::Write as _;

/// The arguments of `cas probe-plan`.
#[derive(clap::Args)]
pub struct Args {
    /// The model JSON file (or a catalog model name).
    #[arg(long)]
    model: String,
    /// A STEP assembly: only these solids (a number from `cas model info`'s list, a path of
    /// placement names, or a solid's name).
    #[arg(long, value_name = "SELECTOR")]
    solid: Option<String>,
    /// A STEP model: skip the faces of unsupported geometry (listed on stderr) instead of
    /// failing.
    #[arg(long)]
    skip_unsupported: bool,
    /// The face id.
    #[arg(long)]
    face: String,
    /// The grid, e.g. 4x3.
    #[arg(long)]
    grid: String,
    /// The pose estimate: a JSON object with a `transform` field.
    #[arg(long)]
    init: Option<String>,
    /// Approach clearance outside the material (model units; halved, down to an eighth, where
    /// the path would pass near the part).
    #[arg(long, default_value_t = 5.0)]
    clearance: f64,
    /// The least distance of a point from the face's edges (model units; default: 5 % of the
    /// face's size, at most 2). Faces of a catalog model keep a tenth of their parameter box
    /// instead.
    #[arg(long)]
    edge_margin: Option<f64>,
}

/// Runs `cas probe-plan`.
pub fn run(a: Args, io: &mut Streams<'_>) -> Result<u8, Failure> {
    let (nu, nv) = a
        .grid
        .split_once(['x', 'X'])
        .and_then(|(x, y)| {
            Some((
                x.trim().parse::<usize>().ok()?,
                y.trim().parse::<usize>().ok()?,
            ))
        })
        .filter(|(x, y)| *x > 0 && *y > 0 && x.saturating_mul(*y) <= 1_000_000)
        .ok_or_else(|| {
            Failure::input(format!(
                "--grid {}: expected NxM with positive N and M (at most 10⁶ points), e.g. 4x3",
                a.grid
            ))
        })?;
    if !(a.clearance > 0.0 && a.clearance <= crate::io::MAX_COORDINATE) {
        return Err(Failure::input(format!(
            "--clearance {}: must be a positive distance of at most {:e} model units",
            surfaces::limits::short(a.clearance),
            crate::io::MAX_COORDINATE
        )));
    }
    let m = load_model(
        &a.model,
        &import_options(a.solid.as_deref(), a.skip_unsupported),
    )?;
    let index = m.face_index(&a.face).ok_or_else(|| {
        Failure::input(format!(
            "{}: no face '{}'; its faces are {}",
            a.model,
            a.face,
            m.faces()
                .iter()
                .map(|f| f.id())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let pose = match &a.init {
        Some(path) => load_pose(path)?,
        None => lie::SE3::identity(),
    };
    let solvers: Vec<homing::HomeSurface> =
        m.faces().iter().map(homing::HomeSurface::new).collect();
    let edge_margin = match a.edge_margin {
        Some(d) if !(0.0..=crate::io::MAX_COORDINATE).contains(&d) => {
            return Err(Failure::input(format!(
                "--edge-margin {}: must be a distance of at least 0",
                surfaces::limits::short(d)
            )));
        }
        Some(d) => d,
        None => (0.05 * m.faces()[index].size()).min(2.0),
    };
    let limits = PlanLimits::new(0.1, edge_margin, a.clearance);
    let plan = plan_face(&m, &solvers, index, Sampling::Grid(nu, nv), &limits)
        .map_err(|e| Failure::input(format!("{}: {e}", a.model)))?;
    let mut s = String::from("x,y,z,nx,ny,nz,start_x,start_y,start_z,face\n");
    for (k, p) in plan.iter().enumerate() {
        let x = pose.act_point(&p.point);
        let n = pose.rotation().act(&p.normal);
        let r = p.request(&pose, 0.0, k);
        let _ = writeln!(
            s,
            "{:.6},{:.6},{:.6},{:.9},{:.9},{:.9},{:.6},{:.6},{:.6},{}",
            x.x, x.y, x.z, n.x, n.y, n.z, r.start.x, r.start.y, r.start.z, a.face
        );
    }
    print(io, &s)?;
    Ok(0)
}
