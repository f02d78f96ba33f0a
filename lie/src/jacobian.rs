//! Left and right Jacobians of SO(3) and SE(3) and their inverses.
//!
//! Definitions (first order in δ):
//! - left:  exp(ξ + δ) = exp(J_l(ξ) δ) · exp(ξ);
//! - right: exp(ξ + δ) = exp(ξ) · exp(J_r(ξ) δ),  J_r(ξ) = J_l(−ξ);
//! - log(g · exp(ε)) = log(g) + J_r(log g)⁻¹ ε, which is what the body-frame updates
//!   g_{k+1} = g_k exp(ξ̂) of thesis eq. (2.24) need.
//!
//! SO(3): J_l(ω) = I + ((1 − cos θ)/θ²) ω̂ + ((θ − sin θ)/θ³) ω̂² and
//! J_l(ω)⁻¹ = I − ½ ω̂ + ((1 − (θ/2)cot(θ/2))/θ²) ω̂².
//!
//! SE(3), twist order (v, ω): J_l(ξ) = [[J_l(ω), Q(v, ω)], [0, J_l(ω)]] and
//! J_l(ξ)⁻¹ = [[J_l⁻¹, −J_l⁻¹ Q J_l⁻¹], [0, J_l⁻¹]], with the coupling block
//! Q = ½ v̂ + a (ω̂v̂ + v̂ω̂ + ω̂v̂ω̂) + b (ω̂²v̂ + v̂ω̂² − 3ω̂v̂ω̂) + c (ω̂v̂ω̂² + ω̂²v̂ω̂),
//! a = (θ − sin θ)/θ³, b = (θ² + 2cos θ − 2)/(2θ⁴), c = (2θ − 3 sin θ + θ cos θ)/(2θ⁵)
//! (the series of ad_ξ summed in closed form; tests check it against finite differences and a
//! 256-bit evaluation).

use crate::scalar::{lit, Real};
use crate::se3::construction::v_matrix;
use crate::se3::ops::v_inverse;
use crate::series::{coupling_b, coupling_c, theta_minus_sin_over_cube};
use crate::so3::hat;
use crate::twist::Twist;
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Left Jacobian of SO(3).
pub fn so3_left<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    v_matrix(w)
}

/// Right Jacobian of SO(3), J_r(ω) = J_l(−ω) = J_l(ω)ᵀ.
pub fn so3_right<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    v_matrix(&(-w))
}

/// Inverse of the left Jacobian of SO(3).
pub fn so3_left_inverse<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    v_inverse(w)
}

/// Inverse of the right Jacobian of SO(3).
pub fn so3_right_inverse<T: Real>(w: &Vector3<T>) -> Matrix3<T> {
    v_inverse(&(-w))
}

/// The coupling block Q(v, ω) of the SE(3) left Jacobian.
pub fn se3_coupling<T: Real>(xi: &Twist<T>) -> Matrix3<T> {
    let theta = xi.omega.norm();
    let w = hat(&xi.omega);
    let v = hat(&xi.v);
    let wv = w * v;
    let vw = v * w;
    let wvw = wv * w;
    let ww = w * w;
    v * lit::<T>(0.5)
        + (wv + vw + wvw) * theta_minus_sin_over_cube(theta)
        + (ww * v + vw * w - wvw * lit::<T>(3.0)) * coupling_b(theta)
        + (wvw * w + ww * v * w) * coupling_c(theta)
}

fn block<T: Real>(diag: &Matrix3<T>, upper: &Matrix3<T>) -> Matrix6<T> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(diag);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(diag);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(upper);
    m
}

/// Left Jacobian of SE(3) in the (v, ω) order.
pub fn se3_left<T: Real>(xi: &Twist<T>) -> Matrix6<T> {
    block(&so3_left(&xi.omega), &se3_coupling(xi))
}

/// Right Jacobian of SE(3), J_r(ξ) = J_l(−ξ).
pub fn se3_right<T: Real>(xi: &Twist<T>) -> Matrix6<T> {
    se3_left(&(-*xi))
}

/// Inverse of the left Jacobian of SE(3).
pub fn se3_left_inverse<T: Real>(xi: &Twist<T>) -> Matrix6<T> {
    let ji = so3_left_inverse(&xi.omega);
    let q = se3_coupling(xi);
    block(&ji, &(-(ji * q * ji)))
}

/// Inverse of the right Jacobian of SE(3).
pub fn se3_right_inverse<T: Real>(xi: &Twist<T>) -> Matrix6<T> {
    se3_left_inverse(&(-*xi))
}
