//! Triangle meshes of the faces for the report's 3-D view: each face's parameter box (its trim,
//! or where a direction is unbounded the range of the parameters of its measured points, widened
//! by a fifth on each side, or ± the model's size without points) sampled on a regular grid
//! and evaluated on the exact surface, so curved faces show their true shape. A face bounded by
//! edge loops keeps the cells whose centre lies inside them, and a cell its loops cross is split
//! into 4 × 4 sub-cells kept the same way (holes and outlines follow the edges to a quarter of
//! a cell). The face's edges go with it as polylines: its loops' edges (but seams, the edges a
//! loop runs along both ways), or the sides of its trim box (but a closed direction's). The mesh
//! is for display only; every deviation in the report is computed on the exact surfaces.

use surfaces::Face;

/// A face's mesh in the model frame.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct FaceMesh {
    /// Vertex coordinates, x y z per vertex.
    pub vertices: Vec<f64>,
    /// Triangles, three vertex indices each.
    pub triangles: Vec<u32>,
    /// The face's edges: polylines, x y z per point.
    pub edges: Vec<Vec<f64>>,
}

/// The sub-cells per direction of a cell a face's loops cross.
const SPLIT: usize = 4;

/// The grid cells per parameter direction.
const CELLS: usize = 32;

/// One parameter range: `[lo, hi]` when finite, otherwise from the measured parameters or ± the
/// fallback half-width.
fn range(lo: f64, hi: f64, measured: &[f64], fallback: f64) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() {
        return (lo, hi);
    }
    let (mut a, mut b) = measured
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if a > b {
        (a, b) = (-fallback, fallback);
    }
    let pad = ((b - a) * 0.2).max(fallback * 0.05);
    ((a - pad).max(lo), (b + pad).min(hi))
}

/// The mesh of `face` (for a face bounded by loops, the cells inside them); `uv` are the foot-point parameters of its measured points (used where
/// the face is unbounded), `size` the model's size.
pub fn tessellate(face: &Face, uv: &[(f64, f64)], size: f64) -> FaceMesh {
    let d = face.domain();
    let us: Vec<f64> = uv.iter().map(|p| p.0).collect();
    let vs: Vec<f64> = uv.iter().map(|p| p.1).collect();
    let (u0, u1) = range(d.u.min, d.u.max, &us, size);
    let (v0, v1) = range(d.v.min, d.v.max, &vs, size);
    let n = CELLS + 1;
    let mut vertices = Vec::with_capacity(3 * n * n);
    let mut ok = Vec::with_capacity(n * n);
    for i in 0..n {
        let u = u0 + (u1 - u0) * i as f64 / CELLS as f64;
        for j in 0..n {
            let v = v0 + (v1 - v0) * j as f64 / CELLS as f64;
            let p = face.point(u, v);
            let finite = p.iter().all(|x| x.is_finite());
            ok.push(finite);
            let p = if finite { p } else { p.map(|_| 0.0) };
            vertices.extend_from_slice(&[p.x, p.y, p.z]);
        }
    }
    let mut triangles = Vec::with_capacity(6 * CELLS * CELLS);
    let at = |i: usize, j: usize| i * n + j;
    let boundary = face.boundary();
    let (du, dv) = ((u1 - u0) / CELLS as f64, (v1 - v0) / CELLS as f64);
    for i in 0..CELLS {
        for j in 0..CELLS {
            let (ua, va) = (u0 + du * i as f64, v0 + dv * j as f64);
            if let Some(b) = boundary {
                // The cell's corners and centre inside the loops: the whole cell; all outside:
                // none; else the sub-cells whose centre is inside.
                let inside = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]
                    .map(|(a, c)| b.contains(ua + a * du, va + c * dv));
                if inside.iter().any(|x| *x) && !inside.iter().all(|x| *x) {
                    let (su, sv) = (du / SPLIT as f64, dv / SPLIT as f64);
                    for a in 0..SPLIT {
                        for c in 0..SPLIT {
                            let (ub, vb) = (ua + su * a as f64, va + sv * c as f64);
                            if !b.contains(ub + 0.5 * su, vb + 0.5 * sv) {
                                continue;
                            }
                            let base = (vertices.len() / 3) as u32;
                            let corners =
                                [(ub, vb), (ub + su, vb), (ub + su, vb + sv), (ub, vb + sv)]
                                    .map(|(u, v)| face.point(u, v));
                            if corners.iter().all(|p| p.iter().all(|x| x.is_finite())) {
                                for p in corners {
                                    vertices.extend_from_slice(&[p.x, p.y, p.z]);
                                }
                                triangles.extend([
                                    base,
                                    base + 1,
                                    base + 2,
                                    base,
                                    base + 2,
                                    base + 3,
                                ]);
                            }
                        }
                    }
                    continue;
                }
                if !inside[4] {
                    continue;
                }
            }
            let (a, b, c, e) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            for t in [[a, b, c], [a, c, e]] {
                if t.iter().all(|&k| ok[k]) {
                    triangles.extend(t.iter().map(|&k| k as u32));
                }
            }
        }
    }
    let edges = edges_of(face, (u0, u1), (v0, v1), size);
    FaceMesh {
        vertices,
        triangles,
        edges,
    }
}

/// The edges of `face` as polylines: its loops' edges but seams (a segment the loop also runs
/// the other way), or the sides of its parameter box `[u0, u1] × [v0, v1]` but those across a
/// closed direction (the seam of a full cylinder).
fn edges_of(face: &Face, (u0, u1): (f64, f64), (v0, v1): (f64, f64), size: f64) -> Vec<Vec<f64>> {
    let flat = |pts: &[nalgebra::Vector3<f64>]| -> Option<Vec<f64>> {
        pts.iter()
            .all(|p| p.iter().all(|x| x.is_finite()))
            .then(|| pts.iter().flat_map(|p| [p.x, p.y, p.z]).collect())
    };
    if let Some(b) = face.boundary() {
        let near = 1e-9 * size.max(1.0);
        let mut out = Vec::new();
        for l in &b.loops {
            let ends: Vec<_> = l
                .edges
                .iter()
                .map(|e| (e.point(0.0), e.point(1.0)))
                .collect();
            for (k, e) in l.edges.iter().enumerate() {
                let (a, z) = ends[k];
                let seam = matches!(e, surfaces::boundary::EdgeCurve::Segment(..))
                    && ends.iter().enumerate().any(|(m, (p, q))| {
                        m != k && (p - z).norm() < near && (q - a).norm() < near
                    });
                if !seam {
                    out.extend(flat(&e.samples(1)));
                }
            }
        }
        return out;
    }
    let d = face.domain();
    let side = |f: &dyn Fn(f64) -> (f64, f64)| {
        let pts: Vec<_> = (0..=CELLS)
            .map(|k| {
                let (u, v) = f(k as f64 / CELLS as f64);
                face.point(u, v)
            })
            .collect();
        flat(&pts)
    };
    let full_u = d.periodic_u && (u1 - u0) >= d.u.length() * (1.0 - 1e-9);
    let full_v = d.periodic_v && (v1 - v0) >= d.v.length() * (1.0 - 1e-9);
    let mut out = Vec::new();
    if !full_v {
        out.extend(side(&|t| (u0 + t * (u1 - u0), v0)));
        out.extend(side(&|t| (u0 + t * (u1 - u0), v1)));
    }
    if !full_u {
        out.extend(side(&|t| (u0, v0 + t * (v1 - v0))));
        out.extend(side(&|t| (u1, v0 + t * (v1 - v0))));
    }
    out
}
