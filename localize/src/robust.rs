//! Robust localization: M-estimators by iteratively reweighted least squares (IRLS), a trimmed
//! mode for partial overlap, and a distance gate, around any update strategy of the executor.
//!
//! Each round takes the signed distances r_i of every point at the current pose, a scale s (the
//! median absolute deviation about zero, s = 1.4826·median |r_i|, or a given value), and the
//! weights w_i = w₀ᵢ·ρ'(u)/u at u = r_i/(c·s):
//!
//! | kernel | weight ρ'(u)/u | c (95% efficiency at the normal) |
//! |---|---|---|
//! | Huber | 1 for \|u\| ≤ 1, 1/\|u\| beyond | 1.345 |
//! | Cauchy | 1/(1 + u²) | 2.3849 |
//! | Tukey (biweight) | (1 − u²)² for \|u\| < 1, 0 beyond | 4.6851 |
//! | Geman–McClure | 1/(1 + u²)² | 2.0 (no standard value; chosen so that ½ the weight falls at \|r\| ≈ 1.3 c s) |
//!
//! then localizes the points of non-zero weight from the current pose with those weights; the
//! rounds stop when the pose changes by less than 10⁻¹⁰ (radians, and relative to the model's
//! size) or after `max_rounds`. The trimmed mode keeps the fraction of the points with the
//! smallest |r_i| (weight 0 for the others), the gate gives weight 0 to |r_i| > gate; both
//! combine with a kernel or stand alone (least squares on what is kept). A point is an
//! *outlier* when its final weight is below a tenth of its own weight.
//!
//! The result carries the final weighted problem of the kept points
//! ([`RobustResult::problem`]): reliability bounds formed on it use the inliers and their
//! robust weights (the F-test and covariance models then treat the weights as known, which the
//! result states).

use crate::error::{Error, Result};
use crate::{localize, LocalizeOptions, LocalizeResult, Measurement, Problem, UpdateStrategy};
use lie::SE3;

/// An M-estimator kernel.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Kernel {
    /// Huber: quadratic inside c·s, linear beyond.
    Huber,
    /// Cauchy (Lorentzian).
    Cauchy,
    /// Tukey's biweight: redescending, zero weight beyond c·s.
    Tukey,
    /// Geman–McClure: redescending, never exactly zero.
    GemanMcClure,
}

impl Kernel {
    /// Every kernel.
    pub const ALL: [Kernel; 4] = [Self::Huber, Self::Cauchy, Self::Tukey, Self::GemanMcClure];

    /// The command-line name: huber, cauchy, tukey, geman-mcclure.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Self::Huber => "huber",
            Self::Cauchy => "cauchy",
            Self::Tukey => "tukey",
            Self::GemanMcClure => "geman-mcclure",
        }
    }

    /// The default tuning constant c.
    pub const fn default_constant(&self) -> f64 {
        match self {
            Self::Huber => 1.345,
            Self::Cauchy => 2.3849,
            Self::Tukey => 4.6851,
            Self::GemanMcClure => 2.0,
        }
    }

    /// The weight ρ'(u)/u.
    pub fn weight(&self, u: f64) -> f64 {
        let a = u.abs();
        match self {
            Self::Huber => {
                if a <= 1.0 {
                    1.0
                } else {
                    1.0 / a
                }
            }
            Self::Cauchy => 1.0 / (1.0 + u * u),
            Self::Tukey => {
                if a < 1.0 {
                    (1.0 - u * u).powi(2)
                } else {
                    0.0
                }
            }
            Self::GemanMcClure => 1.0 / (1.0 + u * u).powi(2),
        }
    }
}

impl std::str::FromStr for Kernel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| Error::UnknownKernel {
                name: s.to_string(),
            })
    }
}

/// Options of [`robust_localize`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RobustOptions {
    /// The kernel; `None`: least squares on the points the trim and the gate keep.
    pub kernel: Option<Kernel>,
    /// The tuning constant c (default: the kernel's).
    pub constant: Option<f64>,
    /// A given scale s (model units); default: the MAD of each round's residuals.
    pub scale: Option<f64>,
    /// Keep this fraction of the points with the smallest |r| (0 < f ≤ 1).
    pub trim: Option<f64>,
    /// Give weight 0 to the points with |r| above this distance.
    pub gate: Option<f64>,
    /// The largest number of reweighting rounds (default 50).
    pub max_rounds: usize,
    /// The options of each localization.
    pub local: LocalizeOptions,
}

impl Default for RobustOptions {
    fn default() -> Self {
        Self {
            kernel: Some(Kernel::Tukey),
            constant: None,
            scale: None,
            trim: None,
            gate: None,
            max_rounds: 50,
            local: LocalizeOptions::default(),
        }
    }
}

impl RobustOptions {
    /// The default options with `kernel`.
    pub fn new(kernel: Option<Kernel>) -> Self {
        Self {
            kernel,
            ..Self::default()
        }
    }
    /// With a tuning constant.
    pub fn with_constant(mut self, c: f64) -> Self {
        self.constant = Some(c);
        self
    }
    /// With a given scale.
    pub fn with_scale(mut self, s: f64) -> Self {
        self.scale = Some(s);
        self
    }
    /// Keeping a fraction of the points.
    pub fn with_trim(mut self, fraction: f64) -> Self {
        self.trim = Some(fraction);
        self
    }
    /// With a distance gate.
    pub fn with_gate(mut self, gate: f64) -> Self {
        self.gate = Some(gate);
        self
    }
    /// With the options of each localization.
    pub fn with_local(mut self, local: LocalizeOptions) -> Self {
        self.local = local;
        self
    }

    /// Rejects a non-positive constant, scale or gate, a trim fraction outside (0, 1], and
    /// options without a kernel, a trim or a gate.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, v: f64| Error::BadOption {
            name,
            value: surfaces::limits::short(v),
            reason: match name {
                "robust trim" => "the fraction kept must lie in (0, 1]",
                _ => "must be a positive number",
            },
        };
        if let Some(c) = self.constant.filter(|c| !(c.is_finite() && *c > 0.0)) {
            return Err(bad("robust constant", c));
        }
        if let Some(s) = self.scale.filter(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(bad("robust scale", s));
        }
        if let Some(g) = self.gate.filter(|g| !(g.is_finite() && *g > 0.0)) {
            return Err(bad("robust gate", g));
        }
        if let Some(f) = self
            .trim
            .filter(|f| !(f.is_finite() && *f > 0.0 && *f <= 1.0))
        {
            return Err(bad("robust trim", f));
        }
        if self.kernel.is_none() && self.trim.is_none() && self.gate.is_none() {
            return Err(Error::BadOption {
                name: "robust",
                value: "none".into(),
                reason: "robust localization needs a kernel, a trim fraction or a gate",
            });
        }
        Ok(())
    }
}

/// The result of [`robust_localize`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct RobustResult {
    /// The last localization (of the kept points, with their robust weights).
    pub fit: LocalizeResult,
    /// The final pose.
    pub pose: SE3<f64>,
    /// Every point's signed distance at the final pose (the original order).
    pub residuals: Vec<f64>,
    /// Every point's final weight relative to its own (0 for the excluded).
    pub weights: Vec<f64>,
    /// The indices of the outliers (final relative weight < 0.1).
    pub outliers: Vec<usize>,
    /// The last scale s.
    pub scale: f64,
    /// Reweighting rounds run.
    pub rounds: usize,
    /// The weighted problem of the kept points: the one to form reliability bounds on.
    pub problem: Problem,
}

/// The median of `values` (the mean of the two middle values for an even count; 0 for none):
/// the one median of the workspace (robust scales, outlier rejection of probing, the
/// studies).
pub fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The scale of residuals `r`: the given one, or the MAD about zero; never below `floor`.
pub(crate) fn scale_of(r: &[f64], options: &RobustOptions, floor: f64) -> f64 {
    options
        .scale
        .unwrap_or_else(|| 1.4826 * median(&r.iter().map(|x| x.abs()).collect::<Vec<_>>()))
        .max(floor)
}

/// The relative weights of residuals `r` at scale `s`: the kernel's, then the gate's and the
/// trim's zeros.
pub(crate) fn weights_of(r: &[f64], options: &RobustOptions, s: f64) -> Vec<f64> {
    let mut w: Vec<f64> = match options.kernel {
        Some(k) => {
            let c = options.constant.unwrap_or(k.default_constant());
            r.iter().map(|x| k.weight(x / (c * s))).collect()
        }
        None => vec![1.0; r.len()],
    };
    if let Some(g) = options.gate {
        for (wi, x) in w.iter_mut().zip(r) {
            if x.abs() > g {
                *wi = 0.0;
            }
        }
    }
    if let Some(f) = options.trim {
        let keep = ((f * r.len() as f64).round() as usize).clamp(1, r.len());
        let mut order: Vec<usize> = (0..r.len()).collect();
        order.sort_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()));
        for &i in &order[keep..] {
            w[i] = 0.0;
        }
    }
    w
}

/// The indices of the points whose relative weight is below a tenth.
pub(crate) fn outliers_of(weights: &[f64]) -> Vec<usize> {
    weights
        .iter()
        .enumerate()
        .filter(|(_, w)| **w < 0.1)
        .map(|(i, _)| i)
        .collect()
}

/// Robust localization of `problem` from `initial` with `strategy` (any of the executor's).
pub fn robust_localize(
    problem: &Problem,
    strategy: &mut dyn UpdateStrategy,
    initial: &SE3<f64>,
    options: &RobustOptions,
) -> Result<RobustResult> {
    options.validate()?;
    let all = problem.measurements();
    let scale_floor = 1e-12 * problem.length_scale();
    let mut pose = *initial;
    let mut last: Option<(LocalizeResult, Problem, Vec<f64>, f64)> = None;
    let mut rounds = 0;
    for round in 0..options.max_rounds.max(1) {
        rounds = round + 1;
        let (_, feet) = problem.feet_at(&pose)?;
        let r: Vec<f64> = feet.iter().map(|f| f.signed_distance).collect();
        let s = scale_of(&r, options, scale_floor);
        let w = weights_of(&r, options, s);
        let kept: Vec<Measurement> = all
            .iter()
            .zip(&w)
            .filter(|(_, w)| **w > 1e-12)
            .map(|(m, w)| {
                let weight = m.weight * w;
                m.clone().with_weight(weight)
            })
            .collect();
        let sub = problem
            .with_measurements(&kept)
            .map_err(|e| Error::TooFewKept {
                kept: kept.len(),
                of: all.len(),
                cause: Box::new(e),
            })?;
        let fit = localize(&sub, strategy, &pose, &options.local, None)?;
        let step = pose.error_to(&fit.pose);
        pose = fit.pose;
        last = Some((fit, sub, w, s));
        if step.rotation < 1e-10 && step.translation < 1e-10 * problem.length_scale() {
            break;
        }
    }
    let Some((fit, sub, _, _)) = last else {
        return Err(Error::Internal("the robust fit ran no round"));
    };
    // The weights and residuals at the final pose.
    let (_, feet) = problem.feet_at(&pose)?;
    let residuals: Vec<f64> = feet.iter().map(|f| f.signed_distance).collect();
    let s = scale_of(&residuals, options, scale_floor);
    let weights = weights_of(&residuals, options, s);
    let outliers = outliers_of(&weights);
    Ok(RobustResult {
        fit,
        pose,
        residuals,
        weights,
        outliers,
        scale: s,
        rounds,
        problem: sub,
    })
}
