//! `POST /v1/morph`: one two-object morph m(A, B, t).

use axum::extract::State;
use axum::Json;
use morphspace_core::Kind;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::app::{compute, ApiJson, AppS};
use crate::codec::json::{decode, encode};
use crate::error::{ApiError, ApiResult};

/// Body of `POST /v1/morph`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MorphBody {
    kind: String,
    morph: Option<String>,
    a: Value,
    b: Value,
    t: f64,
}

/// Handler.
pub async fn morph(
    State(_state): AppS,
    ApiJson(body): ApiJson<MorphBody>,
) -> ApiResult<Json<Value>> {
    let kind = Kind::parse(&body.kind)
        .ok_or_else(|| ApiError::invalid("kind", format!("unknown kind `{}`", body.kind)))?;
    let name = body.morph.unwrap_or_else(|| "linear".into());
    let morph = morphspace_core::morph::by_name(&name).ok_or_else(|| {
        ApiError::invalid(
            "morph",
            format!(
                "unknown morph `{name}`; expected one of {}",
                morphspace_core::morph::NAMES.join(", ")
            ),
        )
    })?;
    if !body.t.is_finite() {
        return Err(ApiError::invalid("t", "must be a finite number"));
    }
    let a = decode(kind, &body.a, "a")?;
    let b = decode(kind, &body.b, "b")?;
    if let Some((field, reason)) = a.shape().mismatch(b.shape()) {
        return Err(ApiError::invalid(format!("b.{field}"), reason));
    }
    morph
        .supports(a.shape())
        .map_err(|e| ApiError::from(e.within("morph")))?;
    let t = body.t;
    let shape = a.shape().clone();
    let out = compute(shape.len(), move || {
        morph.morph(a.shape(), a.values(), b.values(), t)
    })
    .await??;
    Ok(Json(json!({ "object": encode(&shape, &out) })))
}
