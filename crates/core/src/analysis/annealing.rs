//! Simulated annealing in a morph space (5.5.4, eq. 5.34, 5.35): random
//! steps along the morph line to the next base, accepted with the Metropolis
//! probability under a geometric cooling schedule; the best object is kept.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::cyclic::first_approximation;
use super::iterative::{step_weights, Outcome, Run};
use super::options::Stop;
use crate::error::{CoreError, Result};

/// Annealing ends when kT has fallen to this fraction of its start: the
/// acceptance of any worse step is then negligible.
const FINAL_TEMPERATURE: f64 = 1e-9;

/// Runs eq. 5.34/5.35 from C0; the outcome is the best object found.
pub(crate) fn annealing(run: &mut Run) -> Result<Outcome> {
    run.begin("annealing");
    let n = run.space.base_count();
    let (mut cur, mut w, mut d) = first_approximation(run)?;
    let (mut best_w, mut best_d) = (w.clone(), d);
    let t0 = run.options.initial_temperature.unwrap_or(0.1 * d);
    let mut temp = t0;
    let mut rng = ChaCha8Rng::seed_from_u64(run.options.seed);
    let (lo, hi) = run.options.range;
    let mut cand = cur.clone();
    let mut steps = 0u64;
    let mut i = 1usize;
    let stop = loop {
        if best_d == 0.0 || temp <= FINAL_TEMPERATURE * t0 || t0 <= 0.0 {
            break Stop::Converged;
        }
        let k = (i + 1) % n;
        i += 1;
        let x: f64 = rng.gen_range(lo..hi);
        // D = m(C_(i-1), B_k, x), eq. 5.34.
        let dd = match run.morph_distance(&cur, run.space.base(k), x, &mut cand) {
            Ok(v) => v,
            Err(CoreError::BudgetExhausted) => break run.budget_stop(),
            Err(e) => return Err(e),
        };
        // p = exp(-(d(C, D) - d(C, C_(i-1))) / kT), eq. 5.35 (always for a better D).
        let u: f64 = rng.gen();
        if dd < d || u < (-(dd - d) / temp).exp() {
            std::mem::swap(&mut cur, &mut cand);
            step_weights(&mut w, k, x);
            d = dd;
            if d < best_d {
                best_w.copy_from_slice(&w);
                best_d = d;
                run.offer(d, &w);
            }
        }
        temp *= run.options.cooling;
        steps += 1;
        run.progress.step = steps;
        run.progress.temperature = temp;
    };
    let report = run.end("annealing", best_d, steps);
    Ok(Outcome {
        weights: best_w,
        distance: best_d,
        stop,
        report,
    })
}
