//! Webhook endpoints: registering one (its URL checked by the address
//! guard, its events, its secret), and finding a tenant's.

use serde::Deserialize;

use crate::clock::now;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::state::AppState;
use crate::store::WebhookRecord;
use crate::tenant::Tenant;
use crate::webhooks::{guard, new_secret, EVENTS};

/// Endpoints one tenant may keep.
pub const MAX_WEBHOOKS: i64 = 100;

/// Body of `POST /v1/webhooks`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreateWebhook {
    url: String,
    events: Option<Vec<String>>,
}

/// A webhook URL for this service, or 422 naming `field`.
pub fn checked_url(state: &AppState, url: &str, field: &str) -> ApiResult<String> {
    guard::check_url(url, state.config.webhook_allow_private)
        .map(|u| u.to_string())
        .map_err(|why| ApiError::invalid(field, why))
}

/// Registers an endpoint; the record holds its secret, which only the
/// answer to this registration shows.
pub async fn register(
    state: &AppState,
    tenant: Tenant,
    body: CreateWebhook,
) -> ApiResult<WebhookRecord> {
    let url = checked_url(state, &body.url, "url")?;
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
    Ok(record)
}

/// The tenant's endpoint `id`, or 404.
pub async fn tenant_webhook(
    state: &AppState,
    tenant: &Tenant,
    id: &str,
) -> ApiResult<WebhookRecord> {
    state
        .store
        .webhook(id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("webhook", id))
}
