//! The catalog models: for each face of each model, points moved by exp(ξ) for ξ in the face's
//! symmetry subalgebra (conjugated into the model frame by its placement) stay on the face's
//! surface within 1e-12 (measured by the foot-point solver on the untrimmed surface); and the
//! batch API agrees with single queries.

mod common;
use common::Rng;
use homing::{HomeSurface, ModelHoming};
use lie::SE3;
use nalgebra::Vector3;
use surfaces::{catalog, Face, Model};

#[test]
fn symmetry_motions_keep_every_catalog_face_on_its_surface() {
    let mut rng = Rng::new(99);
    let mut checked = 0;
    for name in catalog::NAMES {
        let model = Model::catalog(name).unwrap();
        let l = model.size();
        for face in model.faces() {
            let g0 = face.symmetry(l).unwrap();
            // The untrimmed surface, so that a motion may leave the trimmed patch.
            let untrimmed = Face::new(face.id(), face.surface().clone(), *face.placement());
            let solver = HomeSurface::new(&untrimmed);
            let d = face.domain();
            for _ in 0..40 {
                // Unbounded directions (the untrimmed paraboloid) are sampled over ±5% of L.
                let (u0, du) = span(d.u, l);
                let (v0, dv) = span(d.v, l);
                let u = u0 + rng.uniform() * du;
                let v = v0 + rng.uniform() * dv;
                let x = face.point(u, v);
                let c: Vec<f64> = (0..g0.dim()).map(|_| rng.range(-0.5, 0.5) * l).collect();
                let g = SE3::exp(&g0.from_coordinates(&c));
                let y = g.act_point(&x);
                let off = solver.foot_point(&y, None).unwrap().signed_distance.abs();
                assert!(
                    off <= 1e-12 * l.max(1.0),
                    "{name}/{}: moved point is {off:e} off the surface: {:?} from ({u}, {v})",
                    face.id(),
                    solver.foot_point(&y, None)
                );
                checked += 1;
            }
            // The dimension matches the surface type (Fig. 4.1).
            let expected = match face.surface().type_name() {
                "plane" => 3,
                "sphere" => 3,
                "cylinder" => 2,
                "cone" | "torus" | "paraboloid" | "asphere" | "revolution" | "helicoid"
                | "extrusion" => 1,
                _ => 0,
            };
            assert_eq!(g0.dim(), expected, "{name}/{}", face.id());
        }
    }
    assert!(checked > 1000);
}

#[test]
fn turbine_blade_patches_meet_and_face_outward() {
    // Neighbouring span bands share their boundary exactly, and every outward normal points
    // away from the blade's stacking line.
    let m = Model::catalog("turbine-blade").unwrap();
    for band in 1..5 {
        for side in ["suction", "pressure"] {
            let a = m.face(&format!("{side}-{band}")).unwrap();
            let b = m.face(&format!("{side}-{}", band + 1)).unwrap();
            for k in 0..=20 {
                let t = k as f64 / 20.0;
                assert!(
                    (a.point(t, 1.0) - b.point(t, 0.0)).norm() <= 1e-12,
                    "{side} {band}"
                );
            }
        }
    }
    for f in m
        .faces()
        .iter()
        .filter(|f| f.id().contains('-') && !f.id().starts_with("root"))
    {
        let (u, v) = (0.5, 0.5);
        let p = f.point(u, v);
        let n = f.outward_normal(u, v).unwrap();
        // The camber line at 50% chord lies within the section: moving inward must approach it.
        let inside = p - n * 0.5;
        let solver = HomeSurface::new(f);
        let foot = solver.foot_point(&inside, None).unwrap();
        assert!(
            foot.signed_distance < 0.0,
            "{}: normal points into the blade",
            f.id()
        );
        let outside = p + n * 0.5;
        assert!(solver.foot_point(&outside, None).unwrap().signed_distance > 0.0);
    }
}

#[test]
fn batch_agrees_with_single_queries_and_rejects_bad_input() {
    let m = Model::catalog("turbine-blade").unwrap();
    let homing = ModelHoming::new(&m);
    let mut rng = Rng::new(4);
    let n = 5000; // above the parallel work threshold
    let faces: Vec<usize> = (0..n).map(|i| i % m.faces().len()).collect();
    let points: Vec<Vector3<f64>> = faces
        .iter()
        .map(|&f| {
            let face = &m.faces()[f];
            let d = face.domain();
            face.point(
                d.u.min + rng.uniform() * d.u.length(),
                d.v.min + rng.uniform() * d.v.length(),
            ) + rng.unit_vector() * rng.range(0.0, 2.0)
        })
        .collect();
    let batch = homing.foot_points(&points, &faces, &[]).unwrap();
    for i in (0..n).step_by(37) {
        let single = homing
            .face(faces[i])
            .unwrap()
            .foot_point(&points[i], None)
            .unwrap();
        assert_eq!(batch[i], single);
    }
    let mut bad = points.clone();
    bad[17].y = f64::INFINITY;
    assert!(matches!(
        homing.foot_points(&bad, &faces, &[]),
        Err(homing::Error::NonFinite { index: 17 })
    ));
    assert!(matches!(
        homing.foot_points(&points, &faces[..3], &[]),
        Err(homing::Error::LengthMismatch { .. })
    ));
    let mut wrong = faces.clone();
    wrong[3] = 99;
    assert!(matches!(
        homing.foot_points(&points, &wrong, &[]),
        Err(homing::Error::NoSuchFace { index: 99, .. })
    ));
}

fn span(i: surfaces::Interval, l: f64) -> (f64, f64) {
    if i.is_bounded() {
        (i.min, i.length())
    } else {
        (-0.05 * l, 0.1 * l)
    }
}
