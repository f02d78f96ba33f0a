//! Errors of the `localize` crate.

/// What was wrong with a localization problem, and what to do about it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not enough points for the motions to determine.
    #[error("{got} measurement points cannot determine a pose: at least {needed} are needed")]
    TooFewPoints {
        /// Points given.
        got: usize,
        /// Points needed.
        needed: usize,
    },
    /// A measurement with a NaN or infinite coordinate or weight.
    #[error("measurement {index} has a NaN or infinite {what}")]
    NonFinite {
        /// Index of the measurement.
        index: usize,
        /// "coordinate" or "weight".
        what: &'static str,
    },
    /// A negative or zero total weight.
    #[error("measurement {index} has weight {}; weights must be positive and at most {:e}", surfaces::limits::short(*weight), crate::problem::MAX_WEIGHT)]
    BadWeight {
        /// Index of the measurement.
        index: usize,
        /// The weight.
        weight: f64,
    },
    /// Weights whose largest and smallest differ by more than [`crate::problem::MAX_WEIGHT`]:
    /// the lighter points fall below the rounding of the normal equations.
    #[error("the weights span a ratio of {} (measurement {heavy} has {}, measurement {light} has {}); beyond {:e} the lighter points are lost in rounding and the pose is not determined by them: rescale the weights or drop the lighter points", surfaces::limits::short(heavy_weight / light_weight), surfaces::limits::short(*heavy_weight), surfaces::limits::short(*light_weight), crate::problem::MAX_WEIGHT)]
    WeightRatio {
        /// The measurement of the largest weight.
        heavy: usize,
        /// Its weight.
        heavy_weight: f64,
        /// The measurement of the smallest weight.
        light: usize,
        /// Its weight.
        light_weight: f64,
    },
    /// A face id that the model does not have.
    #[error("measurement {index} names face '{face}', which the model does not have (faces: {available})")]
    UnknownFace {
        /// Index of the measurement.
        index: usize,
        /// The face id.
        face: String,
        /// The model's face ids.
        available: String,
    },
    /// An invalid option.
    #[error("option {name} = {value}: {reason}")]
    BadOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: String,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// An algorithm name that the registry does not have.
    #[error("unknown algorithm '{name}'; expected one of {expected}")]
    UnknownAlgorithm {
        /// The name given.
        name: String,
        /// The names known.
        expected: String,
    },
    /// Arguments whose lengths do not fit together (warm starts per point, the foot-point
    /// solvers of another model, a re-assignment of the faces).
    #[error("{got} {what} for {expected}")]
    Mismatch {
        /// What was given ("warm starts", …).
        what: &'static str,
        /// How many were given.
        got: usize,
        /// What they are for ("12 points", …).
        expected: String,
    },
    /// The model's size gives the motions no metric (a zero or non-finite length scale).
    #[error("the model's size gives no metric: {0}")]
    Metric(#[source] lie::Error),
    /// The model itself: a face it does not have, a symmetry it cannot give.
    #[error("the model: {0}")]
    Model(#[source] Box<surfaces::Error>),
    /// The contact face of 2.5D localization is not a plane of the model on a table at a
    /// finite height.
    #[error("contact face '{face}': {reason}")]
    ContactFace {
        /// The face id given.
        face: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A measured face that 2.5D localization cannot use: not perpendicular to the table.
    #[error("face '{face}' is not perpendicular to the contact face '{contact}': 2.5D localization needs vertical faces (planes normal to the table, cylinders and extrusions along its normal); use 3-D localization for this data")]
    NotVertical {
        /// The measured face.
        face: String,
        /// The contact face.
        contact: String,
    },
    /// Too few points are left after robust weighting, trimming or gating to determine the
    /// motions.
    #[error("{kept} of {of} points kept ({cause}); widen the distance gate, the trim fraction or the scale, or start nearer")]
    TooFewKept {
        /// Points kept.
        kept: usize,
        /// Points given.
        of: usize,
        /// Why they cannot determine the pose.
        #[source]
        cause: Box<Error>,
    },
    /// The nearest-face assignment of unlabelled points did not settle.
    #[error("the nearest-face assignment of the unlabelled points did not settle in {rounds} rounds of the fit; give a closer start (--init) or label more points")]
    AssignmentUnsettled {
        /// Rounds run.
        rounds: usize,
    },
    /// No start of a global search (or none given) converged.
    #[error("{0}")]
    NoStart(&'static str),
    /// An invariant of the library that did not hold: a bug, reported rather than a panic.
    #[error("internal error: {0} (please report this with the input)")]
    Internal(&'static str),
    /// A robust kernel name that is not known.
    #[error("unknown robust kernel {name:?}: use huber, cauchy, tukey or geman-mcclure")]
    UnknownKernel {
        /// The name given.
        name: String,
    },
    /// A strategy could not propose a step (e.g. its convex subproblem has no solution); the
    /// strategy keeps the typed cause (e.g. `envelope::Error::Solver` with clarabel's status).
    #[error("strategy {strategy}: {message}")]
    Strategy {
        /// The strategy's name.
        strategy: &'static str,
        /// What went wrong.
        message: String,
    },
    /// An error from the foot-point layer.
    #[error(transparent)]
    Homing(#[from] homing::Error),
}

impl From<surfaces::Error> for Error {
    fn from(e: surfaces::Error) -> Self {
        Self::Model(Box::new(e))
    }
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, Error>;
