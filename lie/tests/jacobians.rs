//! Jacobians of SO(3) and SE(3): against central finite differences of exp/log, against each
//! other (inverses), and the series branches against a 320-bit evaluation of the closed forms
//! (astro-float) to 1e-12 relative.

mod common;
use astro_float::{BigFloat, Consts, Radix, RoundingMode};
use common::Rng;
use lie::jacobian::*;
use lie::series;
use lie::so3::hat;
use lie::{Twist, SE3, SO3};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

const P: usize = 320;
const RM: RoundingMode = RoundingMode::ToEven;

struct Big {
    cc: Consts,
}

impl Big {
    fn new() -> Self {
        Self {
            cc: Consts::new().expect("constants cache"),
        }
    }
    fn f(&self, x: f64) -> BigFloat {
        BigFloat::from_f64(x, P)
    }
    fn rounded(&mut self, x: &BigFloat) -> f64 {
        x.format(Radix::Dec, RM, &mut self.cc)
            .expect("format")
            .parse()
            .expect("parse")
    }
    /// The closed forms, evaluated with 320 bits (≈ 96 digits): cancellation at θ = 1e-12 costs
    /// at most 48 digits for the θ⁵ denominators, leaving more than f64 needs.
    fn coefficients(&mut self, theta: f64) -> [f64; 5] {
        let t = self.f(theta);
        let s = t.sin(P, RM, &mut self.cc);
        let c = t.cos(P, RM, &mut self.cc);
        let one = self.f(1.0);
        let two = self.f(2.0);
        let three = self.f(3.0);
        let t2 = t.mul(&t, P, RM);
        let t3 = t2.mul(&t, P, RM);
        let t4 = t2.mul(&t2, P, RM);
        let t5 = t4.mul(&t, P, RM);
        // (1 − cos θ)/θ²
        let b = one.sub(&c, P, RM).div(&t2, P, RM);
        // (θ − sin θ)/θ³
        let a = t.sub(&s, P, RM).div(&t3, P, RM);
        // 1/θ² − (1 + cos θ)/(2θ sin θ)
        let d = one.div(&t2, P, RM).sub(
            &one.add(&c, P, RM)
                .div(&two.mul(&t, P, RM).mul(&s, P, RM), P, RM),
            P,
            RM,
        );
        // (θ² + 2cos θ − 2)/(2θ⁴)
        let qb =
            t2.add(&two.mul(&c, P, RM), P, RM)
                .sub(&two, P, RM)
                .div(&two.mul(&t4, P, RM), P, RM);
        // (2θ − 3 sin θ + θ cos θ)/(2θ⁵)
        let qc = two
            .mul(&t, P, RM)
            .sub(&three.mul(&s, P, RM), P, RM)
            .add(&t.mul(&c, P, RM), P, RM)
            .div(&two.mul(&t5, P, RM), P, RM);
        [
            self.rounded(&b),
            self.rounded(&a),
            self.rounded(&d),
            self.rounded(&qb),
            self.rounded(&qc),
        ]
    }
}

fn ours(theta: f64) -> [f64; 5] {
    [
        series::one_minus_cos_over_sq(theta),
        series::theta_minus_sin_over_cube(theta),
        series::inverse_jacobian_coefficient(theta),
        series::coupling_b(theta),
        series::coupling_c(theta),
    ]
}

fn angles() -> Vec<f64> {
    let mut v = Vec::new();
    // A log grid from 1e-12 to 1, denser around every switch-over angle, then up to π.
    let mut t = 1e-12f64;
    while t < 1.0 {
        v.push(t);
        t *= 1.07;
    }
    for &s in &[1e-2, 1e-1, 0.3, 0.5, 1.0, 1.5, 2.0] {
        for k in -20..=20 {
            v.push(s * (1.0 + 1e-3 * k as f64));
        }
    }
    let mut t = 1.0;
    while t < core::f64::consts::PI {
        v.push(t);
        t += 0.01;
    }
    v.push(core::f64::consts::PI - 1e-9);
    v.push(core::f64::consts::PI);
    v
}

#[test]
fn coefficients_match_320_bit_closed_forms_to_1e_12_relative() {
    let mut big = Big::new();
    let names = [
        "(1-cos)/θ²",
        "(θ-sin)/θ³",
        "(1-(θ/2)cot(θ/2))/θ²",
        "Q b",
        "Q c",
    ];
    let mut worst = [0.0f64; 5];
    for theta in angles() {
        let r = big.coefficients(theta);
        let o = ours(theta);
        for k in 0..5 {
            let rel = ((o[k] - r[k]) / r[k]).abs();
            worst[k] = worst[k].max(rel);
            assert!(
                rel <= 1e-12,
                "{} at θ = {theta:e}: ours {:e}, 320-bit {:e}, rel {rel:e}",
                names[k],
                o[k],
                r[k]
            );
        }
    }
    eprintln!("worst relative errors: {worst:?}");
}

#[test]
fn coefficients_at_zero_are_the_limits() {
    let o = ours(0.0);
    let limits = [0.5, 1.0 / 6.0, 1.0 / 12.0, 1.0 / 24.0, 1.0 / 120.0];
    for k in 0..5 {
        assert_eq!(o[k], limits[k]);
    }
    assert_eq!(series::sinc(0.0f64), 1.0);
    assert_eq!(series::half_cot(0.0f64), 1.0);
}

/// The SE(3) coupling block Q and the assembled Jacobians at small angles, against the same
/// formulas built from the 320-bit coefficients (where a single global switch-over leaves 1e-4
/// relative error in Q at θ = 1e-6).
#[test]
fn se3_jacobian_series_branch_matches_high_precision() {
    let mut big = Big::new();
    let mut rng = Rng::new(3);
    for &theta in &[
        1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 0.1, 0.29, 0.31, 0.49, 0.51, 0.99, 1.01, 1.49, 1.51,
        3.0,
    ] {
        for _ in 0..20 {
            let w = rng.unit_vector() * theta;
            let v = rng.unit_vector() * rng.range(0.1, 100.0);
            let xi = Twist::new(v, w);
            let [_b, a, d, qb, qc] = big.coefficients(theta);
            let (wh, vh) = (hat(&w), hat(&v));
            let q_ref = vh * 0.5
                + (wh * vh + vh * wh + wh * vh * wh) * a
                + (wh * wh * vh + vh * wh * wh - wh * vh * wh * 3.0) * qb
                + (wh * vh * wh * wh + wh * wh * vh * wh) * qc;
            let q = se3_coupling(&xi);
            let rel = (q - q_ref).norm() / q_ref.norm();
            assert!(rel <= 1e-12, "Q at θ = {theta:e}: rel {rel:e}");
            let jinv_ref = Matrix3::identity() - wh * 0.5 + wh * wh * d;
            let rel = (so3_left_inverse(&w) - jinv_ref).norm() / jinv_ref.norm();
            assert!(rel <= 1e-12, "J_l⁻¹ at θ = {theta:e}: rel {rel:e}");
        }
    }
}

fn fd_right_se3(xi: &Twist<f64>, h: f64) -> Matrix6<f64> {
    let g_inv = SE3::exp(xi).inverse();
    let mut m = Matrix6::zeros();
    for i in 0..6 {
        let mut e = Vector6::zeros();
        e[i] = h;
        let plus = (g_inv * SE3::exp(&Twist::from_vector(&(xi.to_vector() + e))))
            .log()
            .to_vector();
        let minus = (g_inv * SE3::exp(&Twist::from_vector(&(xi.to_vector() - e))))
            .log()
            .to_vector();
        m.set_column(i, &((plus - minus) / (2.0 * h)));
    }
    m
}

fn fd_left_se3(xi: &Twist<f64>, h: f64) -> Matrix6<f64> {
    let g_inv = SE3::exp(xi).inverse();
    let mut m = Matrix6::zeros();
    for i in 0..6 {
        let mut e = Vector6::zeros();
        e[i] = h;
        let plus = (SE3::exp(&Twist::from_vector(&(xi.to_vector() + e))) * g_inv)
            .log()
            .to_vector();
        let minus = (SE3::exp(&Twist::from_vector(&(xi.to_vector() - e))) * g_inv)
            .log()
            .to_vector();
        m.set_column(i, &((plus - minus) / (2.0 * h)));
    }
    m
}

#[test]
fn se3_jacobians_match_finite_differences() {
    let mut rng = Rng::new(5);
    for i in 0..300 {
        let theta = match i % 3 {
            0 => rng.range(0.0, 1e-6),
            1 => rng.range(0.0, 3.0),
            _ => rng.range(2.5, 3.1),
        };
        let xi = Twist::new(
            rng.unit_vector() * rng.range(0.0, 10.0),
            rng.unit_vector() * theta,
        );
        let jr = se3_right(&xi);
        let jl = se3_left(&xi);
        let er = (fd_right_se3(&xi, 1e-5) - jr).norm() / jr.norm();
        let el = (fd_left_se3(&xi, 1e-5) - jl).norm() / jl.norm();
        assert!(er < 1e-8, "J_r at ξ = {xi:?}: rel {er:e}");
        assert!(el < 1e-8, "J_l at ξ = {xi:?}: rel {el:e}");
        let id = Matrix6::identity();
        assert!((se3_right_inverse(&xi) * jr - id).norm() < 1e-11);
        assert!((se3_left_inverse(&xi) * jl - id).norm() < 1e-11);
        // J_l = Ad_{exp ξ} J_r.
        assert!((SE3::exp(&xi).adjoint() * jr - jl).norm() < 1e-11 * jl.norm());
    }
}

#[test]
fn so3_jacobians_match_finite_differences() {
    let mut rng = Rng::new(6);
    for i in 0..300 {
        let theta = if i % 2 == 0 {
            rng.range(0.0, 1e-7)
        } else {
            rng.range(0.0, 3.1)
        };
        let w = rng.unit_vector() * theta;
        let r_inv = SO3::exp(&w).inverse();
        let h = 1e-6;
        let mut fd = Matrix3::zeros();
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let d = ((r_inv * SO3::exp(&(w + e))).log() - (r_inv * SO3::exp(&(w - e))).log())
                / (2.0 * h);
            fd.set_column(k, &d);
        }
        let jr = so3_right(&w);
        assert!((fd - jr).norm() < 1e-8, "SO(3) J_r at ω = {w:?}");
        assert!((so3_right_inverse(&w) * jr - Matrix3::identity()).norm() < 1e-12);
        assert!((so3_left(&w) - jr.transpose()).norm() < 1e-15);
    }
}
