//! Construction geometry (supplemental points and curves a shape aspect names instead of
//! faces: datum target points, line elements, isolated curves) and the faces it lies on.
//!
//! An item is sampled (a point; a placement's origin, as a datum target's area is placed; a
//! trimmed line or circle at its ends and middle; the members of a curve set or composite
//! curve). A sample lies on a face within the file's tolerance of the face's surface, at
//! parameters inside the face's loops or within that tolerance of its boundary; the item lies
//! on the faces its samples lie on when every sample lies on one (a curve along an edge on
//! both faces, an arc across two faces of a cone on both); an axis or a thread's cylinder
//! lies on none.

use crate::face::Model;
use crate::step::geometry::parameters::{parameters, SeedGrid};
use crate::step::part21::{Exchange, Value};
use crate::step::reader::Reader;
use crate::step::units::{tolerance, uncertainty, units};
use lie::SE3;
use nalgebra::Vector3;

/// Finds the faces construction items lie on.
pub(super) struct Construction<'x> {
    r: Reader<'x>,
    model: &'x Model,
    instances: &'x [u64],
}

impl<'x> Construction<'x> {
    pub(super) fn new(x: &'x Exchange, model: &'x Model, instances: &'x [u64]) -> Self {
        let ((_, mm), angle) = units(x).unwrap_or((("mm".into(), 1.0), 1.0));
        Self {
            r: Reader {
                x,
                scale: mm,
                angle,
                face: None,
                frame: SE3::identity(),
                flip: false,
                tolerance: tolerance(uncertainty(x), mm),
            },
            model,
            instances,
        }
    }

    /// The ids of the faces item `n` lies on; `None` when it is not geometry this samples.
    pub(super) fn faces(&self, n: u64) -> Option<Vec<String>> {
        let mut samples = Vec::new();
        self.sample(n, 0, &mut samples)?;
        if samples.is_empty() {
            return None;
        }
        let tol = self.r.tolerance;
        let mut on: Vec<Vec<&str>> = vec![Vec::new(); samples.len()];
        for (face, &inst) in self.model.faces().iter().zip(self.instances) {
            let to_local = face.placement().inverse();
            let grid = SeedGrid::default();
            for (p, on) in samples.iter().zip(on.iter_mut()) {
                let q = to_local.act_point(p);
                let Ok([u, v]) = parameters(&self.r, inst, face.surface(), &q, None, &grid) else {
                    continue;
                };
                if (face.point(u, v) - p).norm() > tol {
                    continue;
                }
                if face.boundary().is_none_or(|b| {
                    b.contains(u, v) || b.nearest(p).is_some_and(|(e, _, _)| (e - p).norm() <= tol)
                }) {
                    on.push(face.id());
                }
            }
        }
        // Every sample on some face: the item lies on the model, on the union of them.
        if on.iter().any(Vec::is_empty) {
            return Some(Vec::new());
        }
        let mut out: Vec<String> = on.into_iter().flatten().map(str::to_string).collect();
        out.sort();
        out.dedup();
        Some(out)
    }

    /// The sample points of item `n` (mm, root frame); `None` for geometry it cannot sample.
    fn sample(&self, n: u64, depth: usize, out: &mut Vec<Vector3<f64>>) -> Option<()> {
        if depth > 8 {
            return None;
        }
        let r = &self.r;
        let i = r.x.instances.get(&n)?;
        let e = i.parts.first()?;
        match e.name.as_str() {
            "CARTESIAN_POINT" => out.push(r.point(n).ok()?),
            "AXIS2_PLACEMENT_3D" => out.push(r.point(e.params.get(1)?.as_ref_id()?).ok()?),
            "GEOMETRIC_CURVE_SET" | "GEOMETRIC_SET" => {
                for m in e.params.get(1)?.as_list()? {
                    self.sample(m.as_ref_id()?, depth + 1, out)?;
                }
            }
            "COMPOSITE_CURVE" => {
                for s in e.params.get(1)?.as_list()? {
                    let seg =
                        r.x.instances
                            .get(&s.as_ref_id()?)?
                            .part("COMPOSITE_CURVE_SEGMENT")?;
                    self.sample(seg.params.get(2)?.as_ref_id()?, depth + 1, out)?;
                }
            }
            "TRIMMED_CURVE" => {
                let basis = e.params.get(1)?.as_ref_id()?;
                let trim = |k: usize| -> Option<(Option<f64>, Option<Vector3<f64>>)> {
                    let l = e.params.get(k)?.as_list()?;
                    let t = l.iter().find_map(|v| match v {
                        Value::Typed(name, x) if name == "PARAMETER_VALUE" => x.as_f64(),
                        _ => None,
                    });
                    let p = l
                        .iter()
                        .find_map(|v| v.as_ref_id().and_then(|p| r.point(p).ok()));
                    Some((t, p))
                };
                let ((t1, p1), (t2, p2)) = (trim(2)?, trim(3)?);
                let sense = !matches!(e.params.get(4), Some(Value::Enum(s)) if s == "F");
                let b = r.x.instances.get(&basis)?.parts.first()?;
                match b.name.as_str() {
                    "LINE" => {
                        let origin = r.point(b.params.get(1)?.as_ref_id()?).ok()?;
                        let vec = r.x.instances.get(&b.params.get(2)?.as_ref_id()?)?;
                        let ve = vec.part("VECTOR")?;
                        let dir = r.direction(ve.params.get(1)?.as_ref_id()?).ok()?;
                        let len = ve.params.get(2)?.as_f64()? * r.scale;
                        let at = |t: f64| origin + dir * (t * len);
                        let a = p1.or_else(|| t1.map(at))?;
                        let z = p2.or_else(|| t2.map(at))?;
                        out.extend([a, 0.5 * (a + z), z]);
                    }
                    "CIRCLE" => {
                        let frame = r.placement(b.params.get(1)?.as_ref_id()?).ok()?;
                        let radius = b.params.get(2)?.as_f64()? * r.scale;
                        let at = |t: f64| {
                            frame.act_point(&Vector3::new(radius * t.cos(), radius * t.sin(), 0.0))
                        };
                        let angle_of = |p: &Vector3<f64>| {
                            let l = frame.inverse().act_point(p);
                            l.y.atan2(l.x)
                        };
                        let a = t1
                            .map(|t| t * r.angle)
                            .or_else(|| p1.as_ref().map(angle_of))?;
                        let z = t2
                            .map(|t| t * r.angle)
                            .or_else(|| p2.as_ref().map(angle_of))?;
                        // Against the sense the arc runs from the second trim to the first.
                        let (a, mut z) = if sense { (a, z) } else { (z, a) };
                        while z <= a {
                            z += core::f64::consts::TAU;
                        }
                        out.extend([at(a), at(0.5 * (a + z)), at(z)]);
                    }
                    _ => return None,
                }
            }
            _ => return None,
        }
        Some(())
    }
}
