//! NIST ATS least-squares plane conformance (ISO 10360-6 style): symmetric localization of one
//! plane face (G0 = SE(2), 𝓜0 = {v_n, ω_t1, ω_t2}) is the least-squares plane fit. Every data set
//! in `symmetric/data/nist-ats/Plane` (embedded as `symmetric::nist`) must give the reference normal within
//! 1e-9 rad and the reference offset within 1e-9 mm.

use lie::SE3;
use localize::{Measurement, Problem, Status};
use surfaces::analytic::Plane;
use surfaces::{AnySurface, Face, Model};
use symmetric::{symmetric_localize, Algorithm, SymmetricOptions};

#[test]
fn symmetric_localization_of_a_plane_is_the_reference_least_squares_fit() {
    let mut checked = 0;
    for set in symmetric::nist::plane_sets().unwrap() {
        let points = &set.points;
        let (c_ref, n_ref) = (set.point, set.normal);
        let model = Model::new(
            "plane",
            "mm",
            vec![Face::new("p", AnySurface::Plane(Plane), SE3::identity())],
        )
        .unwrap();
        let m: Vec<Measurement> = points.iter().map(|p| Measurement::new(*p, "p")).collect();
        let problem = Problem::new(model, &m).unwrap();
        for alg in [Algorithm::Sfsl, Algorithm::Fsl] {
            let r = symmetric_localize(
                &problem,
                alg,
                &problem.initial_pose(),
                &SymmetricOptions::default(),
                None,
            )
            .unwrap();
            assert!(
                matches!(r.run.status, Status::Converged { .. }),
                "{}",
                set.name
            );
            // The fitted plane in the machine frame: normal R e_z through p.
            let g = r.representative;
            let n = g.rotation().matrix().column(2).into_owned();
            let n = if n.dot(&n_ref) < 0.0 { -n } else { n };
            let angle = n.cross(&n_ref).norm().atan2(n.dot(&n_ref));
            let offset_error = n.dot(&(c_ref - g.translation()));
            assert!(
                angle < 1e-9,
                "{} {alg:?}: normal off by {angle:e} rad",
                set.name
            );
            assert!(
                offset_error.abs() < 1e-9,
                "{} {alg:?}: offset off by {offset_error:e} mm",
                set.name
            );
            eprintln!(
                "{} {alg:?}: {} points, {} iterations, normal {angle:.1e} rad, offset {:.1e} mm",
                set.name,
                points.len(),
                r.run.iterations,
                offset_error.abs()
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 4, "every data set present");
}
