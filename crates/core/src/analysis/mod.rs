//! Analysis: the weights of the space's object closest to a target (5.5.2).

mod annealing;
mod cyclic;
mod gauss_newton;
mod iterative;
pub(crate) mod least_squares;
pub mod options;
mod projection;
mod refine;

pub use iterative::PhaseReport;
pub use least_squares::LeastSquares;
pub use options::{Options, Stop};
pub use projection::Projection;

use crate::control::Control;
use crate::error::{CoreError, Result};
use crate::space::Space;

crate::named_enum! {
    /// An analysis method.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum Method {
        /// `least_squares` for linear l2 spaces, `projection` for other linear ones.
        Auto = "auto",
        /// The exact least-squares solution of a linear morph with l2.
        LeastSquares = "least_squares",
        /// The seed's black-box method for linear spaces: axis projections and M+ (5.5.3).
        Projection = "projection",
        /// Cyclic line minimisation along morph lines to the bases (eq. 5.33).
        Cyclic = "cyclic",
        /// Simulated annealing along morph lines (eq. 5.34, 5.35).
        Annealing = "annealing",
        /// Levenberg-Marquardt on the synthesis residual from the linear
        /// least-squares start (not in the seed; see `gauss_newton.rs`).
        GaussNewton = "gauss_newton",
    }
}

impl Method {
    /// Whether the method is iterative (takes [`Options`]).
    pub fn is_iterative(self) -> bool {
        matches!(
            self,
            Method::Cyclic | Method::Annealing | Method::GaussNewton
        )
    }
}

/// What an analysis found.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The method that ran (never `Auto`).
    pub method: Method,
    /// Barycentric weights x0..x(n-1), summing to 1.
    pub weights: Vec<f64>,
    /// Coordinates x1..x(n-1) with B0 as zero.
    pub coordinates: Vec<f64>,
    /// d(C, synthesis at `weights`): what the user gets.
    pub distance: f64,
    /// The distance of the method's own final object (for cyclic and
    /// annealing the object reached along morph lines, before refinement).
    pub method_distance: f64,
    /// Each phase's evaluations and distance (the method, then `refine`).
    pub phases: Vec<PhaseReport>,
    /// Why the analysis ended.
    pub stopped: Stop,
    /// Black-box morph evaluations used by this analysis (cached work excluded).
    pub morph_evaluations: u64,
    /// Distance evaluations used by this analysis.
    pub distance_evaluations: u64,
}

impl Space {
    /// The method `Auto` stands for on this space, or an error naming why the
    /// requested one does not apply.
    pub fn resolve_method(&self, method: Method) -> Result<Method> {
        let resolved = match method {
            Method::Auto if self.is_linear() && self.distance().is_l2() => Method::LeastSquares,
            Method::Auto if self.is_linear() => Method::Projection,
            // Not the seed's choice: on the issue-15 benchmark (crates/core
            // README) it reaches rounding level in a small fraction of the
            // morphs the refined cyclic search needs.
            Method::Auto => Method::GaussNewton,
            m => m,
        };
        match resolved {
            Method::LeastSquares if !(self.is_linear() && self.distance().is_l2()) => {
                Err(CoreError::NotApplicable {
                    method: resolved.as_str().into(),
                    reason: format!(
                        "least squares needs the linear morph with the l2 distance, this space has `{}` with `{}`",
                        self.morph().name(),
                        self.distance().name()
                    ),
                })
            }
            Method::Projection if !self.is_linear() => Err(CoreError::NotApplicable {
                method: resolved.as_str().into(),
                reason: format!(
                    "axis projection is valid only in linear spaces (5.5.3), morph `{}` is not linear",
                    self.morph().name()
                ),
            }),
            m => Ok(m),
        }
    }

    /// Finds the weights of the object of this space closest to `target`.
    /// `options` apply to the iterative methods.
    pub fn analyze(
        &self,
        target: &[f64],
        method: Method,
        options: &Options,
        control: &Control,
    ) -> Result<Analysis> {
        self.analyze_with_levels(target, None, method, options, control)
    }

    /// The levels of `target` where `analyze_with_levels` reads them: for
    /// least squares (`method` resolving to it) over a space of levels,
    /// when every value of `target` is one. A service makes them once per
    /// target, ahead of its analysis, and on every path, so that an object
    /// gets the same analysis bit for bit whichever way it came.
    pub fn target_levels(
        &self,
        method: Method,
        target: &[f64],
    ) -> Option<crate::levels::TargetLevels> {
        match self.resolve_method(method) {
            Ok(Method::LeastSquares) if self.linear_levels().is_some() => {
                crate::levels::TargetLevels::of(target)
            }
            _ => None,
        }
    }

    /// `analyze`, with the target's levels where the caller made them
    /// (`TargetLevels::of(target)`, say while the target was decoded): least
    /// squares over a space of levels then reads the target as levels (see
    /// `crate::levels`). Levels of another length are ignored; levels of
    /// other values give the analysis of those values.
    pub fn analyze_with_levels(
        &self,
        target: &[f64],
        levels: Option<&crate::levels::TargetLevels>,
        method: Method,
        options: &Options,
        control: &Control,
    ) -> Result<Analysis> {
        // Least squares checks the target itself, its magnitudes inside its
        // pass (one read of a big target instead of two); every other
        // method's target is checked here, before its method is resolved.
        if let Ok(Method::LeastSquares) = self.resolve_method(method) {
            return least_squares::solve(self, target, levels)
                .and_then(|a| self.bounded(a, target));
        }
        self.check_values(target).map_err(|e| e.within("object"))?;
        let method = self.resolve_method(method)?;
        let solver: Box<dyn Solver + '_> = match method {
            Method::LeastSquares => Box::new(least_squares::LeastSquares),
            Method::Projection => Box::new(projection::Projection),
            // `Auto` resolves to one of the others; taken as `gauss_newton`
            // here, so the match needs no unreachable arm.
            Method::Cyclic | Method::Annealing | Method::GaussNewton | Method::Auto => {
                Box::new(Iterative {
                    method: if method == Method::Auto {
                        Method::GaussNewton
                    } else {
                        method
                    },
                    options,
                })
            }
        };
        let analysis = solver.solve(self, target, control)?;
        self.bounded(analysis, target)
    }

    /// `analysis` with its weights within [`crate::space::MAX_WEIGHT`]:
    /// where the method's point lies beyond, the point where the line from
    /// the centroid to it meets the bound, its distance measured, and
    /// `stopped` saying so. An analysis never returns weights a synthesis
    /// refuses.
    fn bounded(&self, mut analysis: Analysis, target: &[f64]) -> Result<Analysis> {
        let Some(weights) = crate::space::bounded_weights(&analysis.weights) else {
            return Ok(analysis);
        };
        let s = self.synthesize(&weights)?;
        analysis.morph_evaluations += s.morph_calls;
        analysis.distance_evaluations += 1;
        analysis.distance = self.distance().distance(&s.values, target);
        analysis.coordinates = weights[1..].to_vec();
        analysis.weights = weights;
        analysis.stopped = Stop::WeightBound;
        Ok(analysis)
    }
}

/// An analysis method over a space, in the shape of argmin's solvers: the
/// solver holds its settings, the problem (a space and a target) is handed
/// to it, and it reports what it found with its evaluation counts.
pub trait Solver {
    /// The method this solver implements.
    fn method(&self) -> Method;
    /// The weights of the object of `space` closest to `target`.
    fn solve(&self, space: &Space, target: &[f64], control: &Control) -> Result<Analysis>;
}

/// Cyclic search (5.33), annealing (5.34, 5.35) or the linear start of
/// Gauss-Newton, then refinement: the iterative methods, with their
/// options. Gauss-Newton always refines: refinement is its method.
pub struct Iterative<'o> {
    /// `Cyclic` or `Annealing`.
    pub method: Method,
    pub options: &'o Options,
}

impl Solver for Iterative<'_> {
    fn method(&self) -> Method {
        self.method
    }

    fn solve(&self, space: &Space, target: &[f64], control: &Control) -> Result<Analysis> {
        let (method, options) = (self.method, self.options);
        options.validate()?;
        let mut run = iterative::Run::new(space, target, control, options);
        // Gauss-Newton's start also ranks the vertices, for its restarts.
        let mut vertices = vec![];
        let outcome = match method {
            Method::Annealing => annealing::annealing(&mut run),
            Method::GaussNewton => gauss_newton::linear_start(&mut run).map(|(o, v)| {
                vertices = v;
                o
            }),
            _ => cyclic::cyclic(&mut run),
        };
        let first = match outcome {
            Ok(v) => v,
            Err(CoreError::BudgetExhausted) => {
                return Err(CoreError::invalid(
                    "options.max_evaluations",
                    "the budget ended before a first approximation was found",
                ))
            }
            Err(e) => return Err(e),
        };
        let method_distance = first.distance;
        let (weights, stopped) = (first.weights, first.stop);
        let mut phases = vec![first.report];
        let refine = options.refine || method == Method::GaussNewton;
        let (weights, distance, stopped) = if refine && !stopped.on_budget() {
            let scale = method_distance.max(f64::MIN_POSITIVE);
            let mut r = refine::refine(&mut run, &weights, scale, "refine")?;
            phases.push(r.report.clone());
            if method == Method::GaussNewton {
                let restarts;
                (r, restarts) = gauss_newton::restarts(&mut run, &vertices, &weights, r)?;
                phases.extend(restarts);
            }
            (r.weights, r.distance, r.stop)
        } else {
            // What the user gets is synthesis at the weights, measured.
            let s = space.synthesize_chain(&weights)?;
            run.progress.morph_evaluations += s.morph_calls;
            let d = space.distance().distance(&s.values, target);
            run.progress.distance_evaluations += 1;
            (weights, d, stopped)
        };
        Ok(Analysis {
            method,
            coordinates: weights[1..].to_vec(),
            weights,
            distance,
            method_distance,
            phases,
            stopped,
            morph_evaluations: run.progress.morph_evaluations,
            distance_evaluations: run.progress.distance_evaluations,
        })
    }
}
