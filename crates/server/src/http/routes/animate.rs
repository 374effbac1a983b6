//! `POST /v1/spaces/{id}/animate`: frames along a curve through keyframes
//! (seed 5.6), and `GET /v1/spaces/{id}/gltf`: a linear mesh space as glTF
//! morph targets (`service::animation`).

use std::collections::HashMap;

use axum::extract::{MatchedPath, Path, Query, State};
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use morphspace_core::Kind;

use crate::error::ApiResult;
use crate::http::auth::Tenant;
use crate::http::extract::ApiJson;
use crate::http::routes::{accept, fixed_format, space_in_format, Rendition};
use crate::service;
use crate::service::animation::{AnimateBody, GLB};
use crate::state::AppS;

/// The renditions beside JSON, one for each kind that has one.
const RENDITIONS: &[Rendition] = &[
    ("png", Kind::Image, "image/apng"),
    ("svg", Kind::Polygon, "image/svg+xml"),
    ("glb", Kind::Mesh, GLB),
];

/// Handler of `/animate` and of its dedicated routes (`/animate/png|svg|glb`):
/// JSON, or an APNG (image spaces), an SMIL animation (polygon spaces) or
/// glTF (mesh spaces), chosen by the route, `?format=` or `Accept`.
pub async fn animate(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    matched: MatchedPath,
    headers: HeaderMap,
    Query(q): Query<HashMap<String, String>>,
    ApiJson(body): ApiJson<AnimateBody>,
) -> ApiResult<Response> {
    let (space, format) = space_in_format(
        &state,
        &tenant,
        &id,
        &q,
        accept(&headers),
        fixed_format(&matched, "animate"),
        RENDITIONS,
    )
    .await?;
    let body = service::animation::animate(&state, space, format, body).await?;
    Ok(body.into_response())
}

/// `GET /v1/spaces/{id}/gltf`: a linear mesh space as B0 with n-1 morph
/// targets; glTF's weights are the space's coordinates.
pub async fn export(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Response> {
    let body = service::animation::export(&state, &tenant, &id).await?;
    Ok(body.into_response())
}
