//! The NIST Algorithm Testing System least-squares plane reference pairs (feature `fixtures`),
//! embedded: `data/nist-plane/plaN.ds` (line 1 the number of points, then x y z per line) and
//! `plaN.fit` (a point of the reference plane, the centroid, then its unit normal). Provenance
//! in `data/nist-plane/README.md`.

use nalgebra::Vector3;

/// One data set with its reference least-squares plane.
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

const FILES: [(&str, &str, &str); 4] = [
    (
        "pla7",
        include_str!("../data/nist-plane/pla7.ds"),
        include_str!("../data/nist-plane/pla7.fit"),
    ),
    (
        "pla8",
        include_str!("../data/nist-plane/pla8.ds"),
        include_str!("../data/nist-plane/pla8.fit"),
    ),
    (
        "pla22",
        include_str!("../data/nist-plane/pla22.ds"),
        include_str!("../data/nist-plane/pla22.fit"),
    ),
    (
        "pla26",
        include_str!("../data/nist-plane/pla26.ds"),
        include_str!("../data/nist-plane/pla26.fit"),
    ),
];

fn numbers(text: &str) -> Option<Vec<f64>> {
    text.split_whitespace().map(|t| t.parse().ok()).collect()
}

/// The four plane sets, or `None` if an embedded file does not parse (it does: tested).
pub fn plane_sets() -> Option<Vec<PlaneSet>> {
    FILES
        .iter()
        .map(|(name, ds, fit)| {
            let v = numbers(ds)?;
            let n = *v.first()? as usize;
            if v.len() != 1 + 3 * n {
                return None;
            }
            let f = numbers(fit)?;
            if f.len() != 6 {
                return None;
            }
            Some(PlaneSet {
                name,
                points: (0..n)
                    .map(|i| Vector3::new(v[1 + 3 * i], v[2 + 3 * i], v[3 + 3 * i]))
                    .collect(),
                point: Vector3::new(f[0], f[1], f[2]),
                normal: Vector3::new(f[3], f[4], f[5]),
            })
        })
        .collect()
}
