//! The webhooks aggregate: a tenant's endpoints, and the outbox of
//! deliveries. The outbox rows are written by the command that ends a job
//! (`ended.rs`): the event once in `webhook_events`, a delivery row per
//! endpoint. This file leases them to
//! the delivery loop, fairly, records how each attempt ended, and prunes
//! what was settled long ago.

use sqlx::QueryBuilder;

use super::{Db, TENANT_LOCK};

use crate::clock::{now, unix_now};
use crate::store::{DeliveryRecord, DueDelivery, Settled, StoreError, StoreResult, WebhookRecord};

/// The backend's pool (this file is compiled once per backend).
type Pool = sqlx::Pool<Db>;

const COLUMNS: &str =
    "id, tenant, url, events, secret, failures, disabled_at, disabled_reason, created_at";

crate::store::from_row! {
    struct Row {
        id: String,
        tenant: String,
        url: String,
        events: String,
        secret: String,
        failures: i64,
        disabled_at: Option<String>,
        disabled_reason: Option<String>,
        created_at: String,
    }
}

impl TryFrom<Row> for WebhookRecord {
    type Error = StoreError;

    fn try_from(r: Row) -> StoreResult<WebhookRecord> {
        Ok(WebhookRecord {
            events: serde_json::from_str(&r.events)
                .map_err(|_| StoreError::Corrupt(format!("webhook {}: bad events", r.id)))?,
            id: r.id,
            tenant: r.tenant,
            url: r.url,
            secret: r.secret,
            failures: r.failures,
            disabled_at: r.disabled_at,
            disabled_reason: r.disabled_reason,
            created_at: r.created_at,
        })
    }
}

/// Counting and inserting are one step under the tenant's lock, as for
/// spaces, so racing registrations cannot pass the limit.
pub(super) async fn insert(pool: &Pool, w: WebhookRecord, limit: i64) -> StoreResult<bool> {
    super::transaction::write(pool, move |tx| {
        Box::pin(async move {
            if let Some(lock) = TENANT_LOCK {
                sqlx::query(lock).bind(&w.tenant).execute(&mut *tx).await?;
            }
            let n = sqlx::query(
                "INSERT INTO webhooks (id, tenant, url, events, secret, created_at)
                 SELECT $1, $2, $3, $4, $5, $6
                 WHERE (SELECT COUNT(*) FROM webhooks WHERE tenant = $2) < $7",
            )
            .bind(&w.id)
            .bind(&w.tenant)
            .bind(&w.url)
            .bind(serde_json::to_string(&w.events).expect("strings serialise"))
            .bind(&w.secret)
            .bind(&w.created_at)
            .bind(limit)
            .execute(&mut *tx)
            .await?
            .rows_affected();
            Ok(n == 1)
        })
    })
    .await
}

pub(super) async fn get(pool: &Pool, id: &str, tenant: &str) -> StoreResult<Option<WebhookRecord>> {
    let row: Option<Row> = sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM webhooks WHERE id = $1 AND tenant = $2"
    ))
    .bind(id)
    .bind(tenant)
    .fetch_optional(pool)
    .await?;
    row.map(WebhookRecord::try_from).transpose()
}

pub(super) async fn list(pool: &Pool, tenant: &str) -> StoreResult<Vec<WebhookRecord>> {
    let rows: Vec<Row> = sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM webhooks WHERE tenant = $1 ORDER BY seq"
    ))
    .bind(tenant)
    .fetch_all(pool)
    .await?;
    rows.into_iter().map(WebhookRecord::try_from).collect()
}

pub(super) async fn delete(pool: &Pool, id: &str, tenant: &str) -> StoreResult<bool> {
    let n = sqlx::query("DELETE FROM webhooks WHERE id = $1 AND tenant = $2")
        .bind(id)
        .bind(tenant)
        .execute(pool)
        .await?
        .rows_affected();
    Ok(n == 1)
}

crate::store::from_row! {
    struct Logged {
        id: String,
        event: String,
        job_id: String,
        status: String,
        attempts: i64,
        next_at: f64,
        last_code: Option<i64>,
        last_error: Option<String>,
        created_at: String,
        delivered_at: Option<String>,
    }
}

pub(super) async fn deliveries(
    pool: &Pool,
    webhook_id: &str,
    tenant: &str,
    limit: i64,
) -> StoreResult<Vec<DeliveryRecord>> {
    let rows: Vec<Logged> = sqlx::query_as(
        "SELECT id, event, job_id, status, attempts, next_at, last_code, last_error, created_at, delivered_at
         FROM deliveries WHERE webhook_id = $1 AND tenant = $2 ORDER BY seq DESC LIMIT $3",
    )
    .bind(webhook_id)
    .bind(tenant)
    .bind(limit)
    .fetch_all(pool)
    .await?;
    Ok(rows
        .into_iter()
        .map(|r| DeliveryRecord {
            next_at: (r.status == "pending").then_some(r.next_at),
            id: r.id,
            event: r.event,
            job_id: r.job_id,
            status: r.status,
            attempts: r.attempts,
            last_code: r.last_code,
            last_error: r.last_error,
            created_at: r.created_at,
            delivered_at: r.delivered_at,
        })
        .collect())
}

/// Attempts in flight at once for one endpoint, over all replicas: a slow
/// receiver holds at most this many of the delivery slots.
pub const PER_ENDPOINT: i64 = 4;
/// Attempts in flight at once for one tenant, over all replicas: half of
/// one replica's slots (`webhooks::IN_FLIGHT`), so that one tenant's slow
/// receivers always leave the other half to everyone else.
pub const PER_TENANT: i64 = 8;

/// Leases due deliveries, fairly: each tenant's due deliveries are ranked
/// by when they fell due, and the lease takes the first of every tenant
/// before the second of any, within `PER_ENDPOINT` and `PER_TENANT`
/// attempts in flight (the leased rows count). The ranking reads every due
/// delivery, which is the backlog of retries due now; the index on due
/// rows keeps the rest out. The outer conditions recheck each row as the
/// update finds it, so two replicas racing never lease one row twice.
const CLAIM: &str = "UPDATE deliveries SET lease_expires = $2
     WHERE seq IN (SELECT seq FROM (
                       SELECT seq, next_at, leased,
                           ROW_NUMBER() OVER (PARTITION BY COALESCE(webhook_id, id) ORDER BY leased DESC, next_at, seq) AS in_endpoint,
                           ROW_NUMBER() OVER (PARTITION BY tenant ORDER BY leased DESC, next_at, seq) AS in_tenant
                       FROM (SELECT seq, id, webhook_id, tenant, next_at,
                                    (lease_expires IS NOT NULL AND lease_expires >= $1) AS leased
                             FROM deliveries WHERE status = 'pending' AND next_at <= $1) AS due) AS ranked
                   WHERE NOT leased AND in_endpoint <= $4 AND in_tenant <= $5
                   ORDER BY in_tenant, next_at LIMIT $3)
       AND status = 'pending' AND (lease_expires IS NULL OR lease_expires < $1)
     RETURNING seq";

crate::store::from_row! {
    struct Due {
        id: String,
        webhook_id: Option<String>,
        url: Option<String>,
        secret: Option<String>,
        payload: String,
        attempts: i64,
        created_unix: f64,
    }
}

/// A read first: the lease is a write, and an idle service would
/// otherwise take the write lock at every poll.
pub(super) async fn claim(pool: &Pool, until: f64, max: usize) -> StoreResult<Vec<DueDelivery>> {
    let t = unix_now();
    let due: Option<i64> = sqlx::query_scalar(
        "SELECT seq FROM deliveries WHERE status = 'pending' AND next_at <= $1
           AND (lease_expires IS NULL OR lease_expires < $1) LIMIT 1",
    )
    .bind(t)
    .fetch_optional(pool)
    .await?;
    if due.is_none() {
        return Ok(vec![]);
    }
    let leased: Vec<i64> = sqlx::query_scalar(CLAIM)
        .bind(t)
        .bind(until)
        .bind(max as i64)
        .bind(PER_ENDPOINT)
        .bind(PER_TENANT)
        .fetch_all(pool)
        .await?;
    if leased.is_empty() {
        return Ok(vec![]);
    }
    // The event and the endpoint's address, read as they are now.
    let mut q = QueryBuilder::<Db>::new(
        "SELECT d.id, d.webhook_id, COALESCE(w.url, e.url) AS url, COALESCE(w.secret, e.secret) AS secret,
                e.payload, d.attempts, d.created_unix
         FROM deliveries d JOIN webhook_events e ON e.id = d.event_id
              LEFT JOIN webhooks w ON w.id = d.webhook_id
         WHERE d.seq IN (",
    );
    let mut seqs = q.separated(", ");
    for s in leased {
        seqs.push_bind(s);
    }
    q.push(") ORDER BY d.seq");
    let rows: Vec<Due> = q.build_query_as().fetch_all(pool).await?;
    Ok(rows
        .into_iter()
        .map(|d| DueDelivery {
            id: d.id,
            webhook_id: d.webhook_id,
            url: d.url.unwrap_or_default(),
            secret: d.secret.unwrap_or_default(),
            payload: d.payload,
            attempts: d.attempts,
            created_unix: d.created_unix,
        })
        .collect())
}

/// Deletes the deliveries settled (delivered or failed) before `before`,
/// and the events no delivery names any more. Pending ones stay, however
/// old: they are retried until `--webhook-retry-seconds`.
pub(super) async fn prune(pool: &Pool, before: f64) -> StoreResult<u64> {
    let n = sqlx::query("DELETE FROM deliveries WHERE status <> 'pending' AND created_unix < $1")
        .bind(before)
        .execute(pool)
        .await?
        .rows_affected();
    sqlx::query(
        "DELETE FROM webhook_events WHERE created_unix < $1
           AND NOT EXISTS (SELECT 1 FROM deliveries d WHERE d.event_id = webhook_events.id)",
    )
    .bind(before)
    .execute(pool)
    .await?;
    Ok(n)
}

/// The attempt and its endpoint's run of failures in one transaction.
pub(super) async fn settle(
    pool: &Pool,
    d: &DueDelivery,
    settled: Settled,
    disable_after: i64,
) -> StoreResult<()> {
    let (id, webhook) = (d.id.clone(), d.webhook_id.clone());
    super::transaction::write(pool, move |tx| {
        Box::pin(async move {
            let (status, code, error, next_at, delivered_at) = match &settled {
                Settled::Delivered { code } => ("delivered", Some(*code), None, None, Some(now())),
                Settled::Retry { code, error, at } => {
                    ("pending", *code, Some(error.clone()), Some(*at), None)
                }
                Settled::Failed { code, error } => ("failed", *code, Some(error.clone()), None, None),
            };
            let n = sqlx::query(
                "UPDATE deliveries SET status = $1, attempts = attempts + 1, last_code = $2, last_error = $3,
                     next_at = COALESCE($4, next_at), delivered_at = $5, lease_expires = NULL
                 WHERE id = $6 AND status = 'pending'",
            )
            .bind(status)
            .bind(code)
            .bind(error.clone())
            .bind(next_at)
            .bind(delivered_at)
            .bind(&id)
            .execute(&mut *tx)
            .await?
            .rows_affected();
            let Some(webhook) = webhook.filter(|_| n == 1) else {
                return Ok(());
            };
            if matches!(settled, Settled::Delivered { .. }) {
                sqlx::query("UPDATE webhooks SET failures = 0 WHERE id = $1")
                    .bind(&webhook)
                    .execute(&mut *tx)
                    .await?;
                return Ok(());
            }
            let failures: Option<i64> = sqlx::query_scalar(
                "UPDATE webhooks SET failures = failures + 1 WHERE id = $1 AND disabled_at IS NULL RETURNING failures",
            )
            .bind(&webhook)
            .fetch_optional(&mut *tx)
            .await?;
            if failures.is_some_and(|f| f >= disable_after) {
                let last = match code {
                    Some(c) => format!("HTTP {c}"),
                    None => error.unwrap_or_default(),
                };
                let reason = format!(
                    "disabled after {disable_after} failed attempts in a row (the last: {last}); delete it and register it again once it answers"
                );
                sqlx::query("UPDATE webhooks SET disabled_at = $1, disabled_reason = $2 WHERE id = $3")
                    .bind(now())
                    .bind(&reason)
                    .bind(&webhook)
                    .execute(&mut *tx)
                    .await?;
                sqlx::query(
                    "UPDATE deliveries SET status = 'failed', last_error = $1, lease_expires = NULL
                     WHERE webhook_id = $2 AND status = 'pending'",
                )
                .bind(format!("not delivered: the endpoint was {reason}"))
                .bind(&webhook)
                .execute(&mut *tx)
                .await?;
            }
            Ok(())
        })
    })
    .await
}
