//! Exact least squares for a linear morph with l2: min |C - sum x_i B_i| over
//! weights summing to 1, i.e. x = G+ A^T (C - B0) with A = [B1 - B0 ...],
//! from the Gram factor cached per space.

use super::{Analysis, Method, PhaseReport, Solver, Stop};
use crate::control::Control;
use crate::error::Result;
use crate::kernels::{
    difference_block, dot_difference, map_segments, project_blocks, square_norm, Dots, Pass, BLOCK,
};
use crate::levels::TargetLevels;
use crate::object::{check_values_from, MAX_ABS_VALUE};
use crate::space::{weights_from_coordinates, Space};

/// Below this ratio of residual^2 to |C - B0|^2 the closed-form residual
/// |C - B0|^2 - b.x loses more than about 1e-11 of relative accuracy to
/// cancellation, so the residual is measured by a second pass instead.
const CLOSED_FORM_RESIDUAL_MIN: f64 = 1e-4;

/// The solver; it has no settings.
#[derive(Debug, Clone, Copy, Default)]
pub struct LeastSquares;

impl Solver for LeastSquares {
    /// Least-squares analysis: one pass over the bases for A^T (C - B0), a
    /// small solve with the cached G+, and the residual in closed form (or a
    /// second pass when the target lies almost in the space, see above).
    fn method(&self) -> Method {
        Method::LeastSquares
    }

    fn solve(&self, space: &Space, target: &[f64], _control: &Control) -> Result<Analysis> {
        solve(space, target, None)
    }
}

/// Least squares on `target`, reading it as levels where `levels` holds
/// them and the bases are levels too (see `crate::levels`).
pub(crate) fn solve(
    space: &Space,
    target: &[f64],
    levels: Option<&TargetLevels>,
) -> Result<Analysis> {
    space.resolve_method(Method::LeastSquares)?;
    // What the pass does not check (the count, landmarks), before it.
    let from = space.checked_by_pass();
    check_values_from(space.shape(), target, from).map_err(|e| e.within("object"))?;
    let factor = space.linear_factor();
    // Over 16-bit levels where the bases are all levels (PNGs): a
    // quarter of the bytes to read (see `crate::levels`), and an eighth
    // of the target's where it is levels too.
    let levels = levels.filter(|l| l.len() == target.len());
    let Pass { b, c2, within } = match (space.linear_levels(), levels) {
        (Some(bases), Some(target)) => crate::levels::project_level_target(bases, target),
        (Some(bases), None) => {
            crate::levels::project_differences(bases, &space.bases()[0], target, MAX_ABS_VALUE)
        }
        (None, _) => project_differences(space.bases(), target, MAX_ABS_VALUE),
    };
    if !within {
        // The full check names the first value out of bounds.
        check_values_from(space.shape(), target, 0).map_err(|e| e.within("object"))?;
    }
    let coordinates = factor.solve(&b);
    let weights = weights_from_coordinates(&coordinates);
    let bx: f64 = b.iter().zip(&coordinates).map(|(x, y)| x * y).sum();
    let r2 = c2 - bx;
    let full_rank = factor.rank() == space.dimension();
    let distance = if full_rank && r2 >= CLOSED_FORM_RESIDUAL_MIN * c2 {
        r2.sqrt()
    } else {
        residual_norm(space.bases(), &weights, target)
    };
    Ok(Analysis {
        method: Method::LeastSquares,
        weights,
        coordinates,
        distance,
        method_distance: distance,
        phases: vec![PhaseReport {
            name: "least_squares",
            morph_evaluations: 0,
            distance_evaluations: 1,
            distance,
            steps: 1,
        }],
        stopped: Stop::Converged,
        morph_evaluations: 0,
        distance_evaluations: 1,
    })
}

/// b[i] = <C - B0, B(i+1) - B0> and |C - B0|^2, in one blocked pass, by
/// segments (threaded for big spaces) whose sums are added in order, with
/// C's values checked against `max_abs` on the way.
pub(crate) fn project_differences(bases: &[Vec<f64>], c: &[f64], max_abs: f64) -> Pass {
    let d = bases.len() - 1;
    project_blocks(
        c.len(),
        d,
        (d + 2) * c.len(),
        #[inline(always)]
        |cd, r| difference_block(cd, &c[r.clone()], &bases[0][r], max_abs),
        #[inline(always)]
        |i, cd, r| dot_difference(cd, &bases[i + 1][r.clone()], &bases[0][r]),
        Dots::one_each(d),
    )
}

/// |C - sum_i w_i B_i|, blocked so that nothing of object size is
/// allocated, by segments like `project_differences`.
fn residual_norm(bases: &[Vec<f64>], weights: &[f64], c: &[f64]) -> f64 {
    let parts = map_segments(c.len(), (bases.len() + 1) * c.len(), |range| {
        let mut block = [0.0f64; BLOCK];
        let mut sum = 0.0;
        for start in range.clone().step_by(BLOCK) {
            let end = (start + BLOCK).min(range.end);
            let w = end - start;
            block[..w].copy_from_slice(&c[start..end]);
            for (base, &wi) in bases.iter().zip(weights) {
                for (x, &y) in block[..w].iter_mut().zip(&base[start..end]) {
                    *x -= wi * y;
                }
            }
            sum += square_norm(&block[..w]);
        }
        sum
    });
    parts.iter().sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_target_value_is_named_by_the_pass_as_by_the_full_check() {
        use crate::analysis::Options;
        use crate::distance::L2;
        use crate::morph::Linear;
        use crate::{Object, Space};
        use std::sync::Arc;
        // Threaded (several segments) with a ragged tail; bases of exact
        // levels (the level pass) and of other values (the f64 pass).
        let len = 3 * crate::kernels::SEGMENT + 5;
        for levels in [true, false] {
            let bases = (0..3)
                .map(|k| {
                    let v = (0..len)
                        .map(|i| {
                            let x = ((i * (k + 2)) % 65536) as f64 / crate::levels::LEVEL_MAX;
                            if levels {
                                x
                            } else {
                                x + 1e-9
                            }
                        })
                        .collect();
                    Object::vector(v).expect("finite")
                })
                .collect();
            let space = Space::new(bases, Arc::new(Linear), Arc::new(L2)).expect("a space");
            assert_eq!(space.linear_levels().is_some(), levels);
            let good: Vec<f64> = (0..len).map(|i| (i as f64 * 1e-3).sin()).collect();
            let analyze = |t: &[f64], m| space.analyze(t, m, &Options::default(), &Control::none());
            assert!(analyze(&good, Method::LeastSquares).is_ok());
            for at in [0, BLOCK - 1, crate::kernels::SEGMENT + 3, len - 1] {
                for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY, 2.0 * MAX_ABS_VALUE] {
                    let mut t = good.clone();
                    t[at] = bad;
                    let want = space
                        .check_values(&t)
                        .expect_err("a bad value")
                        .within("object");
                    assert!(
                        want.to_string().contains(&format!("values[{at}]")),
                        "{want}"
                    );
                    for m in [Method::LeastSquares, Method::Auto] {
                        assert_eq!(analyze(&t, m).expect_err("refused"), want, "{at} {bad}");
                    }
                }
            }
            // The count is checked before the pass reads anything.
            let short = analyze(&good[1..], Method::LeastSquares).expect_err("short");
            assert!(short.to_string().contains("expected"), "{short}");
        }
    }

    #[test]
    fn a_target_of_levels_is_projected_exactly_as_integers() {
        use crate::analysis::Options;
        use crate::distance::L2;
        use crate::levels::{TargetLevels, LEVEL_MAX};
        use crate::morph::Linear;
        use crate::{Object, Space};
        use rand::{Rng, SeedableRng};
        use std::sync::Arc;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        // Across blocks and segments (threaded), with a ragged tail.
        let len = 3 * crate::kernels::SEGMENT + 777;
        let k: Vec<Vec<u16>> = (0..4)
            .map(|_| (0..len).map(|_| rng.gen_range(0..=65535u16)).collect())
            .collect();
        let kc: Vec<u16> = (0..len).map(|_| rng.gen_range(0..=65535u16)).collect();
        let value = |k: &[u16]| {
            k.iter()
                .map(|&x| f64::from(x) / LEVEL_MAX)
                .collect::<Vec<_>>()
        };
        let bases: Vec<Vec<f64>> = k.iter().map(|k| value(k)).collect();
        let c = value(&kc);
        let levels = crate::levels::Levels::of(&bases).expect("levels");
        let target = TargetLevels::of(&c).expect("levels");
        let got = crate::levels::project_level_target(&levels, &target);
        // The exact integers, divided once: equal bit for bit.
        let exact = |x: &[u16]| -> i128 {
            (0..len)
                .map(|j| {
                    (i128::from(kc[j]) - i128::from(k[0][j]))
                        * (i128::from(x[j]) - i128::from(k[0][j]))
                })
                .sum()
        };
        let scale = LEVEL_MAX * LEVEL_MAX;
        for (b, k) in got.b.iter().zip(&k[1..]) {
            assert_eq!(b.to_bits(), (exact(k) as f64 / scale).to_bits());
        }
        assert_eq!(got.c2.to_bits(), (exact(&kc) as f64 / scale).to_bits());
        assert!(got.within);
        // And the f64 pass's rounding of the same.
        let want = project_differences(&bases, &c, 2.0);
        for (x, y) in got.b.iter().zip(&want.b) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{x} against {y}");
        }
        // Through `analyze_with_levels`: the same analysis to rounding;
        // levels of another length are not used.
        let space = Space::new(
            bases
                .into_iter()
                .map(|b| Object::vector(b).expect("finite"))
                .collect(),
            Arc::new(Linear),
            Arc::new(L2),
        )
        .expect("a space");
        let (o, none) = (Options::default(), Control::none());
        let plain = space
            .analyze(&c, Method::LeastSquares, &o, &none)
            .expect("ok");
        let fast = space
            .analyze_with_levels(&c, Some(&target), Method::Auto, &o, &none)
            .expect("ok");
        for (x, y) in fast.coordinates.iter().zip(&plain.coordinates) {
            assert!((x - y).abs() <= 1e-10, "{x} against {y}");
        }
        assert!((fast.distance - plain.distance).abs() <= 1e-10 * plain.distance);
        let short = TargetLevels::of(&c[1..]).expect("levels");
        let ignored = space
            .analyze_with_levels(&c, Some(&short), Method::LeastSquares, &o, &none)
            .expect("ok");
        assert_eq!(ignored.coordinates, plain.coordinates);
    }

    #[test]
    fn the_level_pass_agrees_with_the_f64_pass() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        // Lengths across blocks and segments, with a ragged tail.
        let len = 3 * crate::kernels::SEGMENT + 1234;
        let bases: Vec<Vec<f64>> = (0..5)
            .map(|_| {
                (0..len)
                    .map(|_| f64::from(rng.gen_range(0..=65535u32)) / crate::levels::LEVEL_MAX)
                    .collect()
            })
            .collect();
        let c: Vec<f64> = (0..len).map(|_| rng.gen_range(-0.2..1.2)).collect();
        let levels = crate::levels::Levels::of(&bases).expect("levels");
        assert_eq!(levels.bytes(), 5 * 2 * len);
        let got = crate::levels::project_differences(&levels, &bases[0], &c, 2.0);
        let want = project_differences(&bases, &c, 2.0);
        assert!(got.within && want.within);
        assert_eq!(got.c2.to_bits(), want.c2.to_bits());
        for (x, y) in got.b.iter().zip(&want.b) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{x} against {y}");
        }
    }
}
