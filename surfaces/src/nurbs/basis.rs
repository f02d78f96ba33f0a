//! B-spline basis functions and their first two derivatives (The NURBS Book: the span search
//! A2.1, the triangular scheme A2.2 and the derivative recurrence eq. 2.9).

/// The highest degree supported (work arrays live on the stack): OCCT's limit
/// (`Geom_BSplineCurve::MaxDegree`), so every curve and surface an exchange file can carry
/// reads; CATIA writes degree-11 Bézier spans.
pub const MAX_DEGREE: usize = 25;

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

/// The non-zero basis functions N_{span−p..=span, p}(u) and their derivatives of order 1 and 2:
/// `out[k][j]` is the k-th derivative of N_{span−p+j, p}, for k < `out.len()`; rows for orders
/// above 2, and derivatives of order above p, are zero. The degree must be at most
/// [`MAX_DEGREE`].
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
///
/// The values come from the triangular scheme of A2.2; derivatives of order k ≤ 2 from the
/// derivative recurrence (The NURBS Book eq. 2.9) applied to the basis of degree p − k, whose
/// values the same scheme leaves behind; terms over a zero knot span are zero. Orders above 2 are
/// not computed (zero), nor are derivatives of order above p (zero by definition).
pub(crate) fn basis_with_derivatives<const N: usize>(
    span: usize,
    u: f64,
    p: usize,
    knots: &[f64],
    out: &mut [[f64; N]],
) {
    for row in out.iter_mut() {
        row.iter_mut().for_each(|x| *x = 0.0);
    }
    let orders = out.len().saturating_sub(1).min(2).min(p);
    // b[j] = N_{span−d+j, d} after degree d; keep the degrees p − 1 and p − 2.
    let mut b = [0.0; N];
    let mut d1 = [0.0; N];
    let mut d2 = [0.0; N];
    let mut left = [0.0; N];
    let mut right = [0.0; N];
    b[0] = 1.0;
    if p == 2 {
        d2[0] = 1.0; // the degree-0 basis, which the loop below never leaves behind
    }
    for j in 1..=p {
        if j == p {
            d1[..p].copy_from_slice(&b[..p]);
        }
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            let den = right[r + 1] + left[j - r];
            let temp = if den != 0.0 { b[r] / den } else { 0.0 };
            b[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        b[j] = saved;
        if p >= 2 && j == p - 2 {
            d2[..=j].copy_from_slice(&b[..=j]);
        }
    }
    out[0][..=p].copy_from_slice(&b[..=p]);
    // N_{i,k} for i = span − p + idx, from an array holding N_{span−k+j, k}.
    let lower = |arr: &[f64; N], k: usize, i: isize| -> f64 {
        let j = i - (span as isize - k as isize);
        if j >= 0 && (j as usize) <= k {
            arr[j as usize]
        } else {
            0.0
        }
    };
    let ratio = |num: f64, den: f64| if den != 0.0 { num / den } else { 0.0 };
    let kn = |i: isize| knots[i as usize];
    let pf = p as f64;
    for idx in 0..=p {
        let i = (span - p + idx) as isize;
        if orders >= 1 {
            let a = ratio(lower(&d1, p - 1, i), kn(i + p as isize) - kn(i));
            let c = ratio(lower(&d1, p - 1, i + 1), kn(i + p as isize + 1) - kn(i + 1));
            out[1][idx] = pf * (a - c);
        }
        if orders >= 2 {
            // N'' = p(p−1)[N_{i,p−2}/((u_{i+p}−u_i)(u_{i+p−1}−u_i))
            //   − N_{i+1,p−2}(1/((u_{i+p}−u_i)(u_{i+p}−u_{i+1})) + 1/((u_{i+p+1}−u_{i+1})(u_{i+p}−u_{i+1})))
            //   + N_{i+2,p−2}/((u_{i+p+1}−u_{i+1})(u_{i+p+1}−u_{i+2}))]
            let q = p as isize;
            let (a0, a1) = (kn(i + q) - kn(i), kn(i + q + 1) - kn(i + 1));
            let t0 = ratio(lower(&d2, p - 2, i), a0 * (kn(i + q - 1) - kn(i)));
            let mid = kn(i + q) - kn(i + 1);
            let t1 = lower(&d2, p - 2, i + 1) * (ratio(1.0, a0 * mid) + ratio(1.0, a1 * mid));
            let t2 = ratio(lower(&d2, p - 2, i + 2), a1 * (kn(i + q + 1) - kn(i + 2)));
            out[2][idx] = pf * (pf - 1.0) * (t0 - t1 + t2);
        }
    }
}
