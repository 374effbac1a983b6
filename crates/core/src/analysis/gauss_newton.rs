//! Gauss-Newton analysis for non-linear spaces (issue 15): start from the
//! least-squares weights of the bases taken as plain vectors (the linear
//! space through the same bases, one pass and no morph), or from the best
//! base if one is closer, then Levenberg-Marquardt on the synthesis
//! residual (`refine`). For moderate deformations the linear start lands
//! near the answer, where Gauss-Newton converges quadratically on targets
//! that lie in the space; the seed's line searches need hundreds of morphs
//! to get there.

use super::iterative::{Outcome, Run};
use super::least_squares::project_differences;
use super::options::Stop;
use crate::error::{CoreError, Result};
use crate::space::weights_from_coordinates;

/// The start: the better of the linear least-squares weights (one
/// synthesis) and the closest base (no morph). Reported as the phase
/// `linear_start`.
pub(crate) fn linear_start(run: &mut Run) -> Result<Outcome> {
    run.begin("linear_start");
    let space = run.space;
    let (b, _) = project_differences(space.bases(), run.target);
    let linear = weights_from_coordinates(&space.linear_factor().solve(&b));
    let mut best = (f64::INFINITY, linear.clone());
    for k in 0..space.base_count() {
        let d = run.distance(space.base(k))?;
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
    Ok(Outcome {
        report: run.end("linear_start", distance, 1),
        weights,
        distance,
        stop,
    })
}
