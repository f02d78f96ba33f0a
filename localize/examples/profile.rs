//! Where the time of a Hong-Tan run on the turbine blade goes (foot points vs updates).
use lie::test_utils::Rng;
use lie::{Twist, SE3};
use localize::{localize, HongTan, LocalizeOptions, Measurement, Problem};
use nalgebra::Vector3;
use surfaces::Model;

fn main() {
    let model = Model::catalog("turbine-blade").unwrap();
    let mut rng = Rng::new(9);
    let truth = SE3::from_parts(rng.rotation(), Vector3::new(120.0, -40.0, 300.0));
    let faces = model.faces();
    let m: Vec<Measurement> = (0..70)
        .map(|i| {
            let f = &faces[i % faces.len()];
            let d = f.domain();
            Measurement::new(
                truth.act_point(&f.point(
                    d.u.min + rng.uniform() * d.u.length(),
                    d.v.min + rng.uniform() * d.v.length(),
                )),
                f.id(),
            )
        })
        .collect();
    let problem = Problem::new(model, &m).unwrap();
    let start = truth
        * SE3::exp(&Twist::new(
            Vector3::new(2.0, -1.0, 3.0),
            Vector3::new(1.0, 2.0, -1.0).normalize() * 20f64.to_radians(),
        ));
    let mut tot = (0.0, 0.0, 0.0);
    let n = 200;
    let mut its = 0;
    for _ in 0..n {
        let r = localize(
            &problem,
            &mut HongTan,
            &start,
            &LocalizeOptions::default(),
            None,
        )
        .unwrap();
        tot.0 += r.timings.foot_points.as_secs_f64();
        tot.1 += r.timings.updates.as_secs_f64();
        tot.2 += r.timings.total.as_secs_f64();
        its = r.iterations;
    }
    println!(
        "iterations {its}; per run: foot points {:.3} ms, updates {:.3} ms, total {:.3} ms",
        tot.0 / n as f64 * 1e3,
        tot.1 / n as f64 * 1e3,
        tot.2 / n as f64 * 1e3
    );
}
