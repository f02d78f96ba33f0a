//! The NIST Algorithm Testing System least-squares reference pairs (feature `fixtures`),
//! embedded: 25 data sets of 3-D geometries (`data/nist-ats/<Geometry>/NAME.ds`: line 1 the
//! number of points, then x y z per line) with their reference least-squares fits (`NAME.fit`:
//! one number per line, meaning by geometry, documented and verified in
//! `data/nist-ats/README.md`, which also records the provenance).

use nalgebra::Vector3;

/// One data set with its reference fit.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ReferencePair {
    /// Plane, Line3d, Sphere, Cylinder, Cone, Circle3d.
    pub geometry: &'static str,
    /// The set's name (`pla7`, `cyl21`, …).
    pub name: &'static str,
    /// The points.
    pub points: Vec<Vector3<f64>>,
    /// The fit file's numbers, in order.
    pub fit: Vec<f64>,
}

/// One plane data set with its reference least-squares plane.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PlaneSet {
    /// `pla7`, `pla8`, `pla22`, `pla26`.
    pub name: &'static str,
    /// The points.
    pub points: Vec<Vector3<f64>>,
    /// A point of the reference plane (the centroid of the data).
    pub point: Vector3<f64>,
    /// The reference unit normal (sign arbitrary).
    pub normal: Vector3<f64>,
}

const FILES: [(&str, &str, &str, &str); 25] = [
    (
        "Plane",
        "pla22",
        include_str!("../data/nist-ats/Plane/pla22.ds"),
        include_str!("../data/nist-ats/Plane/pla22.fit"),
    ),
    (
        "Plane",
        "pla26",
        include_str!("../data/nist-ats/Plane/pla26.ds"),
        include_str!("../data/nist-ats/Plane/pla26.fit"),
    ),
    (
        "Plane",
        "pla7",
        include_str!("../data/nist-ats/Plane/pla7.ds"),
        include_str!("../data/nist-ats/Plane/pla7.fit"),
    ),
    (
        "Plane",
        "pla8",
        include_str!("../data/nist-ats/Plane/pla8.ds"),
        include_str!("../data/nist-ats/Plane/pla8.fit"),
    ),
    (
        "Line3d",
        "lin17",
        include_str!("../data/nist-ats/Line3d/lin17.ds"),
        include_str!("../data/nist-ats/Line3d/lin17.fit"),
    ),
    (
        "Line3d",
        "lin3",
        include_str!("../data/nist-ats/Line3d/lin3.ds"),
        include_str!("../data/nist-ats/Line3d/lin3.fit"),
    ),
    (
        "Line3d",
        "lin8",
        include_str!("../data/nist-ats/Line3d/lin8.ds"),
        include_str!("../data/nist-ats/Line3d/lin8.fit"),
    ),
    (
        "Sphere",
        "sph11",
        include_str!("../data/nist-ats/Sphere/sph11.ds"),
        include_str!("../data/nist-ats/Sphere/sph11.fit"),
    ),
    (
        "Sphere",
        "sph14",
        include_str!("../data/nist-ats/Sphere/sph14.ds"),
        include_str!("../data/nist-ats/Sphere/sph14.fit"),
    ),
    (
        "Sphere",
        "sph16",
        include_str!("../data/nist-ats/Sphere/sph16.ds"),
        include_str!("../data/nist-ats/Sphere/sph16.fit"),
    ),
    (
        "Sphere",
        "sph20",
        include_str!("../data/nist-ats/Sphere/sph20.ds"),
        include_str!("../data/nist-ats/Sphere/sph20.fit"),
    ),
    (
        "Sphere",
        "sph22",
        include_str!("../data/nist-ats/Sphere/sph22.ds"),
        include_str!("../data/nist-ats/Sphere/sph22.fit"),
    ),
    (
        "Sphere",
        "sph5",
        include_str!("../data/nist-ats/Sphere/sph5.ds"),
        include_str!("../data/nist-ats/Sphere/sph5.fit"),
    ),
    (
        "Cylinder",
        "cyl21",
        include_str!("../data/nist-ats/Cylinder/cyl21.ds"),
        include_str!("../data/nist-ats/Cylinder/cyl21.fit"),
    ),
    (
        "Cylinder",
        "cyl23",
        include_str!("../data/nist-ats/Cylinder/cyl23.ds"),
        include_str!("../data/nist-ats/Cylinder/cyl23.fit"),
    ),
    (
        "Cylinder",
        "cyl29",
        include_str!("../data/nist-ats/Cylinder/cyl29.ds"),
        include_str!("../data/nist-ats/Cylinder/cyl29.fit"),
    ),
    (
        "Cone",
        "con17",
        include_str!("../data/nist-ats/Cone/con17.ds"),
        include_str!("../data/nist-ats/Cone/con17.fit"),
    ),
    (
        "Cone",
        "con19",
        include_str!("../data/nist-ats/Cone/con19.ds"),
        include_str!("../data/nist-ats/Cone/con19.fit"),
    ),
    (
        "Cone",
        "con24",
        include_str!("../data/nist-ats/Cone/con24.ds"),
        include_str!("../data/nist-ats/Cone/con24.fit"),
    ),
    (
        "Circle3d",
        "cir10",
        include_str!("../data/nist-ats/Circle3d/cir10.ds"),
        include_str!("../data/nist-ats/Circle3d/cir10.fit"),
    ),
    (
        "Circle3d",
        "cir20",
        include_str!("../data/nist-ats/Circle3d/cir20.ds"),
        include_str!("../data/nist-ats/Circle3d/cir20.fit"),
    ),
    (
        "Circle3d",
        "cir22",
        include_str!("../data/nist-ats/Circle3d/cir22.ds"),
        include_str!("../data/nist-ats/Circle3d/cir22.fit"),
    ),
    (
        "Circle3d",
        "cir25",
        include_str!("../data/nist-ats/Circle3d/cir25.ds"),
        include_str!("../data/nist-ats/Circle3d/cir25.fit"),
    ),
    (
        "Circle3d",
        "cir5",
        include_str!("../data/nist-ats/Circle3d/cir5.ds"),
        include_str!("../data/nist-ats/Circle3d/cir5.fit"),
    ),
    (
        "Circle3d",
        "cir7",
        include_str!("../data/nist-ats/Circle3d/cir7.ds"),
        include_str!("../data/nist-ats/Circle3d/cir7.fit"),
    ),
];

fn numbers(text: &str) -> Option<Vec<f64>> {
    text.split_whitespace().map(|t| t.parse().ok()).collect()
}

/// Every reference pair, or `None` if an embedded file does not parse (they do: tested).
pub fn reference_pairs() -> Option<Vec<ReferencePair>> {
    FILES
        .iter()
        .map(|(geometry, name, ds, fit)| {
            let v = numbers(ds)?;
            let n = *v.first()? as usize;
            if v.len() != 1 + 3 * n {
                return None;
            }
            Some(ReferencePair {
                geometry,
                name,
                points: (0..n)
                    .map(|i| Vector3::new(v[1 + 3 * i], v[2 + 3 * i], v[3 + 3 * i]))
                    .collect(),
                fit: numbers(fit)?,
            })
        })
        .collect()
}

/// The four plane sets.
pub fn plane_sets() -> Option<Vec<PlaneSet>> {
    reference_pairs()?
        .into_iter()
        .filter(|p| p.geometry == "Plane")
        .map(|p| {
            (p.fit.len() == 6).then(|| PlaneSet {
                name: p.name,
                point: Vector3::new(p.fit[0], p.fit[1], p.fit[2]),
                normal: Vector3::new(p.fit[3], p.fit[4], p.fit[5]),
                points: p.points,
            })
        })
        .collect()
}
