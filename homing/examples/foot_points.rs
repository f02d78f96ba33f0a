//! Foot points on the faces of the bracket: a labelled query per face, then unlabelled points
//! assigned to their nearest face through the bounding-volume hierarchy.
//!
//! `cargo run --release -p homing --example foot_points`

use homing::{HomeSurface, ModelHoming};
use nalgebra::Vector3;
use surfaces::Model;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = Model::catalog("bracket")?;
    let q = Vector3::new(105.0, 30.0, 14.0);
    println!("the foot of {q:?} on each face of the bracket:");
    for face in model.faces() {
        let f = HomeSurface::new(face).foot_point(&q, None)?;
        println!(
            "  {:<14} distance {:>9.4}  at {:?}  ({:?})",
            face.id(),
            f.signed_distance,
            f.point.as_slice(),
            f.location
        );
    }
    let homing = ModelHoming::new(&model);
    let points = [
        Vector3::new(50.0, 30.0, 12.5),
        Vector3::new(65.0, 30.0, 40.0),
        Vector3::new(-3.0, 20.0, 5.0),
    ];
    println!("nearest faces of points that name none:");
    for (p, (face, foot)) in points.iter().zip(homing.nearest_faces(&points)?) {
        println!(
            "  {:?} -> {} at distance {:.4}",
            p.as_slice(),
            model.faces()[face].id(),
            foot.signed_distance
        );
    }
    Ok(())
}
