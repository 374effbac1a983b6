//! Webhook endpoints: register (the secret shown once), list, read,
//! delete, and each one's delivery log. Tenant-scoped like everything.

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::{json, Value};

use crate::error::{ApiError, ApiResult};
use crate::http::auth::Tenant;
use crate::http::extract::ApiJson;
use crate::service;
use crate::service::webhooks::{tenant_webhook, CreateWebhook};
use crate::state::AppS;
use crate::store::{DeliveryRecord, WebhookRecord};

/// Deliveries a log shows, the newest first.
const LOG_LIMIT: i64 = 100;

fn webhook_json(w: &WebhookRecord) -> Value {
    json!({
        "id": w.id,
        "url": w.url,
        "events": w.events,
        "enabled": w.disabled_at.is_none(),
        "disabled_at": w.disabled_at,
        "disabled_reason": w.disabled_reason,
        "consecutive_failures": w.failures,
        "created_at": w.created_at,
    })
}

fn delivery_json(d: &DeliveryRecord) -> Value {
    json!({
        "id": d.id,
        "event": d.event,
        "job_id": d.job_id,
        "status": d.status,
        "attempts": d.attempts,
        "last_status_code": d.last_code,
        "last_error": d.last_error,
        "next_attempt_at": d.next_at.map(crate::clock::iso),
        "created_at": d.created_at,
        "delivered_at": d.delivered_at,
    })
}

/// Handler of `POST /v1/webhooks`: 201 with the endpoint and its secret,
/// shown here only.
pub async fn create(
    State(state): AppS,
    tenant: Tenant,
    ApiJson(body): ApiJson<CreateWebhook>,
) -> ApiResult<Response> {
    let record = service::webhooks::register(&state, tenant, body).await?;
    let mut body = webhook_json(&record);
    body["secret"] = json!(record.secret);
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, format!("/v1/webhooks/{}", record.id))],
        Json(body),
    )
        .into_response())
}

/// Handler of `GET /v1/webhooks`: the tenant's endpoints, oldest first.
pub async fn list(State(state): AppS, tenant: Tenant) -> ApiResult<Json<Value>> {
    let all = state.store.webhooks(&tenant.0).await?;
    Ok(Json(json!({
        "results": all.iter().map(webhook_json).collect::<Vec<_>>(),
        "total": all.len(),
    })))
}

/// Handler of `GET /v1/webhooks/{id}`.
pub async fn get(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Json<Value>> {
    Ok(Json(webhook_json(
        &tenant_webhook(&state, &tenant, &id).await?,
    )))
}

/// Handler of `DELETE /v1/webhooks/{id}`: the endpoint and its log go;
/// deliveries pending for it are not attempted.
pub async fn delete(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<StatusCode> {
    if state.store.delete_webhook(&id, &tenant.0).await? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::not_found("webhook", &id))
    }
}

/// Handler of `GET /v1/webhooks/{id}/deliveries`: the last deliveries,
/// newest first, with their attempts and the last answer.
pub async fn deliveries(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Json<Value>> {
    tenant_webhook(&state, &tenant, &id).await?;
    let log = state.store.deliveries(&id, &tenant.0, LOG_LIMIT).await?;
    Ok(Json(json!({
        "results": log.iter().map(delivery_json).collect::<Vec<_>>(),
        "limit": LOG_LIMIT,
    })))
}
