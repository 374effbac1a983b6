//! `Idempotency-Key` on the POSTs that create things (IETF httpapi
//! idempotency draft): a retry gets the first response again, the same key
//! with a different request is a 422, a retry while the first is still being
//! handled is a 409. Server errors are not kept, so the client may retry them.

use std::sync::Arc;

use axum::body::{to_bytes, Body};
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

use crate::app::AppState;
use crate::error::ApiError;
use crate::store::sqlite::now;

/// Header names.
const KEY: &str = "idempotency-key";
const REPLAYED: &str = "idempotent-replayed";
/// Longest accepted key.
const MAX_KEY: usize = 255;

/// A kept request and, once done, its response.
#[derive(sqlx::FromRow)]
struct Kept {
    fingerprint: String,
    state: String,
    status: Option<i64>,
    location: Option<String>,
    content_type: Option<String>,
    body: Option<Vec<u8>>,
}

/// The middleware, for routes that create resources.
pub async fn idempotent(State(state): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    match handle(state, req, next).await {
        Ok(r) => r,
        Err(e) => e.into_response(),
    }
}

async fn handle(state: Arc<AppState>, req: Request, next: Next) -> Result<Response, ApiError> {
    let Some(key) = req.headers().get(KEY) else {
        return Ok(next.run(req).await);
    };
    let key = key
        .to_str()
        .ok()
        .filter(|k| !k.is_empty() && k.len() <= MAX_KEY)
        .ok_or_else(|| {
            ApiError::invalid(
                "Idempotency-Key",
                format!("must be 1 to {MAX_KEY} visible ASCII characters"),
            )
        })?
        .to_string();
    // Keys are scoped by tenant: two tenants may use the same key.
    let tenant = req
        .extensions()
        .get::<crate::auth::Tenant>()
        .map(|t| t.0.clone())
        .unwrap_or_default();
    let key = format!("{tenant}:{key}");
    let (parts, body) = req.into_parts();
    let bytes = to_bytes(body, state.config.max_body).await.map_err(|_| {
        ApiError::client(
            StatusCode::PAYLOAD_TOO_LARGE,
            "payload_too_large",
            "the body exceeds the configured size limit (see --max-body)",
        )
    })?;
    let mut h = Sha256::new();
    h.update(parts.method.as_str().as_bytes());
    h.update(b" ");
    h.update(parts.uri.path().as_bytes());
    h.update(b"\n");
    h.update(&bytes);
    let fingerprint: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    let pool = state.store.pool();
    let inserted = sqlx::query(
        "INSERT INTO idempotency (key, fingerprint, state, created_at) VALUES (?, ?, 'in_progress', ?)
         ON CONFLICT (key) DO NOTHING",
    )
    .bind(&key)
    .bind(&fingerprint)
    .bind(now())
    .execute(pool)
    .await?
    .rows_affected()
        == 1;
    if !inserted {
        let row: Option<Kept> = sqlx::query_as(
            "SELECT fingerprint, state, status, location, content_type, body FROM idempotency WHERE key = ?",
        )
        .bind(&key)
        .fetch_optional(pool)
        .await?;
        let Some(Kept {
            fingerprint: fp,
            state: st,
            status,
            location,
            content_type: ctype,
            body,
        }) = row
        else {
            return Err(ApiError::client(
                StatusCode::CONFLICT,
                "request_in_progress",
                "retry the request",
            ));
        };
        if fp != fingerprint {
            return Err(ApiError::client(
                StatusCode::UNPROCESSABLE_ENTITY,
                "idempotency_key_reused",
                "this Idempotency-Key was used for a different request",
            ));
        }
        if st == "in_progress" {
            return Err(ApiError::client(
                StatusCode::CONFLICT,
                "request_in_progress",
                "a request with this Idempotency-Key is still being handled; retry later",
            )
            .retry_after(1));
        }
        let mut r = Response::new(Body::from(body.unwrap_or_default()));
        *r.status_mut() =
            StatusCode::from_u16(status.unwrap_or(200) as u16).unwrap_or(StatusCode::OK);
        let hs = r.headers_mut();
        if let Some(l) = location.and_then(|l| HeaderValue::from_str(&l).ok()) {
            hs.insert(header::LOCATION, l);
        }
        if let Some(c) = ctype.and_then(|c| HeaderValue::from_str(&c).ok()) {
            hs.insert(header::CONTENT_TYPE, c);
        }
        hs.insert(REPLAYED, HeaderValue::from_static("true"));
        return Ok(r);
    }
    let resp = next
        .run(Request::from_parts(parts, Body::from(bytes)))
        .await;
    if resp.status().is_server_error() {
        sqlx::query("DELETE FROM idempotency WHERE key = ?")
            .bind(&key)
            .execute(pool)
            .await?;
        return Ok(resp);
    }
    let (rparts, rbody) = resp.into_parts();
    let rbytes = to_bytes(rbody, usize::MAX)
        .await
        .map_err(|e| ApiError::Internal(format!("reading the response: {e}")))?;
    let hv = |n: header::HeaderName| {
        rparts
            .headers
            .get(n)
            .and_then(|v| v.to_str().ok())
            .map(str::to_string)
    };
    sqlx::query("UPDATE idempotency SET state = 'done', status = ?, location = ?, content_type = ?, body = ? WHERE key = ?")
        .bind(rparts.status.as_u16() as i64)
        .bind(hv(header::LOCATION))
        .bind(hv(header::CONTENT_TYPE))
        .bind(rbytes.to_vec())
        .bind(&key)
        .execute(pool)
        .await?;
    Ok(Response::from_parts(rparts, Body::from(rbytes)))
}
