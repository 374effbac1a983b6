//! Cyclic line minimisation in a morph space (5.5.4, eq. 5.33): minimise
//! along the morph line from the current approximation to one base after
//! another, never constructing any other object.

use super::iterative::{step_weights, Outcome, Run};
use super::options::Stop;
use crate::error::{CoreError, Result};

/// The seed's first approximation C0 = m(B0, B1, w(B0, B1, C)), shared by
/// cyclic search and annealing: (object, weights, distance).
pub(crate) fn first_approximation(run: &mut Run) -> Result<(Vec<f64>, Vec<f64>, f64)> {
    let n = run.space.base_count();
    let mut cur = vec![0.0; run.space.shape().len()];
    let (t, d) = run.line(run.space.base(0), run.space.base(1), &mut cur)?;
    let mut w = vec![0.0; n];
    w[0] = 1.0 - t;
    w[1] = t;
    run.offer(d, &w);
    Ok((cur, w, d))
}

/// Runs eq. 5.33 until a full cycle over the bases improves the distance by
/// less than the tolerance, or the cycles or the budget end. The distance is
/// that of the method's own final object.
pub(crate) fn cyclic(run: &mut Run) -> Result<Outcome> {
    run.begin("cyclic");
    let n = run.space.base_count();
    let (mut cur, mut w, mut d) = first_approximation(run)?;
    let scale = d.max(f64::MIN_POSITIVE);
    let mut next = cur.clone();
    let mut i = 1usize; // C0 used B1; the cycle goes on with B2.
    let mut cycles = 0u64;
    let stop = loop {
        if d == 0.0 {
            break Stop::Converged;
        }
        let before = d;
        let mut out_of_budget = false;
        for _ in 0..n {
            let k = (i + 1) % n;
            i += 1;
            // C_i = m(C_(i-1), B_k, w(C_(i-1), B_k, C)).
            match run.line(&cur, run.space.base(k), &mut next) {
                Ok((t, dn)) if dn <= d => {
                    std::mem::swap(&mut cur, &mut next);
                    step_weights(&mut w, k, t);
                    d = dn;
                    run.offer(d, &w);
                }
                Ok(_) => {}
                Err(CoreError::BudgetExhausted) => {
                    out_of_budget = true;
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        cycles += 1;
        run.progress.step = cycles;
        if out_of_budget {
            break run.budget_stop();
        }
        if before - d <= run.options.tolerance * scale {
            break Stop::Converged;
        }
        if cycles >= run.options.max_cycles {
            break Stop::MaxCycles;
        }
    };
    let report = run.end("cyclic", d, cycles);
    Ok(Outcome {
        weights: w,
        distance: d,
        stop,
        report,
    })
}
