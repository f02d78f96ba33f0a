//! The convex subproblem of one engine iteration, solved by clarabel:
//! minimize ½ xᵀPx + cᵀx subject to G x ≤ h.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

/// A solution of a subproblem and the status clarabel reached: [`SolverStatus::Solved`], or
/// [`SolverStatus::AlmostSolved`] (reduced accuracy), which callers count and report.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Solution {
    /// x.
    pub x: DVector<f64>,
    /// Solved or AlmostSolved.
    pub status: SolverStatus,
}

/// clarabel's duality-gap tolerance (absolute and relative) for a solved subproblem.
pub(crate) const GAP_TOLERANCE: f64 = 1e-12;

impl Solution {
    /// How far the optimal objective `objective` may be from the reported one: the duality-gap
    /// tolerance the solution met (clarabel's reduced tolerance when only almost solved), scaled
    /// by 1 + |objective|, times 10 for the tolerance's own rounding. A decrease the model
    /// predicts below this is not resolved by the solve.
    pub fn resolution(&self, objective: f64) -> f64 {
        let tolerance = if self.status == SolverStatus::AlmostSolved {
            let d = DefaultSettings::<f64>::default();
            d.reduced_tol_gap_abs.max(d.reduced_tol_gap_rel)
        } else {
            GAP_TOLERANCE
        };
        10.0 * tolerance * (1.0 + objective.abs())
    }
}

/// Why a subproblem has no solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SubproblemError {
    /// clarabel refused the problem data (dimensions, settings).
    #[error("clarabel refused the subproblem: {0}")]
    Setup(String),
    /// clarabel ended with this status (infeasible, iteration limit, numerical error, …).
    #[error("clarabel ended with {0:?}")]
    Status(SolverStatus),
}

/// A convex QP/LP with inequality constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Subproblem {
    /// The quadratic term P (n × n, symmetric positive semidefinite), or `None` for an LP.
    p: Option<DMatrix<f64>>,
    /// The linear term c.
    c: DVector<f64>,
    /// Rows of G.
    g: Vec<DVector<f64>>,
    /// Right-hand sides h.
    h: Vec<f64>,
    /// A constant added to the objective (it does not change the solution, only the model
    /// value [`Subproblem::objective`] reports).
    constant: f64,
}

impl Subproblem {
    /// An empty problem in n variables.
    pub fn new(n: usize) -> Self {
        Self {
            p: None,
            c: DVector::zeros(n),
            g: Vec::new(),
            h: Vec::new(),
            constant: 0.0,
        }
    }

    /// The number of variables.
    pub fn variables(&self) -> usize {
        self.c.len()
    }

    /// Sets the cost of variable `i` (the linear term c_i); an index beyond the variables is
    /// ignored.
    pub fn set_cost(&mut self, i: usize, value: f64) {
        if let Some(x) = self.c.get_mut(i) {
            *x = value;
        }
    }

    /// Sets the whole linear term c (its length is the number of variables).
    pub fn set_costs(&mut self, c: DVector<f64>) {
        self.c = c;
    }

    /// Adds α a to the linear term: c ← c + α a (a of the variables' length).
    pub fn add_costs(&mut self, alpha: f64, a: &DVector<f64>) {
        if a.len() == self.c.len() {
            self.c.axpy(alpha, a, 1.0);
        }
    }

    /// Adds a constant to the objective (the model's value at x = 0), so that
    /// [`Subproblem::objective`] is the model value and not only its variable part.
    pub fn add_constant(&mut self, value: f64) {
        self.constant += value;
    }

    /// Sets the quadratic term P (n × n, symmetric positive semidefinite): a QP.
    pub fn set_quadratic(&mut self, p: DMatrix<f64>) {
        self.p = Some(p);
    }

    /// Adds the constraint aᵀx ≤ b.
    pub fn leq(&mut self, a: DVector<f64>, b: f64) {
        self.g.push(a);
        self.h.push(b);
    }

    /// The objective at x: ½ xᵀPx + cᵀx plus the constant.
    pub fn objective(&self, x: &DVector<f64>) -> f64 {
        let q = self.p.as_ref().map_or(0.0, |p| 0.5 * x.dot(&(p * x)));
        q + self.c.dot(x) + self.constant
    }

    /// Solves it; `Err` carries clarabel's status when it is neither solved nor almost solved.
    pub fn solve(&self) -> Result<Solution, SubproblemError> {
        let n = self.c.len();
        let p = match &self.p {
            Some(p) => {
                let rows: Vec<Vec<f64>> = (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| if j >= i { p[(i, j)] } else { 0.0 })
                            .collect()
                    })
                    .collect();
                CscMatrix::from(&rows)
            }
            None => CscMatrix::zeros((n, n)),
        };
        let a_rows: Vec<Vec<f64>> = self.g.iter().map(|r| r.iter().copied().collect()).collect();
        let a = CscMatrix::from(&a_rows);
        let cones = [SupportedConeT::NonnegativeConeT(self.h.len())];
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: GAP_TOLERANCE,
            tol_gap_rel: GAP_TOLERANCE,
            tol_feas: 1e-12,
            max_iter: 400,
            ..DefaultSettings::default()
        };
        let c: Vec<f64> = self.c.iter().copied().collect();
        let mut solver = DefaultSolver::new(&p, &c, &a, &self.h, &cones, settings)
            .map_err(|e| SubproblemError::Setup(format!("{e:?}")))?;
        solver.solve();
        match solver.solution.status {
            status @ (SolverStatus::Solved | SolverStatus::AlmostSolved) => Ok(Solution {
                x: DVector::from_vec(solver.solution.x.clone()),
                status,
            }),
            s => Err(SubproblemError::Status(s)),
        }
    }
}
