//! The reliability request of a run (`--confidence`, `--require-…`), its evaluation and exit
//! status, and the options of the local and robust fits.

use super::args::Args;
use super::args::LockFrameArg;
use crate::cli::output::ReliabilityJson;
use crate::cli::streams::Failure;
use localize::{
    Kernel, LocalizeOptions, LocalizeResult, Lock, LockFrame, Motion, Problem, Status, Weighting,
};
use tolerance::{reliability, reliability_in, tolerance_zones, FaceZone, Reliability};

/// The reliability request.
pub(super) struct Check {
    confidence: Option<f64>,
    translation: Option<f64>,
    rotation_deg: Option<f64>,
}

/// The reliability and the zones of a result (`None` inside: no bound could be formed).
pub(super) struct Extra {
    pub(super) reliability: Option<Reliability>,
    pub(super) zones: Vec<FaceZone>,
    pub(super) met: bool,
}

impl Check {
    pub(super) fn from_args(a: &Args) -> Result<Self, Failure> {
        for (name, v) in [
            ("--require-translation", a.require_translation),
            ("--require-rotation-deg", a.require_rotation_deg),
        ] {
            if let Some(x) = v {
                if !(x.is_finite() && x > 0.0) {
                    return Err(Failure::input(format!(
                        "{name} {x}: the requirement must be a positive number"
                    )));
                }
            }
        }
        let confidence = match a.confidence {
            Some(c) if !(c > 0.0 && c < 1.0) => {
                return Err(Failure::input(format!(
                    "--confidence {c}: it must lie strictly between 0 and 1 (e.g. 0.99)"
                )));
            }
            Some(c) => Some(c),
            None if a.require_translation.is_some() || a.require_rotation_deg.is_some() => {
                Some(0.99)
            }
            None => None,
        };
        Ok(Self {
            confidence,
            translation: a.require_translation,
            rotation_deg: a.require_rotation_deg,
        })
    }

    pub(super) fn evaluate(
        &self,
        problem: &Problem,
        r: &LocalizeResult,
        g0: &lie::Subalgebra<f64>,
        lock: Option<&Lock>,
    ) -> Result<Option<Extra>, Failure> {
        let Some(c) = self.confidence else {
            return Ok(None);
        };
        // A diverged run has no error bounds: its pose is not a localization.
        let rel = if r.status == Status::Diverged {
            None
        } else {
            // A locked fit is bounded in its free motions.
            let bounds = match lock {
                Some(l) => reliability_in(problem, &r.pose, g0, &l.free_at(&r.pose), c),
                None => reliability(problem, &r.pose, g0, c),
            };
            Some(bounds.map_err(|e| Failure::input(format!("cannot bound the errors: {e}")))?)
        };
        let zones = tolerance_zones(problem, &r.pose).map_err(|e| Failure::input(e.to_string()))?;
        let met = match &rel {
            Some(rel) => {
                let worst_t = rel
                    .f_test
                    .translation_bound
                    .max(rel.covariance.bounds.translation_bound);
                let worst_r = rel
                    .f_test
                    .rotation_bound
                    .max(rel.covariance.bounds.rotation_bound)
                    .to_degrees();
                self.translation.is_none_or(|d| worst_t <= d)
                    && self.rotation_deg.is_none_or(|a| worst_r <= a)
            }
            None => self.translation.is_none() && self.rotation_deg.is_none(),
        };
        Ok(Some(Extra {
            reliability: rel,
            zones,
            met,
        }))
    }

    /// Everything checked is within tolerance: the required bounds met and no face's zone
    /// beyond its tolerance (true when nothing was checked).
    pub(super) fn within(&self, extra: Option<&Extra>) -> bool {
        extra.is_none_or(|e| e.met && e.zones.iter().all(|z| z.within_tolerance != Some(false)))
    }
}

/// The options of the run: --max-iterations, --tolerance, the weighting stage (--robust,
/// --trim, --max-distance), the lock (--lock, --lock-frame) and --time-limit, validated.
pub(super) fn run_options(a: &Args) -> Result<LocalizeOptions, Failure> {
    let mut options = LocalizeOptions::default();
    if let Some(n) = a.max_iterations {
        options.max_iterations = n;
    }
    if let Some(t) = a.tolerance {
        options.relative_decrease = t;
    }
    if let Some(w) = weighting(a)? {
        options = options.with_weighting(w);
    }
    if let Some(lock) = lock(a)? {
        options = options.with_lock(lock);
    }
    if let Some(t) = a.time_limit {
        if !(t.is_finite() && t > 0.0 && t < 1e9) {
            return Err(Failure::input(format!(
                "--time-limit {t}: give the seconds the fit may take, a positive number"
            )));
        }
        options = options.with_time_limit(std::time::Duration::from_secs_f64(t));
    }
    options.validate().map_err(option_failure)?;
    Ok(options)
}

/// The command-line flag of a library option.
const FLAGS: [(&str, &str); 7] = [
    ("max_iterations", "--max-iterations"),
    ("relative_decrease", "--tolerance"),
    ("robust trim", "--trim"),
    ("robust gate", "--max-distance"),
    ("robust scale", "--robust KERNEL:SCALE, the scale"),
    ("robust constant", "--robust-constant"),
    ("lock", "--lock"),
];

/// An invalid option, named by its flag (never blamed on a file).
fn option_failure(e: localize::Error) -> Failure {
    match e {
        localize::Error::BadOption {
            name,
            value,
            reason,
        } => {
            let flag = FLAGS
                .iter()
                .find(|(n, _)| *n == name)
                .map_or(name, |(_, f)| *f);
            Failure::input(format!("{flag} {value}: {reason}"))
        }
        other => Failure::input(other.to_string()),
    }
}

/// The lock of --lock and --lock-frame, if any motion is locked.
fn lock(a: &Args) -> Result<Option<Lock>, Failure> {
    if a.lock.is_empty() {
        return Ok(None);
    }
    let locked = a
        .lock
        .iter()
        .map(|m| m.parse::<Motion>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(option_failure)?;
    let frame = match a.lock_frame {
        LockFrameArg::Model => LockFrame::Model,
        LockFrameArg::Machine => LockFrame::Machine,
    };
    Ok(Some(Lock::motions(&locked, frame)))
}

/// The weighting stage of the arguments (--robust, --trim, --max-distance), if any was asked for.
pub(super) fn weighting(a: &Args) -> Result<Option<Weighting>, Failure> {
    if a.robust.is_none() && a.trim.is_none() && a.max_distance.is_none() {
        if a.robust_constant.is_some() {
            return Err(Failure::input("--robust-constant needs --robust KERNEL"));
        }
        return Ok(None);
    }
    let (kernel, scale) = match a.robust.as_deref() {
        None => (None, None),
        Some(text) => {
            let (name, scale) = match text.split_once(':') {
                None => (text, None),
                Some((n, s)) => (
                    n,
                    Some(s.parse::<f64>().map_err(|_| {
                        Failure::input(format!(
                            "--robust {text}: the scale after ':' is not a number (e.g. tukey:0.01)"
                        ))
                    })?),
                ),
            };
            let k = name
                .parse::<Kernel>()
                .map_err(|e| Failure::input(format!("--robust: {e}")))?;
            (Some(k), scale)
        }
    };
    let mut w = Weighting::new(kernel);
    w.constant = a.robust_constant;
    w.scale = scale;
    w.trim = a.trim;
    w.gate = a.max_distance;
    w.validate().map_err(option_failure)?;
    Ok(Some(w))
}

/// The `reliability` of the JSON document, when bounds were formed.
pub(super) fn reliability_json(extra: Option<&Extra>) -> Option<ReliabilityJson<'_>> {
    extra.and_then(|e| {
        e.reliability.as_ref().map(|rel| ReliabilityJson {
            reliability: rel,
            requirements_met: e.met,
        })
    })
}
