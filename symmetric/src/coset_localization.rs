//! [`symmetric_localize`]: the driver of `localize` run with a symmetric update over 𝓜0, and the
//! result as a coset gG0.

use crate::error::{Error, Result};
use crate::line_search::LineSearch;
use crate::update::{Algorithm, SymmetricUpdate};
use lie::{CosetDistance, CosetSpace, Subalgebra, Twist, SE3};
use localize::{LocalizeOptions, LocalizeResult, Observer, Problem, RelativeTest};

/// Where 𝒢0 comes from.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Symmetry {
    /// From the measured faces ([`Problem::symmetry`]): the intersection of their symmetry
    /// subalgebras in the model frame.
    #[default]
    Auto,
    /// 𝒢0 = {0}: localize on all of SE(3); symmetric data then end `Degenerate`.
    None,
    /// A given subalgebra (model frame); it must be closed under the bracket.
    Given(Subalgebra<f64>),
}

/// Options of a symmetric localization run.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SymmetricOptions {
    /// The driver's options. The default uses the paper's two-sided relative test
    /// (|1 − ε_{k+1}/ε_k| ≤ δ, Algorithm 2 step 6) with the objective floor of `localize`.
    pub local: LocalizeOptions,
    /// Where 𝒢0 comes from.
    pub symmetry: Symmetry,
    /// The ball radius α of eq. 15, a length: a step may move the points by at most α (RMS, to
    /// first order). With FSL it gives "FSL with bound constraints"; SFSL
    /// defaults to ρ/2 ([`crate::DEFAULT_BALL_FRACTION`]); TSL and STSL ignore it.
    pub ball_radius: Option<f64>,
    /// Overrides the algorithm's line search.
    pub line_search: Option<LineSearch>,
    /// Compute foot points on the untrimmed surfaces of the symmetric faces (default true): the
    /// symmetry G0 belongs to the whole surface, and a trim box breaks it (points beyond a plane
    /// patch's edge would be pulled onto the edge, which creates false minima along G0).
    pub untrim_symmetric_faces: bool,
}

impl Default for SymmetricOptions {
    fn default() -> Self {
        Self {
            local: LocalizeOptions::new().with_relative_test(RelativeTest::Change),
            symmetry: Symmetry::Auto,
            ball_radius: None,
            line_search: None,
            untrim_symmetric_faces: true,
        }
    }
}

impl SymmetricOptions {
    /// The defaults, as the start of a builder chain.
    pub fn new() -> Self {
        Self::default()
    }
    /// With these executor options.
    pub fn with_local(mut self, local: LocalizeOptions) -> Self {
        self.local = local;
        self
    }
    /// With 𝒢0 from here.
    pub fn with_symmetry(mut self, symmetry: Symmetry) -> Self {
        self.symmetry = symmetry;
        self
    }
    /// With this ball radius α.
    pub fn with_ball_radius(mut self, radius: Option<f64>) -> Self {
        self.ball_radius = radius;
        self
    }
    /// With this line search instead of the algorithm's.
    pub fn with_line_search(mut self, line_search: LineSearch) -> Self {
        self.line_search = Some(line_search);
        self
    }
    /// With the foot points on the untrimmed symmetric faces (true, the default) or not.
    pub fn with_untrimmed_symmetric_faces(mut self, untrim: bool) -> Self {
        self.untrim_symmetric_faces = untrim;
        self
    }

    /// Rejects a non-positive or non-finite ball radius, a given 𝒢0 that is not a subalgebra,
    /// and the driver's invalid options.
    pub fn validate(&self) -> Result<()> {
        self.local.validate()?;
        if let Some(a) = self.ball_radius {
            if !(a.is_finite() && a > 0.0) {
                return Err(Error::BadBallRadius(a));
            }
        }
        if let Symmetry::Given(g) = &self.symmetry {
            if !g.is_closed_under_bracket() {
                return Err(Error::NotASubgroup { dim: g.dim() });
            }
        }
        Ok(())
    }
}

/// A symmetric localization result: the coset gG0.
#[derive(Debug, Clone)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SymmetricResult {
    /// The driver's result; `run.pose` is the last iterate g^k.
    pub run: LocalizeResult,
    /// The representative of the coset that keeps the initial pose's component along G0:
    /// g_init·exp(m̂) with g_init⁻¹ g^k = exp(m̂)·exp(λ̂), m ∈ 𝓜0, λ ∈ 𝒢0 (thesis eq. 4.8). When
    /// that split does not converge (far from the initial coset) it is g^k itself.
    pub representative: SE3<f64>,
    /// The twists the result leaves free, model frame: a basis of 𝒢0, then any further motions
    /// the points could not determine inside 𝓜0 (`run.status` is then `Degenerate`).
    pub free_twists: Vec<Twist<f64>>,
    #[cfg_attr(feature = "serde", serde(skip))]
    coset: CosetSpace<f64>,
}

impl SymmetricResult {
    /// 𝒢0.
    pub fn g0(&self) -> &Subalgebra<f64> {
        self.coset.g0()
    }
    /// 𝓜0, the complement the steps moved in.
    pub fn m0(&self) -> &Subalgebra<f64> {
        self.coset.m0()
    }
    /// The homogeneous space SE(3)/G0 of the result.
    pub fn coset_space(&self) -> &CosetSpace<f64> {
        &self.coset
    }
    /// The distance between the result's coset and gG0 (e.g. a true pose).
    pub fn distance_to(&self, g: &SE3<f64>) -> CosetDistance<f64> {
        self.coset.distance(&self.representative, g)
    }
}

/// Localizes the problem's points on SE(3)/G0 with `algorithm`, from `initial`.
///
/// 𝒢0 is derived from the measured faces unless `options.symmetry` says otherwise. The update
/// moves in a complement 𝓜0 that Ad(G0) maps onto itself (the metric-orthogonal complement about
/// the point of the symmetry axes nearest the points, [`lie::Subalgebra::reductive_complement`]),
/// so that starting from g·exp(λ̂), λ ∈ 𝒢0, gives the iterates g_k·exp(λ̂) exactly; the driver
/// tests degeneracy inside 𝓜0. With 𝒢0 = {0} this is regular localization with a TSL (Tangent-like)
/// or FSL (Hong-Tan-like) update.
pub fn symmetric_localize(
    problem: &Problem,
    algorithm: Algorithm,
    initial: &SE3<f64>,
    options: &SymmetricOptions,
    observer: Option<&mut dyn Observer>,
) -> Result<SymmetricResult> {
    options.validate()?;
    let extended;
    let problem = if options.untrim_symmetric_faces {
        extended = problem.with_symmetric_faces_untrimmed()?;
        &extended
    } else {
        problem
    };
    let l = problem.length_scale();
    let g0 = match &options.symmetry {
        Symmetry::Auto => problem.symmetry().clone(),
        Symmetry::None => Subalgebra::trivial(l)?,
        Symmetry::Given(g) => g.with_length_scale(l)?,
    };
    // 𝓜0: the complement that Ad(G0) maps onto itself (about the symmetry axis nearest the
    // points), so that the iterates commute with the symmetry; the metric complement otherwise.
    let near = initial.inverse_act_point(&problem.centroid());
    let coset = CosetSpace::reductive(g0, &near);
    let mut update = SymmetricUpdate::new(algorithm, coset.m0().basis(), options.ball_radius);
    if let Some(ls) = options.line_search {
        update = update.with_line_search(ls);
    }
    let run = localize::localize(problem, &mut update, initial, &options.local, observer)?;
    let representative = match coset.split(&(initial.inverse() * run.pose)) {
        Ok((m, _)) => *initial * SE3::exp(&m),
        Err(_) => run.pose,
    };
    let mut free_twists = coset.g0().basis();
    free_twists.extend(run.free_twists.iter().copied());
    Ok(SymmetricResult {
        run,
        representative,
        free_twists,
        coset,
    })
}
