//! Gauss-Newton analysis for non-linear spaces (issue 15): start from the
//! least-squares weights of the bases taken as plain vectors (the linear
//! space through the same bases, one pass and no morph), or from the best
//! base if one is closer, then Levenberg-Marquardt on the synthesis
//! residual (`refine`). For moderate deformations the linear start lands
//! near the answer, where Gauss-Newton converges quadratically on targets
//! that lie in the space; the seed's line searches need hundreds of morphs
//! to get there.
//!
//! Guarded against local minima: when refinement ends above
//! `RESTART_ABOVE` of the target's size, it restarts (`restarts`), at most
//! `options.restarts` times, each a phase `restart`, and the best end
//! stands. A target outside the space pays those restarts too, within the
//! same budget; `restarts: 0` turns them off for data known to lie off the
//! space.

use super::iterative::{Outcome, PhaseReport, Run};
use super::least_squares::project_differences;
use super::options::Stop;
use super::{cyclic, refine};
use crate::error::{CoreError, Result};
use crate::space::weights_from_coordinates;

/// The fraction by which a restart's end must lie below the best to replace it.
const RESTART_GAIN: f64 = 1e-6;

/// A refinement ending above this fraction of the target's size restarts.
pub(crate) const RESTART_ABOVE: f64 = 1e-8;

/// The start: the better of the linear least-squares weights (one
/// synthesis) and the closest base (no morph). Reported as the phase
/// `linear_start`. Also returns the bases by distance, closest first, for
/// restarts.
pub(crate) fn linear_start(run: &mut Run) -> Result<(Outcome, Vec<(usize, f64)>)> {
    run.begin("linear_start");
    let space = run.space;
    // The target was checked before the run began.
    let b = project_differences(space.bases(), run.target, f64::INFINITY).b;
    let linear = weights_from_coordinates(&space.linear_factor().solve(&b));
    let mut best = (f64::INFINITY, linear.clone());
    let mut vertices = vec![];
    for k in 0..space.base_count() {
        let d = run.distance(space.base(k))?;
        vertices.push((k, d));
        if d < best.0 {
            let mut w = vec![0.0; space.base_count()];
            w[k] = 1.0;
            best = (d, w);
        }
    }
    let stop = match run.synthesis_distance(&linear) {
        Ok((_, d)) => {
            if d < best.0 {
                best = (d, linear);
            }
            Stop::Converged
        }
        Err(CoreError::BudgetExhausted) => run.budget_stop(),
        Err(e) => return Err(e),
    };
    let (distance, weights) = best;
    run.offer(distance, &weights);
    vertices.sort_by(|a, b| a.1.total_cmp(&b.1));
    let outcome = Outcome {
        report: run.end("linear_start", distance, 1),
        weights,
        distance,
        stop,
    };
    Ok((outcome, vertices))
}

/// A place to restart from: a vertex (base k, its distance), or the end of
/// the seed's cyclic search.
#[derive(Clone, Copy)]
enum Candidate {
    Vertex(usize, f64),
    Cyclic,
}

/// Restarts, at most `options.restarts`, while the best end so far lies
/// above `RESTART_ABOVE` of the target's size: from the two closest
/// vertices not yet the start, then from the end of the seed's cyclic
/// search (it moves along morph lines, not in the coordinates, so it can
/// leave a valley that traps refinement), then from the other vertices by
/// distance. Returns the best of `best` and the restarts, with the
/// restarts' reports (a `cyclic` phase before the restart from its end).
pub(crate) fn restarts(
    run: &mut Run,
    vertices: &[(usize, f64)],
    start: &[f64],
    mut best: Outcome,
) -> Result<(Outcome, Vec<PhaseReport>)> {
    let size = run
        .space
        .distance()
        .distance(run.target, &vec![0.0; run.target.len()]);
    let n = run.space.base_count();
    let vertex = |k: usize| {
        let mut w = vec![0.0; n];
        w[k] = 1.0;
        w
    };
    let mut candidates: Vec<Candidate> = vertices
        .iter()
        .filter(|&&(k, _)| vertex(k) != start)
        .map(|&(k, d)| Candidate::Vertex(k, d))
        .collect();
    candidates.insert(candidates.len().min(2), Candidate::Cyclic);
    let mut reports = vec![];
    for candidate in candidates.into_iter().take(run.options.restarts as usize) {
        if best.distance <= RESTART_ABOVE * size || best.stop.on_budget() {
            break;
        }
        let (from, scale) = match candidate {
            Candidate::Vertex(k, d) => (vertex(k), d),
            Candidate::Cyclic => {
                let c = match cyclic::cyclic(run) {
                    Ok(c) => c,
                    Err(CoreError::BudgetExhausted) => {
                        best.stop = run.budget_stop();
                        break;
                    }
                    Err(e) => return Err(e),
                };
                reports.push(c.report.clone());
                if c.stop.on_budget() {
                    best.stop = c.stop;
                    break;
                }
                (c.weights, c.distance)
            }
        };
        let r = refine::refine(run, &from, scale.max(f64::MIN_POSITIVE), "restart")?;
        reports.push(r.report.clone());
        // Only a clearly lower end replaces the best: near a minimum with a
        // residual the distance is flat, and two refinements into the same
        // minimum end on distances that differ by rounding, not on better
        // weights.
        if r.distance < (1.0 - RESTART_GAIN) * best.distance {
            best = r;
        } else if r.stop.on_budget() {
            best.stop = r.stop;
        }
    }
    Ok((best, reports))
}
