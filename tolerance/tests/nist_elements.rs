//! All 25 NIST ATS least-squares reference pairs (`symmetric::nist`, layouts documented and
//! verified in `symmetric/data/nist-ats/README.md`) against the Gaussian element fits: position,
//! direction and size within 1e-9 mm and 1e-9 rad of the reference results. The reading of each
//! fit file is the README's: plane/line (centroid, unit normal/direction), sphere (center,
//! diameter), cylinder (the centroid's projection onto the axis, axis, diameter), cone (the same
//! point, the axis toward the wider end, the orthogonal distance s from the point to the cone,
//! the full apex angle in degrees), circle (center, the normal of the data's least-squares plane,
//! diameter).

use nalgebra::Vector3;
use tolerance::elements::{fit, Element, ElementKind, FitMethod};

fn v(f: &[f64], i: usize) -> Vector3<f64> {
    Vector3::new(f[i], f[i + 1], f[i + 2])
}

/// The angle between two axes, sign of either ignored.
fn axis_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let c = a.normalize().dot(&b.normalize()).abs().min(1.0);
    let s = a.normalize().cross(&b.normalize()).norm();
    s.atan2(c)
}

#[test]
fn every_nist_reference_fit_is_reproduced_to_1e_9() {
    let pairs = symmetric::nist::reference_pairs().unwrap();
    assert_eq!(pairs.len(), 25);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for p in &pairs {
        let kind = match p.geometry {
            "Plane" => ElementKind::Plane,
            "Line3d" => ElementKind::Line3,
            "Sphere" => ElementKind::Sphere,
            "Cylinder" => ElementKind::Cylinder,
            "Cone" => ElementKind::Cone,
            "Circle3d" => ElementKind::Circle3,
            other => panic!("{other}"),
        };
        let r = fit(kind, &p.points, FitMethod::LeastSquares)
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        let f = &p.fit;
        // (position error, direction error in rad, size error)
        let (dp, da, ds) = match r.element {
            Element::Plane { point, normal } => {
                ((point - v(f, 0)).norm(), axis_angle(&normal, &v(f, 3)), 0.0)
            }
            Element::Line3 { point, direction } => (
                (point - v(f, 0)).norm(),
                axis_angle(&direction, &v(f, 3)),
                0.0,
            ),
            Element::Sphere { center, radius } => {
                ((center - v(f, 0)).norm(), 0.0, (2.0 * radius - f[3]).abs())
            }
            Element::Cylinder {
                point,
                direction,
                radius,
            } => (
                (point - v(f, 0)).norm(),
                axis_angle(&direction, &v(f, 3)),
                (2.0 * radius - f[6]).abs(),
            ),
            Element::Cone {
                point,
                direction,
                half_angle,
                distance,
            } => {
                // The same sense: toward the wider end.
                assert!(
                    direction.dot(&v(f, 3)) > 0.0,
                    "{}: cone axis reversed",
                    p.name
                );
                let apex = (2.0 * half_angle.to_degrees() - f[7]).abs().to_radians();
                (
                    (point - v(f, 0)).norm(),
                    axis_angle(&direction, &v(f, 3)).max(apex),
                    (distance - f[6]).abs(),
                )
            }
            Element::Circle {
                center,
                normal,
                radius,
            } => (
                (center - v(f, 0)).norm(),
                axis_angle(&normal, &v(f, 3)),
                (2.0 * radius - f[6]).abs(),
            ),
            other => panic!("{other:?}"),
        };
        eprintln!(
            "{:>5}: position {dp:.1e}, direction {da:.1e} rad, size {ds:.1e} ({} iterations)",
            p.name, r.iterations
        );
        worst = (worst.0.max(dp), worst.1.max(da), worst.2.max(ds));
        assert!(
            dp < 1e-9 && da < 1e-9 && ds < 1e-9,
            "{}: {dp:e} {da:e} {ds:e}",
            p.name
        );
    }
    eprintln!(
        "worst: position {:.1e}, direction {:.1e} rad, size {:.1e}",
        worst.0, worst.1, worst.2
    );
}
