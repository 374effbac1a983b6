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
use sqlx::postgres::{PgConnectOptions, PgPoolOptions};
use sqlx::{PgConnection, PgPool};

use super::{StoreError, StoreResult};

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
#[path = "../sql/store.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod store;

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
