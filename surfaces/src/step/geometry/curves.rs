//! The curves of edges: lines, circles, ellipses, B-spline curves (rational too) and trimmed
//! curves, as [`EdgeCurve`]s from one vertex to the other; the file's parameters of an edge's
//! ends (for its pcurves).

use crate::boundary::EdgeCurve;
use crate::nurbs::NurbsCurve;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use core::f64::consts::TAU;
use nalgebra::Vector3;

/// Knots with multiplicities expanded.
pub(crate) fn knots(r: &Reader<'_>, n: u64, mults: &[Value], values: &[Value]) -> R<Vec<f64>> {
    if mults.len() != values.len() {
        return Err(r.err(
            Some(n),
            format!(
                "{} knot multiplicities for {} knots",
                mults.len(),
                values.len()
            ),
        ));
    }
    let mut out = Vec::new();
    for (m, k) in mults.iter().zip(values) {
        let m = match m {
            Value::Integer(i) if (1..=64).contains(i) => *i as usize,
            _ => {
                return Err(r.err(
                    Some(n),
                    "a knot multiplicity must be an integer from 1 to 64",
                ))
            }
        };
        let k = k
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| r.err(Some(n), "a knot must be a number"))?;
        out.extend(std::iter::repeat_n(k, m));
    }
    Ok(out)
}

/// The B-spline forms whose knots the file lists or implies.
const CURVE_FORMS: [&str; 4] = [
    "B_SPLINE_CURVE_WITH_KNOTS",
    "QUASI_UNIFORM_CURVE",
    "UNIFORM_CURVE",
    "BEZIER_CURVE",
];

/// Whether an instance is a B-spline curve this reader takes (with listed or implied knots).
pub(crate) fn is_bspline_curve(inst: &crate::step::part21::Instance) -> bool {
    CURVE_FORMS.iter().any(|f| inst.part(f).is_some())
}

/// The knots ISO 10303-42 implies for `n` control points of degree `p`: QUASI_UNIFORM (ends of
/// multiplicity p + 1, unit steps between), UNIFORM (unit steps from −p, multiplicity 1) or
/// BEZIER (one span, ends of multiplicity p + 1).
pub(crate) fn implied_knots(form: &str, n: usize, p: usize) -> Vec<f64> {
    match form {
        f if f.starts_with("UNIFORM") => (0..n + p + 1).map(|k| k as f64 - p as f64).collect(),
        f if f.starts_with("BEZIER") => [vec![0.0; p + 1], vec![1.0; p + 1]].concat(),
        _ => {
            let spans = n.saturating_sub(p);
            let mut k = vec![0.0; p + 1];
            k.extend((1..spans).map(|i| i as f64));
            k.extend(std::iter::repeat_n(spans as f64, p + 1));
            k
        }
    }
}

/// The knots of a B-spline curve or surface as its form gives them: listed (`k`, the
/// multiplicities and values) or implied by `form`.
enum Knots<'v> {
    Listed(&'v [Value]),
    Implied(&'static str),
}

pub(crate) fn bspline_curve(r: &Reader<'_>, c: u64) -> R<NurbsCurve> {
    let inst = r.get(c)?;
    // Simple form: (name, degree, points, form, closed, self-intersect[, mults, knots, spec]);
    // complex form: B_SPLINE_CURVE(name?, degree, …) with the knots' entity beside it.
    let simple = CURVE_FORMS.iter().find_map(|f| {
        inst.part(f)
            .filter(|e| e.params.len() >= 6)
            .map(|e| (*f, e))
    });
    let (p, k): (&[Value], Knots) = if let Some((form, e)) = simple {
        if form == "B_SPLINE_CURVE_WITH_KNOTS" {
            if e.params.len() < 9 {
                return Err(r.err(Some(c), "a B_SPLINE_CURVE_WITH_KNOTS needs 9 parameters"));
            }
            (&e.params[1..], Knots::Listed(&e.params[6..9]))
        } else {
            (&e.params[1..], Knots::Implied(form))
        }
    } else {
        let b = inst
            .part("B_SPLINE_CURVE")
            .ok_or_else(|| r.err(Some(c), "expected B_SPLINE_CURVE_WITH_KNOTS"))?;
        let p = if matches!(b.params.first(), Some(Value::Str(_))) {
            &b.params[1..]
        } else {
            &b.params[..]
        };
        let k = match inst.part("B_SPLINE_CURVE_WITH_KNOTS") {
            Some(kw) => Knots::Listed(&kw.params[..]),
            None => Knots::Implied(
                CURVE_FORMS[1..]
                    .iter()
                    .find(|f| inst.part(f).is_some())
                    .ok_or_else(|| {
                        r.err(
                            Some(c),
                            "a B_SPLINE_CURVE needs its knots: WITH_KNOTS, QUASI_UNIFORM, UNIFORM or BEZIER",
                        )
                    })?,
            ),
        };
        (p, k)
    };
    let degree = match r.param(c, p, 0)? {
        Value::Integer(i) if (1..=crate::nurbs::MAX_DEGREE as i64).contains(i) => *i as usize,
        _ => {
            return Err(r.err(
                Some(c),
                "the degree must be an integer from 1 to the supported maximum",
            ))
        }
    };
    let pts = r
        .list(c, p, 1)?
        .iter()
        .map(|v| {
            r.point(
                v.as_ref_id()
                    .ok_or_else(|| r.err(Some(c), "a control point must be a reference"))?,
            )
        })
        .collect::<R<Vec<_>>>()?;
    let kn = match k {
        Knots::Listed(k) => {
            let mults = k
                .first()
                .and_then(Value::as_list)
                .ok_or_else(|| r.err(Some(c), "the knot multiplicities are missing"))?;
            let values = k
                .get(1)
                .and_then(Value::as_list)
                .ok_or_else(|| r.err(Some(c), "the knots are missing"))?;
            knots(r, c, mults, values)?
        }
        Knots::Implied(form) => implied_knots(form, pts.len(), degree),
    };
    let weights = inst
        .part("RATIONAL_B_SPLINE_CURVE")
        .and_then(|w| w.params.first())
        .and_then(Value::as_list)
        .map(|v| v.iter().filter_map(Value::as_f64).collect());
    NurbsCurve::new(degree, kn, pts, weights)
        .map_err(|e| r.err(Some(c), format!("inconsistent B-spline curve: {e}")))
}

/// The end angle of an arc from angle `a` to the angle `b` of its end point, running forward
/// (increasing) or backward; a whole turn when the edge is closed.
fn angle_end(a: f64, b: f64, closed: bool, forward: bool) -> f64 {
    let turn = |d: f64| if closed || d == 0.0 { TAU } else { d };
    if forward {
        a + turn((b - a).rem_euclid(TAU))
    } else {
        a - turn((a - b).rem_euclid(TAU))
    }
}

/// The basis of a TRIMMED_CURVE (nested ones too) and `forward` flipped when its sense does
/// not agree with the basis; any other curve as it is.
pub(crate) fn trimmed_basis(r: &Reader<'_>, mut curve: u64, mut forward: bool) -> R<(u64, bool)> {
    for _ in 0..8 {
        let Ok((_, t)) = r.params(curve, &["TRIMMED_CURVE"]) else {
            return Ok((curve, forward));
        };
        if !r.boolean(curve, t, 4)? {
            forward = !forward;
        }
        curve = r.reference(curve, t, 1)?;
    }
    Err(r.err(Some(curve), "trimmed curves nested more than 8 deep"))
}

/// The file's parameters of the curve `curve` at the start and the end of `edge` (read from it):
/// a LINE's t of p + t v, a circle's or an ellipse's angle in the file's unit, a B-spline's
/// knot value.
pub(crate) fn file_parameters(r: &Reader<'_>, curve: u64, edge: &EdgeCurve) -> Option<(f64, f64)> {
    match edge {
        EdgeCurve::Segment(a, b) => {
            let (_, l) = r.params(curve, &["LINE"]).ok()?;
            let p = r.point(r.reference(curve, l, 1).ok()?).ok()?;
            let v = r.reference(curve, l, 2).ok()?;
            let (_, vp) = r.params(v, &["VECTOR"]).ok()?;
            let d = r.direction(r.reference(v, vp, 1).ok()?).ok()?;
            let m = r.length(v, vp, 2).ok()?;
            let t = |q: &Vector3<f64>| (q - p).dot(&d) / m;
            (m.is_finite() && m != 0.0).then(|| (t(a), t(b)))
        }
        EdgeCurve::Arc { t0, t1, .. } | EdgeCurve::Ellipse { t0, t1, .. } => {
            Some((t0 / r.angle, t1 / r.angle))
        }
        EdgeCurve::Nurbs { t0, t1, .. } => Some((*t0, *t1)),
    }
}

/// The edge from `start` to `end` on the 3-D curve `curve`, along it when `forward`.
pub(crate) fn edge_curve(
    r: &Reader<'_>,
    curve: u64,
    start: Vector3<f64>,
    end: Vector3<f64>,
    forward: bool,
) -> R<EdgeCurve> {
    let inst = r.get(curve)?;
    if inst.part("LINE").is_some() {
        return Ok(EdgeCurve::Segment(start, end));
    }
    if let Some(ci) = inst.part("CIRCLE") {
        let g = r.placement(r.reference(curve, &ci.params, 1)?)?;
        let radius = r.length(curve, &ci.params, 2)?;
        let (centre, x, y) = (
            *g.translation(),
            g.act_vector(&Vector3::x()),
            g.act_vector(&Vector3::y()),
        );
        let angle = |q: &Vector3<f64>| (q - centre).dot(&y).atan2((q - centre).dot(&x));
        let (a, b) = (angle(&start), angle(&end));
        let closed = (start - end).norm() <= 1e-9 * (1.0 + radius);
        let t1 = angle_end(a, b, closed, forward);
        return Ok(EdgeCurve::Arc {
            centre,
            x,
            y,
            radius,
            t0: a,
            t1,
        });
    }
    if let Some(el) = inst.part("ELLIPSE") {
        let g = r.placement(r.reference(curve, &el.params, 1)?)?;
        let (a, b) = (
            r.length(curve, &el.params, 2)?,
            r.length(curve, &el.params, 3)?,
        );
        if !(a > 0.0 && b > 0.0) {
            return Err(r.err(Some(curve), "the semi-axes of an ellipse must be positive"));
        }
        let (centre, x, y) = (
            *g.translation(),
            g.act_vector(&Vector3::x()),
            g.act_vector(&Vector3::y()),
        );
        // The parameter of a point of the ellipse: the angle of its scaled coordinates.
        let param = |q: &Vector3<f64>| ((q - centre).dot(&y) / b).atan2((q - centre).dot(&x) / a);
        let (s, e) = (param(&start), param(&end));
        let closed = (start - end).norm() <= 1e-9 * (1.0 + a);
        let t1 = angle_end(s, e, closed, forward);
        return Ok(EdgeCurve::Ellipse {
            centre,
            x,
            y,
            a,
            b,
            t0: s,
            t1,
        });
    }
    if is_bspline_curve(inst) {
        let c = bspline_curve(r, curve)?;
        let dom = c.domain();
        // The vertices' parameters: the nearest sample, refined by Newton's method.
        let param_of = |q: &Vector3<f64>| c.nearest(q, None);
        let (t0, t1) = if (start - end).norm() <= 1e-9 * (1.0 + start.norm()) {
            if forward {
                (dom.min, dom.max)
            } else {
                (dom.max, dom.min)
            }
        } else {
            let (mut t0, mut t1) = (param_of(&start), param_of(&end));
            // On a closed curve the edge runs the way its sense says, across the seam when
            // that is the way from one vertex to the other (a vertex at the seam is taken at
            // the end of the domain the edge leaves or reaches it by).
            if c.is_closed() && dom.length() > 0.0 {
                let at = |t: f64, x: f64| (t - x).abs() <= 1e-12 * (1.0 + dom.length());
                if forward {
                    if at(t0, dom.max) {
                        t0 = dom.min;
                    }
                    if at(t1, dom.min) {
                        t1 = dom.max;
                    }
                    if t1 < t0 {
                        t1 += dom.length();
                    }
                } else {
                    if at(t0, dom.min) {
                        t0 = dom.max;
                    }
                    if at(t1, dom.max) {
                        t1 = dom.min;
                    }
                    if t1 > t0 {
                        t1 -= dom.length();
                    }
                }
            }
            (t0, t1)
        };
        return Ok(EdgeCurve::Nurbs { curve: c, t0, t1 });
    }
    let ty = inst.type_name();
    let is_curve = ty.split('+').any(|part| {
        part.ends_with("CURVE")
            || part.ends_with("_CURVE_WITH_KNOTS")
            || matches!(
                part,
                "LINE" | "CIRCLE" | "ELLIPSE" | "PARABOLA" | "HYPERBOLA" | "POLYLINE"
            )
    });
    if !is_curve {
        return Err(r.err(
            Some(curve),
            format!("an edge's curve must be a curve entity, not a {ty}: the file is corrupt"),
        ));
    }
    Err(r.err(
        Some(curve),
        format!("the edge curve {ty} is not supported yet"),
    ))
}

#[cfg(test)]
mod tests {
    use super::implied_knots;

    /// ISO 10303-42's implied knots: quasi-uniform ends of multiplicity p + 1 with unit steps
    /// between, uniform unit steps from −p, Bézier one span.
    #[test]
    fn knots_the_forms_imply() {
        assert_eq!(
            implied_knots("QUASI_UNIFORM_CURVE", 5, 2),
            [0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 3.0, 3.0]
        );
        assert_eq!(
            implied_knots("QUASI_UNIFORM_SURFACE", 2, 1),
            [0.0, 0.0, 1.0, 1.0]
        );
        assert_eq!(
            implied_knots("UNIFORM_CURVE", 4, 2),
            [-2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0]
        );
        assert_eq!(
            implied_knots("BEZIER_SURFACE", 4, 3),
            [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]
        );
    }
}
