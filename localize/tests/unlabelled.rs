//! Unlabelled points: 300 points on the bracket with their faces removed, localized from a
//! start 2° and 2 mm off by the nearest-face assignment re-decided every iteration, against the
//! localization of the same points with their true faces; a mix of labelled and unlabelled
//! points; the per-face counts.

use lie::random::Rng;
use lie::SE3;
use localize::simulate::sample;
use localize::{localize, localize_unlabelled, HongTan, LocalizeOptions, Measurement, Problem};
use nalgebra::Vector3;
use surfaces::Model;

fn truth() -> SE3<f64> {
    SE3::from_yaw_pitch_roll(0.3, -0.15, 0.1, Vector3::new(120.0, -40.0, 15.0))
}

fn start() -> SE3<f64> {
    truth() * SE3::from_yaw_pitch_roll(0.02, -0.02, 0.03, Vector3::new(1.5, -1.0, 1.0))
}

#[test]
fn unlabelled_points_find_their_faces_and_the_pose() {
    let model = Model::catalog("bracket").unwrap();
    let m = sample(&model, &truth(), 300, &mut Rng::new(9), 0.0, 0.002);
    let labelled = Problem::new(model.clone(), &m).unwrap();
    let oracle = localize(
        &labelled,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
        None,
    )
    .unwrap();
    for keep_every in [0usize, 2] {
        // keep_every = 0: no labels at all; 2: every other point keeps its face.
        let scan: Vec<Measurement> = m
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let mut p = p.clone();
                if keep_every == 0 || i % keep_every != 0 {
                    p.face.clear();
                }
                p
            })
            .collect();
        let r = localize_unlabelled(
            &model,
            &scan,
            &mut HongTan,
            &start(),
            &LocalizeOptions::default(),
        )
        .unwrap();
        let wrong: Vec<usize> = (0..m.len())
            .filter(|&i| model.faces()[r.assignment[i]].id() != m[i].face)
            .collect();
        let d = oracle.pose.error_to(&r.fit.pose);
        let e = truth().error_to(&r.fit.pose);
        eprintln!(
            "labels kept every {keep_every}: {} rounds, {} of 300 on another face than sampled, {:.1e} mm / {:.1e} rad from the labelled fit, {:.1e} mm from the truth",
            r.rounds,
            wrong.len(),
            d.translation,
            d.rotation,
            e.translation
        );
        // A point sampled within noise of an edge may be nearer the neighbouring face; its
        // distance there is as small, so the pose barely moves.
        assert!(wrong.len() <= 6, "{wrong:?}");
        assert!(d.translation < 2e-4 && d.rotation < 5e-6, "{d:?}");
        assert!(e.translation < 3e-3, "{e:?}");
        assert_eq!(r.counts.iter().map(|c| c.1).sum::<usize>(), 300);
        if keep_every == 2 {
            for i in (0..300).step_by(2) {
                assert_eq!(
                    model.faces()[r.assignment[i]].id(),
                    m[i].face,
                    "labelled points keep their face"
                );
            }
        }
    }
}

#[test]
fn an_unknown_face_label_is_still_an_error() {
    let model = Model::catalog("bracket").unwrap();
    let mut m = sample(&model, &truth(), 30, &mut Rng::new(1), 0.0, 0.002);
    m[3].face = "no-such-face".into();
    let e = localize_unlabelled(
        &model,
        &m,
        &mut HongTan,
        &start(),
        &LocalizeOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no-such-face"), "{e}");
}
