//! Analysis: the weights of the space's object closest to a target (5.5.2).

mod annealing;
mod cyclic;
mod iterative;
mod least_squares;
pub mod options;
mod projection;
mod refine;

pub use iterative::PhaseReport;
pub use options::{Options, Stop};

use std::fmt;

use crate::control::Control;
use crate::error::{CoreError, Result};
use crate::space::Space;

/// An analysis method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// `least_squares` for linear l2 spaces, `projection` for other linear ones.
    Auto,
    /// The exact least-squares solution of a linear morph with l2.
    LeastSquares,
    /// The seed's black-box method for linear spaces: axis projections and M+ (5.5.3).
    Projection,
    /// Cyclic line minimisation along morph lines to the bases (eq. 5.33).
    Cyclic,
    /// Simulated annealing along morph lines (eq. 5.34, 5.35).
    Annealing,
}

impl Method {
    /// The stable API name.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::LeastSquares => "least_squares",
            Method::Projection => "projection",
            Method::Cyclic => "cyclic",
            Method::Annealing => "annealing",
        }
    }

    /// Parses the API name.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "auto" => Some(Method::Auto),
            "least_squares" => Some(Method::LeastSquares),
            "projection" => Some(Method::Projection),
            "cyclic" => Some(Method::Cyclic),
            "annealing" => Some(Method::Annealing),
            _ => None,
        }
    }

    /// All API names.
    pub const NAMES: &'static [&'static str] =
        &["auto", "least_squares", "projection", "cyclic", "annealing"];

    /// Whether the method is iterative (takes [`Options`]).
    pub fn is_iterative(self) -> bool {
        matches!(self, Method::Cyclic | Method::Annealing)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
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
            Method::Auto => Method::Cyclic,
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
        self.check_values(target).map_err(|e| e.within("object"))?;
        match self.resolve_method(method)? {
            Method::LeastSquares => self.analyze_least_squares(target),
            Method::Projection => self.analyze_projection(target, control),
            m @ (Method::Cyclic | Method::Annealing) => {
                self.analyze_iterative(target, m, options, control)
            }
            Method::Auto => unreachable!("resolve_method never returns Auto"),
        }
    }

    fn analyze_iterative(
        &self,
        target: &[f64],
        method: Method,
        options: &Options,
        control: &Control,
    ) -> Result<Analysis> {
        options.validate()?;
        let mut run = iterative::Run::new(self, target, control, options);
        let outcome = match method {
            Method::Cyclic => cyclic::cyclic(&mut run),
            _ => annealing::annealing(&mut run),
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
        let (weights, distance, stopped) = if options.refine && !stopped.on_budget() {
            let r = refine::refine(&mut run, &weights, method_distance.max(f64::MIN_POSITIVE))?;
            phases.push(r.report);
            (r.weights, r.distance, r.stop)
        } else {
            // What the user gets is synthesis at the weights, measured.
            let s = self.synthesize_chain(&weights)?;
            run.progress.morph_evaluations += s.morph_calls;
            let d = self.distance().distance(&s.values, target);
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
