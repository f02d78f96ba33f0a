//! The scalar coefficient functions of the exponential map, its inverse and the Jacobians.
//!
//! Each coefficient is a ratio whose closed form loses digits near θ = 0 (cancellation of the
//! leading Taylor terms) and sometimes near θ = π. Each one therefore has its *own* switch-over
//! angle, chosen so that below it the truncated Taylor series (evaluated by Horner's rule in θ²)
//! has a truncation error below 1e-17 relative, and above it the closed form has a rounding error
//! below about 1e-14 relative. A single global ε for all of them is a known trap: it leaves 1e-4
//! relative error in the SE(3) Jacobian coupling block at θ = 1e-6.
//!
//! | function | closed form | series (θ → 0) | switch f64 / f32 |
//! |---|---|---|---|
//! | [`sinc`] | sin θ / θ | 1 − θ²/6 + θ⁴/120 − … | 1e-2 / 1e-1 |
//! | [`one_minus_cos_over_sq`] | (1 − cos θ)/θ² = ½ sinc²(θ/2) | (via sinc, no cancellation) | — |
//! | [`theta_minus_sin_over_cube`] | (θ − sin θ)/θ³ | 1/6 − θ²/120 + … | 0.5 / 1.0 |
//! | [`inverse_jacobian_coefficient`] | (1 − (θ/2)cot(θ/2))/θ² | 1/12 + θ²/720 + … | 0.3 / 1.0 |
//! | [`coupling_b`] | (θ² + 2cos θ − 2)/(2θ⁴) | 1/24 − θ²/720 + … | 1.0 / 1.5 |
//! | [`coupling_c`] | (2θ − 3 sin θ + θ cos θ)/(2θ⁵) | 1/120 − θ²/2520 + … | 1.5 / 2.0 |
//!
//! Near π the inverse-Jacobian coefficient is evaluated with the half-angle cotangent
//! cos(θ/2)/sin(θ/2), which is exact at θ = π, instead of (1 + cos θ)/(2θ sin θ), which is 0/0 there.

use crate::scalar::Real;

/// Evaluates Σ c_k x^k by Horner's rule (x is θ² in every caller).
fn horner<T: Real>(x: T, coefficients: &[f64]) -> T {
    let mut acc = T::zero();
    for &c in coefficients.iter().rev() {
        acc = acc * x + nalgebra::convert::<f64, T>(c);
    }
    acc
}

/// True when `T` has (at least) double precision.
fn is_double<T: Real>() -> bool {
    T::default_epsilon() < nalgebra::convert::<f64, T>(1e-10)
}

fn switch<T: Real>(double: f64, single: f64) -> T {
    nalgebra::convert::<f64, T>(if is_double::<T>() { double } else { single })
}

/// sin θ / θ, exact at θ = 0.
pub fn sinc<T: Real>(theta: T) -> T {
    if theta.abs() < switch::<T>(1e-2, 1e-1) {
        // (-1)^k / (2k+1)!
        horner(
            theta * theta,
            &[
                1.0,
                -1.0 / 6.0,
                1.0 / 120.0,
                -1.0 / 5040.0,
                1.0 / 362_880.0,
                -1.0 / 39_916_800.0,
            ],
        )
    } else {
        theta.sin() / theta
    }
}

/// (1 − cos θ)/θ², computed as ½ (sin(θ/2)/(θ/2))², which has no cancellation anywhere.
pub fn one_minus_cos_over_sq<T: Real>(theta: T) -> T {
    let half = theta * nalgebra::convert::<f64, T>(0.5);
    let s = sinc(half);
    s * s * nalgebra::convert::<f64, T>(0.5)
}

/// (θ − sin θ)/θ³: the Ω² coefficient of the SO(3) left Jacobian and of V in the SE(3) exp.
pub fn theta_minus_sin_over_cube<T: Real>(theta: T) -> T {
    if theta.abs() < switch::<T>(0.5, 1.0) {
        // (-1)^k / (2k+3)!, k = 0..9
        horner(
            theta * theta,
            &[
                1.0 / 6.0,
                -1.0 / 120.0,
                1.0 / 5040.0,
                -1.0 / 362_880.0,
                1.0 / 39_916_800.0,
                -1.0 / 6_227_020_800.0,
                1.0 / 1_307_674_368_000.0,
                -1.0 / 355_687_428_096_000.0,
                1.0 / 121_645_100_408_832_000.0,
                -1.0 / 51_090_942_171_709_440_000.0,
            ],
        )
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    }
}

/// (1 − (θ/2) cot(θ/2))/θ²: the Ω² coefficient of the inverse SO(3) left Jacobian, and of V⁻¹
/// in the SE(3) log. Equal to 1/θ² − (1 + cos θ)/(2θ sin θ), evaluated with the half-angle
/// cotangent so that it is exact at θ = π.
pub fn inverse_jacobian_coefficient<T: Real>(theta: T) -> T {
    if theta.abs() < switch::<T>(0.3, 1.0) {
        // From (θ/2)cot(θ/2) = Σ (-1)^n B_2n θ^2n / (2n)! (Bernoulli numbers).
        horner(
            theta * theta,
            &[
                1.0 / 12.0,
                1.0 / 720.0,
                1.0 / 30_240.0,
                1.0 / 1_209_600.0,
                1.0 / 47_900_160.0,
                691.0 / 1_307_674_368_000.0,
                1.0 / 74_724_249_600.0,
            ],
        )
    } else {
        let half = theta * nalgebra::convert::<f64, T>(0.5);
        (T::one() - half * half.cos() / half.sin()) / (theta * theta)
    }
}

/// (θ/2) cot(θ/2), the diagonal of the SE(2) V⁻¹; equals 1 − θ² · [`inverse_jacobian_coefficient`].
pub fn half_cot<T: Real>(theta: T) -> T {
    T::one() - theta * theta * inverse_jacobian_coefficient(theta)
}

/// (θ² + 2 cos θ − 2)/(2θ⁴): the second coefficient of the SE(3) Jacobian coupling block Q.
pub fn coupling_b<T: Real>(theta: T) -> T {
    if theta.abs() < switch::<T>(1.0, 1.5) {
        // (-1)^k / (2k)!, k = 2..11
        horner(
            theta * theta,
            &[
                1.0 / 24.0,
                -1.0 / 720.0,
                1.0 / 40_320.0,
                -1.0 / 3_628_800.0,
                1.0 / 479_001_600.0,
                -1.0 / 87_178_291_200.0,
                1.0 / 20_922_789_888_000.0,
                -1.0 / 6_402_373_705_728_000.0,
                1.0 / 2_432_902_008_176_640_000.0,
                -1.0 / 1_124_000_727_777_607_680_000.0,
            ],
        )
    } else {
        let t2 = theta * theta;
        (t2 + nalgebra::convert::<f64, T>(2.0) * (theta.cos() - T::one()))
            / (nalgebra::convert::<f64, T>(2.0) * t2 * t2)
    }
}

/// (2θ − 3 sin θ + θ cos θ)/(2θ⁵): the third coefficient of the SE(3) Jacobian coupling block Q.
pub fn coupling_c<T: Real>(theta: T) -> T {
    if theta.abs() < switch::<T>(1.5, 2.0) {
        // (-1)^k (k − 1)/(2k + 1)!, k = 2..14
        let mut c = [0.0f64; 13];
        let mut fact = 120.0f64; // 5!
        for (i, ck) in c.iter_mut().enumerate() {
            let k = (i + 2) as f64;
            if i > 0 {
                fact *= (2.0 * k) * (2.0 * k + 1.0);
            }
            let sign = if (i + 2) % 2 == 0 { 1.0 } else { -1.0 };
            *ck = sign * (k - 1.0) / fact;
        }
        horner(theta * theta, &c)
    } else {
        let two: T = nalgebra::convert(2.0);
        let three: T = nalgebra::convert(3.0);
        let t2 = theta * theta;
        (two * theta - three * theta.sin() + theta * theta.cos()) / (two * t2 * t2 * theta)
    }
}
