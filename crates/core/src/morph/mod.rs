//! The morphing function m(A, B, t) of Definition 5.1, as a black box.

mod arap;
mod intrinsic;
mod linear;
mod warp;

pub use arap::{triangulate, Arap, ArapFactor, ArapPolygon, Stretch};
pub use intrinsic::{Intrinsic, IntrinsicMesh};
pub use linear::Linear;
pub use warp::{Warp, WarpField, TPS_GRID};

use std::fmt::Debug;

use crate::error::Result;
use crate::object::Shape;

/// A two-object morphing technique: m(A, B, t) for every real t, with
/// m(A, B, 0) = A (eq. 5.1) and m(A, B, 1) = B (eq. 5.2); t outside [0, 1]
/// extrapolates.
///
/// Synthesis and analysis use a morph only through this trait, exactly as the
/// seed treats morphing as a black box. Objects are passed as flat values of a
/// shape that the caller has validated; `out` has the same length.
pub trait Morph: Send + Sync + Debug {
    /// The stable API name (`linear`, later `arap`, `intrinsic`).
    fn name(&self) -> &'static str;

    /// Writes m(a, b, t) into `out`.
    fn morph_into(
        &self,
        shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()>;

    /// True when m(A, B, t) = (1 - t) A + t B on the flat values. Such a morph
    /// is neat (5.14), which lets synthesis use a weighted sum and analysis an
    /// exact least-squares solve; tests prove both equal the black-box paths.
    fn is_linear(&self) -> bool {
        false
    }

    /// Readies the morph for objects of `shape` whose reference (a space's
    /// first base, or the A of a single morph) is `reference`: an error
    /// (field `morph`) says why it cannot morph them; otherwise it is ready
    /// as it is, or a specialisation takes its place (the polygon `arap`
    /// triangulates the reference once for all objects). The default takes
    /// any shape as it is. Callers go through [`prepare`], which returns the
    /// ready morph.
    fn prepare(&self, _shape: &Shape, _reference: &[f64]) -> Result<Prepared> {
        Ok(Prepared::Itself)
    }

    /// Checks one object the prepared morph will morph (each base of a
    /// space, A and B of a single morph) beyond its shape: the landmarked
    /// warp refuses landmarks that fold its triangulation over. Errors name
    /// the field within the object (`landmarks[3]`). The default accepts
    /// every object of the shape.
    fn check_object(&self, _shape: &Shape, _values: &[f64]) -> Result<()> {
        Ok(())
    }

    /// Seconds one evaluation m(a, b, t) takes for objects of `values`
    /// numbers, after any factorisation is cached: the cost model that
    /// registration checks its precomputation against. The default is a
    /// cautious guess for a morph that does not say (5 us + 50 ns a value);
    /// the built-in morphs give figures measured on a 2-core machine of this
    /// project's class (`cargo bench -p morphspace-core --bench cost_model`
    /// sets the model against measurements).
    fn evaluation_seconds(&self, values: usize) -> f64 {
        5e-6 + 5e-8 * values as f64
    }

    /// m(a, b, t) as a new vector.
    fn morph(&self, shape: &Shape, a: &[f64], b: &[f64], t: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; a.len()];
        self.morph_into(shape, a, b, t, &mut out)?;
        Ok(out)
    }
}

/// What [`Morph::prepare`] made of a morph for a shape.
#[derive(Debug)]
pub enum Prepared {
    /// The morph is ready as it is.
    Itself,
    /// This specialisation takes its place.
    Specialised(std::sync::Arc<dyn Morph>),
}

/// The morph ready for objects of `shape` with `reference` (see
/// [`Morph::prepare`]): the one step between choosing a morph and using it,
/// for a space and for a single morph alike.
pub fn prepare(
    morph: std::sync::Arc<dyn Morph>,
    shape: &Shape,
    reference: &[f64],
) -> Result<std::sync::Arc<dyn Morph>> {
    Ok(match morph.prepare(shape, reference)? {
        Prepared::Itself => morph,
        Prepared::Specialised(m) => m,
    })
}

/// [`Prepared::Itself`] for polygons; for any other shape the error that
/// `what` morphs polygons only.
pub(crate) fn polygons_only(what: &str, shape: &Shape) -> Result<Prepared> {
    match shape {
        Shape::Polygon { .. } => Ok(Prepared::Itself),
        other => Err(crate::error::CoreError::invalid(
            "morph",
            format!("{what} morphs polygons, not {}", other.kind()),
        )),
    }
}

/// The morph for an API name, if it is one this build knows.
pub fn by_name(name: &str) -> Option<std::sync::Arc<dyn Morph>> {
    match name {
        "linear" => Some(std::sync::Arc::new(Linear)),
        "arap" => Some(std::sync::Arc::new(Arap::new())),
        "intrinsic" => Some(std::sync::Arc::new(Intrinsic)),
        "warp" => Some(std::sync::Arc::new(Warp::affine())),
        "warp_tps" => Some(std::sync::Arc::new(Warp::thin_plate())),
        _ => None,
    }
}

/// Names of all morphs this build knows, for error messages and the API.
pub const NAMES: &[&str] = &["linear", "arap", "intrinsic", "warp", "warp_tps"];
