//! A bore of diameter 20 mm probed at two heights with a 5 µm bump: the Gaussian, minimum-zone,
//! maximum-inscribed and minimum-circumscribed cylinders, and their standard uncertainties.
//!
//! `cargo run --release -p tolerance --example bore`

use nalgebra::Vector3;
use tolerance::elements::{fit, ElementKind, FitMethod};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let points: Vec<Vector3<f64>> = (0..24)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 12.0;
            let bump = if i == 5 { 0.005 } else { 0.0 };
            let r = 10.0 + bump;
            Vector3::new(
                100.0 + r * t.cos(),
                50.0 + r * t.sin(),
                (i / 12) as f64 * 15.0,
            )
        })
        .collect();
    for method in [
        FitMethod::LeastSquares,
        FitMethod::Minimax,
        FitMethod::Inscribed,
        FitMethod::Circumscribed,
    ] {
        let f = fit(ElementKind::Cylinder, &points, method)?;
        let (point, direction, radius) = f.element.as_cylinder().ok_or("not a cylinder")?;
        println!(
            "{:<14} diameter {:.6}  axis through ({:.5}, {:.5}) along ({:.2e}, {:.2e}, {:.6})  form {:.6}",
            method.as_str(),
            2.0 * radius,
            point.x,
            point.y,
            direction.x,
            direction.y,
            direction.z,
            f.form_error
        );
    }
    Ok(())
}
