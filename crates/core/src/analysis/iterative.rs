//! What the iterative analyses share: counted, budgeted, cancelable morph and
//! distance evaluations, line searches along morph lines (the seed's w), and
//! the best point found so far.

use super::options::{Budget, Options, Stop};
use crate::control::{Control, Progress};
use crate::error::{CoreError, Result};
use crate::line;
use crate::space::Space;
use crate::synthesis::Chain;

/// One phase's share of an analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseReport {
    /// `cyclic`, `annealing`, `linear_start` (of `gauss_newton`), `refine`,
    /// `least_squares` or `projection`.
    pub name: &'static str,
    /// Morph evaluations of this phase.
    pub morph_evaluations: u64,
    /// Distance evaluations of this phase.
    pub distance_evaluations: u64,
    /// The distance this phase ended on.
    pub distance: f64,
    /// Cycles, sweeps, annealing steps or axes.
    pub steps: u64,
}

/// Where a phase ended: its weights and distance, why, and its report.
#[derive(Debug)]
pub(crate) struct Outcome {
    pub weights: Vec<f64>,
    pub distance: f64,
    pub stop: Stop,
    pub report: PhaseReport,
}

/// The state of one iterative analysis.
pub(crate) struct Run<'a> {
    pub space: &'a Space,
    pub target: &'a [f64],
    pub control: &'a Control,
    pub options: &'a Options,
    pub progress: Progress,
    pub budget: Budget,
    phase_start: (u64, u64),
}

impl<'a> Run<'a> {
    pub fn new(
        space: &'a Space,
        target: &'a [f64],
        control: &'a Control,
        options: &'a Options,
    ) -> Self {
        Run {
            space,
            target,
            control,
            options,
            progress: Progress::default(),
            budget: Budget::new(options),
            phase_start: (0, 0),
        }
    }

    /// Starts a phase: progress reports it, its evaluations count from here.
    pub fn begin(&mut self, name: &'static str) {
        self.progress.phase = name;
        self.progress.step = 0;
        self.phase_start = (
            self.progress.morph_evaluations,
            self.progress.distance_evaluations,
        );
    }

    /// Why the run stopped once the budget ran out (evaluations or time).
    pub fn budget_stop(&self) -> Stop {
        self.budget.exhausted.unwrap_or(Stop::MaxEvaluations)
    }

    /// The report of the phase begun last.
    pub fn end(&self, name: &'static str, distance: f64, steps: u64) -> PhaseReport {
        PhaseReport {
            name,
            morph_evaluations: self.progress.morph_evaluations - self.phase_start.0,
            distance_evaluations: self.progress.distance_evaluations - self.phase_start.1,
            distance,
            steps,
        }
    }

    /// d(m(a, b, t), C) with m(a, b, t) written into `out`, counted, budgeted
    /// and polled for cancellation.
    pub fn morph_distance(&mut self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) -> Result<f64> {
        self.budget.check(self.progress.morph_evaluations)?;
        let made = self
            .space
            .morph()
            .morph_into(self.space.shape(), a, b, t, out);
        self.progress.morph_evaluations += 1;
        match made {
            Ok(()) => self.distance(out),
            Err(e) => unreachable_point(e),
        }
    }

    /// d(x, C), counted and polled.
    pub fn distance(&mut self, x: &[f64]) -> Result<f64> {
        let d = self.space.distance().distance(x, self.target);
        self.progress.distance_evaluations += 1;
        self.control.poll(&self.progress)?;
        Ok(d)
    }

    /// Synthesis (eq. 5.31) at `weights` and its distance to C.
    pub fn synthesis_distance(&mut self, weights: &[f64]) -> Result<(Vec<f64>, f64)> {
        self.budget.check(self.progress.morph_evaluations)?;
        // Past the weight bound is outside what analysis returns.
        if crate::space::first_beyond_weight_bound(weights).is_some() {
            return Ok((vec![], UNREACHABLE));
        }
        let s = match self.space.synthesize_chain(weights) {
            Ok(s) => s,
            Err(e) => {
                self.progress.morph_evaluations += 1;
                return Ok((vec![], unreachable_point(e)?));
            }
        };
        self.progress.morph_evaluations += s.morph_calls;
        let d = self.distance(&s.values)?;
        Ok((s.values, d))
    }

    /// The synthesis chain at `weights` (any positive sum, see
    /// `Space::chain`), counted, budgeted and polled; no distance.
    pub fn chain(
        &mut self,
        weights: &[f64],
        reuse: Option<&Chain>,
        record: bool,
    ) -> Result<(Vec<f64>, Option<Chain>)> {
        self.budget.check(self.progress.morph_evaluations)?;
        if let Some(bad) = weights.iter().find(|w| !w.is_finite()) {
            return Err(CoreError::invalid(
                "weights",
                format!("{bad} is not finite"),
            ));
        }
        let (s, chain) = self.space.chain(weights, reuse, record)?;
        self.progress.morph_evaluations += s.morph_calls;
        self.control.poll(&self.progress)?;
        Ok((s.values, chain))
    }

    /// Records a candidate for the best point so far.
    pub fn offer(&mut self, distance: f64, weights: &[f64]) {
        if distance < self.progress.best_distance {
            self.progress.best_distance = distance;
            self.progress.best_weights = weights.to_vec();
        }
    }

    /// w(a, b, C): the t minimising d(m(a, b, t), C), minima outside [0, 1]
    /// included. The object there is left in `best`; returns (t, distance).
    pub fn line(&mut self, a: &[f64], b: &[f64], best: &mut [f64]) -> Result<(f64, f64)> {
        let mut scratch = vec![0.0; a.len()];
        let mut found = (0.0, f64::INFINITY);
        let r = line::minimize(
            |t| {
                let d = self.morph_distance(a, b, t, &mut scratch)?;
                if d < found.1 {
                    found = (t, d);
                    best.copy_from_slice(&scratch);
                }
                Ok(d * d)
            },
            line::DEFAULT_TOL,
        );
        match r {
            // Out of budget mid-search: the best point of the search stands.
            Err(CoreError::BudgetExhausted) if found.1.is_finite() => Ok(found),
            Err(e) => Err(e),
            Ok(_) => Ok(found),
        }
    }
}

/// The distance a search gives a point the morph cannot make (an intrinsic
/// morph whose edge lengths would turn negative far out on a line): no
/// object of the space is there, so the point is as far as any finite
/// distance can square to, and the search goes elsewhere. Every morph's
/// failure means the same: a point not taken. Other errors stand.
pub(crate) const UNREACHABLE: f64 = 1e150;

fn unreachable_point(e: CoreError) -> Result<f64> {
    match e {
        CoreError::Morph { .. } => Ok(UNREACHABLE),
        e => Err(e),
    }
}

/// (1 - t) w + t e_k: the weights of m(C, B_k, t) when C has weights w.
pub(crate) fn step_weights(w: &mut [f64], k: usize, t: f64) {
    for x in w.iter_mut() {
        *x *= 1.0 - t;
    }
    w[k] += t;
}
