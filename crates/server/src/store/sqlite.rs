//! SQLite through sqlx: WAL, a busy timeout, migrations at start.

use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use futures_util::future::BoxFuture;
use morphspace_core::Space;

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{QueryBuilder, Sqlite, SqliteConnection, SqlitePool};

use super::to_blob;
use crate::clock::{now, unix_now};

/// A stored space (without its bases).
#[derive(Debug, Clone, sqlx::FromRow)]
pub struct SpaceRow {
    pub seq: i64,
    pub id: String,
    pub name: Option<String>,
    pub kind: String,
    pub morph: String,
    pub distance: String,
    pub base_count: i64,
    pub object_size: i64,
    pub shape: String,
    pub quality: String,
    pub gram: Option<Vec<u8>>,
    pub projection: Option<Vec<u8>>,
    pub projection_evaluations: Option<i64>,
    pub align: String,
    pub alignment: Option<String>,
    pub tenant: String,
    pub created_at: String,
}

/// A stored job (without its target object).
#[derive(Debug, Clone, sqlx::FromRow)]
pub struct JobRow {
    pub seq: i64,
    pub id: String,
    pub space_id: String,
    pub status: String,
    pub method: String,
    pub options: String,
    pub progress: Option<String>,
    pub result: Option<String>,
    pub error: Option<String>,
    pub attempts: i64,
    pub enqueued_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    pub tenant: String,
}

/// A job claimed by a worker, with what it needs to run.
#[derive(Debug, Clone, sqlx::FromRow)]
pub struct ClaimedJob {
    pub id: String,
    pub space_id: String,
    pub method: String,
    pub options: String,
    pub target: Vec<u8>,
    /// The attempt number, which fences this attempt's writes.
    #[sqlx(rename = "attempts")]
    pub attempt: i64,
    /// The tenant the job (and its space) belongs to.
    pub tenant: String,
}

const JOB_COLUMNS: &str = "seq, id, space_id, status, method, options, progress, result, error, attempts, enqueued_at, started_at, finished_at, tenant";
const SPACE_COLUMNS: &str = "seq, id, name, kind, morph, distance, base_count, object_size, shape, quality, gram, projection, projection_evaluations, align, alignment, tenant, created_at";

/// Filters of the job list.
#[derive(Debug, Default, Clone)]
pub struct JobFilter {
    pub tenant: Option<String>,
    pub status: Option<String>,
    pub space_id: Option<String>,
}

/// The database handle.
#[derive(Debug, Clone)]
pub struct Store {
    pool: SqlitePool,
}

/// Marks a write as no longer wanted when its caller's future is dropped.
struct Abandon(Arc<AtomicBool>);

impl Drop for Abandon {
    fn drop(&mut self) {
        self.0.store(false, Ordering::Relaxed);
    }
}

impl Store {
    /// Opens (creating if missing) the database with `synchronous = FULL`
    /// and runs the migrations.
    pub async fn open(url: &str) -> Result<Store, sqlx::Error> {
        Store::open_with(
            url,
            crate::config::Synchronous::Full,
            Duration::from_secs(10),
        )
        .await
    }

    /// Opens the database with the given synchronous mode and busy timeout.
    /// FULL is the default because a 202 promises that the job is on disk; in
    /// WAL mode NORMAL may lose the last commits on power loss. A write that
    /// waits longer than `busy` for a lock fails, and answers 503.
    pub async fn open_with(
        url: &str,
        sync: crate::config::Synchronous,
        busy: Duration,
    ) -> Result<Store, sqlx::Error> {
        let opts = SqliteConnectOptions::from_str(url)?
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(match sync {
                crate::config::Synchronous::Full => SqliteSynchronous::Full,
                crate::config::Synchronous::Normal => SqliteSynchronous::Normal,
            })
            .busy_timeout(busy)
            .foreign_keys(true);
        let pool = SqlitePoolOptions::new()
            .max_connections(8)
            .acquire_timeout(Duration::from_secs(15))
            .connect_with(opts)
            .await?;
        sqlx::migrate!("../../migrations").run(&pool).await?;
        Ok(Store { pool })
    }

    /// The pool (for tests and health checks).
    pub fn pool(&self) -> &SqlitePool {
        &self.pool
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
    ) -> Result<T, sqlx::Error> {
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
        task.await
            .map_err(|e| sqlx::Error::Protocol(format!("write task ended: {e}")))?
    }

    /// Whether a write could take the database's write lock within `within`:
    /// readiness means writes work, not only reads. The probe begins and
    /// rolls back an empty write transaction on its own task, so giving up on
    /// it early leaves nothing open.
    pub async fn can_write(&self, within: Duration) -> Result<(), sqlx::Error> {
        let probe = self.write_transaction(|tx| {
            Box::pin(async move { sqlx::query("SELECT 1").execute(&mut *tx).await.map(|_| ()) })
        });
        tokio::time::timeout(within, probe)
            .await
            .map_err(|_| sqlx::Error::PoolTimedOut)?
    }

    /// Stores a space and its bases in one transaction.
    ///
    /// Statements that bind large blobs are not kept in the connection's
    /// statement cache (`persistent(false)`): sqlx clears a cached
    /// statement's bindings only before its next use, so every pooled
    /// connection kept its last base (hundreds of MB) alive for good.
    pub async fn insert_space(&self, row: SpaceRow, space: Arc<Space>) -> Result<(), sqlx::Error> {
        self.write_transaction(move |tx| Box::pin(async move {
        sqlx::query(
            "INSERT INTO spaces (id, name, kind, morph, distance, base_count, object_size, shape, quality, gram, projection, projection_evaluations, align, alignment, tenant, created_at)
             VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        )
        .bind(&row.id)
        .bind(&row.name)
        .bind(&row.kind)
        .bind(&row.morph)
        .bind(&row.distance)
        .bind(row.base_count)
        .bind(row.object_size)
        .bind(&row.shape)
        .bind(&row.quality)
        .bind(&row.gram)
        .bind(&row.projection)
        .bind(row.projection_evaluations)
        .bind(&row.align)
        .bind(&row.alignment)
        .bind(&row.tenant)
        .bind(&row.created_at)
        .execute(&mut *tx)
        .await?;
        for (i, b) in space.bases().iter().enumerate() {
            sqlx::query("INSERT INTO bases (space_id, idx, data) VALUES (?, ?, ?)")
                .bind(&row.id)
                .bind(i as i64)
                .bind(super::blob_view(b).as_ref())
                .persistent(false)
                .execute(&mut *tx)
                .await?;
        }
        Ok(())
        }))
        .await
    }

    /// One space of `tenant` by id (`None` also for another tenant's: the
    /// store scopes every read and write by tenant, so no caller can forget).
    pub async fn space(&self, id: &str, tenant: &str) -> Result<Option<SpaceRow>, sqlx::Error> {
        sqlx::query_as(&format!(
            "SELECT {SPACE_COLUMNS} FROM spaces WHERE id = ? AND tenant = ?"
        ))
        .bind(id)
        .bind(tenant)
        .fetch_optional(&self.pool)
        .await
    }

    /// A page of a tenant's spaces from sequence number `from`, and their count.
    pub async fn spaces(
        &self,
        tenant: &str,
        from: i64,
        limit: i64,
    ) -> Result<(Vec<SpaceRow>, i64), sqlx::Error> {
        let rows = sqlx::query_as(&format!(
            "SELECT {SPACE_COLUMNS} FROM spaces WHERE tenant = ? AND seq >= ? ORDER BY seq LIMIT ?"
        ))
        .bind(tenant)
        .bind(from)
        .bind(limit)
        .fetch_all(&self.pool)
        .await?;
        let total = self.space_count(tenant).await?;
        Ok((rows, total))
    }

    /// How many spaces a tenant keeps.
    pub async fn space_count(&self, tenant: &str) -> Result<i64, sqlx::Error> {
        sqlx::query_scalar("SELECT COUNT(*) FROM spaces WHERE tenant = ?")
            .bind(tenant)
            .fetch_one(&self.pool)
            .await
    }

    /// All bases of a space, in order.
    pub async fn bases(&self, id: &str) -> Result<Vec<Vec<f64>>, sqlx::Error> {
        let rows: Vec<(Vec<u8>,)> =
            sqlx::query_as("SELECT data FROM bases WHERE space_id = ? ORDER BY idx")
                .bind(id)
                .fetch_all(&self.pool)
                .await?;
        Ok(rows.into_iter().map(|(b,)| super::from_blob(&b)).collect())
    }

    /// Stores the black-box M once it has been built.
    pub async fn set_projection(
        &self,
        id: &str,
        entries: &[f64],
        evaluations: u64,
    ) -> Result<(), sqlx::Error> {
        sqlx::query("UPDATE spaces SET projection = ?, projection_evaluations = ? WHERE id = ?")
            .persistent(false)
            .bind(to_blob(entries))
            .bind(evaluations as i64)
            .bind(id)
            .execute(&self.pool)
            .await
            .map(|_| ())
    }

    /// Deletes a space and cancels its unfinished jobs; returns the ids of
    /// the canceled jobs, or `None` if there was no such space.
    pub async fn delete_space(
        &self,
        id: &str,
        tenant: &str,
    ) -> Result<Option<Vec<String>>, sqlx::Error> {
        let (id, tenant) = (id.to_string(), tenant.to_string());
        self.write_transaction(move |tx| Box::pin(async move {
        let gone = sqlx::query("DELETE FROM spaces WHERE id = ? AND tenant = ?")
            .bind(&id)
            .bind(&tenant)
            .execute(&mut *tx)
            .await?
            .rows_affected();
        if gone == 0 {
            return Ok(None);
        }
        let canceled: Vec<(String,)> = sqlx::query_as(
            "UPDATE jobs SET status = 'canceled', finished_at = ?, target = X'',
                 error = json_object('type', 'urn:morphspace:problem:space_deleted', 'title', 'Canceled', 'status', 409,
                                     'detail', 'the space was deleted', 'code', 'space_deleted')
             WHERE space_id = ? AND status IN ('enqueued', 'processing') RETURNING id",
        )
        .bind(now())
        .bind(&id)
        .fetch_all(&mut *tx)
        .await?;
        Ok(Some(canceled.into_iter().map(|(i,)| i).collect()))
        }))
        .await
    }

    /// A tenant's jobs enqueued or processing.
    pub async fn unfinished_jobs(&self, tenant: &str) -> Result<i64, sqlx::Error> {
        sqlx::query_scalar(
            "SELECT COUNT(*) FROM jobs WHERE tenant = ? AND status IN ('enqueued', 'processing')",
        )
        .bind(tenant)
        .fetch_one(&self.pool)
        .await
    }

    /// Jobs by status (for metrics).
    pub async fn job_counts(&self) -> Result<Vec<(String, i64)>, sqlx::Error> {
        sqlx::query_as("SELECT status, COUNT(*) FROM jobs GROUP BY status")
            .fetch_all(&self.pool)
            .await
    }

    /// Enqueues a job.
    pub async fn insert_job(
        &self,
        id: &str,
        space_id: &str,
        method: &str,
        options: &str,
        target: &[f64],
        tenant: &str,
    ) -> Result<JobRow, sqlx::Error> {
        sqlx::query_as(&format!(
            "INSERT INTO jobs (id, space_id, status, method, options, target, enqueued_at, tenant)
             VALUES (?, ?, 'enqueued', ?, ?, ?, ?, ?) RETURNING {JOB_COLUMNS}"
        ))
        .bind(id)
        .bind(space_id)
        .bind(method)
        .bind(options)
        .bind(to_blob(target))
        .bind(now())
        .bind(tenant)
        .persistent(false)
        .fetch_one(&self.pool)
        .await
    }

    /// One job by id.
    pub async fn job(&self, id: &str) -> Result<Option<JobRow>, sqlx::Error> {
        sqlx::query_as(&format!("SELECT {JOB_COLUMNS} FROM jobs WHERE id = ?"))
            .bind(id)
            .fetch_optional(&self.pool)
            .await
    }

    /// A page of jobs matching `filter` from sequence number `from`, and the
    /// number of all matching jobs.
    pub async fn jobs(
        &self,
        filter: &JobFilter,
        from: i64,
        limit: i64,
    ) -> Result<(Vec<JobRow>, i64), sqlx::Error> {
        fn filtered<'a>(q: &mut QueryBuilder<'a, Sqlite>, f: &'a JobFilter) {
            if let Some(t) = &f.tenant {
                q.push(" AND tenant = ").push_bind(t);
            }
            if let Some(s) = &f.status {
                q.push(" AND status = ").push_bind(s);
            }
            if let Some(s) = &f.space_id {
                q.push(" AND space_id = ").push_bind(s);
            }
        }
        let mut q = QueryBuilder::new(format!("SELECT {JOB_COLUMNS} FROM jobs WHERE seq >= "));
        q.push_bind(from);
        filtered(&mut q, filter);
        q.push(" ORDER BY seq LIMIT ").push_bind(limit);
        let rows = q.build_query_as().fetch_all(&self.pool).await?;
        let mut c = QueryBuilder::new("SELECT COUNT(*) FROM jobs WHERE 1 = 1");
        filtered(&mut c, filter);
        let total: i64 = c.build_query_scalar().fetch_one(&self.pool).await?;
        Ok((rows, total))
    }

    /// Takes a job that is enqueued (and past its backoff) or whose lease
    /// has expired, and leases it to `owner` for `lease` seconds. The
    /// returned attempt number fences all of this attempt's later writes.
    ///
    /// Claims are fair across tenants: the job taken is the oldest of the
    /// tenant with the fewest jobs running now, so one tenant's queue of long
    /// jobs delays another's next job by at most one job's length, not by
    /// the whole queue. Within a tenant the order stays first in, first out.
    pub async fn claim(&self, owner: &str, lease: f64) -> Result<Option<ClaimedJob>, sqlx::Error> {
        let t = unix_now();
        sqlx::query_as(
            "WITH running AS (
                 SELECT tenant, COUNT(*) AS n FROM jobs
                 WHERE status = 'processing' AND lease_expires >= ?1 GROUP BY tenant),
             next AS (
                 SELECT tenant, MIN(seq) AS seq FROM jobs
                 WHERE (status = 'enqueued' AND (not_before IS NULL OR not_before <= ?1))
                    OR (status = 'processing' AND (lease_expires IS NULL OR lease_expires < ?1))
                 GROUP BY tenant)
             UPDATE jobs SET status = 'processing', started_at = ?2, attempts = attempts + 1,
                 lease_owner = ?3, lease_expires = ?4
             WHERE seq = (SELECT next.seq FROM next LEFT JOIN running ON running.tenant = next.tenant
                          ORDER BY COALESCE(running.n, 0), next.seq LIMIT 1)
             RETURNING id, space_id, method, options, target, attempts, tenant",
        )
        .bind(t)
        .bind(now())
        .bind(owner)
        .bind(t + lease)
        .fetch_optional(&self.pool)
        .await
    }

    /// Extends the lease of an attempt; false when the attempt no longer owns
    /// the job (canceled, or reclaimed after its lease expired).
    pub async fn heartbeat(&self, id: &str, attempt: i64, lease: f64) -> Result<bool, sqlx::Error> {
        let n = sqlx::query("UPDATE jobs SET lease_expires = ? WHERE id = ? AND attempts = ? AND status = 'processing'")
            .bind(unix_now() + lease)
            .bind(id)
            .bind(attempt)
            .execute(&self.pool)
            .await?
            .rows_affected();
        Ok(n == 1)
    }

    /// Writes a processing attempt's progress snapshot.
    pub async fn set_progress(
        &self,
        id: &str,
        attempt: i64,
        progress: &str,
    ) -> Result<(), sqlx::Error> {
        sqlx::query(
            "UPDATE jobs SET progress = ? WHERE id = ? AND attempts = ? AND status = 'processing'",
        )
        .bind(progress)
        .bind(id)
        .bind(attempt)
        .execute(&self.pool)
        .await
        .map(|_| ())
    }

    /// Hands an attempt's job back to the queue after `backoff` seconds, with
    /// the error that ended the attempt. Fenced like [`Store::finish`].
    pub async fn retry(
        &self,
        id: &str,
        attempt: i64,
        backoff: f64,
        error: &str,
    ) -> Result<bool, sqlx::Error> {
        let n = sqlx::query(
            "UPDATE jobs SET status = 'enqueued', not_before = ?, error = ?, lease_owner = NULL, lease_expires = NULL
             WHERE id = ? AND attempts = ? AND status = 'processing'",
        )
        .bind(unix_now() + backoff)
        .bind(error)
        .bind(id)
        .bind(attempt)
        .execute(&self.pool)
        .await?
        .rows_affected();
        Ok(n == 1)
    }

    /// Hands every job `owner` still holds back to the queue (graceful shutdown).
    pub async fn release(&self, owner: &str) -> Result<u64, sqlx::Error> {
        sqlx::query(
            "UPDATE jobs SET status = 'enqueued', lease_owner = NULL, lease_expires = NULL
             WHERE status = 'processing' AND lease_owner = ?",
        )
        .bind(owner)
        .execute(&self.pool)
        .await
        .map(|r| r.rows_affected())
    }

    /// Records the last progress of a job that was canceled while running.
    pub async fn set_canceled_progress(&self, id: &str, progress: &str) -> Result<(), sqlx::Error> {
        sqlx::query("UPDATE jobs SET progress = ? WHERE id = ? AND status = 'canceled'")
            .bind(progress)
            .bind(id)
            .execute(&self.pool)
            .await
            .map(|_| ())
    }

    /// Ends a processing attempt as succeeded (with `result`) or failed (with
    /// `error`). Only the job's current attempt, still `processing`, can end
    /// it: a job canceled meanwhile keeps its state and a stale attempt
    /// (whose lease expired and was reclaimed) is refused. Returns whether
    /// this write took effect.
    pub async fn finish(
        &self,
        id: &str,
        attempt: i64,
        status: &str,
        progress: Option<&str>,
        result: Option<&str>,
        error: Option<&str>,
    ) -> Result<bool, sqlx::Error> {
        let n = sqlx::query(
            "UPDATE jobs SET status = ?, progress = COALESCE(?, progress), result = ?, error = ?, finished_at = ?,
                 lease_owner = NULL, lease_expires = NULL, target = X''
             WHERE id = ? AND attempts = ? AND status = 'processing'",
        )
        .bind(status)
        .bind(progress)
        .bind(result)
        .bind(error)
        .bind(now())
        .bind(id)
        .bind(attempt)
        .execute(&self.pool)
        .await?
        .rows_affected();
        Ok(n == 1)
    }

    /// Cancels an enqueued or processing job. Returns the job after the
    /// change, and whether it changed (false: it had already finished).
    pub async fn cancel(&self, id: &str) -> Result<Option<(JobRow, bool)>, sqlx::Error> {
        let changed: Option<JobRow> = sqlx::query_as(&format!(
            "UPDATE jobs SET status = 'canceled', finished_at = ?, target = X'',
                 error = json_object('type', 'urn:morphspace:problem:canceled', 'title', 'Canceled', 'status', 409,
                                     'detail', 'the job was canceled on request', 'code', 'canceled')
             WHERE id = ? AND status IN ('enqueued', 'processing') RETURNING {JOB_COLUMNS}"
        ))
        .bind(now())
        .bind(id)
        .fetch_optional(&self.pool)
        .await?;
        match changed {
            Some(row) => Ok(Some((row, true))),
            None => Ok(self.job(id).await?.map(|r| (r, false))),
        }
    }
}

/// A kept Idempotency-Key: its request's fingerprint and, once done, the
/// response.
#[derive(Debug, sqlx::FromRow)]
pub struct KeptResponse {
    pub fingerprint: String,
    pub state: String,
    pub status: Option<i64>,
    pub location: Option<String>,
    pub content_type: Option<String>,
    pub body: Option<Vec<u8>>,
}

impl Store {
    /// Takes `key` for a request now being handled: true when it was free,
    /// or held `in_progress` since before `stale_before` (a request that was
    /// cut off without releasing it, or a process that died).
    pub async fn idempotency_claim(
        &self,
        key: &str,
        fingerprint: &str,
        stale_before: f64,
    ) -> Result<bool, sqlx::Error> {
        let n = sqlx::query(
            "INSERT INTO idempotency (key, fingerprint, state, created_at, created_unix)
             VALUES (?1, ?2, 'in_progress', ?3, ?4)
             ON CONFLICT (key) DO UPDATE SET fingerprint = excluded.fingerprint,
                 created_at = excluded.created_at, created_unix = excluded.created_unix
             WHERE idempotency.state = 'in_progress' AND idempotency.created_unix < ?5",
        )
        .bind(key)
        .bind(fingerprint)
        .bind(now())
        .bind(unix_now())
        .bind(stale_before)
        .execute(&self.pool)
        .await?
        .rows_affected();
        Ok(n == 1)
    }

    /// The kept state of `key`.
    pub async fn idempotency_kept(&self, key: &str) -> Result<Option<KeptResponse>, sqlx::Error> {
        sqlx::query_as(
            "SELECT fingerprint, state, status, location, content_type, body FROM idempotency WHERE key = ?",
        )
        .bind(key)
        .fetch_optional(&self.pool)
        .await
    }

    /// Keeps the response of the request holding `key`.
    pub async fn idempotency_done(
        &self,
        key: &str,
        status: u16,
        location: Option<String>,
        content_type: Option<String>,
        body: Vec<u8>,
    ) -> Result<(), sqlx::Error> {
        sqlx::query("UPDATE idempotency SET state = 'done', status = ?, location = ?, content_type = ?, body = ? WHERE key = ?")
            .bind(status as i64)
            .bind(location)
            .bind(content_type)
            .bind(body)
            .bind(key)
            .persistent(false)
            .execute(&self.pool)
            .await
            .map(|_| ())
    }

    /// Frees `key` while it is still `in_progress` (its request ended
    /// without a response to keep).
    pub async fn idempotency_release(&self, key: &str) -> Result<(), sqlx::Error> {
        sqlx::query("DELETE FROM idempotency WHERE key = ? AND state = 'in_progress'")
            .bind(key)
            .execute(&self.pool)
            .await
            .map(|_| ())
    }

    /// A per-database setting (see migration 0007).
    pub async fn setting(&self, name: &str) -> Result<Option<Vec<u8>>, sqlx::Error> {
        sqlx::query_scalar("SELECT value FROM settings WHERE name = ?")
            .bind(name)
            .fetch_optional(&self.pool)
            .await
    }

    /// Forgets every key taken before `before` (seconds since the epoch).
    pub async fn idempotency_expire(&self, before: f64) -> Result<u64, sqlx::Error> {
        sqlx::query("DELETE FROM idempotency WHERE created_unix < ?")
            .bind(before)
            .execute(&self.pool)
            .await
            .map(|r| r.rows_affected())
    }
}
