//! Persistence behind one seam: the [`Store`] trait. Only typed records
//! ([`records`]) and [`StoreError`] cross it; SQL, connections and a
//! database's error codes stay inside a backend (`sqlite`, `postgres`), each
//! one implementation of the trait.

mod errors;
pub mod format;
mod migrations;
pub mod postgres;
pub mod records;
pub mod signals;
pub mod sqlite;

use std::sync::Arc;
use std::time::Duration;

use futures_util::future::BoxFuture;
use morphspace_core::Space;
use serde_json::Value;

pub use records::*;
pub use signals::Signal;

/// `sqlx::FromRow` for a struct of named columns, written out: the derive
/// needs sqlx's `macros` feature, whose proc-macro builds a second copy of
/// sqlx and of SQLite's C source for the host. Each backend's `Db` is the
/// row's database (the aggregates' SQL is compiled once per backend).
macro_rules! from_row {
    ($(#[$m:meta])* struct $name:ident { $($field:ident: $ty:ty,)* }) => {
        $(#[$m])*
        struct $name {
            $($field: $ty,)*
        }

        impl<'r> sqlx::FromRow<'r, <super::Db as sqlx::Database>::Row> for $name {
            fn from_row(row: &'r <super::Db as sqlx::Database>::Row) -> Result<Self, sqlx::Error> {
                use sqlx::Row as _;
                Ok($name {
                    $($field: row.try_get(stringify!($field))?,)*
                })
            }
        }
    };
}
pub(crate) use from_row;

/// Closes a pool so that no connection outlives the call. sqlx's `close`
/// closes the idle connections and waits for the checked-out ones, but a
/// connection on its way back when it starts (its return task awaiting the
/// ping that tests it) is queued as idle after `close` has looked, and stays
/// open until the last clone of the pool is dropped: with SQLite, its file
/// handles stay open past shutdown (the storage-fault test caught one under
/// load). So first wait, up to 5 s, until every connection is idle; at
/// shutdown nothing checks one out any more.
pub(crate) async fn close_pool<DB: sqlx::Database>(pool: &sqlx::Pool<DB>) {
    let deadline = tokio::time::Instant::now() + Duration::from_secs(5);
    while pool.size() as usize > pool.num_idle() && tokio::time::Instant::now() < deadline {
        tokio::time::sleep(Duration::from_millis(2)).await;
    }
    pool.close().await;
}

use crate::problem::Problem;

/// A pooled connection idle for this long is pinged before it is handed
/// out. sqlx pings on every acquire by default, which costs a round trip
/// before each statement (to the connection's thread for SQLite, to the
/// server for PostgreSQL) on top of the ping it sends as every connection
/// goes back. A connection in steady use proves itself with each
/// statement; one idle for a while may have been cut (a restarted server,
/// a proxy's idle timeout), and a statement on it fails as unavailable
/// (503) where the ping would have replaced it.
const PING_IDLE: Duration = Duration::from_secs(1);

/// `options` testing a connection only after `PING_IDLE` idle, and
/// shrinking its buffers as it goes back.
///
/// A PostgreSQL connection's socket buffers keep the capacity of the
/// largest message they carried, so every pooled connection that once
/// moved a big base or target would keep megabytes for good
/// (docs/measurements.md). Shrinking drops only capacity beyond 8 KiB, so
/// for the usual small statement it frees nothing and costs nothing. SQLite's connections have
/// no such buffers; theirs is a no-op.
pub(crate) fn ping_when_idle<DB: sqlx::Database>(
    options: sqlx::pool::PoolOptions<DB>,
) -> sqlx::pool::PoolOptions<DB> {
    options
        .test_before_acquire(false)
        .before_acquire(|conn, meta| {
            Box::pin(async move {
                if meta.idle_for >= PING_IDLE {
                    sqlx::Connection::ping(conn).await?;
                }
                Ok(true)
            })
        })
        .after_release(|conn, _| {
            Box::pin(async move {
                sqlx::Connection::shrink_buffers(conn);
                Ok(true)
            })
        })
}

/// Why a store call failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum StoreError {
    /// Busy, locked, read-only, full or unreachable: faults that clear by
    /// themselves; retry after `retry_after` seconds.
    #[error("storage unavailable: {cause}")]
    Unavailable { retry_after: u32, cause: String },
    /// The write collides with what is stored (a duplicate id).
    #[error("conflict: {0}")]
    Conflict(String),
    /// No such record.
    #[error("not found")]
    NotFound,
    /// A stored record does not read back (a bad document or blob).
    #[error("corrupt record: {0}")]
    Corrupt(String),
    /// Anything else: a bug or a fault the caller cannot help.
    #[error("storage: {0}")]
    Internal(String),
}

/// The result of a store call.
pub type StoreResult<T> = Result<T, StoreError>;

/// Targets of up to this many values are kept in their job's row and come
/// with its claim; larger ones are kept apart (migrations/sqlite/0011) and
/// read by the worker, or handed over in memory (`jobs::handoff`).
pub const INLINE_TARGET_MAX: usize = 4096;

/// A store call's future.
pub type Call<'a, T> = BoxFuture<'a, StoreResult<T>>;

/// The shared handle to the store.
pub type SharedStore = Arc<dyn Store>;

/// Spaces, jobs, idempotency keys and settings. Every read and write of a
/// tenant's data is scoped by its tenant, so no caller can forget to.
///
/// Methods return boxed futures so that the trait is object-safe: one box
/// per database call is nothing beside the call.
pub trait Store: Send + Sync + std::fmt::Debug {
    // Spaces.

    /// Stores a space and its bases (taken from `space`) in one
    /// transaction, which commits whole even if the caller goes away, if
    /// the tenant keeps fewer than `limit` spaces: false when it keeps that
    /// many. Counting and storing are one step for every replica.
    fn insert_space(
        &self,
        record: SpaceRecord,
        shape_and_precomputed: Precomputed,
        space: Arc<Space>,
        limit: i64,
    ) -> Call<'_, bool>;
    /// One space of `tenant` (`None` also for another tenant's).
    fn space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<SpaceRecord>>;
    /// One space of `tenant` with everything needed to rebuild it.
    fn load_space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<StoredSpace>>;
    /// A page of a tenant's spaces from sequence number `from`, and the
    /// tenant's count of spaces.
    fn spaces<'a>(
        &'a self,
        tenant: &'a str,
        from: i64,
        limit: i64,
    ) -> Call<'a, (Vec<SpaceRecord>, i64)>;
    /// How many spaces a tenant keeps.
    fn space_count<'a>(&'a self, tenant: &'a str) -> Call<'a, i64>;
    /// Keeps the black-box M once a job has built it.
    fn set_projection<'a>(
        &'a self,
        id: &'a str,
        entries: Vec<f64>,
        evaluations: u64,
    ) -> Call<'a, ()>;
    /// Deletes a space and cancels its unfinished jobs; the ids of the
    /// canceled jobs, or `None` if the tenant has no such space.
    fn delete_space<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<Vec<String>>>;

    // Jobs.

    /// Enqueues a job if its tenant has fewer than `limit` jobs enqueued
    /// or processing (`None`: its queue is full). Counting and enqueueing
    /// are one step for every replica.
    fn insert_job(&self, job: NewJob, limit: i64) -> Call<'_, Option<JobRecord>>;
    /// Enqueues `jobs` as [`Store::insert_job`] enqueues each, in one
    /// statement and one commit where they may (small targets, tenants far
    /// below `limit`): their records, or `None`, in order. `Err` as a whole
    /// only when none was written; otherwise each job has its own answer.
    fn insert_jobs(
        &self,
        jobs: Vec<NewJob>,
        limit: i64,
    ) -> Call<'_, Vec<StoreResult<Option<JobRecord>>>>;
    /// One job of `tenant` (`None` also for another tenant's).
    fn job<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<JobRecord>>;
    /// The same job without a batch's results (`results` is `None`): its
    /// status and progress, read without its chunks.
    fn job_state<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<JobRecord>>;
    /// A page of at most `limit` jobs matching `filter` from sequence
    /// number `from`: fewer where their batch results pass
    /// `PAGE_RESULT_BYTES`.
    fn jobs<'a>(&'a self, filter: &'a JobFilter, from: i64, limit: i64) -> Call<'a, JobPage>;
    /// Jobs of every tenant by status (for metrics).
    fn job_counts(&self) -> Call<'_, Vec<(JobStatus, i64)>>;
    /// Leases up to `max` jobs to `owner` for `lease` seconds, in one
    /// statement: fair across tenants (a tenant's k-th job ranks by the
    /// jobs it has running plus k, so a batch takes the tenants in turn, the
    /// one with the fewest running first), first in, first out within a
    /// tenant; an expired lease is taken over. In queue order.
    fn claim<'a>(&'a self, owner: &'a str, lease: f64, max: usize) -> Call<'a, Vec<ClaimedJob>>;
    /// Claims one job whose cost is bounded before it starts (a single
    /// least-squares or projection analysis), as [`Store::claim`] does,
    /// for the worker slot reserved for them.
    fn claim_short<'a>(&'a self, owner: &'a str, lease: f64) -> Call<'a, Option<ClaimedJob>>;
    /// A job's target kept apart from its row (`ClaimedJob::target` is
    /// `None`), while the job has not ended.
    fn job_target<'a>(&'a self, id: &'a str) -> Call<'a, Option<Vec<f64>>>;
    /// Drops the targets kept apart of ended jobs: job `id`'s, or (`None`)
    /// every ended job's. Not in the update that ends a job: freeing a big
    /// value costs SQLite tens of milliseconds, which that commit, and so
    /// the job's end, would wait for.
    fn drop_targets<'a>(&'a self, id: Option<&'a str>) -> Call<'a, u64>;
    /// Deletes the stored parts of bases whose space's row never came (a
    /// registration cut off between them), an hour after they were written.
    fn sweep_base_parts(&self) -> Call<'_, u64>;
    /// Extends an attempt's lease; false when the attempt no longer owns its
    /// job (canceled, or reclaimed after its lease expired).
    fn heartbeat<'a>(&'a self, id: &'a str, attempt: i64, lease: f64) -> Call<'a, bool>;
    /// Writes a processing attempt's progress snapshot.
    fn set_progress<'a>(&'a self, id: &'a str, attempt: i64, progress: &'a Value) -> Call<'a, ()>;
    /// Hands an attempt's job back to the queue after `backoff` seconds with
    /// the error that ended the attempt; fenced like [`Store::finish`].
    fn retry<'a>(
        &'a self,
        id: &'a str,
        attempt: i64,
        backoff: f64,
        error: &'a Problem,
    ) -> Call<'a, bool>;
    /// Hands every job `owner` holds back to the queue (graceful shutdown).
    fn release<'a>(&'a self, owner: &'a str) -> Call<'a, u64>;
    /// Records the last progress of a job canceled while it ran.
    fn set_canceled_progress<'a>(&'a self, id: &'a str, progress: &'a Value) -> Call<'a, ()>;
    /// Ends a processing attempt. Only the job's current attempt, still
    /// processing, can end it; returns whether this write took effect.
    fn finish<'a>(&'a self, id: &'a str, attempt: i64, outcome: Outcome) -> Call<'a, bool>;
    /// Ends many attempts in one statement and one commit, each fenced like
    /// [`Store::finish`]: whether each write took effect, in order. Ends
    /// of short jobs arrive faster than commits: one commit each was the
    /// largest part of a job's cost to PostgreSQL.
    fn finish_many(&self, ends: Vec<End>) -> Call<'_, Vec<bool>>;
    /// The runs of a batch job's entries already written, as (start, count).
    fn chunk_spans<'a>(&'a self, id: &'a str) -> Call<'a, Vec<(usize, usize)>>;
    /// Writes a chunk of a batch job's results and its progress in one
    /// transaction, fenced like [`Store::finish`]; returns whether it took
    /// effect. A chunk written again (by an attempt that resumed) replaces
    /// the one before.
    fn write_chunk<'a>(
        &'a self,
        id: &'a str,
        attempt: i64,
        chunk: &'a Chunk,
        progress: &'a Value,
    ) -> Call<'a, bool>;
    /// Cancels an enqueued or processing job of `tenant`: the job after the
    /// change and whether it changed (false: it had already finished).
    fn cancel<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<(JobRecord, bool)>>;

    // Webhooks.

    /// Stores an endpoint if its tenant keeps fewer than `limit`: false
    /// when it keeps that many.
    fn insert_webhook(&self, webhook: WebhookRecord, limit: i64) -> Call<'_, bool>;
    /// One endpoint of `tenant`.
    fn webhook<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, Option<WebhookRecord>>;
    /// A tenant's endpoints, oldest first.
    fn webhooks<'a>(&'a self, tenant: &'a str) -> Call<'a, Vec<WebhookRecord>>;
    /// Deletes an endpoint and its deliveries; false if `tenant` has none
    /// such.
    fn delete_webhook<'a>(&'a self, id: &'a str, tenant: &'a str) -> Call<'a, bool>;
    /// An endpoint's last `limit` deliveries, newest first.
    fn deliveries<'a>(
        &'a self,
        webhook_id: &'a str,
        tenant: &'a str,
        limit: i64,
    ) -> Call<'a, Vec<DeliveryRecord>>;
    /// Leases up to `max` due deliveries until `until` (seconds since the
    /// epoch), for one attempt each; an expired lease is taken over (a
    /// replica that died mid-attempt), so delivery is at least once.
    fn claim_deliveries(&self, until: f64, max: usize) -> Call<'_, Vec<DueDelivery>>;
    /// Deletes deliveries settled before `before` (seconds since the
    /// epoch) and the events left with none; the count deleted.
    fn prune_deliveries(&self, before: f64) -> Call<'_, u64>;
    /// Records an attempt's end, and its endpoint's run of failures: at
    /// `disable_after` failed attempts in a row the endpoint is disabled,
    /// saying why, and its pending deliveries fail.
    fn settle_delivery<'a>(
        &'a self,
        delivery: &'a DueDelivery,
        settled: Settled,
        disable_after: i64,
    ) -> Call<'a, ()>;

    // Idempotency keys.

    /// Takes `key` for a request now handled: true when it was free, or held
    /// in progress since before `stale_before` (seconds since the epoch).
    fn idempotency_claim<'a>(
        &'a self,
        key: &'a str,
        fingerprint: &'a str,
        stale_before: f64,
    ) -> Call<'a, bool>;
    /// The kept state of `key`.
    fn idempotency_kept<'a>(&'a self, key: &'a str) -> Call<'a, Option<KeptResponse>>;
    /// Keeps the response of the request holding `key`.
    fn idempotency_done<'a>(&'a self, key: &'a str, response: StoredResponse) -> Call<'a, ()>;
    /// Frees `key` while it is still in progress.
    fn idempotency_release<'a>(&'a self, key: &'a str) -> Call<'a, ()>;
    /// The job submitted with the (tenant-scoped) key, if one committed.
    fn idempotency_job<'a>(&'a self, key: &'a str) -> Call<'a, Option<JobRecord>>;
    /// Forgets every key taken before `before`.
    fn idempotency_expire(&self, before: f64) -> Call<'_, u64>;

    // Signals between replicas (see `signals`).

    /// Tells every replica, this one included, of `signal`. Never waits and
    /// never fails: a signal that cannot go out is lost, and the fallback
    /// polls find the change a second later.
    fn publish(&self, signal: Signal);
    /// A receiver of every replica's signals, from now on.
    fn subscribe(&self) -> signals::Receiver;
    /// Tells the store that an analysis of this process starts (`true`) or
    /// ends computing, so that its housekeeping waits for a quiet moment
    /// (SQLite's checkpoints; see there) instead of taking a core and
    /// memory bandwidth from it.
    fn computing(&self, started: bool);

    // The database.

    /// A per-database setting.
    fn setting<'a>(&'a self, name: &'a str) -> Call<'a, Option<Vec<u8>>>;
    /// Whether a write could begin within `within` (readiness).
    fn can_write(&self, within: Duration) -> Call<'_, ()>;
    /// Closes the connections.
    fn close(&self) -> BoxFuture<'_, ()>;
}
