//! The weighting stage of the executor: robust kernels (M-estimators by iteratively reweighted
//! least squares), a trim for partial overlap and a distance gate, with a graduated scale.
//!
//! At the start of each *level* the executor takes the signed distances r_i of every point at
//! the current pose and a scale s, and fixes the weights w_i = w₀ᵢ·ρ'(u)/u at u = r_i/(c·s):
//!
//! | kernel | weight ρ'(u)/u | c (95% efficiency at the normal) |
//! |---|---|---|
//! | Huber | 1 for \|u\| ≤ 1, 1/\|u\| beyond | 1.345 |
//! | Cauchy | 1/(1 + u²) | 2.3849 |
//! | Tukey (biweight) | (1 − u²)² for \|u\| < 1, 0 beyond | 4.6851 |
//! | Geman–McClure | 1/(1 + u²)² | 2.0 (no standard value; chosen so that ½ the weight falls at \|r\| ≈ 1.3 c s) |
//!
//! and the gate's and the trim's zeros (|r_i| > gate, or beyond `reject` scales, |r_i| > k·s; all but the fraction `trim` of the
//! smallest |r_i|). Within a level the weights are fixed: the strategy's step minimizes the
//! weighted least-squares surrogate and the acceptance compares it, which lowers the robust
//! objective (IRLS is a majorize–minimize method for these kernels; the trimmed and gated
//! sums are lowered by the C-step argument of FAST-LTS). A level ends when the executor's
//! stopping tests hold for it; then the next level re-weights, until a level changes neither the
//! scale (beyond 1%) nor which points are kept, and the run has converged.
//!
//! **The scale.** Without a given scale, each level takes the MAD about zero,
//! s = 1.4826·median |r_i|. A given scale s* from a poor start would call the true inliers
//! outliers at the first level and fit what is left (a confident wrong pose): the scale is
//! *annealed* instead (graduated non-convexity, Black & Rangarajan 1996; Yang et al. 2020),
//! starting at the residuals' spread (the MAD) and falling by half per level to s*, never
//! below it. The path is reported ([`crate::LocalizeResult::scale_path`]).
//!
//! A point is an *outlier* when its final weight is below a tenth of its own weight.

use crate::error::{Error, Result};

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

/// The options of the weighting stage ([`crate::LocalizeOptions::weighting`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Weighting {
    /// The M-estimator (none: least squares on the points the trim and the gate keep).
    pub kernel: Option<Kernel>,
    /// The kernel's tuning constant c (default: the kernel's).
    pub constant: Option<f64>,
    /// The scale s* in model units (default: the MAD of the residuals at each level). A given
    /// scale is reached by annealing from the residuals' spread.
    pub scale: Option<f64>,
    /// Keep this fraction (0, 1] of the points with the smallest |r_i| at each level.
    pub trim: Option<f64>,
    /// Give weight 0 to points farther than this from their faces.
    pub gate: Option<f64>,
    /// Give weight 0 to points farther than this many scales from their faces, |r_i| > k·s (a
    /// gross-outlier rejection: k = 5 rejects normal noise with probability 6·10⁻⁷).
    pub reject: Option<f64>,
    /// The smallest scale (model units; default 10⁻¹² L): a floor under the MAD for data
    /// whose residuals are at rounding level.
    pub min_scale: Option<f64>,
    /// The most levels (re-weightings) of a run (default 50).
    pub max_levels: usize,
}

impl Default for Weighting {
    fn default() -> Self {
        Self {
            kernel: None,
            constant: None,
            scale: None,
            trim: None,
            gate: None,
            reject: None,
            min_scale: None,
            max_levels: 50,
        }
    }
}

impl Weighting {
    /// Weighting by `kernel` at the MAD scale.
    pub fn new(kernel: Option<Kernel>) -> Self {
        Self {
            kernel,
            ..Self::default()
        }
    }

    /// The same weighting at the given scale s* (reached by annealing).
    pub fn with_scale(self, scale: f64) -> Self {
        Self {
            scale: Some(scale),
            ..self
        }
    }

    /// The same weighting with the kernel's tuning constant c.
    pub fn with_constant(self, constant: f64) -> Self {
        Self {
            constant: Some(constant),
            ..self
        }
    }

    /// The same weighting keeping the fraction `trim` of the points at each level.
    pub fn with_trim(self, trim: f64) -> Self {
        Self {
            trim: Some(trim),
            ..self
        }
    }

    /// The same weighting with a distance gate (model units).
    pub fn with_gate(self, gate: f64) -> Self {
        Self {
            gate: Some(gate),
            ..self
        }
    }

    /// The same weighting rejecting points beyond `k` scales.
    pub fn with_reject(self, k: f64) -> Self {
        Self {
            reject: Some(k),
            ..self
        }
    }

    /// The same weighting with a floor under the scale (model units).
    pub fn with_min_scale(self, min_scale: f64) -> Self {
        Self {
            min_scale: Some(min_scale),
            ..self
        }
    }

    /// Rejects a non-positive constant, scale or gate, a trim fraction outside (0, 1], zero
    /// levels, and weighting without a kernel, a trim or a gate.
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
        if let Some(k) = self.reject.filter(|k| !(k.is_finite() && *k > 0.0)) {
            return Err(bad("robust reject", k));
        }
        if let Some(m) = self.min_scale.filter(|m| !(m.is_finite() && *m > 0.0)) {
            return Err(bad("robust min_scale", m));
        }
        if let Some(f) = self
            .trim
            .filter(|f| !(f.is_finite() && *f > 0.0 && *f <= 1.0))
        {
            return Err(bad("robust trim", f));
        }
        if self.kernel.is_none()
            && self.trim.is_none()
            && self.gate.is_none()
            && self.reject.is_none()
        {
            return Err(Error::BadOption {
                name: "robust",
                value: "none".into(),
                reason:
                    "robust localization needs a kernel, a trim fraction, a gate or a rejection",
            });
        }
        if self.max_levels == 0 {
            return Err(Error::BadOption {
                name: "robust max_levels",
                value: "0".into(),
                reason: "at least one level is needed",
            });
        }
        Ok(())
    }

    /// The MAD scale of residuals `r`, never below `floor`.
    pub(crate) fn spread(r: &[f64], floor: f64) -> f64 {
        (1.4826 * median(&r.iter().map(|x| x.abs()).collect::<Vec<_>>())).max(floor)
    }

    /// The relative weights of residuals `r` at scale `s`: the kernel's, then the gate's and
    /// the trim's zeros (the rejection's gate is k·s).
    pub fn weights(&self, r: &[f64], s: f64) -> Vec<f64> {
        let mut w: Vec<f64> = match self.kernel {
            Some(k) => {
                let c = self.constant.unwrap_or(k.default_constant());
                r.iter().map(|x| k.weight(x / (c * s))).collect()
            }
            None => vec![1.0; r.len()],
        };
        let gate = self
            .reject
            .map(|k| k * s)
            .into_iter()
            .chain(self.gate)
            .fold(f64::INFINITY, f64::min);
        for (wi, x) in w.iter_mut().zip(r) {
            if x.abs() > gate {
                *wi = 0.0;
            }
        }
        if let Some(f) = self.trim {
            let keep = ((f * r.len() as f64).round() as usize).clamp(1, r.len().max(1));
            let mut order: Vec<usize> = (0..r.len()).collect();
            order.sort_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()));
            for &i in order.iter().skip(keep) {
                w[i] = 0.0;
            }
        }
        w
    }
}

/// The indices of the points whose relative weight is below a tenth.
pub fn outliers_of(weights: &[f64]) -> Vec<usize> {
    weights
        .iter()
        .enumerate()
        .filter(|(_, w)| **w < 0.1)
        .map(|(i, _)| i)
        .collect()
}

/// The state of the weighting stage during a run.
#[derive(Debug, Clone)]
pub(crate) struct Stage {
    options: Weighting,
    /// The scale of the current level.
    pub(crate) scale: f64,
    /// The relative weights of the current level.
    pub(crate) factors: Vec<f64>,
    /// The scale of every level.
    pub(crate) path: Vec<f64>,
    floor: f64,
}

impl Stage {
    /// The first level at the residuals `r` of the initial pose.
    pub(crate) fn new(options: &Weighting, r: &[f64], length_scale: f64) -> Self {
        let floor = options.min_scale.unwrap_or(1e-12 * length_scale);
        let spread = Weighting::spread(r, floor);
        let scale = options.scale.map_or(spread, |s| s.max(spread));
        let factors = options.weights(r, scale);
        Self {
            options: options.clone(),
            scale,
            factors,
            path: vec![scale],
            floor,
        }
    }

    /// The weights of this level's scale at residuals `r`.
    pub(crate) fn weights_at(&self, r: &[f64]) -> Vec<f64> {
        self.options.weights(r, self.scale)
    }

    /// The next level at residuals `r` (the current level has converged): `false` when the
    /// weights would not change (to 1e-9) — the next level's weighted problem would be the one
    /// just solved — or the level budget is spent. An annealed scale that does not change the
    /// weights keeps falling within the call until it does or reaches its target. (The
    /// executor also ends the weighting when a whole level no longer moves the pose.)
    pub(crate) fn next_level(&mut self, r: &[f64]) -> bool {
        if self.path.len() >= self.options.max_levels {
            return false;
        }
        let spread = Weighting::spread(r, self.floor);
        let mut scale = self.scale;
        let factors = loop {
            scale = match self.options.scale {
                // Annealing: halve towards the given scale, never below it, never above the
                // residuals' spread.
                Some(target) => (0.5 * scale).min(spread).max(target),
                None => spread,
            };
            let factors = self.options.weights(r, scale);
            let same = factors
                .iter()
                .zip(&self.factors)
                .all(|(a, b)| (a - b).abs() <= 1e-9);
            let annealing = self.options.scale.is_some_and(|t| scale > t);
            match (same, annealing) {
                (false, _) => break factors,
                (true, true) => continue,
                (true, false) => return false,
            }
        };
        self.scale = scale;
        self.factors = factors;
        self.path.push(scale);
        true
    }
}

/// The empirical p-quantile of `values` by nearest rank: the smallest value with at least a
/// fraction `p` of the values at or below it (p clamped to [0, 1]; the smallest value for
/// p = 0; 0 for no values). Non-finite values sort by `total_cmp`. The one percentile of the
/// workspace (report statistics, the studies).
pub fn percentile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let p = if p.is_nan() { 0.5 } else { p.clamp(0.0, 1.0) };
    let k = ((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    v[k]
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

#[cfg(test)]
mod quantile_tests {
    use super::{median, percentile};

    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).rev().map(f64::from).collect();
        assert_eq!(percentile(&v, 0.05), 5.0);
        assert_eq!(percentile(&v, 0.5), 50.0);
        assert_eq!(percentile(&v, 0.95), 95.0);
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&v, 1.0), 100.0);
        assert_eq!(percentile(&v, 7.0), 100.0);
        assert_eq!(percentile(&[], 0.5), 0.0);
        assert_eq!(percentile(&[3.0], 0.99), 3.0);
        assert_eq!(median(&[1.0, 2.0, 3.0, 4.0]), 2.5);
    }
}
