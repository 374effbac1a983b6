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
use crate::synthesis::Chain;
use nalgebra::{DMatrix, DVector};

/// First trial step along a coordinate: a tenth of a base.
const FIRST_STEP: f64 = 0.1;

/// Below this weight of the chain's start base, its Jacobian column is
/// measured rather than taken from the homogeneity of synthesis (dividing
/// by a small weight would amplify the other columns' difference errors).
const DEDUCED_START_WEIGHT_MIN: f64 = 0.1;

/// Distances at most this fraction of the target's size are at the rounding
/// level of synthesis: a few ulps of each value. Refinement stops there
/// rather than damp steps that cannot improve on rounding.
const ROUNDING: f64 = 8.0 * f64::EPSILON;

/// Refines `weights` in a phase named `phase`. Returns the new weights and
/// distance, why it stopped, and its report.
pub(crate) fn refine(
    run: &mut Run,
    weights: &[f64],
    scale: f64,
    phase: &'static str,
) -> Result<Outcome> {
    let dist = run.space.distance();
    if dist.is_l2() || dist.is_l1() {
        levenberg_marquardt(run, weights, scale, dist.is_l1(), phase)
    } else {
        powell(run, weights, scale, phase)
    }
}

/// Synthesis at coordinates `x` with its chain recorded, and its distance.
fn point(run: &mut Run, x: &[f64]) -> Result<(Vec<f64>, Chain, f64)> {
    let (obj, chain) = run.chain(&weights_from_coordinates(x), None, true)?;
    let d = run.distance(&obj)?;
    Ok((obj, chain.expect("a recorded chain"), d))
}

/// The forward-difference Jacobian of synthesis in the coordinates at `x`,
/// where synthesis is `obj` by way of `chain`. Differences are taken in the
/// weights, each weight changed alone: synthesis depends on the weights'
/// ratios only (`Space::chain`), and a change of weight j leaves the chain's
/// steps before base j as they were, so those are reused, not morphed
/// again. The start base's column then follows from that homogeneity,
/// J_w w = 0, and costs no morph. Over n bases a Jacobian costs
/// n (n - 1) / 2 morphs instead of the (n - 1)^2 of differences in the
/// coordinates. Coordinate x_j moves weight from B0 to Bj, so its column is
/// J_w[j] - J_w[0].
fn jacobian(run: &mut Run, x: &[f64], obj: &[f64], chain: &Chain) -> Result<DMatrix<f64>> {
    let w = weights_from_coordinates(x);
    let (n, len) = (w.len(), obj.len());
    let mut jw = DMatrix::<f64>::zeros(len, n);
    let (start, w_start) = chain.steps[0];
    let deduce = w_start >= DEDUCED_START_WEIGHT_MIN;
    for j in 0..n {
        if deduce && j == start {
            continue;
        }
        let mut wp = w.clone();
        wp[j] += 1e-7 * w[j].abs().max(1.0);
        let h = wp[j] - w[j];
        // Normalised, w + h e_j is w + h / (1 + h) (e_j - w): a step along a
        // straight line in the plane of weights summing to 1, of length
        // h / (1 + h). Divided by that, the difference is exact wherever
        // synthesis is affine (a linear morph), as one in the coordinates.
        let along = h / (1.0 + h);
        let (op, _) = run.chain(&wp, Some(chain), false)?;
        for (r, (a, b)) in op.iter().zip(obj).enumerate() {
            jw[(r, j)] = (a - b) / along;
        }
    }
    if deduce {
        for r in 0..len {
            let others: f64 = (0..n)
                .filter(|&k| k != start)
                .map(|k| w[k] * jw[(r, k)])
                .sum();
            jw[(r, start)] = -others / w_start;
        }
    }
    Ok(DMatrix::from_fn(len, n - 1, |r, j| {
        jw[(r, j + 1)] - jw[(r, 0)]
    }))
}

/// Broyden's rank-one update of `jac` by the secant of a step `dx` that
/// changed the synthesis by `dr`: J += (dr - J dx) dx^T / |dx|^2.
fn broyden(jac: &mut DMatrix<f64>, dx: &DVector<f64>, dr: DVector<f64>) {
    let nn = dx.norm_squared();
    if nn > 0.0 && nn.is_finite() {
        let miss = dr - &*jac * dx;
        jac.ger(1.0 / nn, &miss, dx, 1.0);
    }
}

/// Levenberg-Marquardt on r(x) = synthesis(x) - C; for l1 each residual is
/// weighted by 1/|r_i| (iteratively reweighted least squares), so that the
/// model's minimum is that of the sum of absolute residuals. Steps are
/// accepted on the true distance.
///
/// The Jacobian is measured by differences (`jacobian`) and then carried
/// along by Broyden updates from every trial synthesis, which cost nothing
/// extra; it is measured again when a step on an updated Jacobian fails or
/// stalls, so the stopping test is always made on a measured one. Near a
/// zero residual the updated steps converge superlinearly at one synthesis
/// each.
fn levenberg_marquardt(
    run: &mut Run,
    weights: &[f64],
    scale: f64,
    l1: bool,
    phase: &'static str,
) -> Result<Outcome> {
    run.begin(phase);
    let mut x: Vec<f64> = weights[1..].to_vec();
    let (mut obj, mut chain, mut d) = match point(run, &x) {
        Ok(v) => v,
        Err(CoreError::BudgetExhausted) => return Ok(unstarted(run, weights, phase)),
        Err(e) => return Err(e),
    };
    run.offer(d, &weights_from_coordinates(&x));
    let rounding = ROUNDING
        * run
            .space
            .distance()
            .distance(run.target, &vec![0.0; obj.len()]);
    let mut lambda = 1e-3;
    let mut steps = 0u64;
    let mut jac: Option<DMatrix<f64>> = None;
    let stop = 'outer: loop {
        if d <= 1e-15 * scale || d <= rounding {
            break Stop::Converged;
        }
        let measured = jac.is_none();
        if measured {
            match jacobian(run, &x, &obj, &chain) {
                Ok(j) => jac = Some(j),
                Err(CoreError::BudgetExhausted) => break 'outer run.budget_stop(),
                // The morph fails right beside this point: no direction
                // out of it can be measured, so it stands.
                Err(CoreError::Morph { .. }) => break 'outer Stop::Converged,
                Err(e) => return Err(e),
            }
        }
        let j = jac.as_mut().expect("a Jacobian");
        let (jtj, jtr) = normal_equations(j, &obj, run.target, d, l1);
        let dim = jtj.nrows();
        // Damped steps until one lowers the distance (or damping gives up).
        let before = d;
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..dim {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-300);
            }
            let delta = a
                .lu()
                .solve(&(-&jtr))
                .filter(|v| v.iter().all(|e| e.is_finite()));
            let Some(delta) = delta else {
                lambda *= 10.0;
                continue;
            };
            let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            if delta.norm() <= f64::EPSILON * (1.0 + norm) {
                // A step below the coordinates' rounding changes nothing.
                break;
            }
            let xn: Vec<f64> = x.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            if crate::space::first_beyond_weight_bound(&weights_from_coordinates(&xn)).is_some() {
                // Past the weight bound: a shorter step.
                lambda *= 10.0;
                continue;
            }
            let (on, cn, dn) = match point(run, &xn) {
                Ok(v) => v,
                Err(CoreError::BudgetExhausted) => break 'outer run.budget_stop(),
                // A point the morph cannot make is not taken: a shorter step.
                Err(CoreError::Morph { .. }) => {
                    lambda *= 10.0;
                    continue;
                }
                Err(e) => return Err(e),
            };
            let dr = DVector::from_iterator(on.len(), on.iter().zip(&obj).map(|(a, b)| a - b));
            broyden(j, &delta, dr);
            if dn < d {
                (x, obj, chain, d) = (xn, on, cn, dn);
                run.offer(d, &weights_from_coordinates(&x));
                lambda = (lambda / 10.0).max(1e-12);
                improved = true;
                break;
            }
            if !measured {
                // An updated Jacobian misled the step: measure it again
                // rather than damp further.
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
            if measured {
                break Stop::Converged;
            }
            jac = None;
        }
    };
    Ok(ended(run, &x, d, stop, steps, phase))
}

/// J^T J and J^T r at the synthesis `obj`, rows weighted by 1/sqrt|r_i|
/// for l1 (floored so that exact residuals stay finite).
fn normal_equations(
    jac: &DMatrix<f64>,
    obj: &[f64],
    target: &[f64],
    d: f64,
    l1: bool,
) -> (DMatrix<f64>, DVector<f64>) {
    let len = obj.len();
    let resid = DVector::from_iterator(len, obj.iter().zip(target).map(|(a, c)| a - c));
    if !l1 {
        return (jac.transpose() * jac, jac.transpose() * &resid);
    }
    let floor = 1e-12 * (d / len as f64).max(f64::MIN_POSITIVE);
    let w = DVector::from_iterator(len, resid.iter().map(|r| 1.0 / r.abs().max(floor).sqrt()));
    let jw = DMatrix::from_fn(len, jac.ncols(), |r, k| jac[(r, k)] * w[r]);
    let rw = resid.component_mul(&w);
    (jw.transpose() * &jw, jw.transpose() * rw)
}

/// The outcome when the budget ran out before the first synthesis: the
/// weights as they came, at an unknown (infinite) distance.
fn unstarted(run: &Run, weights: &[f64], phase: &'static str) -> Outcome {
    Outcome {
        weights: weights.to_vec(),
        distance: f64::INFINITY,
        stop: run.budget_stop(),
        report: run.end(phase, f64::INFINITY, 0),
    }
}

/// The outcome at coordinates `x` and distance `d` after `steps` steps.
fn ended(run: &Run, x: &[f64], d: f64, stop: Stop, steps: u64, phase: &'static str) -> Outcome {
    Outcome {
        weights: weights_from_coordinates(x),
        distance: d,
        stop,
        report: run.end(phase, d, steps),
    }
}

/// Coordinate Brent searches with Powell's extra direction.
fn powell(run: &mut Run, weights: &[f64], scale: f64, phase: &'static str) -> Result<Outcome> {
    run.begin(phase);
    let dim = run.space.dimension();
    let mut x: Vec<f64> = weights[1..].to_vec();
    let (_, mut d) = match run.synthesis_distance(&weights_from_coordinates(&x)) {
        Ok(v) => v,
        Err(CoreError::BudgetExhausted) => return Ok(unstarted(run, weights, phase)),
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
    Ok(ended(run, &x, d, stop, sweeps, phase))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Options;
    use crate::control::Control;
    use crate::distance::L2;
    use crate::morph::Intrinsic;
    use crate::object::{Object, Shape};
    use crate::space::Space;
    use std::sync::Arc;

    #[test]
    fn the_jacobian_by_weights_matches_central_differences_in_the_coordinates_for_fewer_morphs() {
        let bases = (0..5)
            .map(|k| {
                let a = 0.25 * k as f64;
                let values = (0..7)
                    .flat_map(|i| {
                        let t = i as f64 / 7.0 * std::f64::consts::TAU;
                        let r = 1.0 + 0.1 * a * (2.0 * t).cos();
                        let (x, y) = (r * t.cos() + a * r * t.sin(), r * t.sin());
                        [x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos()]
                    })
                    .collect();
                Object::new(Shape::Polygon { points: 7 }, values).unwrap()
            })
            .collect();
        let space = Space::new(bases, Arc::new(Intrinsic), Arc::new(L2)).unwrap();
        let target = space.base(2).to_vec();
        let (options, control) = (Options::default(), Control::none());
        for x in [
            [0.2, 0.2, 0.2, 0.3],
            [0.4, -0.3, 0.5, 0.2],
            [-0.2, 0.6, 0.3, 0.05],
        ] {
            let mut run = Run::new(&space, &target, &control, &options);
            let (obj, chain, _) = point(&mut run, &x).unwrap();
            let before = run.progress.morph_evaluations;
            let jac = jacobian(&mut run, &x, &obj, &chain).unwrap();
            let cost = run.progress.morph_evaluations - before;
            let n = space.base_count() as u64;
            let deduced = chain.steps[0].1 >= DEDUCED_START_WEIGHT_MIN;
            if deduced && x.iter().all(|&v| v > 0.0) {
                assert_eq!(cost, n * (n - 1) / 2, "coordinates {x:?}");
            }
            assert!(cost < (n - 1) * (n - 1), "coordinates {x:?}: {cost} morphs");
            for j in 0..x.len() {
                let h = 1e-5;
                let at = |s: f64| {
                    let mut p = x.to_vec();
                    p[j] += s;
                    let w = space.weights_from_coordinates(&p).unwrap();
                    space.synthesize_chain(&w).unwrap().values
                };
                let (plus, minus) = (at(h), at(-h));
                let scale = plus.iter().map(|v| v.abs()).fold(1.0, f64::max);
                for r in 0..obj.len() {
                    let central = (plus[r] - minus[r]) / (2.0 * h);
                    assert!(
                        (jac[(r, j)] - central).abs() <= 1e-5 * scale,
                        "coordinates {x:?}, column {j}, row {r}: {} vs {central}",
                        jac[(r, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn a_broyden_update_makes_the_jacobian_reproduce_the_step_it_saw() {
        let mut jac = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let dx = DVector::from_column_slice(&[0.5, -0.25]);
        let dr = DVector::from_column_slice(&[0.7, -0.2, 0.1]);
        broyden(&mut jac, &dx, dr.clone());
        assert!((&jac * &dx - dr).norm() < 1e-15);
        // Directions orthogonal to the step are left as they were.
        let across = DVector::from_column_slice(&[0.25, 0.5]);
        let before = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert!((&jac * &across - before * across).norm() < 1e-15);
    }
}
