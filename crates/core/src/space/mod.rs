//! A morph space: ordered bases B0..B(n-1), a morph and a distance (5.3),
//! with weights and coordinates (eq. 5.17, 5.18) and the per-space caches.

mod precompute;
mod properties;

use std::fmt;
use std::sync::{Arc, OnceLock};

use crate::distance::Distance;
use crate::error::{CoreError, Result};
use crate::morph::Morph;
use crate::object::{check_values, Object, Shape};
use crate::quality::{LinearFactor, ProjectionMatrix};

/// Weights must sum to 1 within this tolerance, relative to the sum of their
/// magnitudes (extrapolated weights such as (3, -2) carry more rounding).
pub const WEIGHT_SUM_TOL: f64 = 1e-9;

/// Largest |weight| an analysis returns and a synthesis accepts (the
/// coordinates are weights too). Points a million times the basis' extent
/// away are beyond any use; the bound keeps every synthesis finite for
/// every object the core accepts, and is one rule for both directions.
pub const MAX_WEIGHT: f64 = 1e6;

/// The first of `values` (weights or coordinates) that is not finite or
/// exceeds [`MAX_WEIGHT`] in magnitude: the one test of the bound, for
/// synthesis's refusal and for analysis's searches alike.
pub fn first_beyond_weight_bound(values: &[f64]) -> Option<usize> {
    values
        .iter()
        .position(|x| !x.is_finite() || x.abs() > MAX_WEIGHT)
}

/// `weights` moved toward the centroid (1/n, ..., 1/n) along the line
/// between them, just far enough that no weight exceeds [`MAX_WEIGHT`] in
/// magnitude; the sum stays 1. `None` where they are within the bound.
pub fn bounded_weights(weights: &[f64]) -> Option<Vec<f64>> {
    first_beyond_weight_bound(weights)?;
    let c = 1.0 / weights.len() as f64;
    // A non-finite weight has no direction to scale back along: the
    // centroid is the one bounded point the method's answer implies.
    if weights.iter().any(|w| !w.is_finite()) {
        return Some(vec![c; weights.len()]);
    }
    // Largest s in [0, 1] with |c + s (w_i - c)| <= MAX_WEIGHT for every i,
    // just inside, so rounding never leaves a weight over the bound.
    let s = weights
        .iter()
        .filter(|w| w.abs() > MAX_WEIGHT)
        .map(|&w| (MAX_WEIGHT * (w - c).signum() - c) / (w - c))
        .fold(1.0f64, f64::min)
        * (1.0 - 1e-12);
    let mut out: Vec<f64> = weights.iter().map(|&w| c + s * (w - c)).collect();
    // The first weight takes the rounding of the sum.
    let rest: f64 = out[1..].iter().sum();
    out[0] = 1.0 - rest;
    Some(out)
}

/// The most bases one space holds; analysis costs grow with n^2 (M) and the
/// seed's spaces are small, so this bound keeps every request finite.
pub const MAX_BASES: usize = 1024;

/// Ordered bases with a morph and a distance. Immutable once built; the
/// caches fill on first use and are shared by every request and job.
pub struct Space {
    shape: Shape,
    bases: Vec<Vec<f64>>,
    morph: Arc<dyn Morph>,
    distance: Arc<dyn Distance>,
    pub(crate) projection: OnceLock<ProjectionMatrix>,
    pub(crate) linear: OnceLock<LinearFactor>,
    pub(crate) levels: OnceLock<Option<crate::levels::Levels>>,
    pub(crate) modes: OnceLock<crate::modes::Modes>,
    pub(crate) properties: OnceLock<crate::properties::PropertyReport>,
}

impl fmt::Debug for Space {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Space")
            .field("shape", &self.shape.kind())
            .field("bases", &self.bases.len())
            .field("object_size", &self.shape.len())
            .field("morph", &self.morph.name())
            .field("distance", &self.distance.name())
            .finish()
    }
}

impl Space {
    /// Builds a space, checking that there are at least two bases, that all
    /// share the first one's kind, size and faces, and that the morph
    /// supports them. Errors name the base (`bases[2].faces`).
    pub fn new(
        bases: Vec<Object>,
        morph: Arc<dyn Morph>,
        distance: Arc<dyn Distance>,
    ) -> Result<Space> {
        if bases.len() < 2 {
            return Err(CoreError::invalid(
                "bases",
                format!("a space needs at least 2 bases, got {}", bases.len()),
            ));
        }
        if bases.len() > MAX_BASES {
            return Err(CoreError::invalid(
                "bases",
                format!(
                    "a space holds at most {MAX_BASES} bases, got {}",
                    bases.len()
                ),
            ));
        }
        let shape = bases[0].shape().clone();
        for (i, b) in bases.iter().enumerate().skip(1) {
            if let Some((field, reason)) = shape.mismatch(b.shape()) {
                return Err(CoreError::invalid(format!("bases[{i}].{field}"), reason));
            }
        }
        let morph = crate::morph::prepare(morph, &shape, bases[0].values())?;
        for (i, b) in bases.iter().enumerate().skip(1) {
            morph
                .check_object(&shape, b.values())
                .map_err(|e| e.within(&format!("bases[{i}]")))?;
        }
        let bases = bases.into_iter().map(Object::into_values).collect();
        Ok(Space {
            shape,
            bases,
            morph,
            distance,
            projection: OnceLock::new(),
            linear: OnceLock::new(),
            levels: OnceLock::new(),
            modes: OnceLock::new(),
            properties: OnceLock::new(),
        })
    }

    /// The shape every object of this space has.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// n, the number of bases.
    pub fn base_count(&self) -> usize {
        self.bases.len()
    }

    /// n - 1, the number of coordinates (the dimension bound of 5.4.1).
    pub fn dimension(&self) -> usize {
        self.bases.len() - 1
    }

    /// The flat values of base i.
    pub fn base(&self, i: usize) -> &[f64] {
        &self.bases[i]
    }

    /// All bases' flat values, in order.
    pub fn bases(&self) -> &[Vec<f64>] {
        &self.bases
    }

    /// The morph technique.
    pub fn morph(&self) -> &dyn Morph {
        self.morph.as_ref()
    }

    /// The distance function.
    pub fn distance(&self) -> &dyn Distance {
        self.distance.as_ref()
    }

    /// True when the morph is linear interpolation, so the space is a vector
    /// space (5.4) and the fast paths apply.
    pub fn is_linear(&self) -> bool {
        self.morph.is_linear()
    }

    /// Checks a target object for this space: its shape must equal the bases'.
    pub fn check_object(&self, object: &Object) -> Result<()> {
        if let Some((field, reason)) = self.shape.mismatch(object.shape()) {
            return Err(CoreError::invalid(field, reason));
        }
        Ok(())
    }

    /// The values whose magnitudes the least-squares pass checks as it
    /// reads them (`..` this): all but an image's landmarks, which have
    /// their own checks and are few.
    pub(crate) fn checked_by_pass(&self) -> usize {
        self.shape.pixels().map_or(self.shape.len(), |(_, p)| p)
    }

    /// Checks flat values for this space's shape (count, finiteness).
    pub fn check_values(&self, values: &[f64]) -> Result<()> {
        check_values(&self.shape, values)
    }

    /// Wraps flat values of this space's shape as an object.
    pub fn object(&self, values: Vec<f64>) -> Object {
        Object::from_parts(self.shape.clone(), values)
    }

    /// Checks weights (x0..x(n-1)): n finite numbers summing to 1 (eq. 5.18).
    pub fn check_weights(&self, weights: &[f64]) -> Result<()> {
        if weights.len() != self.base_count() {
            return Err(CoreError::invalid(
                "weights",
                format!(
                    "expected {} weights (one per base), got {}",
                    self.base_count(),
                    weights.len()
                ),
            ));
        }
        finite("weights", weights)?;
        let sum: f64 = weights.iter().sum();
        let mag: f64 = weights.iter().map(|w| w.abs()).sum();
        if (sum - 1.0).abs() > WEIGHT_SUM_TOL * mag.max(1.0) {
            return Err(CoreError::invalid(
                "weights",
                format!("weights must sum to 1 (barycentric, eq. 5.18), they sum to {sum}"),
            ));
        }
        Ok(())
    }

    /// Coordinates (x1..x(n-1)) with B0 as zero, to weights: x0 = 1 - sum.
    pub fn weights_from_coordinates(&self, coordinates: &[f64]) -> Result<Vec<f64>> {
        if coordinates.len() != self.dimension() {
            return Err(CoreError::invalid(
                "coordinates",
                format!(
                    "expected {} coordinates (n - 1), got {}",
                    self.dimension(),
                    coordinates.len()
                ),
            ));
        }
        finite("coordinates", coordinates)?;
        Ok(weights_from_coordinates(coordinates))
    }

    /// Weights to coordinates: drop x0 (after checking the weights).
    pub fn coordinates_from_weights(&self, weights: &[f64]) -> Result<Vec<f64>> {
        self.check_weights(weights)?;
        Ok(weights[1..].to_vec())
    }
}

/// x0 = 1 - (x1 + ... + x(n-1)), then the coordinates.
pub fn weights_from_coordinates(coordinates: &[f64]) -> Vec<f64> {
    let mut w = Vec::with_capacity(coordinates.len() + 1);
    w.push(1.0 - coordinates.iter().sum::<f64>());
    w.extend_from_slice(coordinates);
    w
}

fn finite(field: &str, xs: &[f64]) -> Result<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(CoreError::invalid(
            format!("{field}[{i}]"),
            "numbers must be finite",
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::{bounded_weights, MAX_WEIGHT};

    #[test]
    fn bounded_weights_stay_on_the_line_from_the_centroid_and_sum_to_one() {
        assert_eq!(bounded_weights(&[0.2, 0.3, 0.5]), None);
        assert_eq!(bounded_weights(&[-MAX_WEIGHT + 1.0, MAX_WEIGHT, 0.0]), None);
        for w in [
            vec![-1.85e9, 1.85e9 + 1.0, 0.0],
            vec![3.0e6, -1.0e6, -2.0e6 + 1.0],
            vec![1.0e300, -1.0e300, 1.0],
        ] {
            let b = bounded_weights(&w).expect("beyond the bound");
            let c = 1.0 / 3.0;
            let top = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(top <= MAX_WEIGHT && top > 0.999 * MAX_WEIGHT, "{b:?}");
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{b:?}");
            // b - c is a positive multiple of w - c: the same direction.
            let s = (b[1] - c) / (w[1] - c);
            assert!(s > 0.0);
            for k in 0..3 {
                let want = c + s * (w[k] - c);
                assert!(
                    (b[k] - want).abs() <= 1e-9 * MAX_WEIGHT,
                    "{k}: {b:?} against {want}"
                );
            }
        }
        // No direction to scale back along: the centroid.
        assert_eq!(
            bounded_weights(&[f64::NAN, 0.5, 0.5]),
            Some(vec![1.0 / 3.0; 3])
        );
    }
}
