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

impl Space {
    /// Synthesis by n-1 morphs, eq. 5.31, through the black-box morph.
    /// Weights are checked (n of them, sum 1) and used normalised by their sum.
    pub fn synthesize_chain(&self, weights: &[f64]) -> Result<Synthesized> {
        self.check_weights(weights)?;
        let order = chain_order(weights);
        let (&last, rest) = order
            .split_last()
            .ok_or_else(|| CoreError::invalid("weights", "no positive weight"))?;
        let mut current = self.base(last).to_vec();
        let mut next = vec![0.0; current.len()];
        let mut partial = weights[last];
        let mut calls = 0;
        for &k in rest.iter().rev() {
            let sum = partial + weights[k];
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
        }
        Ok(Synthesized {
            values: current,
            morph_calls: calls,
        })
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
