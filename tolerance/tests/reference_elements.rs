//! The element fits against reference data sets whose exact solutions are known by construction
//! (`tolerance::elements::reference`, the null-space method): every element with every fit that
//! applies to it, whole and partial features, placed up to 10³ from the origin. The fitted
//! element must equal the constructed one within 1e-9 of the data's size in position and size
//! and 1e-9 rad in direction; a Chebyshev fit's zone must equal the constructed half-width h.
//!
//! The count per (element, method) is `REFERENCE_SETS` (default 200; `REFERENCE_SETS=1000` is
//! the study of the README).
//!
//! The fits are local searches from screened starts; on sparse partial cones and tori (40 points
//! on a 90°-around cone patch 20 long, or a 90° × 180° torus patch) a start can land in another
//! basin. Measured over 1000 sets per (element, method), 31 000 in all: 1 Chebyshev torus set
//! and 1 Chebyshev cone set, both partial. Those two elements' partial sets may miss in at
//! most 1% of the sets (each one is printed); every other set must be met.

use nalgebra::Vector3;
use tolerance::elements::reference::{reference_set, ReferenceSet};
use tolerance::elements::{fit, Element, ElementKind, FitMethod};

/// The angle between two axes; `signed`: the sense matters (a cone's axis).
fn angle(a: &Vector3<f64>, b: &Vector3<f64>, signed: bool) -> f64 {
    let (a, b) = (a.normalize(), b.normalize());
    let c = a.dot(&b);
    let c = if signed { c } else { c.abs() };
    a.cross(&b).norm().atan2(c)
}

/// (position error, direction error in rad, size error) between two elements of one kind.
fn errors(got: &Element, want: &Element) -> (f64, f64, f64) {
    use Element as E;
    match (got, want) {
        (
            E::Line2 {
                point: p,
                direction: a,
            },
            E::Line2 {
                point: q,
                direction: b,
            },
        )
        | (
            E::Line3 {
                point: p,
                direction: a,
            },
            E::Line3 {
                point: q,
                direction: b,
            },
        )
        | (
            E::Plane {
                point: p,
                normal: a,
            },
            E::Plane {
                point: q,
                normal: b,
            },
        ) => ((p - q).norm(), angle(a, b, false), 0.0),
        (
            E::Circle {
                center: p,
                normal: a,
                radius: r,
            },
            E::Circle {
                center: q,
                normal: b,
                radius: s,
            },
        ) => ((p - q).norm(), angle(a, b, false), (r - s).abs()),
        (
            E::Sphere {
                center: p,
                radius: r,
            },
            E::Sphere {
                center: q,
                radius: s,
            },
        ) => ((p - q).norm(), 0.0, (r - s).abs()),
        (
            E::Cylinder {
                point: p,
                direction: a,
                radius: r,
            },
            E::Cylinder {
                point: q,
                direction: b,
                radius: s,
            },
        ) => ((p - q).norm(), angle(a, b, false), (r - s).abs()),
        (
            E::Cone {
                point: p,
                direction: a,
                half_angle: f,
                distance: r,
            },
            E::Cone {
                point: q,
                direction: b,
                half_angle: g,
                distance: s,
            },
        ) => (
            (p - q).norm(),
            angle(a, b, true).max((f - g).abs()),
            (r - s).abs(),
        ),
        (
            E::Torus {
                center: p,
                normal: a,
                major_radius: r1,
                minor_radius: r2,
            },
            E::Torus {
                center: q,
                normal: b,
                major_radius: s1,
                minor_radius: s2,
            },
        ) => (
            (p - q).norm(),
            angle(a, b, false),
            (r1 - s1).abs().max((r2 - s2).abs()),
        ),
        _ => (f64::INFINITY, f64::INFINITY, f64::INFINITY),
    }
}

const KINDS: [ElementKind; 9] = [
    ElementKind::Line2,
    ElementKind::Line3,
    ElementKind::Plane,
    ElementKind::Circle2,
    ElementKind::Circle3,
    ElementKind::Sphere,
    ElementKind::Cylinder,
    ElementKind::Cone,
    ElementKind::Torus,
];

fn count() -> u64 {
    std::env::var("REFERENCE_SETS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200)
}

/// A set the fit did not meet.
struct Failure {
    partial: bool,
    what: String,
}

/// Fits every set of (kind, method), prints the worst relative errors, returns the failures.
fn check(kind: ElementKind, method: FitMethod) -> Vec<Failure> {
    let mut failures = Vec::new();
    let mut worst = [0.0f64; 4];
    let mut made = 0;
    let mut reasons = std::collections::BTreeMap::new();
    for seed in 0..count() {
        let Some(set): Option<ReferenceSet> = reference_set(kind, method, seed) else {
            failures.push(Failure {
                partial: false,
                what: format!("{kind} {method:?} seed {seed}: no set was constructed"),
            });
            continue;
        };
        made += 1;
        let r = match fit(kind, &set.points, method) {
            Ok(r) => r,
            Err(e) => {
                failures.push(Failure {
                    partial: set.partial,
                    what: format!("{kind} {method:?} seed {seed}: {e}"),
                });
                continue;
            }
        };
        let (dp, da, ds) = errors(&r.element, &set.element);
        let (dp, ds) = (dp / set.scale, ds / set.scale);
        // The minimum zone's width is 2h (equal deviations of both signs at the optimum; a 3-D
        // line: the cylinder of radius h).
        let dz = set
            .zone
            .map(|h| (r.form_error - 2.0 * h).abs() / set.scale)
            .unwrap_or(0.0);
        for (w, e) in worst.iter_mut().zip([dp, da, ds, dz]) {
            *w = w.max(e);
        }
        // A fit that reached the constructed optimum says it converged (issue 24: the
        // sequential LP used to end on its trust radius alone, and at 500 iterations silently).
        if dp < 1e-9 && da < 1e-9 && ds < 1e-9 && dz < 1e-9 && !r.status.is_converged() {
            failures.push(Failure {
                partial: false,
                what: format!(
                    "{kind} {method:?} seed {seed}: at the constructed optimum but ended {}",
                    r.status.reason()
                ),
            });
        }
        *reasons.entry(r.status.reason()).or_insert(0usize) += 1;
        if !(dp < 1e-9 && da < 1e-9 && ds < 1e-9 && dz < 1e-9) {
            failures.push(Failure {
                partial: set.partial,
                what: format!(
                    "{kind} {method:?} seed {seed} (partial {}): position {dp:.1e}, direction \
                     {da:.1e} rad, size {ds:.1e}, zone {dz:.1e} (relative to the size {:.1}; \
                     sensitivity {:.1e})",
                    set.partial, set.scale, set.sensitivity
                ),
            });
        }
    }
    eprintln!(
        "{kind:>9} {:>13}: {made} sets, worst position {:.1e}, direction {:.1e} rad, size {:.1e}, zone {:.1e}",
        format!("{method:?}"),
        worst[0],
        worst[1],
        worst[2],
        worst[3]
    );
    eprintln!("{kind:>9} {:>13}: ended {reasons:?}", format!("{method:?}"));
    failures
}

fn run(method: FitMethod, kinds: &[ElementKind]) {
    let mut failures = Vec::new();
    for kind in kinds {
        let (partial, other): (Vec<Failure>, Vec<Failure>) = check(*kind, method)
            .into_iter()
            .partition(|f| f.partial && matches!(kind, ElementKind::Cone | ElementKind::Torus));
        for f in &partial {
            eprintln!(
                "allowed (a partial {kind} started in another basin): {}",
                f.what
            );
        }
        // Partial sets are the odd seeds: half of the count.
        if partial.len() as f64 > 0.01 * (count() / 2).max(1) as f64 {
            failures.extend(partial.into_iter().map(|f| f.what));
        }
        failures.extend(other.into_iter().map(|f| f.what));
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn gaussian_fits_recover_the_constructed_elements() {
    run(FitMethod::LeastSquares, &KINDS);
}

#[test]
fn chebyshev_fits_recover_the_constructed_zones() {
    run(FitMethod::Minimax, &KINDS);
}

#[test]
fn inscribed_and_circumscribed_fits_recover_the_constructed_elements() {
    let kinds = [
        ElementKind::Circle2,
        ElementKind::Circle3,
        ElementKind::Sphere,
        ElementKind::Cylinder,
    ];
    run(FitMethod::Inscribed, &kinds);
    run(FitMethod::Circumscribed, &kinds);
}

#[test]
fn methods_that_do_not_apply_have_no_sets() {
    for kind in [
        ElementKind::Line2,
        ElementKind::Plane,
        ElementKind::Cone,
        ElementKind::Torus,
    ] {
        assert!(reference_set(kind, FitMethod::Inscribed, 0).is_none());
        assert!(fit(
            kind,
            &reference_set(kind, FitMethod::LeastSquares, 0)
                .unwrap()
                .points,
            FitMethod::Inscribed
        )
        .is_err());
    }
}
