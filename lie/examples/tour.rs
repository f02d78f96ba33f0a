//! A tour of the `lie` crate on the features of a machined bracket: poses, right perturbations,
//! the symmetry of each face (thesis Fig. 4.1), the symmetry of faces taken together
//! (intersection), and coordinates on SE(3)/G0 (thesis eq. 4.8-4.9).
//!
//! Run with `cargo run --release -p lie --example tour`.

use lie::symmetry::SymmetryKind;
use lie::{CosetSpace, OneParameterSubgroup, Subalgebra, Twist, SE3};
use nalgebra::Vector3;

fn describe(name: &str, g0: &Subalgebra<f64>) {
    println!(
        "  {name:<34} dim G0 = {}  dim SE(3)/G0 = {}",
        g0.dim(),
        g0.quotient_dim()
    );
    for b in g0.basis() {
        let sub = OneParameterSubgroup::from_generator(b).ok();
        match sub.and_then(|s| s.axis().zip(s.pitch())) {
            Some(((q, d), h)) if h.abs() < 1e-12 => println!(
                "      rotation about the axis through ({:.1}, {:.1}, {:.1}) along ({:+.3}, {:+.3}, {:+.3})",
                q.x, q.y, q.z, d.x, d.y, d.z
            ),
            Some(((q, d), h)) => println!(
                "      screw about the axis through ({:.1}, {:.1}, {:.1}) along ({:+.3}, {:+.3}, {:+.3}), pitch {h:.3}",
                q.x, q.y, q.z, d.x, d.y, d.z
            ),
            None => {
                let d = b.v.normalize();
                println!("      translation along ({:+.3}, {:+.3}, {:+.3})", d.x, d.y, d.z)
            }
        }
    }
}

fn main() -> Result<(), lie::Error> {
    let part_size = 100.0f64; // mm: the characteristic length of the metric
    println!("Symmetry subgroups of thesis Fig. 4.1 (canonical frames):");
    for kind in SymmetryKind::ALL {
        let g0 = kind.canonical_subalgebra(part_size)?;
        println!(
            "  {:<22} {:<14} dim G0 = {}  dim SE(3)/G0 = {}",
            format!("{kind:?}"),
            kind.group_name(),
            g0.dim(),
            kind.configuration_space_dim()
        );
    }

    // A bracket: base plane z = 0, side plane x = 0, a bore along z through (40, 25).
    let base = Subalgebra::plane(&Vector3::zeros(), &Vector3::z(), part_size)?;
    let side = Subalgebra::plane(&Vector3::zeros(), &Vector3::x(), part_size)?;
    let bore = Subalgebra::cylinder(&Vector3::new(40.0, 25.0, 0.0), &Vector3::z(), part_size)?;
    println!("\nSymmetry of faces probed together (intersection of their subalgebras):");
    describe("base plane", &base);
    describe("base ∩ side plane", &base.intersection(&side)?);
    describe(
        "base ∩ bore (axis normal to base)",
        &base.intersection(&bore)?,
    );
    describe(
        "base ∩ side ∩ bore",
        &base.intersection(&side)?.intersection(&bore)?,
    );

    // The true pose of the bracket on the machine table, and an estimate that differs from it by
    // a slide in the base plane and a spin about the base normal: equivalent modulo G0.
    let truth = SE3::<f64>::from_yaw_pitch_roll(0.5, 0.02, -0.01, Vector3::new(250.0, 120.0, 35.0));
    let slide = SE3::exp(&Twist::new(
        Vector3::new(12.0, -7.0, 0.0),
        Vector3::new(0.0, 0.0, 0.3),
    ));
    let estimate = truth * slide;
    let space = CosetSpace::new(base.clone());
    let e = truth.error_to(&estimate);
    println!("\nOnly the base plane probed: estimate vs truth");
    println!(
        "  pose error: E_R = {:.4}°, E_p = {:.4} mm",
        e.rotation.to_degrees(),
        e.translation
    );
    println!(
        "  equivalent modulo G0 (base plane): {}",
        space.equivalent(&truth, &estimate, 1e-9)
    );
    let d = space.distance(&truth, &estimate);
    println!(
        "  coset distance: {:.2e}° and {:.2e} mm",
        d.rotation.to_degrees(),
        d.translation
    );

    // A tilt of the base is not absorbed by G0.
    let tilted = estimate * SE3::from_axis_angle(&Vector3::x(), 0.001, Vector3::zeros())?;
    let d = space.distance(&truth, &tilted);
    println!(
        "  after a 0.001 rad tilt: equivalent = {}, coset distance {:.4}° and {:.2e} mm",
        space.equivalent(&truth, &tilted, 1e-9),
        d.rotation.to_degrees(),
        d.translation
    );

    // Coordinates on SE(3)/G0 (eq. 4.8): split the relative pose into exp(m)·exp(λ); m holds
    // what the base plane determines (offset along z, tilts about x and y), λ the free slide.
    let (m, lambda) = space.split(&(truth.inverse() * tilted))?;
    println!(
        "  split g = exp(m)·exp(λ) (eq. 4.8): m = (v_z {:+.2e} mm, ω_x {:+.4} mrad, ω_y {:+.4} mrad), λ = (v {:+.3}, {:+.3} mm, ω_z {:+.4} rad)",
        m.v.z, 1e3 * m.omega.x, 1e3 * m.omega.y, lambda.v.x, lambda.v.y, lambda.omega.z
    );
    Ok(())
}
