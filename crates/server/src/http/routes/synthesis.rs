//! `POST /v1/spaces/{id}/synthesize` and its renditions: the object at
//! given weights (eq. 5.31), or the objects at many points in one request
//! (`service::synthesis`).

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
use crate::service::synthesis::SynthesizeBody;
use crate::state::AppS;

/// The renditions beside JSON, one for each kind that has one.
const RENDITIONS: &[Rendition] = &[
    ("png", Kind::Image, "image/png"),
    ("obj", Kind::Mesh, "model/obj"),
    ("svg", Kind::Polygon, "image/svg+xml"),
];

/// Handler of `/synthesize` and of its dedicated routes
/// (`/synthesize/png|obj|svg`); PNG, OBJ and SVG for image, mesh and polygon
/// spaces, chosen by the route, `?format=` or `Accept`.
pub async fn synthesize(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    matched: MatchedPath,
    headers: HeaderMap,
    Query(q): Query<HashMap<String, String>>,
    ApiJson(body): ApiJson<SynthesizeBody>,
) -> ApiResult<Response> {
    let (space, format) = space_in_format(
        &state,
        &tenant,
        &id,
        &q,
        accept(&headers),
        fixed_format(&matched, "synthesize"),
        RENDITIONS,
    )
    .await?;
    let body = service::synthesis::synthesize(&state, space, format, body).await?;
    Ok(body.into_response())
}
