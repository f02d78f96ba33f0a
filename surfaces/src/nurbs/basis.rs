//! B-spline basis functions and their derivatives (The NURBS Book, A2.1 and A2.3).

/// The highest degree supported (work arrays live on the stack).
pub const MAX_DEGREE: usize = 9;

/// One row of basis-function values (only the first p + 1 entries are used).
pub type BasisRow = [f64; MAX_DEGREE + 1];

/// The knot span index i with `U[i] ≤ u < U[i+1]` (A2.1), for `n_ctrl` control points of
/// degree `p`; u at or beyond the last knot maps to the last non-empty span.
pub fn find_span(n_ctrl: usize, p: usize, u: f64, knots: &[f64]) -> usize {
    let n = n_ctrl - 1;
    if u >= knots[n + 1] {
        // Last non-empty span.
        let mut i = n;
        while i > p && knots[i] >= knots[n + 1] {
            i -= 1;
        }
        return i;
    }
    if u <= knots[p] {
        let mut i = p;
        while i < n && knots[i + 1] <= knots[p] {
            i += 1;
        }
        return i;
    }
    let (mut low, mut high) = (p, n + 1);
    let mut mid = (low + high) / 2;
    while u < knots[mid] || u >= knots[mid + 1] {
        if u < knots[mid] {
            high = mid;
        } else {
            low = mid;
        }
        mid = (low + high) / 2;
    }
    mid
}

/// The non-zero basis functions N_{span−p..=span, p}(u) and their derivatives up to order `n`
/// (A2.3): `out[k][j]` is the k-th derivative of N_{span−p+j, p}, for k < `out.len()`;
/// derivatives above p are zero. The degree must be at most [`MAX_DEGREE`].
pub fn basis_functions_with_derivatives(
    span: usize,
    u: f64,
    p: usize,
    knots: &[f64],
    out: &mut [BasisRow],
) {
    basis_with_derivatives::<{ MAX_DEGREE + 1 }>(span, u, p, knots, out)
}

/// [`basis_functions_with_derivatives`] with work arrays of N entries (N ≥ p + 1): small degrees
/// use small arrays, which keeps the evaluation of bicubic patches cheap.
pub(crate) fn basis_with_derivatives<const N: usize>(
    span: usize,
    u: f64,
    p: usize,
    knots: &[f64],
    out: &mut [[f64; N]],
) {
    let n = out.len().saturating_sub(1);
    let mut ndu = [[0.0; N]; N];
    let mut left = [0.0; N];
    let mut right = [0.0; N];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            // Lower triangle: knot differences; upper: basis functions.
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for row in out.iter_mut() {
        row.iter_mut().for_each(|x| *x = 0.0);
    }
    for j in 0..=p {
        out[0][j] = ndu[j][p];
    }
    let mut a = [[0.0; N]; 2];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for k in 1..=n.min(p) {
            let mut d = 0.0;
            let rk = r as isize - k as isize;
            let pk = p - k;
            if r >= k {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                d = a[s2][0] * ndu[rk as usize][pk];
            }
            let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2 = if (r as isize - 1) <= pk as isize {
                k - 1
            } else {
                p - r
            };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                d += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                d += a[s2][k] * ndu[r][pk];
            }
            out[k][r] = d;
            core::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = p as f64;
    for k in 1..=n.min(p) {
        for j in 0..=p {
            out[k][j] *= factor;
        }
        factor *= (p - k) as f64;
    }
}
