//! Options and budgets of the iterative analyses (5.5.4).

use std::time::{Duration, Instant};

use crate::error::{CoreError, Result};

/// Options of `cyclic` and `annealing` (and the refinement after them).
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Cyclic search stops when a full cycle lowers the distance by less than
    /// `tolerance` times the first approximation's distance; refinement when
    /// a sweep lowers it by less than `tolerance` times the current distance.
    pub tolerance: f64,
    /// Cycles of the seed's scheme at most (cyclic search crawls in spaces
    /// that do not compose exactly, where refinement then takes over).
    pub max_cycles: u64,
    /// Morph evaluations allowed over all phases.
    pub max_evaluations: u64,
    /// Wall-clock seconds allowed over all phases.
    pub max_seconds: f64,
    /// Minimise d(synthesis(weights), C) directly after the seed's scheme.
    pub refine: bool,
    /// Annealing: kT at the start; `None` takes a tenth of the first
    /// approximation's distance, so that the schedule is scale-free.
    pub initial_temperature: Option<f64>,
    /// Annealing: kT is multiplied by this after every step.
    pub cooling: f64,
    /// Annealing: the random generator's seed (same seed, same result).
    pub seed: u64,
    /// Annealing: the range x of eq. 5.34 is drawn from.
    pub range: (f64, f64),
    /// Gauss-Newton: restarts at most, when refinement ends above 1e-8 of
    /// the target's size (two closest bases, cyclic search, other bases).
    /// Two by default: a refinement each, where the cyclic search that
    /// would come third costs several refinements and rescued no target of
    /// the benchmark to success; but every target off the space pays them.
    pub restarts: u64,
}

/// Most restarts an analysis may ask for: one per base of a big space and
/// the cyclic search, each bounded by the budget anyway.
pub const RESTARTS_MAX: u64 = 64;

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-8,
            max_cycles: 5,
            max_evaluations: 200_000,
            max_seconds: 600.0,
            refine: true,
            initial_temperature: None,
            cooling: 0.995,
            seed: 0,
            range: (0.0, 1.0),
            restarts: 2,
        }
    }
}

impl Options {
    /// Checks ranges, naming the option.
    pub fn validate(&self) -> Result<()> {
        let bad = |f: &str, r: &str| Err(CoreError::invalid(format!("options.{f}"), r.to_string()));
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return bad("tolerance", "must be a finite number >= 0");
        }
        if self.max_cycles == 0 {
            return bad("max_cycles", "must be at least 1");
        }
        if self.max_evaluations == 0 {
            return bad("max_evaluations", "must be at least 1");
        }
        if !(self.max_seconds.is_finite() && self.max_seconds > 0.0) {
            return bad("max_seconds", "must be a positive number");
        }
        if let Some(t) = self.initial_temperature {
            if !(t.is_finite() && t > 0.0) {
                return bad("initial_temperature", "must be a positive number");
            }
        }
        if !(self.cooling > 0.0 && self.cooling < 1.0) {
            return bad("cooling", "must lie strictly between 0 and 1");
        }
        if self.restarts > RESTARTS_MAX {
            return bad("restarts", &format!("must be at most {RESTARTS_MAX}"));
        }
        if !(self.range.0.is_finite() && self.range.1.is_finite() && self.range.0 < self.range.1) {
            return bad("range", "must be two finite numbers [lo, hi] with lo < hi");
        }
        Ok(())
    }
}

crate::named_enum! {
    /// Why an iterative analysis stopped.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Stop {
        /// The last cycle improved by less than the tolerance (or the target was hit).
        Converged = "converged",
        /// `max_cycles` of the seed's scheme were run (refinement goes on from there).
        MaxCycles = "max_cycles",
        /// `max_evaluations` was reached.
        MaxEvaluations = "max_evaluations",
        /// `max_seconds` passed.
        MaxSeconds = "max_seconds",
        /// The method's point lay beyond [`crate::space::MAX_WEIGHT`]: the
        /// result is the point on the way from the centroid to it where
        /// the largest weight reaches the bound.
        WeightBound = "weight_bound",
    }
}

impl Stop {
    /// True for a stop on a budget (evaluations or time), not on convergence.
    pub fn on_budget(self) -> bool {
        matches!(self, Stop::MaxEvaluations | Stop::MaxSeconds)
    }
}

/// Evaluation and time budget shared by the phases of one analysis.
#[derive(Debug)]
pub(crate) struct Budget {
    max_evaluations: u64,
    deadline: Instant,
    /// Why the budget ran out, once it has.
    pub(crate) exhausted: Option<Stop>,
}

impl Budget {
    pub(crate) fn new(o: &Options) -> Self {
        Budget {
            max_evaluations: o.max_evaluations,
            deadline: Instant::now() + Duration::from_secs_f64(o.max_seconds.min(1e9)),
            exhausted: None,
        }
    }

    /// Errors with `BudgetExhausted` once `evaluations` reach the limit or the
    /// deadline passes.
    pub(crate) fn check(&mut self, evaluations: u64) -> Result<()> {
        if self.exhausted.is_none() {
            if evaluations >= self.max_evaluations {
                self.exhausted = Some(Stop::MaxEvaluations);
            } else if Instant::now() >= self.deadline {
                self.exhausted = Some(Stop::MaxSeconds);
            }
        }
        match self.exhausted {
            Some(_) => Err(CoreError::BudgetExhausted),
            None => Ok(()),
        }
    }
}
