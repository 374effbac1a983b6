//! Refinement: the seed's schemes move along morph lines from the current
//! approximation, so where morphs do not compose exactly (arap, intrinsic) the
//! object they end on is not what synthesis (eq. 5.31) returns at the tracked
//! weights. Refinement minimises d(synthesis(x), C) over the coordinates x
//! directly, until a step improves by less than the tolerance:
//! - for l2 and l1, by Levenberg-Marquardt on the residual synthesis(x) - C
//!   with a forward-difference Jacobian (n - 1 extra syntheses a step),
//!   reweighted for l1: targets that lie in the space are zero-residual
//!   problems, where it converges quadratically even in the long valleys of
//!   nearly dependent bases (coordinate searches stall there, and at the
//!   kinks of l1);
//! - for other distances, by Brent along each coordinate in turn and then
//!   along the sweep's displacement (Powell's extra direction).

use super::iterative::{Outcome, Run};
use super::options::Stop;
use crate::error::{CoreError, Result};
use crate::line;
use crate::space::weights_from_coordinates;

/// First trial step along a coordinate: a tenth of a base.
const FIRST_STEP: f64 = 0.1;

/// Refines `weights`. Returns the new weights and distance, why it stopped,
/// and its report.
pub(crate) fn refine(run: &mut Run, weights: &[f64], scale: f64) -> Result<Outcome> {
    let dist = run.space.distance();
    if dist.is_l2() || dist.is_l1() {
        levenberg_marquardt(run, weights, scale, dist.is_l1())
    } else {
        powell(run, weights, scale)
    }
}

/// Levenberg-Marquardt on r(x) = synthesis(x) - C; for l1 each residual is
/// weighted by 1/|r_i| (iteratively reweighted least squares), so that the
/// model's minimum is that of the sum of absolute residuals. Steps are
/// accepted on the true distance.
fn levenberg_marquardt(run: &mut Run, weights: &[f64], scale: f64, l1: bool) -> Result<Outcome> {
    use nalgebra::{DMatrix, DVector};
    run.begin("refine");
    let dim = run.space.dimension();
    let mut x: Vec<f64> = weights[1..].to_vec();
    let (mut obj, mut d) = match run.synthesis_distance(&weights_from_coordinates(&x)) {
        Ok(v) => v,
        Err(CoreError::BudgetExhausted) => return Ok(unstarted(run, weights)),
        Err(e) => return Err(e),
    };
    run.offer(d, &weights_from_coordinates(&x));
    let mut lambda = 1e-3;
    let mut steps = 0u64;
    let stop = 'outer: loop {
        if d <= 1e-15 * scale {
            break Stop::Converged;
        }
        // Forward-difference Jacobian of the synthesis.
        let len = obj.len();
        let mut jac = DMatrix::<f64>::zeros(len, dim);
        for j in 0..dim {
            let h = 1e-7 * x[j].abs().max(1.0);
            let mut xp = x.clone();
            xp[j] += h;
            let (op, _) = match run.synthesis_distance(&weights_from_coordinates(&xp)) {
                Ok(v) => v,
                Err(CoreError::BudgetExhausted) => break 'outer run.budget_stop(),
                Err(e) => return Err(e),
            };
            for (r, (a, b)) in op.iter().zip(&obj).enumerate() {
                jac[(r, j)] = (a - b) / h;
            }
        }
        let mut resid = DVector::from_iterator(len, obj.iter().zip(run.target).map(|(a, c)| a - c));
        if l1 {
            // sqrt(1 / |r_i|) on rows, floored so that exact residuals stay finite.
            let floor = 1e-12 * (d / len as f64).max(f64::MIN_POSITIVE);
            for r in 0..len {
                let w = 1.0 / resid[r].abs().max(floor).sqrt();
                resid[r] *= w;
                for j in 0..dim {
                    jac[(r, j)] *= w;
                }
            }
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &resid;
        // Damped steps until one lowers the distance (or damping gives up).
        let before = d;
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..dim {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-300);
            }
            let Some(delta) = a.lu().solve(&(-&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let xn: Vec<f64> = x.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            let (on, dn) = match run.synthesis_distance(&weights_from_coordinates(&xn)) {
                Ok(v) => v,
                Err(CoreError::BudgetExhausted) => break 'outer run.budget_stop(),
                Err(e) => return Err(e),
            };
            if dn < d {
                x = xn;
                obj = on;
                d = dn;
                run.offer(d, &weights_from_coordinates(&x));
                lambda = (lambda / 10.0).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
            if lambda > 1e12 {
                break;
            }
        }
        steps += 1;
        run.progress.step = steps;
        if !improved || before - d <= run.options.tolerance * before {
            break Stop::Converged;
        }
    };
    Ok(ended(run, &x, d, stop, steps))
}

/// The outcome when the budget ran out before the first synthesis: the
/// weights as they came, at an unknown (infinite) distance.
fn unstarted(run: &Run, weights: &[f64]) -> Outcome {
    Outcome {
        weights: weights.to_vec(),
        distance: f64::INFINITY,
        stop: run.budget_stop(),
        report: run.end("refine", f64::INFINITY, 0),
    }
}

/// The outcome at coordinates `x` and distance `d` after `steps` steps.
fn ended(run: &Run, x: &[f64], d: f64, stop: Stop, steps: u64) -> Outcome {
    Outcome {
        weights: weights_from_coordinates(x),
        distance: d,
        stop,
        report: run.end("refine", d, steps),
    }
}

/// Coordinate Brent searches with Powell's extra direction.
fn powell(run: &mut Run, weights: &[f64], scale: f64) -> Result<Outcome> {
    run.begin("refine");
    let dim = run.space.dimension();
    let mut x: Vec<f64> = weights[1..].to_vec();
    let (_, mut d) = match run.synthesis_distance(&weights_from_coordinates(&x)) {
        Ok(v) => v,
        Err(CoreError::BudgetExhausted) => return Ok(unstarted(run, weights)),
        Err(e) => return Err(e),
    };
    run.offer(d, &weights_from_coordinates(&x));
    let mut steps = vec![FIRST_STEP; dim];
    let mut sweeps = 0u64;
    let stop = 'outer: loop {
        if d == 0.0 {
            break Stop::Converged;
        }
        let before = d;
        let start = x.clone();
        let mut directions: Vec<Vec<f64>> = (0..dim)
            .map(|k| {
                let mut e = vec![0.0; dim];
                e[k] = 1.0;
                e
            })
            .collect();
        directions.push(Vec::new()); // filled with the sweep's displacement below
        for j in 0..=dim {
            if j == dim {
                let disp: Vec<f64> = x.iter().zip(&start).map(|(a, b)| a - b).collect();
                if disp.iter().all(|v| *v == 0.0) {
                    break;
                }
                directions[dim] = disp;
            }
            let dir = directions[j].clone();
            let h = if j < dim { steps[j] } else { 1.0 };
            match search(run, &x, &dir, h) {
                Ok((s, dn)) => {
                    if dn < d {
                        for (xi, di) in x.iter_mut().zip(&dir) {
                            *xi += s * di;
                        }
                        d = dn;
                        run.offer(d, &weights_from_coordinates(&x));
                        if j < dim && s != 0.0 {
                            steps[j] = s.abs().max(1e-8);
                        }
                    }
                }
                Err(CoreError::BudgetExhausted) => break 'outer run.budget_stop(),
                Err(e) => return Err(e),
            }
        }
        sweeps += 1;
        run.progress.step = sweeps;
        // Relative to the current distance: Powell's extra direction makes
        // the sweeps converge fast, so this reaches rounding level.
        if before - d <= run.options.tolerance * before || d <= 1e-15 * scale {
            break Stop::Converged;
        }
    };
    Ok(ended(run, &x, d, stop, sweeps))
}

/// Brent along x + s dir, from the trial points 0 and h. Returns the best
/// (s, distance) seen, also when the budget ends mid-search.
fn search(run: &mut Run, x: &[f64], dir: &[f64], h: f64) -> Result<(f64, f64)> {
    let mut found = (0.0, f64::INFINITY);
    let r = line::minimize_from(
        |s| {
            let p: Vec<f64> = x.iter().zip(dir).map(|(a, b)| a + s * b).collect();
            let (_, d) = run.synthesis_distance(&weights_from_coordinates(&p))?;
            if d < found.1 {
                found = (s, d);
            }
            Ok(d * d)
        },
        0.0,
        h,
        line::DEFAULT_TOL,
    );
    match r {
        Ok(_) => Ok(found),
        Err(CoreError::BudgetExhausted) if found.1.is_finite() => Ok(found),
        Err(e) => Err(e),
    }
}
