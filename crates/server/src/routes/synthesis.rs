//! `POST /v1/spaces/{id}/synthesize`: the object at given weights (eq. 5.31).

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::response::{IntoResponse, Response};
use morphspace_core::{Kind, Shape};
use serde::Deserialize;
use serde_json::json;

use crate::auth::Tenant;
use crate::codec::{json::encode, obj, png, svg};
use crate::compute::Cost;
use crate::error::{finite_result, ApiError, ApiResult};
use crate::extract::ApiJson;
use crate::router::AppS;
use crate::routes::{space_in_format, Encoded};

/// Body: exactly one of `weights` (n) or `coordinates` (n - 1).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthesizeBody {
    weights: Option<Vec<f64>>,
    coordinates: Option<Vec<f64>>,
}

/// Handler; `?format=png|obj|svg` answers that media type for image, mesh
/// and polygon spaces.
pub async fn synthesize(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    Query(q): Query<HashMap<String, String>>,
    ApiJson(body): ApiJson<SynthesizeBody>,
) -> ApiResult<Response> {
    let (space, format) = space_in_format(
        &state,
        &tenant,
        &id,
        &q,
        &[
            ("png", Kind::Image),
            ("obj", Kind::Mesh),
            ("svg", Kind::Polygon),
        ],
    )
    .await?;
    let body_had_coordinates = body.coordinates.is_some();
    let weights = match (body.weights, body.coordinates) {
        (Some(w), None) => {
            bounded(&w, "weights")?;
            space.check_weights(&w)?;
            w
        }
        (None, Some(c)) => {
            bounded(&c, "coordinates")?;
            space.weights_from_coordinates(&c)?
        }
        _ => {
            return Err(ApiError::invalid(
                "weights",
                "give exactly one of `weights` or `coordinates`",
            ))
        }
    };
    let from_coordinates = body_had_coordinates;
    let cost = space.base_count() * space.shape().len();
    let format = format.to_owned();
    // The object as f64, a scratch copy, and its JSON text (up to 24 bytes
    // a value).
    let bytes = space.shape().len() * 40;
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
                "png" => Encoded {
                    content_type: "image/png",
                    bytes: png::encode(shape, &synth.values).map_err(ApiError::Internal)?,
                },
                "obj" => {
                    let Shape::Mesh { dim, faces, .. } = shape else {
                        unreachable!("checked by space_in_format")
                    };
                    Encoded {
                        content_type: "model/obj",
                        bytes: obj::write(*dim, &synth.values, faces).into_bytes(),
                    }
                }
                "svg" => Encoded {
                    content_type: "image/svg+xml",
                    bytes: svg::polygon(&synth.values).into_bytes(),
                },
                _ => Encoded::json(&json!({
                    "object": encode(shape, &synth.values),
                    "coordinates": weights[1..],
                    "weights": weights,
                    "morph_calls": synth.morph_calls,
                }))?,
            };
            Ok((synth.morph_calls, body))
        })
        .await??;
    if morph_calls > 0 {
        state.metrics.morphs("synthesis", morph_calls);
    }
    Ok(body.into_response())
}

/// Largest |weight| or |coordinate| accepted. Points a million times the
/// basis' extent away are beyond any use, and the bound keeps linear
/// synthesis finite for every object the core accepts.
pub const MAX_WEIGHT: f64 = 1e6;

/// 422 naming the first weight or coordinate beyond [`MAX_WEIGHT`].
pub fn bounded(values: &[f64], field: &str) -> ApiResult<()> {
    match values
        .iter()
        .position(|x| !x.is_finite() || x.abs() > MAX_WEIGHT)
    {
        None => Ok(()),
        Some(i) => Err(ApiError::invalid(
            format!("{field}[{i}]"),
            format!("must be a finite number in [-{MAX_WEIGHT:e}, {MAX_WEIGHT:e}]"),
        )),
    }
}
