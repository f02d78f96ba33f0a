//! No public function of the localization stack panics on any finite input: points anywhere up to
//! 1e300 (beyond what the file readers accept), weights from 1e-300 to 1e300, through
//! `Problem::new`, the executor with every regular update, symmetric localization, the
//! reliability bounds, the tolerance zones and the minimum zones. Each call returns a value or
//! an error.

use lie::random::Rng;
use lie::SE3;
use localize::{localize, Measurement, Problem, Regular};
use nalgebra::Vector3;
use proptest::prelude::*;
use surfaces::Model;

fn magnitude(rng: &mut Rng) -> f64 {
    let e = rng.range(-300.0, 300.0);
    let s = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
    s * 10f64.powf(e)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn nothing_panics_on_finite_inputs(seed in any::<u64>(), wild in 0usize..4) {
        let mut rng = Rng::new(seed);
        let model = Model::catalog("bracket").unwrap();
        let faces: Vec<&str> = model.faces().iter().map(|f| f.id()).collect();
        let truth = SE3::from_yaw_pitch_roll(rng.range(-3.0, 3.0), 0.1, -0.2, Vector3::new(10.0, 20.0, 30.0));
        let mut m = localize::simulate::sample(&model, &truth, 24, &mut rng, 0.0, 0.01);
        for _ in 0..wild {
            let i = (rng.next_u64() % m.len() as u64) as usize;
            let k = (rng.next_u64() % 3) as usize;
            m[i].point[k] = magnitude(&mut rng);
            if rng.uniform() < 0.3 {
                m[i] = Measurement::new(m[i].point, faces[i % faces.len()]).with_weight(10f64.powf(rng.range(-300.0, 300.0)));
            }
        }
        let Ok(p) = Problem::new(model, &m) else { return Ok(()) };
        let start = p.initial_pose();
        for r in Regular::ALL {
            let mut s = r.strategy();
            let opts = localize::LocalizeOptions::new().with_max_iterations(30);
            if let Ok(res) = localize(&p, s.as_mut(), &start, &opts, None) {
                let _ = tolerance::reliability(&p, &res.pose, p.symmetry(), 0.99);
                let _ = tolerance::tolerance_zones(&p, &res.pose);
            }
        }
        let _ = symmetric::symmetric_localize(&p, symmetric::Algorithm::Sfsl, &start, &Default::default(), None);
        let _ = tolerance::minimum_zones(&p, &start);
    }
}
