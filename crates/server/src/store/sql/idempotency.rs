//! The idempotency aggregate: keys, their request fingerprints and the
//! responses kept for replay.

use super::Db;
use crate::clock::{now, unix_now};
use crate::store::{KeptResponse, StoreResult, StoredResponse};

/// The backend's pool (this file is compiled once per backend).
type Pool = sqlx::Pool<Db>;

pub(super) async fn claim(
    pool: &Pool,
    key: &str,
    fingerprint: &str,
    stale_before: f64,
) -> StoreResult<bool> {
    let n = sqlx::query(
        "INSERT INTO idempotency (key, fingerprint, state, created_at, created_unix)
         VALUES ($1, $2, 'in_progress', $3, $4)
         ON CONFLICT (key) DO UPDATE SET fingerprint = excluded.fingerprint,
             created_at = excluded.created_at, created_unix = excluded.created_unix
         WHERE idempotency.state = 'in_progress' AND idempotency.created_unix < $5",
    )
    .bind(key)
    .bind(fingerprint)
    .bind(now())
    .bind(unix_now())
    .bind(stale_before)
    .execute(pool)
    .await?
    .rows_affected();
    Ok(n == 1)
}

crate::store::from_row! {
    struct Row {
        fingerprint: String,
        state: String,
        status: Option<i64>,
        location: Option<String>,
        content_type: Option<String>,
        body: Option<Vec<u8>>,
    }
}

pub(super) async fn kept(pool: &Pool, key: &str) -> StoreResult<Option<KeptResponse>> {
    let row: Option<Row> = sqlx::query_as(
        "SELECT fingerprint, state, status, location, content_type, body FROM idempotency WHERE key = $1",
    )
    .bind(key)
    .fetch_optional(pool)
    .await?;
    Ok(row.map(|r| KeptResponse {
        response: (r.state == "done").then(|| StoredResponse {
            status: r.status.and_then(|s| u16::try_from(s).ok()).unwrap_or(200),
            location: r.location,
            content_type: r.content_type,
            body: r.body.unwrap_or_default(),
        }),
        fingerprint: r.fingerprint,
    }))
}

pub(super) async fn done(pool: &Pool, key: &str, r: StoredResponse) -> StoreResult<()> {
    sqlx::query(
        "UPDATE idempotency SET state = 'done', status = $1, location = $2, content_type = $3, body = $4 WHERE key = $5",
    )
    .bind(i64::from(r.status))
    .bind(r.location)
    .bind(r.content_type)
    .bind(r.body)
    .bind(key)
    .persistent(false)
    .execute(pool)
    .await?;
    Ok(())
}

/// Frees a key whose request kept no response, unless a job was committed
/// under it: then the key stays, so that a retry finds that job (and a
/// different request with the key is still refused).
pub(super) async fn release(pool: &Pool, key: &str) -> StoreResult<()> {
    sqlx::query(
        "DELETE FROM idempotency WHERE key = $1 AND state = 'in_progress'
           AND NOT EXISTS (SELECT 1 FROM jobs WHERE idempotency_key = $1)",
    )
    .bind(key)
    .execute(pool)
    .await?;
    Ok(())
}

/// Forgets the keys older than `before`, and those of jobs enqueued before
/// it (so that a key may make a new job after its retention, as it may
/// make any other request again).
pub(super) async fn expire(pool: &Pool, before: f64) -> StoreResult<u64> {
    let n = sqlx::query("DELETE FROM idempotency WHERE created_unix < $1")
        .bind(before)
        .execute(pool)
        .await?
        .rows_affected();
    sqlx::query(
        "UPDATE jobs SET idempotency_key = NULL WHERE idempotency_key IS NOT NULL AND enqueued_at < $1",
    )
    .bind(crate::clock::iso(before))
    .execute(pool)
    .await?;
    Ok(n)
}
