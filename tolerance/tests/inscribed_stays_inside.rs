//! Regression: the maximum inscribed cylinder of three rings of points (a bore probed at three
//! heights, its axis tilted 10⁻⁴ rad) is the bore, not an empty cylinder of radius 9,482 far
//! off to one side that the multi-start once returned (every point outside it, the
//! formulation's objective larger). Exact answer: the rings are horizontal circles of radius
//! 4.03 about the tilted axis, so the inscribed radius is 4.03·cos θ to first order.

use nalgebra::Vector3;
use std::f64::consts::TAU;
use tolerance::elements::{fit, Element, ElementKind, FitMethod};

#[test]
fn the_inscribed_cylinder_of_a_probed_bore_is_the_bore() {
    let mut q = Vec::new();
    for z in [2.0, 5.0, 8.0] {
        for k in 0..12 {
            let t = TAU * k as f64 / 12.0;
            q.push(Vector3::new(
                30.03 + 1e-4 * z + 4.03 * t.cos(),
                19.96 + 4.03 * t.sin(),
                z,
            ));
        }
    }
    let f = fit(ElementKind::Cylinder, &q, FitMethod::Inscribed).unwrap();
    let Element::Cylinder {
        point,
        direction,
        radius,
    } = f.element
    else {
        unreachable!()
    };
    assert!((radius - 4.03).abs() < 1e-7, "{radius}");
    assert!(
        (direction.normalize().x.abs() - 1e-4).abs() < 1e-7,
        "{direction}"
    );
    assert!(
        (point.xy() - nalgebra::Vector2::new(30.0305, 19.96)).norm() < 1e-6,
        "{point}"
    );
}
