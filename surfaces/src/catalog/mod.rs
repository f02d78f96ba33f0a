//! The embedded catalog of sample workpieces ([`Model::catalog`]), each also available as JSON
//! ([`json`]). All dimensions are millimetres.
//!
//! | name | what it is | where it comes from |
//! |---|---|---|
//! | `paraboloid` | the paraboloid x² + y² = 2pz, p = 1000, untrimmed (probed in x, y ∈ [−20, 20]) | `symmetric-localization-convergence.txt`, Section 4 and Table 1 |
//! | `bracket` | an L-shaped machined bracket of twelve plane patches and a cylindrical bore | thesis Fig. 6.10 (the setup experiment) |
//! | `workpiece-a` | a 2.5D plate whose outline has three conic arcs (an ellipse, a parabola and a hyperbola, as rational quadratic NURBS extrusions), two line segments, and top and bottom planes | thesis Fig. 2.8 (workpiece A) |
//! | `turbine-blade` | a twisted, tapered, cambered blade of 10 bicubic B-spline patches (suction and pressure sides in five span bands) standing on a root block with three planar faces | thesis Fig. 2.9 (workpiece B) |
//! | `one-finished-plane` | a block with one finished plane (the CAD xy-plane) and three unfinished planes with allowances 1.8, 1.9, 1.6 | thesis Example 4.3.1, Fig. 4.4 |
//! | `two-finished-planes` | a block with two finished planes meeting along the y-axis and an unfinished sculptured NURBS top with allowance 1.5 | thesis Example 4.3.2, Fig. 4.6 |

mod blade;
mod bracket;
mod partial;
mod parts;
mod plate;

use crate::analytic::Paraboloid;
use crate::any::AnySurface;
use crate::error::{Error, Result};
use crate::face::{Face, Model};
use lie::SE3;

/// The names of the catalog models.
pub const NAMES: [&str; 6] = [
    "paraboloid",
    "bracket",
    "workpiece-a",
    "turbine-blade",
    "one-finished-plane",
    "two-finished-planes",
];

/// The catalog model `name` in the JSON format.
pub fn json(name: &str) -> Result<String> {
    Ok(Model::catalog(name)?.to_json_string())
}

impl Model {
    /// A sample workpiece of the catalog (see [`crate::catalog`]).
    pub fn catalog(name: &str) -> Result<Model> {
        match name {
            "paraboloid" => paraboloid(),
            "bracket" => bracket::bracket(),
            "workpiece-a" => plate::workpiece_a(),
            "turbine-blade" => blade::turbine_blade(),
            "one-finished-plane" => partial::one_finished_plane(),
            "two-finished-planes" => partial::two_finished_planes(),
            _ => Err(Error::UnknownCatalogModel {
                name: name.to_string(),
                available: NAMES.join(", "),
            }),
        }
    }
}

/// The paraboloid of the paper's Section 4: x² + y² = 2pz, p = 1000, untrimmed. The paper
/// samples its points in x, y ∈ [−20, 20], but the surface is the whole paraboloid: a square trim
/// would break its rotational symmetry (G0 must map the face onto itself), and the paper's TSL
/// run (Table 1) is reproduced digit for digit only on the untrimmed surface.
fn paraboloid() -> Result<Model> {
    let face = Face::new(
        "paraboloid",
        AnySurface::Paraboloid(Paraboloid::new(1000.0)?),
        SE3::identity(),
    )
    .with_tolerance(0.01)?;
    Model::new("paraboloid", "mm", vec![face])
}
