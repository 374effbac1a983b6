//! The PostgreSQL backend through sqlx, for N replicas on one database.
//! Split by aggregate like the SQLite backend: `spaces`, `jobs` and
//! `idempotency` each own their SQL; this file holds the pool, the
//! migrations (run under sqlx's advisory lock, so concurrent starts are
//! safe) and the write transaction. Commits are durable as the server is
//! configured (`synchronous_commit` on by default).

use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use futures_util::future::BoxFuture;
use morphspace_core::Space;
use serde_json::Value;
use sqlx::postgres::{PgConnectOptions, PgPoolOptions};
use sqlx::{PgConnection, PgPool};

use super::{
    Call, ClaimedJob, JobFilter, JobRecord, JobStatus, KeptResponse, NewJob, Outcome, Precomputed,
    SpaceRecord, Store, StoreError, StoreResult, StoredResponse, StoredSpace,
};
use crate::problem::Problem;

// The aggregates' SQL is written once (`store/sql/`, with `$n` parameters,
// which both SQLite and PostgreSQL take) and compiled for each backend with
// that backend's `Db`, `Backend`, `EMPTY_BLOB` and `CLAIM`.
#[path = "../sql/idempotency.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod idempotency;
#[path = "../sql/jobs.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod jobs;
#[path = "../sql/spaces.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod spaces;

type Db = sqlx::Postgres;
type Backend = PgStore;
/// An empty bytea literal.
const EMPTY_BLOB: &str = "''::bytea";
/// Takes the next job as the SQLite backend does, skipping rows another
/// replica holds locked (`FOR UPDATE SKIP LOCKED`), so replicas never wait
/// on one another's claims and never take the same job.
const CLAIM: &str = "WITH running AS (
         SELECT tenant, COUNT(*) AS n FROM jobs
         WHERE status = 'processing' AND lease_expires >= $1 GROUP BY tenant),
     next AS (
         SELECT j.seq FROM jobs j LEFT JOIN running r ON r.tenant = j.tenant
         WHERE (j.status = 'enqueued' AND (j.not_before IS NULL OR j.not_before <= $1))
            OR (j.status = 'processing' AND (j.lease_expires IS NULL OR j.lease_expires < $1))
         ORDER BY COALESCE(r.n, 0), j.seq
         LIMIT 1
         FOR UPDATE OF j SKIP LOCKED)
     UPDATE jobs SET status = 'processing', started_at = $2, attempts = attempts + 1,
         lease_owner = $3, lease_expires = $4
     WHERE seq = (SELECT seq FROM next)
     RETURNING id, space_id, method, options, target, attempts, tenant";

/// The PostgreSQL store.
#[derive(Debug, Clone)]
pub struct PgStore {
    pool: PgPool,
}

/// Marks a write as no longer wanted when its caller's future is dropped.
struct Abandon(Arc<AtomicBool>);

impl Drop for Abandon {
    fn drop(&mut self) {
        self.0.store(false, Ordering::Relaxed);
    }
}

impl PgStore {
    /// Connects to `url` (`postgres://user@host/db`; `sslmode` is honoured
    /// from the URL) and runs the migrations.
    pub async fn open(url: &str) -> StoreResult<PgStore> {
        let opts = PgConnectOptions::from_str(url)?;
        let pool = PgPoolOptions::new()
            .max_connections(16)
            .acquire_timeout(Duration::from_secs(5))
            .connect_with(opts)
            .await?;
        sqlx::migrate!("../../migrations/postgres")
            .run(&pool)
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?;
        Ok(PgStore { pool })
    }

    /// Runs `f` in a transaction on a task of its own, as the SQLite
    /// backend does: a request cut off mid-write drops only its wait, so a
    /// write that has begun commits whole or rolls back whole. On any error
    /// it rolls back before the connection goes back to the pool; a
    /// connection whose rollback fails is closed.
    async fn write_transaction<T: Send + 'static>(
        &self,
        f: impl for<'c> FnOnce(&'c mut PgConnection) -> BoxFuture<'c, Result<T, sqlx::Error>>
            + Send
            + 'static,
    ) -> StoreResult<T> {
        let pool = self.pool.clone();
        let wanted = Arc::new(AtomicBool::new(true));
        let _abandon = Abandon(wanted.clone());
        let task = tokio::spawn(async move {
            let mut conn = pool.acquire().await?;
            sqlx::query("BEGIN").execute(&mut *conn).await?;
            // A write whose request went away while it waited for the lock
            // is not begun: nobody will hear of it, and it would only keep
            // the writes queued behind it waiting.
            if !wanted.load(Ordering::Relaxed) {
                sqlx::query("ROLLBACK").execute(&mut *conn).await?;
                return Err(sqlx::Error::PoolClosed);
            }
            let result = match f(&mut conn).await {
                Ok(v) => sqlx::query("COMMIT").execute(&mut *conn).await.map(|_| v),
                Err(e) => Err(e),
            };
            if result.is_err() {
                match sqlx::query("ROLLBACK").execute(&mut *conn).await {
                    Ok(_) => {}
                    Err(e) => {
                        tracing::warn!(error = %e, "rollback failed; closing the connection");
                        let _ = conn.close().await;
                    }
                }
            }
            result
        });
        Ok(task
            .await
            .map_err(|e| StoreError::Internal(format!("write task ended: {e}")))??)
    }
}

impl Store for PgStore {
    fn insert_space(
        &self,
        record: SpaceRecord,
        precomputed: Precomputed,
        space: Arc<Space>,
    ) -> Call<'_, ()> {
        Box::pin(spaces::insert(self, record, precomputed, space))
    }

    fn space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<SpaceRecord>> {
        Box::pin(spaces::get(&self.pool, id, tenant))
    }

    fn load_space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<StoredSpace>> {
        Box::pin(spaces::load(&self.pool, id, tenant))
    }

    fn spaces<'a>(
        &'a self,
        tenant: &'a str,
        from: i64,
        limit: i64,
    ) -> Call<'a, (Vec<SpaceRecord>, i64)> {
        Box::pin(spaces::page(&self.pool, tenant, from, limit))
    }

    fn space_count<'a>(&'a self, tenant: &'a str) -> Call<'a, i64> {
        Box::pin(spaces::count(&self.pool, tenant))
    }

    fn set_projection<'a>(
        &'a self,
        id: &'a str,
        entries: Vec<f64>,
        evaluations: u64,
    ) -> Call<'a, ()> {
        Box::pin(spaces::set_projection(&self.pool, id, entries, evaluations))
    }

    fn delete_space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<Vec<String>>> {
        Box::pin(spaces::delete(self, id, tenant))
    }

    fn insert_job(&self, job: NewJob) -> Call<'_, JobRecord> {
        Box::pin(jobs::insert(&self.pool, job))
    }

    fn job<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<JobRecord>> {
        Box::pin(jobs::get(&self.pool, id, tenant))
    }

    fn jobs<'a>(
        &'a self,
        filter: &'a JobFilter,
        from: i64,
        limit: i64,
    ) -> Call<'a, (Vec<JobRecord>, i64)> {
        Box::pin(jobs::page(&self.pool, filter, from, limit))
    }

    fn unfinished_jobs<'a>(&'a self, tenant: &'a str) -> Call<'a, i64> {
        Box::pin(jobs::unfinished(&self.pool, tenant))
    }

    fn job_counts(&self) -> Call<'_, Vec<(JobStatus, i64)>> {
        Box::pin(jobs::counts(&self.pool))
    }

    fn claim<'a>(&'a self, owner: &'a str, lease: f64) -> Call<'a, Option<ClaimedJob>> {
        Box::pin(jobs::claim(&self.pool, owner, lease))
    }

    fn heartbeat<'a>(&'a self, id: &'a str, attempt: i64, lease: f64) -> Call<'a, bool> {
        Box::pin(jobs::heartbeat(&self.pool, id, attempt, lease))
    }

    fn set_progress<'a>(&'a self, id: &'a str, attempt: i64, progress: &'a Value) -> Call<'a, ()> {
        Box::pin(jobs::set_progress(&self.pool, id, attempt, progress))
    }

    fn retry<'a>(
        &'a self,
        id: &'a str,
        attempt: i64,
        backoff: f64,
        error: &'a Problem,
    ) -> Call<'a, bool> {
        Box::pin(jobs::retry(&self.pool, id, attempt, backoff, error))
    }

    fn release<'a>(&'a self, owner: &'a str) -> Call<'a, u64> {
        Box::pin(jobs::release(&self.pool, owner))
    }

    fn set_canceled_progress<'a>(&'a self, id: &'a str, progress: &'a Value) -> Call<'a, ()> {
        Box::pin(jobs::set_canceled_progress(&self.pool, id, progress))
    }

    fn finish<'a>(&'a self, id: &'a str, attempt: i64, outcome: Outcome) -> Call<'a, bool> {
        Box::pin(jobs::finish(&self.pool, id, attempt, outcome))
    }

    fn cancel<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<(JobRecord, bool)>> {
        Box::pin(jobs::cancel(&self.pool, id, tenant))
    }

    fn idempotency_claim<'a>(
        &'a self,
        key: &'a str,
        fingerprint: &'a str,
        stale_before: f64,
    ) -> Call<'a, bool> {
        Box::pin(idempotency::claim(
            &self.pool,
            key,
            fingerprint,
            stale_before,
        ))
    }

    fn idempotency_kept<'a>(&'a self, key: &'a str) -> Call<'a, Option<KeptResponse>> {
        Box::pin(idempotency::kept(&self.pool, key))
    }

    fn idempotency_done<'a>(&'a self, key: &'a str, response: StoredResponse) -> Call<'a, ()> {
        Box::pin(idempotency::done(&self.pool, key, response))
    }

    fn idempotency_release<'a>(&'a self, key: &'a str) -> Call<'a, ()> {
        Box::pin(idempotency::release(&self.pool, key))
    }

    fn idempotency_expire(&self, before: f64) -> Call<'_, u64> {
        Box::pin(idempotency::expire(&self.pool, before))
    }

    fn setting<'a>(&'a self, name: &'a str) -> Call<'a, Option<Vec<u8>>> {
        Box::pin(async move {
            Ok(
                sqlx::query_scalar("SELECT value FROM settings WHERE name = $1")
                    .bind(name)
                    .fetch_optional(&self.pool)
                    .await?,
            )
        })
    }

    /// Readiness means writes work, not only reads: the probe begins and
    /// rolls back an empty write transaction on its own task, so giving up
    /// on it early leaves nothing open.
    fn can_write(&self, within: Duration) -> Call<'_, ()> {
        Box::pin(async move {
            let probe = self.write_transaction(|tx| {
                Box::pin(async move { sqlx::query("SELECT 1").execute(&mut *tx).await.map(|_| ()) })
            });
            tokio::time::timeout(within, probe)
                .await
                .map_err(|_| StoreError::Unavailable {
                    retry_after: 1,
                    cause: "a write transaction did not begin within the readiness bound".into(),
                })?
        })
    }

    fn close(&self) -> BoxFuture<'_, ()> {
        Box::pin(self.pool.close())
    }
}
