//! The `boundary` of a face in the model JSON: the edge loops of a trimmed B-rep face (what
//! `cas model import` carries over from a STEP file), read and written exactly.
//!
//! ```json
//! "boundary": {"loops": [
//!   {"outer": true,
//!    "edges": [
//!      {"type": "segment", "from": [0,0,0], "to": [60,0,0]},
//!      {"type": "arc", "center": [30,20,0], "x_axis": [1,0,0], "y_axis": [0,1,0],
//!       "radius": 5, "t0": 0, "t1": 6.283185307179586},
//!      {"type": "ellipse", "center": [..], "x_axis": [..], "y_axis": [..], "a": 5.77, "b": 5,
//!       "t0": 0, "t1": 3.14},
//!      {"type": "nurbs", "degree": 3, "knots": [..], "control_points": [[x,y,z], ..],
//!       "weights": [..], "t0": 0, "t1": 1}],
//!    "uv": [[u, v], ...]}]}
//! ```
//!
//! Edges are in the model frame, traversed in the loop's direction, each starting where the
//! previous one ends (checked; a loop closed across gaps, as STEP files' loops close at shared
//! vertices within their tolerance, states the largest as `"closure": mm`); an arc is center + radius (cos t · x_axis + sin t · y_axis) for t
//! from `t0` to `t1` (orthonormal axes, checked), an ellipse the same with semi-axes `a` and `b`,
//! a `nurbs` edge the span from `t0` to `t1` of its curve. `uv` is the closed polygon of the loop
//! in the surface's local parameters (unwrapped along periodic directions) on which the
//! point-in-face test runs; it is stored, not recomputed, so a model reads back with the same
//! faces it was written with. Exactly the loops with `outer: true` are outer loops (at least
//! one); the others are holes.

use super::check::Check;
use super::document::{BoundaryDoc, EdgeDoc, LoopDoc, V3};
use crate::boundary::periodic::{gaps, periods};
use crate::boundary::{BoundaryLoop, EdgeCurve, FaceBoundary};
use crate::error::Result;
use crate::nurbs::NurbsCurve;
use crate::surface::Domain;
use nalgebra::Vector3;

/// A point or vector of an edge, finite.
fn vector(c: &Check<'_>, field: &str, x: &V3) -> Result<Vector3<f64>> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(Vector3::new(x[0], x[1], x[2]))
    } else {
        Err(c.err(field, "must be three finite numbers"))
    }
}

/// The axes of an arc or ellipse: unit and orthogonal to 1e-9.
fn axes(c: &Check<'_>, field: &str, x: &V3, y: &V3) -> Result<(Vector3<f64>, Vector3<f64>)> {
    let (x, y) = (
        vector(c, &format!("{field}.x_axis"), x)?,
        vector(c, &format!("{field}.y_axis"), y)?,
    );
    if (x.norm() - 1.0).abs() > 1e-9 || (y.norm() - 1.0).abs() > 1e-9 || x.dot(&y).abs() > 1e-9 {
        return Err(c.err(
            &format!("{field}.x_axis"),
            "x_axis and y_axis must be orthogonal unit vectors",
        ));
    }
    Ok((x, y))
}

/// The parameter range of an edge: finite and not empty.
fn range(c: &Check<'_>, field: &str, t0: f64, t1: f64) -> Result<()> {
    if t0.is_finite() && t1.is_finite() && t0 != t1 {
        Ok(())
    } else {
        Err(c.err(
            &format!("{field}.t0"),
            "t0 and t1 must be finite and different",
        ))
    }
}

fn edge(c: &Check<'_>, field: &str, e: &EdgeDoc) -> Result<EdgeCurve> {
    let positive = |name: &str, x: f64| {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(c.err(&format!("{field}.{name}"), "must be a positive number"))
        }
    };
    Ok(match e {
        EdgeDoc::Segment { from, to } => EdgeCurve::Segment(
            vector(c, &format!("{field}.from"), from)?,
            vector(c, &format!("{field}.to"), to)?,
        ),
        EdgeDoc::Arc {
            center,
            x_axis,
            y_axis,
            radius,
            t0,
            t1,
        } => {
            let (x, y) = axes(c, field, x_axis, y_axis)?;
            range(c, field, *t0, *t1)?;
            EdgeCurve::Arc {
                centre: vector(c, &format!("{field}.center"), center)?,
                x,
                y,
                radius: positive("radius", *radius)?,
                t0: *t0,
                t1: *t1,
            }
        }
        EdgeDoc::Ellipse {
            center,
            x_axis,
            y_axis,
            a,
            b,
            t0,
            t1,
        } => {
            let (x, y) = axes(c, field, x_axis, y_axis)?;
            range(c, field, *t0, *t1)?;
            EdgeCurve::Ellipse {
                centre: vector(c, &format!("{field}.center"), center)?,
                x,
                y,
                a: positive("a", *a)?,
                b: positive("b", *b)?,
                t0: *t0,
                t1: *t1,
            }
        }
        EdgeDoc::Nurbs {
            degree,
            knots,
            control_points,
            weights,
            t0,
            t1,
        } => {
            let points = control_points
                .iter()
                .enumerate()
                .map(|(k, p)| vector(c, &format!("{field}.control_points[{k}]"), p))
                .collect::<Result<Vec<_>>>()?;
            let curve = NurbsCurve::new(*degree, knots.clone(), points, weights.clone())
                .map_err(c.lift(field))?;
            range(c, field, *t0, *t1)?;
            let d = curve.domain();
            let slack = 1e-9 * (1.0 + d.length());
            if [t0, t1]
                .iter()
                .any(|t| **t < d.min - slack || **t > d.max + slack)
            {
                return Err(c.err(
                    &format!("{field}.t0"),
                    format!(
                        "t0 and t1 must lie in the curve's domain [{}, {}]",
                        d.min, d.max
                    ),
                ));
            }
            EdgeCurve::Nurbs {
                curve,
                t0: d.clamp(*t0),
                t1: d.clamp(*t1),
            }
        }
    })
}

/// The boundary of a face on a surface with parameter domain `domain`, every value checked.
pub(super) fn read(c: &Check<'_>, doc: &BoundaryDoc, domain: &Domain) -> Result<FaceBoundary> {
    if doc.loops.is_empty() {
        return Err(c.err("boundary.loops", "must hold at least one loop"));
    }
    let mut loops = Vec::new();
    for (i, l) in doc.loops.iter().enumerate() {
        let at = format!("boundary.loops[{i}]");
        if l.edges.is_empty() {
            return Err(c.err(&format!("{at}.edges"), "must hold at least one edge"));
        }
        let edges = l
            .edges
            .iter()
            .enumerate()
            .map(|(k, e)| edge(c, &format!("{at}.edges[{k}]"), e))
            .collect::<Result<Vec<_>>>()?;
        let closure = match l.closure {
            None => 0.0,
            Some(g) if g.is_finite() && g >= 0.0 => g,
            Some(_) => {
                return Err(c.err(
                    &format!("{at}.closure"),
                    "must be a finite gap in mm, zero or more",
                ))
            }
        };
        if let Some((k, gap)) = gaps(&edges).find(|(_, gap)| !(*gap <= closure)) {
            let stated = match l.closure {
                Some(g) => format!(", beyond the loop's closure {g:.3e} mm"),
                None => String::new(),
            };
            return Err(c.err(
                &format!("{at}.edges[{k}]"),
                format!("ends {gap:.3e} mm from where the next edge starts{stated}: a loop must close (\"closure\": the largest gap in mm it is closed across)"),
            ));
        }
        if l.uv.len() < 3 || !l.uv.iter().flatten().all(|x| x.is_finite()) {
            return Err(c.err(
                &format!("{at}.uv"),
                "must be a polygon of at least 3 finite [u, v] points",
            ));
        }
        loops.push(BoundaryLoop {
            edges,
            uv: l.uv.clone(),
            outer: l.outer,
        });
    }
    if !loops.iter().any(|l| l.outer) {
        return Err(c.err("boundary.loops", "needs an outer loop (\"outer\": true)"));
    }
    let (pu, pv) = periods(domain);
    Ok(FaceBoundary::new(loops, pu, pv))
}

/// The `boundary` object of a face.
pub(super) fn write(b: &FaceBoundary) -> BoundaryDoc {
    let v3 = |p: &Vector3<f64>| [p.x, p.y, p.z];
    let edge = |e: &EdgeCurve| match e {
        EdgeCurve::Segment(a, b) => EdgeDoc::Segment {
            from: v3(a),
            to: v3(b),
        },
        EdgeCurve::Arc {
            centre,
            x,
            y,
            radius,
            t0,
            t1,
        } => EdgeDoc::Arc {
            center: v3(centre),
            x_axis: v3(x),
            y_axis: v3(y),
            radius: *radius,
            t0: *t0,
            t1: *t1,
        },
        EdgeCurve::Ellipse {
            centre,
            x,
            y,
            a,
            b,
            t0,
            t1,
        } => EdgeDoc::Ellipse {
            center: v3(centre),
            x_axis: v3(x),
            y_axis: v3(y),
            a: *a,
            b: *b,
            t0: *t0,
            t1: *t1,
        },
        EdgeCurve::Nurbs { curve, t0, t1 } => EdgeDoc::Nurbs {
            degree: curve.degree(),
            knots: curve.knots().to_vec(),
            control_points: curve.control_points().iter().map(v3).collect(),
            weights: curve
                .weights()
                .iter()
                .any(|w| *w != 1.0)
                .then(|| curve.weights().to_vec()),
            t0: *t0,
            t1: *t1,
        },
    };
    BoundaryDoc {
        loops: b
            .loops
            .iter()
            .map(|l| LoopDoc {
                outer: l.outer,
                edges: l.edges.iter().map(edge).collect(),
                uv: l.uv.clone(),
                // (The largest gap the loop was closed across, when its edges do not meet.)
                closure: gaps(&l.edges).map(|(_, g)| g).reduce(f64::max),
            })
            .collect(),
    }
}
