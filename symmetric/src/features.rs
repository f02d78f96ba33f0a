//! Example features for every row of thesis Fig. 4.1 and the two-face combinations of §4.2,
//! each placed away from the model origin (so that 𝒢0 is conjugated), with the dimension of its
//! symmetry subalgebra and a sampler of points on it. Used by the tests (library and command
//! line) and handy for demonstrations.

use crate::error::Result;
use lie::random::Rng;
use lie::{Twist, SE3};
use nalgebra::Vector3;
use surfaces::analytic::{Cone, Cylinder, Helicoid, Paraboloid, Plane, Sphere, Torus};
use surfaces::nurbs::{interpolate_grid, NurbsCurve};
use surfaces::swept::{Extrusion, Revolution};
use surfaces::{AnySurface, Face, Interval, Model};

/// A feature: a model whose faces all carry points, and dim 𝒢0 from Fig. 4.1 / §4.2.
#[non_exhaustive]
#[derive(Debug, Clone)]
pub struct Feature {
    /// A short name ("cylinder", "two intersecting planes", …).
    pub name: &'static str,
    /// The model.
    pub model: Model,
    /// dim 𝒢0 of the faces together.
    pub g0_dim: usize,
}

fn placed(origin: [f64; 3], axis: [f64; 3]) -> Result<SE3<f64>> {
    surfaces::face::frame_from_axes(&Vector3::from(origin), &Vector3::from(axis), None)
        .map_err(setup)
}

fn setup(e: surfaces::Error) -> crate::Error {
    crate::Error::Localize(e.into())
}

fn face(id: &str, s: AnySurface, g: SE3<f64>) -> Face {
    Face::new(id, s, g)
}

/// A face of `s` placed with its local origin at `origin` and its z along `axis`.
fn at(id: &str, s: AnySurface, origin: [f64; 3], axis: [f64; 3]) -> Result<Face> {
    Ok(face(id, s, placed(origin, axis)?))
}

fn model(name: &'static str, faces: Vec<Face>, g0_dim: usize) -> Result<Feature> {
    Ok(Feature {
        name,
        model: Model::new(name, "mm", faces).map_err(setup)?,
        g0_dim,
    })
}

/// Every row of Fig. 4.1 (sphere, plane, cylinder, cone, torus and a general surface of
/// revolution, paraboloid, extrusion, helicoid, sculptured NURBS) and the §4.2 combinations (two
/// intersecting planes, two parallel planes, a plane with a cylinder along or across its normal,
/// a sphere with a plane, a cylinder with a coaxial cone).
pub fn catalog() -> Result<Vec<Feature>> {
    use AnySurface as S;
    let e = setup;
    let tilt = placed([30.0, -20.0, 10.0], [0.3, -0.2, 1.0])?;
    let profile = NurbsCurve::clamped_uniform(
        3,
        vec![
            Vector3::new(20.0, 0.0, -30.0),
            Vector3::new(28.0, 0.0, -10.0),
            Vector3::new(18.0, 0.0, 10.0),
            Vector3::new(25.0, 0.0, 30.0),
        ],
    )
    .map_err(e)?;
    let wave = NurbsCurve::clamped_uniform(
        3,
        vec![
            Vector3::new(-40.0, 0.0, 0.0),
            Vector3::new(-15.0, 12.0, 0.0),
            Vector3::new(10.0, -10.0, 0.0),
            Vector3::new(40.0, 6.0, 0.0),
        ],
    )
    .map_err(e)?;
    let grid: Vec<Vec<Vector3<f64>>> = (0..6)
        .map(|i| {
            (0..6)
                .map(|j| {
                    let (x, y) = (16.0 * i as f64, 16.0 * j as f64);
                    Vector3::new(x, y, 8.0 * (0.07 * x).sin() * (0.05 * y + 0.3).cos())
                })
                .collect()
        })
        .collect();
    let cyl = |r: f64| Cylinder::new(r).map(S::Cylinder).map_err(e);
    Ok(vec![
        model(
            "sphere",
            vec![face("s", S::Sphere(Sphere::new(30.0).map_err(e)?), tilt)],
            3,
        )?,
        model("plane", vec![face("p", S::Plane(Plane), tilt)], 3)?,
        model("cylinder", vec![face("c", cyl(20.0)?, tilt)], 2)?,
        model(
            "cone",
            vec![face("k", S::Cone(Cone::new(0.4).map_err(e)?), tilt)],
            1,
        )?,
        model(
            "torus",
            vec![face(
                "t",
                S::Torus(Torus::new(40.0, 10.0).map_err(e)?),
                tilt,
            )],
            1,
        )?,
        model(
            "revolution",
            vec![face(
                "r",
                S::Revolution(Revolution::new(profile).map_err(e)?),
                tilt,
            )],
            1,
        )?,
        model(
            "paraboloid",
            vec![face(
                "q",
                S::Paraboloid(Paraboloid::new(200.0).map_err(e)?),
                tilt,
            )],
            1,
        )?,
        model(
            "extrusion",
            vec![face(
                "x",
                S::Extrusion(Extrusion::new(wave).map_err(e)?),
                tilt,
            )],
            1,
        )?,
        model(
            "helicoid",
            vec![face("h", S::Helicoid(Helicoid::new(5.0).map_err(e)?), tilt)],
            1,
        )?,
        model(
            "sculptured",
            vec![face(
                "n",
                S::Nurbs(interpolate_grid(&grid, 3, 3).map_err(e)?),
                tilt,
            )],
            0,
        )?,
        model(
            "two intersecting planes",
            vec![
                at("bottom", S::Plane(Plane), [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])?,
                at("side", S::Plane(Plane), [0.0, 0.0, 0.0], [-0.6, 0.0, 0.8])?,
            ],
            1,
        )?,
        model(
            "two parallel planes",
            vec![
                at("bottom", S::Plane(Plane), [0.0, 0.0, 0.0], [0.0, 0.0, -1.0])?,
                at("top", S::Plane(Plane), [0.0, 0.0, 50.0], [0.0, 0.0, 1.0])?,
            ],
            3,
        )?,
        model(
            "plane and perpendicular cylinder",
            vec![
                at("base", S::Plane(Plane), [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])?,
                at("bore", cyl(15.0)?, [40.0, 30.0, 0.0], [0.0, 0.0, 1.0])?,
            ],
            1,
        )?,
        model(
            "plane and parallel cylinder",
            vec![
                at("base", S::Plane(Plane), [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])?,
                at("rod", cyl(15.0)?, [0.0, 0.0, 40.0], [1.0, 0.0, 0.0])?,
            ],
            1,
        )?,
        model(
            "sphere and plane",
            vec![
                at(
                    "ball",
                    S::Sphere(Sphere::new(25.0).map_err(e)?),
                    [0.0, 0.0, 60.0],
                    [0.0, 0.0, 1.0],
                )?,
                at("base", S::Plane(Plane), [0.0, 0.0, 0.0], [0.0, 0.0, 1.0])?,
            ],
            1,
        )?,
        model(
            "cylinder and coaxial cone",
            vec![
                at("shaft", cyl(15.0)?, [10.0, 5.0, 0.0], [0.0, 1.0, 1.0])?,
                at(
                    "taper",
                    S::Cone(Cone::new(0.5).map_err(e)?),
                    [10.0, 5.0, 0.0],
                    [0.0, 1.0, 1.0],
                )?,
            ],
            1,
        )?,
    ])
}

/// The sampling range of a parameter interval: inside a bounded interval, 10 to 40 beyond the
/// finite end of a half-bounded one, ±30 on an unbounded one.
fn range(i: Interval) -> (f64, f64) {
    match (i.min.is_finite(), i.max.is_finite()) {
        (true, true) => (i.min + 0.05 * i.length(), i.max - 0.05 * i.length()),
        (true, false) => (i.min + 10.0, i.min + 40.0),
        (false, true) => (i.max - 40.0, i.max - 10.0),
        (false, false) => (-30.0, 30.0),
    }
}

/// `per_face` random points on each face of the model (model frame) with their face ids.
pub fn sample(model: &Model, per_face: usize, rng: &mut Rng) -> Vec<(Vector3<f64>, String)> {
    let mut out = Vec::with_capacity(per_face * model.faces().len());
    for f in model.faces() {
        let d = f.domain();
        let (u0, u1) = range(d.u);
        let (v0, v1) = range(d.v);
        for _ in 0..per_face {
            let p = f.point(rng.range(u0, u1), rng.range(v0, v1));
            out.push((p, f.id().to_string()));
        }
    }
    out
}

/// A small perturbation of a pose, for starts near the truth: a rotation of `angle` radians about
/// a random axis and a random translation of length `shift`.
pub fn perturb(g: &SE3<f64>, angle: f64, shift: f64, rng: &mut Rng) -> SE3<f64> {
    *g * SE3::exp(&Twist::new(
        rng.unit_vector() * shift,
        rng.unit_vector() * angle,
    ))
}

/// A scan of `n` points on a bore (cylinder of radius 50, 200 long, one face "bore") with
/// N(0, 0.002²) noise along random directions, placed by a fixed true pose, and a start 3.9° and
/// 1.9 mm from it: the benchmark and demonstration of a large symmetric data set. Returns the
/// problem, the true pose and the start.
pub fn cylinder_scan(n: usize, seed: u64) -> Result<(localize::Problem, SE3<f64>, SE3<f64>)> {
    let face = Face::new(
        "bore",
        AnySurface::Cylinder(Cylinder::new(50.0).map_err(setup)?),
        SE3::identity(),
    )
    .trimmed(Interval::new(0.0, 6.2), Interval::new(-100.0, 100.0))
    .map_err(setup)?;
    let model = Model::new("bore", "mm", vec![face]).map_err(setup)?;
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.2, 0.3, Vector3::new(120.0, -40.0, 15.0));
    let mut rng = Rng::new(seed);
    let m: Vec<localize::Measurement> = (0..n)
        .map(|_| {
            let x = model.faces()[0].point(rng.range(0.0, 6.2), rng.range(-100.0, 100.0));
            let noise = rng.unit_vector() * (0.002 * rng.normal());
            localize::Measurement::new(truth.act_point(&x) + noise, "bore")
        })
        .collect();
    let problem = localize::Problem::new(model, &m)?;
    let start = truth
        * SE3::exp(&Twist::new(
            Vector3::new(1.5, -1.0, 0.5),
            Vector3::new(0.05, -0.04, 0.02),
        ));
    Ok((problem, truth, start))
}
