//! A surface type defined here, outside the workspace's crates, plugs into the model through
//! `AnySurface::Custom`: foot points on it (seeded Newton, nothing surface-specific) are never
//! farther than a brute-force dense search, and localization on it recovers the pose.

use homing::HomeSurface;
use lie::{Subalgebra, SE3};
use localize::{localize, HongTan, LocalizeOptions, Measurement, Problem};
use nalgebra::Vector3;
use std::sync::Arc;
use surfaces::{AnySurface, CustomSurface, Derivatives, Domain, Face, Interval, Model, Surface};

/// A wavy plate z = a·sin(kx)·sin(ky) over [0, 100] × [0, 60] (a user's own surface type).
#[derive(Debug)]
struct Wavy {
    a: f64,
    k: f64,
}

impl Surface for Wavy {
    fn derivatives(&self, u: f64, v: f64) -> Derivatives {
        let (a, k) = (self.a, self.k);
        let (su, cu, sv, cv) = ((k * u).sin(), (k * u).cos(), (k * v).sin(), (k * v).cos());
        Derivatives {
            point: Vector3::new(u, v, a * su * sv),
            du: Vector3::new(1.0, 0.0, a * k * cu * sv),
            dv: Vector3::new(0.0, 1.0, a * k * su * cv),
            duu: Vector3::new(0.0, 0.0, -a * k * k * su * sv),
            duv: Vector3::new(0.0, 0.0, a * k * k * cu * cv),
            dvv: Vector3::new(0.0, 0.0, -a * k * k * su * sv),
        }
    }
    fn domain(&self) -> Domain {
        Domain {
            u: Interval::new(0.0, 100.0),
            v: Interval::new(0.0, 60.0),
            periodic_u: false,
            periodic_v: false,
        }
    }
    fn symmetry(&self, length_scale: f64) -> lie::Result<Subalgebra<f64>> {
        Subalgebra::trivial(length_scale)
    }
    fn size(&self) -> f64 {
        117.0
    }
}

fn model() -> Model {
    let s = CustomSurface::new("wavy", Arc::new(Wavy { a: 4.0, k: 0.09 }));
    Model::new(
        "wavy plate",
        "mm",
        vec![Face::new("top", AnySurface::Custom(s), SE3::identity())],
    )
    .unwrap()
}

#[test]
fn foot_points_on_a_custom_surface_are_the_nearest_points() {
    let m = model();
    let face = m.face("top").unwrap();
    let solver = HomeSurface::new(face);
    let wavy = Wavy { a: 4.0, k: 0.09 };
    let mut rng = lie::random::Rng::new(5);
    for _ in 0..120 {
        let q = Vector3::new(
            rng.range(-10.0, 110.0),
            rng.range(-10.0, 70.0),
            rng.range(-8.0, 8.0),
        );
        let f = solver.foot_point(&q, None).unwrap();
        // Brute force: a 1001 × 601 grid, then the best of it refined by a shrinking pattern.
        let (mut best, mut bu, mut bv) = (f64::INFINITY, 0.0, 0.0);
        for i in 0..=1000 {
            for j in 0..=600 {
                let (u, v) = (0.1 * i as f64, 0.1 * j as f64);
                let d = (wavy.point(u, v) - q).norm();
                if d < best {
                    (best, bu, bv) = (d, u, v);
                }
            }
        }
        let mut h = 0.05;
        while h > 1e-12 {
            let mut moved = false;
            for (du, dv) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
                let (u, v) = ((bu + du).clamp(0.0, 100.0), (bv + dv).clamp(0.0, 60.0));
                let d = (wavy.point(u, v) - q).norm();
                if d < best {
                    (best, bu, bv, moved) = (d, u, v, true);
                }
            }
            if !moved {
                h *= 0.5;
            }
        }
        assert!(
            f.signed_distance.abs() <= best + 1e-9,
            "q = {q:?}: foot {} farther than the dense search {best}",
            f.signed_distance.abs()
        );
    }
}

#[test]
fn localization_on_a_custom_surface_recovers_the_pose() {
    let m = model();
    let face = m.face("top").unwrap();
    let truth = SE3::from_yaw_pitch_roll(0.4, -0.2, 0.3, Vector3::new(200.0, -50.0, 30.0));
    let mut rng = lie::random::Rng::new(9);
    let points: Vec<Measurement> = (0..60)
        .map(|_| {
            let x = face.point(rng.range(5.0, 95.0), rng.range(5.0, 55.0));
            Measurement::new(truth.act_point(&x), "top")
        })
        .collect();
    let problem = Problem::new(m, &points).unwrap();
    let start = truth * SE3::from_yaw_pitch_roll(0.1, 0.05, -0.05, Vector3::new(2.0, -1.0, 1.0));
    let r = localize(
        &problem,
        &mut HongTan,
        &start,
        &LocalizeOptions::new().with_max_iterations(200),
        None,
    )
    .unwrap();
    let e = truth.error_to(&r.pose);
    assert!(
        e.rotation < 1e-9 && e.translation < 1e-9,
        "{e:?} ({})",
        r.status.as_str()
    );
    assert!(r.free_twists.is_empty());
}
