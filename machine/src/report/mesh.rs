//! Triangle meshes of the faces for the report's 3-D view: each face's parameter box (its trim,
//! or where a direction is unbounded the range of the parameters of its measured points, widened
//! by a fifth on each side, or ± the model's size without points) sampled on a regular grid
//! and evaluated on the exact surface, so curved faces show their true shape. The mesh is for
//! display only; every deviation in the report is computed on the exact surfaces.

use surfaces::Face;

/// A face's mesh in the model frame.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct FaceMesh {
    /// Vertex coordinates, x y z per vertex.
    pub vertices: Vec<f64>,
    /// Triangles, three vertex indices each.
    pub triangles: Vec<u32>,
}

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
    for i in 0..CELLS {
        for j in 0..CELLS {
            // A face bounded by loops (STEP): the cells whose centre lies inside them.
            if let Some(b) = boundary {
                let (uc, vc) = (
                    u0 + (u1 - u0) * (i as f64 + 0.5) / CELLS as f64,
                    v0 + (v1 - v0) * (j as f64 + 0.5) / CELLS as f64,
                );
                if !b.contains(uc, vc) {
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
    FaceMesh {
        vertices,
        triangles,
    }
}
