//! Distance functions d(A, B) on the flat values (seed 5.5.2).

use std::fmt::Debug;
use std::sync::Arc;

/// A distance between two objects of one shape, given by their flat values.
pub trait Distance: Send + Sync + Debug {
    /// The stable API name (`l2`, `l1`).
    fn name(&self) -> &'static str;
    /// d(a, b) >= 0.
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;
    /// True for the Euclidean norm, for which the linear least-squares
    /// solution is the minimum-distance point (5.5.3).
    fn is_l2(&self) -> bool {
        false
    }
    /// True for the sum of absolute differences (refinement then solves it
    /// as iteratively reweighted least squares).
    fn is_l1(&self) -> bool {
        false
    }
}

/// The Euclidean norm of the difference.
#[derive(Debug, Clone, Copy, Default)]
pub struct L2;

/// The sum of absolute differences.
#[derive(Debug, Clone, Copy, Default)]
pub struct L1;

use crate::kernels::sum_pairs;

impl Distance for L2 {
    fn name(&self) -> &'static str {
        "l2"
    }
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        sum_pairs(a, b, |x, y| (x - y) * (x - y)).sqrt()
    }
    fn is_l2(&self) -> bool {
        true
    }
}

impl Distance for L1 {
    fn name(&self) -> &'static str {
        "l1"
    }
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        sum_pairs(a, b, |x, y| (x - y).abs())
    }
    fn is_l1(&self) -> bool {
        true
    }
}

/// The distance for an API name.
pub fn by_name(name: &str) -> Option<Arc<dyn Distance>> {
    match name {
        "l2" => Some(Arc::new(L2)),
        "l1" => Some(Arc::new(L1)),
        _ => None,
    }
}

/// Names of all distances, for error messages and the API.
pub const NAMES: &[&str] = &["l2", "l1"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms() {
        let a: Vec<f64> = (0..19).map(|i| i as f64).collect();
        let b: Vec<f64> = (0..19)
            .map(|i| (i as f64) + if i % 2 == 0 { 2.0 } else { -1.0 })
            .collect();
        // 10 entries differ by 2, 9 by 1.
        assert!((L2.distance(&a, &b) - (10.0 * 4.0 + 9.0f64).sqrt()).abs() < 1e-12);
        assert!((L1.distance(&a, &b) - 29.0).abs() < 1e-12);
        assert_eq!(L2.distance(&a, &a), 0.0);
    }
}
