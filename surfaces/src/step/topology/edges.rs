//! The edges of a loop: an ORIENTED_EDGE as its curve from start to end, with the pcurves that
//! lie on the face's surface and the file's parameters of its ends.

use crate::boundary::EdgeCurve;
use crate::step::geometry::curves::{edge_curve, file_parameters, trimmed_basis};
use crate::step::geometry::pcurve;
use crate::step::part21::Value;
use crate::step::reader::{Reader, R};
use nalgebra::Vector3;

/// An ORIENTED_EDGE as the curve traversed from its start to its end.
pub(crate) fn oriented_edge(r: &Reader<'_>, oe: u64, surface: u64) -> R<(EdgeCurve, EdgeUse)> {
    let (_, p) = r.params(oe, &["ORIENTED_EDGE"])?;
    let ec = r.reference(oe, p, 3)?;
    let orientation = r.boolean(oe, p, 4)?;
    let (_, e) = r.params(ec, &["EDGE_CURVE"])?;
    let vertex = |k: usize| -> R<Vector3<f64>> {
        let v = r.reference(ec, e, k)?;
        let (_, vp) = r.params(v, &["VERTEX_POINT"])?;
        r.point(r.reference(v, vp, 1)?)
    };
    let (v1, v2) = (vertex(1)?, vertex(2)?);
    let (i1, i2) = (r.reference(ec, e, 1)?, r.reference(ec, e, 2)?);
    let vertices = if orientation { (i1, i2) } else { (i2, i1) };
    let mut curve = r.reference(ec, e, 3)?;
    let same_sense = r.boolean(ec, e, 4)?;
    let (start, end) = if orientation { (v1, v2) } else { (v2, v1) };
    let mut forward = same_sense == orientation;
    // SURFACE_CURVE / SEAM_CURVE: the 3-D curve; a TRIMMED_CURVE: its basis curve (the
    // vertices bound the edge), run the other way when its sense does not agree.
    let mut pcurves = Vec::new();
    let mut trimmed = false;
    for _ in 0..2 {
        if let Ok((_, sc)) = r.params(curve, &["SURFACE_CURVE", "SEAM_CURVE"]) {
            if let Some(Value::List(g)) = sc.get(2) {
                pcurves.extend(g.iter().filter_map(Value::as_ref_id));
            }
            curve = r.reference(curve, sc, 1)?;
        }
        let basis = trimmed_basis(r, curve, forward)?;
        trimmed |= basis.0 != curve;
        (curve, forward) = basis;
    }
    // (A trimmed curve's pcurves are not read: their parameters need not be the basis's.)
    if trimmed {
        pcurves.clear();
    }
    let edge = edge_curve(r, curve, start, end, forward)?;
    let file = file_parameters(r, curve, &edge);
    let pcurves = pcurves
        .into_iter()
        .filter_map(|pc| pcurve::on_surface(r, pc, surface))
        .collect();
    Ok((
        edge,
        EdgeUse {
            pcurves,
            file,
            vertices,
        },
    ))
}

/// How a loop uses an edge besides its 3-D curve: the edge's pcurves on the face's surface,
/// and the file's parameters of its curve at the edge's start and end (as the loop runs it).
pub(crate) struct EdgeUse {
    pub(crate) pcurves: Vec<pcurve::Curve2>,
    pub(crate) file: Option<(f64, f64)>,
    /// The VERTEX_POINTs the loop runs the edge from and to.
    pub(crate) vertices: (u64, u64),
}
