//! Spaces: register, list, read, read a base, delete.

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::{json, Value};

use crate::error::{ApiError, ApiResult};
use crate::http::auth::Tenant;
use crate::http::extract::ApiJson;
use crate::http::routes::{only_params, page, paging};
use crate::service;
use crate::service::spaces::CreateSpace;
use crate::state::AppS;
use crate::store::SpaceRecord;

/// `POST /v1/spaces`: 201 with the space and its `Location`.
pub async fn create(
    State(state): AppS,
    tenant: Tenant,
    ApiJson(body): ApiJson<CreateSpace>,
) -> ApiResult<Response> {
    let loaded = service::spaces::register(&state, tenant, body).await?;
    let location = format!("/v1/spaces/{}", loaded.record.id);
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, location)],
        Json(space_json(&loaded.record)),
    )
        .into_response())
}

/// The Space view of a record.
pub fn space_json(r: &SpaceRecord) -> Value {
    let finite = |x: f64| x.is_finite().then_some(x);
    let q = &r.quality;
    json!({
        "id": r.id,
        "name": r.name,
        "kind": r.kind.as_str(),
        "morph": r.morph.name(),
        "distance": r.distance.name(),
        "base_count": r.base_count,
        "dimension": r.base_count - 1,
        "object_size": r.object_size,
        "linear": r.morph.is_linear(),
        "quality": {
            "singular_values": q.singular_values.iter().map(|&x| finite(x)).collect::<Vec<_>>(),
            "condition_ratio": finite(q.condition_ratio),
            "rank": q.rank,
            "independent": q.independent,
        },
        "align": r.align.as_str(),
        "alignment": r.alignment.as_ref().map(|a| a.iter().map(|t| json!({
            "rotation": t.rotation,
            "translation": t.translation,
        })).collect::<Vec<_>>()),
        "created_at": r.created_at,
    })
}

/// `GET /v1/spaces`.
pub async fn list(
    State(state): AppS,
    tenant: Tenant,
    Query(q): Query<HashMap<String, String>>,
) -> ApiResult<Response> {
    only_params(&q, &["limit", "from"])?;
    let cursors = state.cursors(&tenant);
    let (limit, from) = paging(&q, &cursors)?;
    let (rows, total) = state.store.spaces(&tenant.0, from, limit + 1).await?;
    let seqs: Vec<i64> = rows.iter().map(|r| r.seq).collect();
    Ok(Json(page(
        rows.iter().map(space_json).collect(),
        &seqs,
        total,
        limit,
        q.get("from"),
        &cursors,
    ))
    .into_response())
}

/// `GET /v1/spaces/{id}`.
pub async fn get(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Json<Value>> {
    let row = state
        .store
        .space(&id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("space", &id))?;
    Ok(Json(space_json(&row)))
}

/// `GET /v1/spaces/{id}/bases/{index}`: the base as an object of the space's kind.
pub async fn base(
    State(state): AppS,
    tenant: Tenant,
    Path((id, index)): Path<(String, String)>,
) -> ApiResult<Response> {
    Ok(service::spaces::base(&state, &tenant, &id, &index)
        .await?
        .into_response())
}

/// `DELETE /v1/spaces/{id}`: 204; its unfinished jobs are canceled.
pub async fn delete(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<StatusCode> {
    service::spaces::delete(&state, &tenant, id).await?;
    Ok(StatusCode::NO_CONTENT)
}
