//! Webhook endpoints: register (the secret shown once), list, read,
//! delete, and each one's delivery log. Tenant-scoped like everything.

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::auth::Tenant;
use crate::clock::now;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::extract::ApiJson;
use crate::router::AppS;
use crate::store::{DeliveryRecord, WebhookRecord};
use crate::webhooks::{guard, new_secret, EVENTS};

/// Endpoints one tenant may keep.
pub const MAX_WEBHOOKS: i64 = 100;
/// Deliveries a log shows, the newest first.
const LOG_LIMIT: i64 = 100;

/// Body of `POST /v1/webhooks`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreateWebhook {
    url: String,
    events: Option<Vec<String>>,
}

/// A webhook URL for this service, or 422 naming `field`.
pub fn checked_url(state: &crate::state::AppState, url: &str, field: &str) -> ApiResult<String> {
    guard::check_url(url, state.config.webhook_allow_private)
        .map(|u| u.to_string())
        .map_err(|why| ApiError::invalid(field, why))
}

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
    let url = checked_url(&state, &body.url, "url")?;
    let events = match body.events {
        None => EVENTS.iter().map(|e| e.to_string()).collect(),
        Some(events) => {
            if events.is_empty() {
                return Err(ApiError::invalid("events", "give at least one event"));
            }
            if let Some(e) = events.iter().find(|e| !EVENTS.contains(&e.as_str())) {
                return Err(ApiError::invalid(
                    "events",
                    format!(
                        "unknown event `{e}`; expected some of {}",
                        EVENTS.join(", ")
                    ),
                ));
            }
            let mut events = events;
            events.sort();
            events.dedup();
            events
        }
    };
    let record = WebhookRecord {
        id: uuid::Uuid::new_v4().to_string(),
        tenant: tenant.0,
        url,
        events,
        secret: new_secret(),
        failures: 0,
        disabled_at: None,
        disabled_reason: None,
        created_at: now(),
    };
    if !state
        .store
        .insert_webhook(record.clone(), MAX_WEBHOOKS)
        .await?
    {
        return Err(ApiError::new(
            ErrorCode::WebhookQuotaExceeded,
            format!("a tenant keeps at most {MAX_WEBHOOKS} webhook endpoints; delete one first"),
        ));
    }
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

async fn tenant_webhook(
    state: &crate::state::AppState,
    tenant: &Tenant,
    id: &str,
) -> ApiResult<WebhookRecord> {
    state
        .store
        .webhook(id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("webhook", id))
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
