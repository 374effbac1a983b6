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
