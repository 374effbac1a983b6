//! The SQLite backend through sqlx: WAL, a busy timeout, migrations at
//! start. Split by aggregate: `spaces`, `jobs` and `idempotency` each own
//! their SQL (`store/sql/`); this file holds the connection and the write transaction
//! (`store/errors.rs` maps SQLite's result codes).

use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use futures_util::future::BoxFuture;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{SqliteConnection, SqlitePool};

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

type Db = sqlx::Sqlite;
type Backend = SqliteStore;
/// An empty blob literal.
const EMPTY_BLOB: &str = "X''";
/// Takes the next job: the oldest of the tenant with the fewest jobs
/// running (an expired lease counts as free), leased to `$3` until `$4`.
/// SQLite serialises writers, so the one UPDATE is the claim.
const CLAIM: &str = "WITH running AS (
         SELECT tenant, COUNT(*) AS n FROM jobs
         WHERE status = 'processing' AND lease_expires >= $1 GROUP BY tenant),
     next AS (
         SELECT tenant, MIN(seq) AS seq FROM jobs
         WHERE (status = 'enqueued' AND (not_before IS NULL OR not_before <= $1))
            OR (status = 'processing' AND (lease_expires IS NULL OR lease_expires < $1))
         GROUP BY tenant)
     UPDATE jobs SET status = 'processing', started_at = $2, attempts = attempts + 1,
         lease_owner = $3, lease_expires = $4
     WHERE seq = (SELECT next.seq FROM next LEFT JOIN running ON running.tenant = next.tenant
          ORDER BY COALESCE(running.n, 0), next.seq LIMIT 1)
     RETURNING id, space_id, method, options, target, attempts, tenant";

/// The log filter that keeps the driver's per-statement logs out of the
/// service's default `info` level (slow-statement warnings stay).
pub const QUIET_LOGS: &str = "sqlx=warn";

/// Durability of commits (`PRAGMA synchronous`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Durability {
    /// Every commit is on disk before it returns (the default: a 202
    /// promises the job is stored).
    Full,
    /// WAL's NORMAL: the last commits may be lost on power loss.
    Normal,
}

/// The SQLite store.
#[derive(Debug, Clone)]
pub struct SqliteStore {
    pool: SqlitePool,
}

/// Marks a write as no longer wanted when its caller's future is dropped.
struct Abandon(Arc<AtomicBool>);

impl Drop for Abandon {
    fn drop(&mut self) {
        self.0.store(false, Ordering::Relaxed);
    }
}

impl SqliteStore {
    /// Opens (creating if missing) the database with `synchronous = FULL`
    /// and a 10 s busy timeout, and runs the migrations.
    pub async fn open(url: &str) -> StoreResult<SqliteStore> {
        SqliteStore::open_with(url, Durability::Full, Duration::from_secs(10)).await
    }

    /// Opens the database with the given durability and busy timeout. A
    /// write that waits longer than `busy` for the lock fails as
    /// unavailable (503).
    pub async fn open_with(
        url: &str,
        durability: Durability,
        busy: Duration,
    ) -> StoreResult<SqliteStore> {
        let opts = SqliteConnectOptions::from_str(url)?
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(match durability {
                Durability::Full => SqliteSynchronous::Full,
                Durability::Normal => SqliteSynchronous::Normal,
            })
            .busy_timeout(busy)
            .foreign_keys(true);
        let pool = SqlitePoolOptions::new()
            .max_connections(8)
            .acquire_timeout(Duration::from_secs(15))
            .connect_with(opts)
            .await?;
        sqlx::migrate!("../../migrations/sqlite")
            .run(&pool)
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?;
        Ok(SqliteStore { pool })
    }

    /// Runs `f` in a write transaction (`BEGIN IMMEDIATE`, so the write lock
    /// is taken, or waited for, up front), on a task of its own: a request
    /// cut off mid-write (a closed socket, `--request-timeout`) drops only
    /// its wait for the answer, never the transaction, so a write that has
    /// begun commits whole or rolls back whole. A dropped future used to hand
    /// its connection back to the pool inside an open transaction, which held
    /// the write lock for every tenant until a restart.
    ///
    /// On any error it rolls back on the same connection before that goes
    /// back to the pool: after SQLITE_FULL or an I/O error a failed COMMIT may
    /// leave its transaction open (SQLite says it "might or might not" roll
    /// back), and a pooled connection inside a stale transaction served old
    /// snapshots to later reads (the storage-fault test caught it). A
    /// connection whose rollback fails for another reason than "no
    /// transaction is active" is closed instead.
    async fn write_transaction<T: Send + 'static>(
        &self,
        f: impl for<'c> FnOnce(&'c mut SqliteConnection) -> BoxFuture<'c, Result<T, sqlx::Error>>
            + Send
            + 'static,
    ) -> StoreResult<T> {
        let pool = self.pool.clone();
        let wanted = Arc::new(AtomicBool::new(true));
        let _abandon = Abandon(wanted.clone());
        let task = tokio::spawn(async move {
            let mut conn = pool.acquire().await?;
            sqlx::query("BEGIN IMMEDIATE").execute(&mut *conn).await?;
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
                    Err(sqlx::Error::Database(d))
                        if d.message().contains("no transaction is active") => {}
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
