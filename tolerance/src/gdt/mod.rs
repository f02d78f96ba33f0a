//! Datum reference frames and GD&T evaluation (ASME Y14.5, ISO 5459, ISO 1101).
//!
//! A [`Spec`] names datums (A primary, B secondary, C tertiary, by the order a control lists
//! them) and controls; [`evaluate`] builds each control's datum reference frame from the
//! measured points of the datum features and evaluates the control in it.
//!
//! **Datum stages and symmetry.** A datum feature's simulator is invariant under the symmetry
//! subgroup G0 of its nominal surface (thesis Fig. 4.1): a plane under the translations along
//! it and the rotation about its normal, a cylinder under the translation along and rotation
//! about its axis, a sphere under the rotations about its centre. Datum k is fitted over the
//! motions the datums 1…k−1 left free, and removes from them exactly those not in its G0: with
//! F₀ = se(3) and F_k = F_{k−1} ∩ g0_k, datum k fixes F_{k−1} ⊖ F_k. A primary plane fixes 3
//! motions (its normal translation and the two rotations about in-plane axes), a perpendicular
//! secondary plane 2 (the rotation about the primary's normal and its own normal translation),
//! a tertiary plane perpendicular to both the last translation; a hole perpendicular to a primary
//! plane fixes the 2 translations across its axis, and then a second hole (or a plane) the
//! rotation about the axis. [`GdtResult::datums`] lists the twists each fixed and
//! [`GdtResult::free`] what is left; a control that needs a motion fixed that is still free is
//! refused with that motion named.
//!
//! **Methods** ([`DatumMethod`]): `ls`, the constrained least-squares simulator (a plane's
//! offset the mean, a hole's axis the least-squares circle's); `minmax`, constrained Chebyshev
//! on the material side (a plane tangent to the material minimizing the largest gap — it has
//! the direction of the minimum-zone plane — a hole's largest inscribed and a pin's smallest
//! circumscribed cylinder); `l1`, the least sum of absolute deviations (an LP; the offset a
//! median).
//!
//! **Characteristics** (each a measured value in model units, the tolerance with any bonus,
//! pass/fail and the worst point; see [`Characteristic`]):
//! - form, without datums: flatness (minimum-zone planes), straightness (the smallest cylinder
//!   about a line), circularity (minimum-zone circles per cross-section), cylindricity;
//! - orientation in the datum frame: a plane face between two planes of its nominal normal
//!   (value max nᵀq − min nᵀq), an axis in a cylinder of its nominal direction (the derived
//!   axis's ends across it);
//! - position: the derived axis (the unrelated mating envelope's axis, between the points'
//!   extreme stations; under LMC the unrelated minimum material envelope's, ASME Y14.5-2018:
//!   the smallest cylinder about a hole's surface, the largest inside a pin's) in a cylinder
//!   about the true position, value 2·max distance of its ends, with the MMC bonus (the mating
//!   size's departure from MMC) or the LMC bonus (the minimum material size's departure from
//!   LMC); a sphere's centre (its mating sphere's) in a spherical zone about the true centre,
//!   value 2·|c − c₀|; where the datums leave a rotation free about a datum axis (a plane and
//!   one hole), the zone turns about it to its most favourable place (the datums do not
//!   locate it in that freedom; the datum shift is then not explored);
//! - coaxiality: a hole's or pin's derived axis (as for position) in a cylinder coaxial with
//!   the primary datum axis, for a feature nominally coaxial with it;
//! - profile of a surface: signed distances d to the nominal face in the datum frame (or after
//!   a best fit without datums), value 2·max |d| (equal-bilateral) or the scaled disposed zone;
//! - circular and total runout about the primary datum axis (radial for cylinders, axial for
//!   faces across the axis).
//!
//! **The drawing's own GD&T** (feature `step`): `Spec::from_pmi` makes the specification of an
//! AP242 file's semantic PMI (`surfaces::step::Pmi`), with what it cannot evaluate yet listed
//! (`NotEvaluated`); `Spec::restricted` keeps what the measured faces allow.
//!
//! **Size checks** ([`SizeSpec`], [`SizeResult`]): a hole, pin or sphere against its drawn
//! limits, read as Rule #1's envelope (ASME Y14.5): the actual mating envelope within the
//! maximum material limit, the actual minimum material envelope within the least material
//! limit, the least-squares size beside them.
//!
//! **Datum shift** (datum features of size at MMB or LMB): the frame may move within the
//! simulator (at MMB a pin of MMB size in a hole; at LMB a boundary of LMB size in the material
//! around it); position is evaluated at the most favourable admissible shift, reported, and
//! never added to the tolerance (`shift`). Other controls are evaluated without the shift: a
//! conservative value (the zero shift is admissible, so a shift could only lower it).
//!
//! ## Example: flatness
//! ```
//! use localize::Measurement;
//! use tolerance::gdt::{evaluate, Characteristic, ControlSpec, Spec};
//! let model = surfaces::Model::catalog("bracket")?;
//! // 16 points on the base, exact but one 3 µm proud: its minimum zone is 0.003 wide.
//! let face = model.face("base-bottom")?;
//! let d = face.domain();
//! let m: Vec<Measurement> = (0..16)
//!     .map(|k| {
//!         let u = d.u.min + d.u.length() * (0.1 + 0.8 * (k % 4) as f64 / 3.0);
//!         let v = d.v.min + d.v.length() * (0.1 + 0.8 * (k / 4) as f64 / 3.0);
//!         let bump = if k == 5 { 0.003 } else { 0.0 };
//!         Measurement::new(face.point(u, v) + face.outward_normal(u, v).unwrap() * bump, "base-bottom")
//!     })
//!     .collect();
//! let spec = Spec::new(
//!     Default::default(),
//!     vec![ControlSpec::new("flat-1", Characteristic::Flatness, &["base-bottom"], 0.01)],
//! );
//! let r = evaluate(&model, &m, &spec)?;
//! assert!((r.controls[0].value - 0.003).abs() < 1e-9 && r.controls[0].pass);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Worked example: one plate, every kind of control
//!
//! A plate 100 × 60 × 10 (A its bottom, B and C two sides, a hole H of ⌀8 at (30, 20)), its
//! datum faces measured on nominal, the top z = 10 + 0.004·x/100 (rising 0.004), H probed on a
//! cylinder of ⌀8.06 whose axis is 0.03, −0.04 off and tilted 10⁻⁴ rad in x, the
//! side B leaning 0.002 over its height. Each value below is the construction's closed form:
//! - flatness of the top: 0 (a plane, however tilted: form needs no datum);
//! - parallelism of the top to A: 0.004·0.9 over the probed x ∈ [5, 95] (two planes whose
//!   orientation A fixes);
//! - perpendicularity of B to A: 0.002·6/10 over the probed heights z ∈ [2, 8];
//! - perpendicularity of H's axis to A: the tilt across the probed heights, 0.0001·6 (⌀);
//! - position of H to A|B|C: twice the largest distance of its axis ends from the true axis,
//!   measured from B's simulator, the material-side plane through B's outermost point
//!   (x = 0.0004 at z = 2); with MMC its bonus is 8.06 − 8.0 = 0.06;
//! - profile of the top to A|B|C: 2·max |d| = 2·0.004·0.95;
//! - cylindricity of H: 0 (a true cylinder, however placed); total runout of the top about
//!   H's own axis D (a datum axis as the primary reference): the spread of the axial
//!   coordinate, which the axis's tilt adds to the top's rise, (0.004/100 + 10⁻⁴)·90.
//!
//! The hole's sections are horizontal circles, so across its tilted axis they are ellipses
//! R(1 − θ²/2) by R: the values that involve H hold to the 10⁻⁸ of that second-order term
//! (the tests use untilted holes and hold every value to 10⁻⁹).
//! ```
//! use localize::Measurement;
//! use nalgebra::Vector3;
//! use std::f64::consts::TAU;
//! use tolerance::gdt::*;
//! let plane = |id: &str, o: [f64; 3], n: [f64; 3], x: [f64; 3], u: [f64; 2], v: [f64; 2]| {
//!     format!(r#"{{"id": "{id}", "surface": {{"type": "plane", "origin": {o:?}, "normal": {n:?}, "x_axis": {x:?}}}, "trim": {{"u": {u:?}, "v": {v:?}}}}}"#)
//! };
//! let model = surfaces::Model::from_json_str(&format!(
//!     r#"{{"name": "plate", "units": "mm", "faces": [{}, {}, {}, {},
//!        {{"id": "H", "reversed": true, "surface": {{"type": "cylinder", "origin": [30.0, 20.0, 0.0],
//!          "axis": [0.0, 0.0, 1.0], "x_axis": [1.0, 0.0, 0.0], "radius": 4.0}},
//!          "trim": {{"u": [0.0, 6.283185307179586], "v": [0.0, 10.0]}}}}]}}"#,
//!     plane("A", [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [-60.0, 0.0]),
//!     plane("B", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 60.0], [-10.0, 0.0]),
//!     plane("C", [0.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 10.0]),
//!     plane("top", [0.0, 0.0, 10.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 100.0], [0.0, 60.0]),
//! ))?;
//! let p = |x: f64, y: f64, z: f64, f: &str| Measurement::new(Vector3::new(x, y, z), f);
//! let mut m = Vec::new();
//! for i in 0..6 {
//!     for j in 0..4 {
//!         let (x, y) = (5.0 + 18.0 * i as f64, 5.0 + 16.0 * j as f64);
//!         m.push(p(x, y, 0.0, "A"));
//!         m.push(p(x, y, 10.0 + 0.004 * x / 100.0, "top"));
//!     }
//! }
//! for i in 0..4 {
//!     for z in [2.0, 5.0, 8.0] {
//!         m.push(p(0.002 * z / 10.0, 5.0 + 16.0 * i as f64, z, "B"));
//!         m.push(p(5.0 + 30.0 * i as f64, 0.0, z, "C"));
//!     }
//! }
//! for z in [2.0, 5.0, 8.0] {
//!     for k in 0..12 {
//!         let t = TAU * k as f64 / 12.0;
//!         m.push(p(30.03 + 0.0001 * z + 4.03 * t.cos(), 19.96 + 4.03 * t.sin(), z, "H"));
//!     }
//! }
//! let size = Size::new(8.0, 0.1, 0.0);
//! let mut datums = std::collections::BTreeMap::new();
//! for l in ["A", "B", "C"] {
//!     datums.insert(l.to_string(), DatumSpec::new(&[l], DatumMethod::Minmax));
//! }
//! datums.insert("D".to_string(), DatumSpec::new(&["H"], DatumMethod::Ls));
//! let abc = ["A", "B", "C"];
//! let spec = Spec::new(
//!     datums,
//!     vec![
//!         ControlSpec::new("flat", Characteristic::Flatness, &["top"], 0.01),
//!         ControlSpec::new("par", Characteristic::Parallelism, &["top"], 0.01).with_datums(&["A"]),
//!         ControlSpec::new("perp-B", Characteristic::Perpendicularity, &["B"], 0.01).with_datums(&["A"]),
//!         ControlSpec::new("perp-H", Characteristic::Perpendicularity, &["H"], 0.01).with_datums(&["A"]),
//!         ControlSpec::new("pos", Characteristic::Position, &["H"], 0.1).with_datums(&abc).with_modifier(Modifier::Mmc, size),
//!         ControlSpec::new("prof", Characteristic::Profile, &["top"], 0.01).with_datums(&abc),
//!         ControlSpec::new("cyl", Characteristic::Cylindricity, &["H"], 0.01),
//!         ControlSpec::new("run", Characteristic::TotalRunout, &["top"], 0.01).with_datums(&["D"]),
//!     ],
//! );
//! let r = evaluate(&model, &m, &spec)?;
//! let v: Vec<f64> = r.controls.iter().map(|c| c.value).collect();
//! let end = |z: f64| ((0.03 - 0.0004 + 0.0001 * z).powi(2) + 0.04f64.powi(2)).sqrt();
//! let want = [0.0, 0.004 * 0.9, 0.002 * 0.6, 0.0006, 2.0 * end(8.0), 2.0 * 0.004 * 0.95, 0.0, (0.004 / 100.0 + 1e-4) * 90.0];
//! for (c, (got, want)) in r.controls.iter().zip(v.iter().zip(want)) {
//!     let tol = if ["perp-H", "pos", "cyl", "run"].contains(&c.id.as_str()) { 1e-7 } else { 1e-9 };
//!     assert!((got - want).abs() < tol, "{}: {got} vs {want}", c.id);
//! }
//! assert!((r.controls[4].bonus - 0.06).abs() < 1e-7 && r.controls[4].pass);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod control;
mod datum;
mod evaluate;
mod frame;
mod nominal;
#[cfg(feature = "step")]
mod pmi;
mod result;
mod shift;
mod size;
mod spec;
mod validate;

pub use control::Worst;
pub use evaluate::evaluate;
pub use nominal::Nominal;
#[cfg(feature = "step")]
pub use pmi::NotEvaluated;
pub use result::{ControlResult, DatumResult, GdtResult};
pub use size::SizeResult;
pub use spec::{
    Boundary, Characteristic, ControlSpec, DatumMethod, DatumRef, DatumSpec, Modifier, Size,
    SizeSpec, Spec, Zone,
};
