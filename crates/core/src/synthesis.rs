//! Synthesis: the object of a space at given weights, by n-1 morphs (eq. 5.31),
//! and the weighted-sum fast path for linear morphs (eq. 5.17, 5.36).

use crate::error::{CoreError, Result};
use crate::kernels::weighted_sum_into;
use crate::space::Space;

/// A synthesised object and how many black-box morphs built it.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthesized {
    /// The flat values.
    pub values: Vec<f64>,
    /// Calls of the morph (0 for the weighted-sum fast path).
    pub morph_calls: u64,
}

/// The order in which the chain of eq. 5.31 visits the bases, last first.
///
/// Eq. 5.31 divides by the partial sums S_k = x_k + ... + x(n-1). In base order
/// these vanish for ordinary weights such as (1, 0, 0) or (0.5, 1, -0.5), so we
/// fix an order in which they cannot: bases with zero weight are skipped
/// (m(B, C, 1) = C by eq. 5.2, so they change nothing), then the negative
/// weights come first and the positive ones last, each group in base order.
/// The chain starts at the last positive base, and its partial sums grow over
/// the positive weights and then fall to exactly 1 over the negative ones, so
/// every S_k is positive and every transition parameter lies in (0, 1)
/// (positive phase) or in (1, P], P the sum of positive weights (negative
/// phase). Inside the simplex this is the seed's base order, so non-linear
/// spaces, where order matters, keep the seed's construction there.
pub fn chain_order(weights: &[f64]) -> Vec<usize> {
    let neg = (0..weights.len()).filter(|&i| weights[i] < 0.0);
    let pos = (0..weights.len()).filter(|&i| weights[i] > 0.0);
    neg.chain(pos).collect()
}

/// The objects one synthesis chain passed through, for a later chain that
/// starts the same way (see [`Space::chain`]).
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    /// (base, weight) in the order the chain visits them, its start first.
    pub steps: Vec<(usize, f64)>,
    /// The object after each step (after the first: the start base).
    states: Vec<Vec<f64>>,
    /// The partial sum of the weights after each step.
    partials: Vec<f64>,
}

impl Space {
    /// Synthesis by n-1 morphs, eq. 5.31, through the black-box morph.
    /// Weights are checked (n of them, sum 1) and used normalised by their sum.
    pub fn synthesize_chain(&self, weights: &[f64]) -> Result<Synthesized> {
        self.check_weights(weights)?;
        Ok(self.chain(weights, None, false)?.0)
    }

    /// The chain of eq. 5.31 at weights with a positive sum, not necessarily
    /// 1: each transition parameter is a ratio of partial sums, so the chain
    /// is the same at any positive multiple of the weights (a derivative in
    /// one weight is then a change of that weight alone). With `reuse`, the
    /// steps that `reuse` shares with this chain from its start, the same
    /// bases at the same weights bit for bit, are not morphed again: their
    /// object is taken from `reuse`. With `record`, the objects the chain
    /// passes through are kept for a later `reuse`.
    pub(crate) fn chain(
        &self,
        weights: &[f64],
        reuse: Option<&Chain>,
        record: bool,
    ) -> Result<(Synthesized, Option<Chain>)> {
        let steps: Vec<(usize, f64)> = chain_order(weights)
            .into_iter()
            .rev()
            .map(|k| (k, weights[k]))
            .collect();
        let Some(&(first, w_first)) = steps.first().filter(|s| s.1 > 0.0) else {
            return Err(CoreError::invalid("weights", "no positive weight"));
        };
        let shared = reuse.map_or(0, |c| {
            c.steps
                .iter()
                .zip(&steps)
                .take_while(|(a, b)| a.0 == b.0 && a.1.to_bits() == b.1.to_bits())
                .count()
                .min(c.states.len())
        });
        let (mut current, mut partial) = match reuse {
            Some(c) if shared > 0 => (c.states[shared - 1].clone(), c.partials[shared - 1]),
            _ => (self.base(first).to_vec(), w_first),
        };
        let mut chain = record.then(|| Chain {
            steps: steps.clone(),
            states: Vec::with_capacity(steps.len()),
            partials: Vec::with_capacity(steps.len()),
        });
        if let (Some(c), Some(r)) = (&mut chain, reuse) {
            c.states.extend_from_slice(&r.states[..shared.max(1) - 1]);
            c.partials
                .extend_from_slice(&r.partials[..shared.max(1) - 1]);
        }
        if let Some(c) = &mut chain {
            c.states.push(current.clone());
            c.partials.push(partial);
        }
        let mut next = vec![0.0; current.len()];
        let mut calls = 0;
        for &(k, w) in &steps[shared.max(1)..] {
            let sum = partial + w;
            // C_k = m(B_k, C_(k+1), S_(k+1) / S_k), eq. 5.31.
            self.morph().morph_into(
                self.shape(),
                self.base(k),
                &current,
                partial / sum,
                &mut next,
            )?;
            std::mem::swap(&mut current, &mut next);
            partial = sum;
            calls += 1;
            if let Some(c) = &mut chain {
                c.states.push(current.clone());
                c.partials.push(partial);
            }
        }
        let synthesized = Synthesized {
            values: current,
            morph_calls: calls,
        };
        Ok((synthesized, chain))
    }

    /// The weighted sum of the bases, eq. 5.17 (5.36 for meshes): equal to
    /// [`Space::synthesize_chain`] for a linear morph, in one pass over the
    /// bases. Errors if the morph is not linear.
    pub fn synthesize_linear(&self, weights: &[f64]) -> Result<Synthesized> {
        if !self.is_linear() {
            return Err(CoreError::NotApplicable {
                method: "weighted sum".into(),
                reason: format!("morph `{}` is not linear", self.morph().name()),
            });
        }
        self.check_weights(weights)?;
        let sum: f64 = weights.iter().sum();
        let w: Vec<f64> = weights.iter().map(|x| x / sum).collect();
        let mut out = vec![0.0; self.shape().len()];
        weighted_sum_into(self.bases(), &w, &mut out);
        Ok(Synthesized {
            values: out,
            morph_calls: 0,
        })
    }

    /// Synthesis by the fastest exact path: the weighted sum for a linear
    /// morph, otherwise the chain of eq. 5.31.
    pub fn synthesize(&self, weights: &[f64]) -> Result<Synthesized> {
        if self.is_linear() {
            self.synthesize_linear(weights)
        } else {
            self.synthesize_chain(weights)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distance::L2;
    use crate::morph::Intrinsic;
    use crate::object::{Object, Shape};
    use std::sync::Arc;

    /// Four 6-gons, each a different affine image of a hexagon.
    fn polygons() -> Space {
        let bases = (0..4)
            .map(|k| {
                let a = 0.3 * k as f64;
                let values = (0..6)
                    .flat_map(|i| {
                        let t = i as f64 / 6.0 * std::f64::consts::TAU;
                        let (x, y) = ((1.0 + 0.2 * a) * t.cos(), t.sin() + a * t.cos());
                        [x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos()]
                    })
                    .collect();
                Object::new(Shape::Polygon { points: 6 }, values).unwrap()
            })
            .collect();
        Space::new(bases, Arc::new(Intrinsic), Arc::new(L2)).unwrap()
    }

    #[test]
    fn a_chain_that_shares_its_start_reuses_it_and_ends_bit_for_bit_where_a_fresh_one_does() {
        let s = polygons();
        for w in [
            [0.1, 0.2, 0.3, 0.4],
            [0.6, -0.3, 0.5, 0.2],
            [0.0, 0.5, 0.0, 0.5],
        ] {
            let (whole, chain) = s.chain(&w, None, true).unwrap();
            assert_eq!(whole, s.synthesize_chain(&w).unwrap());
            let chain = chain.unwrap();
            for j in 0..4 {
                let mut wp = w;
                wp[j] += 1e-3;
                let fresh = s.chain(&wp, None, false).unwrap().0;
                let (reused, _) = s.chain(&wp, Some(&chain), false).unwrap();
                assert_eq!(reused.values, fresh.values, "weights {wp:?}");
                // Only the steps after those the chains share are morphed:
                // the new chain's visits from base j on.
                let steps: Vec<(usize, f64)> = chain_order(&wp)
                    .into_iter()
                    .rev()
                    .map(|k| (k, wp[k]))
                    .collect();
                let shared = steps.iter().position(|&(k, _)| k == j).unwrap();
                assert_eq!(steps[..shared], chain.steps[..shared]);
                let after = (steps.len() - shared.max(1)) as u64;
                assert_eq!(reused.morph_calls, after, "weights {wp:?}");
                assert!(reused.morph_calls <= fresh.morph_calls);
            }
            // Twice the weights: every transition parameter is the same
            // ratio, so the same object, exactly.
            let twice: Vec<f64> = w.iter().map(|x| 2.0 * x).collect();
            assert_eq!(s.chain(&twice, None, false).unwrap().0.values, whole.values);
        }
    }

    #[test]
    fn chain_order_keeps_partial_sums_positive() {
        let cases: &[&[f64]] = &[
            &[1.0, 0.0, 0.0],
            &[0.0, 0.0, 1.0],
            &[0.5, 1.0, -0.5],
            &[-2.0, 1.5, 1.5],
            &[3.0, -1.0, -1.0, 0.0],
            &[0.25, 0.25, 0.25, 0.25],
        ];
        for w in cases {
            let order = chain_order(w);
            let mut s = 0.0;
            for &k in order.iter().rev() {
                s += w[k];
                assert!(s > 0.0, "{w:?} order {order:?}");
            }
            assert!((s - 1.0).abs() < 1e-15);
        }
        assert_eq!(chain_order(&[0.2, 0.3, 0.5]), vec![0, 1, 2]);
    }
}
