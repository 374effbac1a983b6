//! Synthesis (eq. 5.31): the object at given weights, coordinates or mode
//! coefficients, in JSON or the kind's rendition, or the objects at many
//! points in one computation, each encoded as it is made.

use std::io::Write;
use std::sync::Arc;

use morphspace_core::space::Space;
use morphspace_core::{CoreError, Shape};
use serde::Deserialize;
use serde_json::json;

use crate::codec::encoded::{spool_bytes, Encoded, Spool};
use crate::codec::{json::encode, obj, png, svg};
use crate::compute::Cost;
use crate::error::{finite_result, ApiError, ApiResult};
use crate::state::AppState;

/// Body: exactly one of `weights` (n) or `coordinates` (n - 1), or
/// `points`, a list of such.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthesizeBody {
    weights: Option<Vec<f64>>,
    coordinates: Option<Vec<f64>>,
    modes: Option<Vec<f64>>,
    points: Option<Vec<Point>>,
}

/// One point of a batch: exactly one of `weights` or `coordinates`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    weights: Option<Vec<f64>>,
    coordinates: Option<Vec<f64>>,
    modes: Option<Vec<f64>>,
}

/// Most points in one batch synthesis. Memory is bounded apart from this
/// by the compute pool's budget, which refuses a batch whose objects would
/// not fit (413).
pub const MAX_POINTS: usize = 4096;

/// The weights of a point given by `weights`, by `coordinates` or by
/// `modes` coefficients (in standard deviations along the space's principal
/// modes, which [`modes_ready`] has computed), checked; fields named under
/// `at` (`points[i]`) in a batch.
fn point_weights(
    space: &Space,
    weights: Option<Vec<f64>>,
    coordinates: Option<Vec<f64>>,
    modes: Option<Vec<f64>>,
    at: Option<&str>,
) -> ApiResult<Vec<f64>> {
    let field = |name: &str| match at {
        Some(at) => format!("{at}.{name}"),
        None => name.to_string(),
    };
    let placed = |e: CoreError| match at {
        Some(at) => ApiError::from(e.within(at)),
        None => ApiError::from(e),
    };
    match (weights, coordinates, modes) {
        (Some(w), None, None) => {
            bounded(&w, &field("weights"))?;
            space.check_weights(&w).map_err(placed)?;
            Ok(w)
        }
        (None, Some(c), None) => {
            bounded(&c, &field("coordinates"))?;
            space.weights_from_coordinates(&c).map_err(placed)
        }
        (None, None, Some(c)) => {
            bounded(&c, &field("modes"))?;
            let modes = space.modes();
            let w = modes.weights_at(&c).ok_or_else(|| {
                ApiError::invalid(
                    field("modes"),
                    format!(
                        "the space has {} modes; {} coefficients given",
                        modes.variances.len(),
                        c.len()
                    ),
                )
            })?;
            bounded(&w, &field("modes"))?;
            Ok(w)
        }
        _ => Err(ApiError::invalid(
            field("weights"),
            "give exactly one of `weights`, `coordinates` or `modes`",
        )),
    }
}

/// One synthesis as JSON: the object, its weights and coordinates, and the
/// morphs it took.
fn synthesis_json(
    shape: &Shape,
    weights: &[f64],
    synth: &morphspace_core::synthesis::Synthesized,
) -> serde_json::Value {
    json!({
        "object": encode(shape, &synth.values),
        "coordinates": weights[1..],
        "weights": weights,
        "morph_calls": synth.morph_calls,
    })
}

/// The objects at `points`, in order, as JSON: one computation in the pool
/// for the whole batch, each object encoded as it is made.
async fn synthesize_points(
    state: &AppState,
    space: Arc<Space>,
    points: Vec<Point>,
) -> ApiResult<Encoded> {
    if points.is_empty() || points.len() > MAX_POINTS {
        return Err(ApiError::invalid(
            "points",
            format!("give 1 to {MAX_POINTS} points"),
        ));
    }
    let mut weights = Vec::with_capacity(points.len());
    for (i, p) in points.into_iter().enumerate() {
        weights.push(point_weights(
            &space,
            p.weights,
            p.coordinates,
            p.modes,
            Some(&format!("points[{i}]")),
        )?);
    }
    let (n, d) = (space.base_count(), space.shape().len());
    let m = weights.len();
    let cost = m * n * d;
    let (morph_calls, body) = state
        .compute
        .run(
            Cost::new(cost, points_working_bytes(m, n, d)),
            move |control| -> ApiResult<_> {
                let shape = space.shape();
                // Each object is printed into the answer as it is made, so
                // only one object's JSON tree is alive at a time, and a large
                // answer is spooled to disk instead of being held whole.
                let mut out = Spool::new();
                let io = |e: std::io::Error| ApiError::Internal(e.to_string());
                out.write_all(b"{\"objects\":[").map_err(io)?;
                let mut calls = 0;
                for (i, w) in weights.iter().enumerate() {
                    if control.is_canceled() {
                        return Err(CoreError::Canceled.into());
                    }
                    let synth = space.synthesize(w)?;
                    finite_result(&synth.values, &format!("points[{i}]"))?;
                    calls += synth.morph_calls;
                    if i > 0 {
                        out.write_all(b",").map_err(io)?;
                    }
                    serde_json::to_writer(&mut out, &synthesis_json(shape, w, &synth))
                        .map_err(|e| ApiError::Internal(e.to_string()))?;
                }
                out.write_all(b"]}").map_err(io)?;
                let body = Encoded::spooled("application/json", out)?;
                Ok((calls, body))
            },
        )
        .await??;
    if morph_calls > 0 {
        state.metrics.morphs("synthesis", morph_calls);
    }
    Ok(body)
}

/// Bytes of the JSON answer of `m` points of a space of `n` bases of `d`
/// values, at most: a number prints in at most 24 characters and its comma
/// (ryu's shortest form, exponent included), each object carries its `d`
/// values and its `2n - 1` weights and coordinates, and 256 bytes of keys
/// and the morph count.
pub fn points_text_bytes(m: usize, n: usize, d: usize) -> usize {
    m.saturating_mul((d + 2 * n).saturating_mul(25) + 256) + 64
}

/// Working memory of a batch of `m` points, at most: the answer's spool
/// (its text up to the spool's memory), and one object at a time as values
/// (8 bytes each) and as a JSON tree (a `Value` of 32 bytes and its share
/// of the array per value, 48 with room for the array's growth).
pub fn points_working_bytes(m: usize, n: usize, d: usize) -> usize {
    spool_bytes(points_text_bytes(m, n, d)) + (d + 2 * n) * (8 + 48) + 4096
}

/// The object at one point, in `format` (`json`, or the space kind's
/// rendition `png`, `obj` or `svg`), or the objects at `points` as JSON.
pub async fn synthesize(
    state: &AppState,
    space: Arc<Space>,
    format: String,
    body: SynthesizeBody,
) -> ApiResult<Encoded> {
    let by_modes = body.modes.is_some() || body.points.iter().flatten().any(|p| p.modes.is_some());
    if by_modes {
        modes_ready(state, &space).await?;
    }
    if let Some(points) = body.points {
        if body.weights.is_some() || body.coordinates.is_some() || body.modes.is_some() {
            return Err(ApiError::invalid(
                "points",
                "give `points` or one point's `weights` or `coordinates`, not both",
            ));
        }
        if format != "json" {
            return Err(ApiError::invalid(
                "format",
                "a batch of points is answered as JSON only",
            ));
        }
        return synthesize_points(state, space, points).await;
    }
    let from_coordinates = body.coordinates.is_some();
    let weights = point_weights(&space, body.weights, body.coordinates, body.modes, None)?;
    let cost = space.base_count() * space.shape().len();
    let bytes = object_working_bytes(space.shape().len());
    let (morph_calls, body) = state
        .compute
        .run(Cost::new(cost, bytes), move |_| -> ApiResult<_> {
            let synth = space.synthesize(&weights)?;
            let input = if from_coordinates {
                "coordinates"
            } else {
                "weights"
            };
            finite_result(&synth.values, input)?;
            let shape = space.shape();
            let body = match format.as_str() {
                "png" => Encoded::new(
                    "image/png",
                    png::encode(shape, &synth.values).map_err(ApiError::Internal)?,
                ),
                "obj" => {
                    let Shape::Mesh { dim, faces, .. } = shape else {
                        unreachable!("checked by space_in_format")
                    };
                    Encoded::new(
                        "model/obj",
                        obj::write(*dim, &synth.values, faces).into_bytes(),
                    )
                }
                "svg" => Encoded::new("image/svg+xml", svg::polygon(&synth.values).into_bytes()),
                _ => Encoded::json(&synthesis_json(shape, &weights, &synth))?,
            };
            Ok((synth.morph_calls, body))
        })
        .await??;
    if morph_calls > 0 {
        state.metrics.morphs("synthesis", morph_calls);
    }
    Ok(body)
}

/// The working memory of synthesising one object of `size` values: the
/// object as f64, a scratch copy (a warp's two warped sides), and its JSON
/// text (up to 24 bytes a value) or its PNG.
pub fn object_working_bytes(size: usize) -> usize {
    size.saturating_mul(40)
}

/// Computes the space's principal modes in the compute pool where they are
/// not kept yet (a thin SVD of the bases), so that `point_weights` reads
/// them without computing on the runtime.
async fn modes_ready(state: &AppState, space: &Arc<Space>) -> ApiResult<()> {
    let space = space.clone();
    let (n, size) = (space.base_count(), space.shape().len());
    state
        .compute
        .run(Cost::new(size * n * n, size * n * 16), move |_| {
            space.modes();
        })
        .await
}

/// Largest |weight| or |coordinate| accepted: the core's one bound, which
/// analysis also keeps to.
pub use morphspace_core::space::MAX_WEIGHT;

/// 422 naming the first weight or coordinate beyond [`MAX_WEIGHT`].
pub fn bounded(values: &[f64], field: &str) -> ApiResult<()> {
    match morphspace_core::space::first_beyond_weight_bound(values) {
        None => Ok(()),
        Some(i) => Err(ApiError::invalid(
            format!("{field}[{i}]"),
            format!("must be a finite number in [-{MAX_WEIGHT:e}, {MAX_WEIGHT:e}]"),
        )),
    }
}
