//! `POST /v1/spaces/{id}/synthesize`: the object at given weights (eq. 5.31).

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::response::{IntoResponse, Response};
use morphspace_core::{Kind, Shape};
use serde::Deserialize;
use serde_json::json;

use crate::app::{compute, ApiJson, AppS};
use crate::auth::Tenant;
use crate::codec::{json::encode, obj, png, svg};
use crate::error::{ApiError, ApiResult};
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
    let weights = match (body.weights, body.coordinates) {
        (Some(w), None) => {
            space.check_weights(&w)?;
            w
        }
        (None, Some(c)) => space.weights_from_coordinates(&c)?,
        _ => {
            return Err(ApiError::invalid(
                "weights",
                "give exactly one of `weights` or `coordinates`",
            ))
        }
    };
    let cost = space.base_count() * space.shape().len();
    let format = format.to_owned();
    let (morph_calls, body) = compute(cost, move || -> ApiResult<_> {
        let synth = space.synthesize(&weights)?;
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
