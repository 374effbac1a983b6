//! The SQLite backend through sqlx: WAL, a busy timeout, migrations at
//! start. Split by aggregate: `spaces`, `jobs` and `idempotency` each own
//! their SQL (`store/sql/`); this file holds the connection and the write transaction
//! (`store/errors.rs` maps SQLite's result codes).

use std::str::FromStr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::SqlitePool;
use tokio::task::JoinHandle;

use super::signals::Hub;
use super::{Signal, StoreError, StoreResult};

// The aggregates' SQL is written once (`store/sql/`, with `$n` parameters,
// which both SQLite and PostgreSQL take) and compiled for each backend with
// that backend's `dialect.rs`.
#[path = "../sql/ended.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod ended;
#[path = "../sql/idempotency.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod idempotency;
#[path = "../sql/jobs/mod.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod jobs;
#[path = "../sql/spaces.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod spaces;
#[path = "../sql/store.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod store;
#[path = "../sql/transaction.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod transaction;
#[path = "../sql/webhooks.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod webhooks;

mod dialect;
use dialect::*;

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

/// How often the log is checkpointed into the database file, by a task of
/// its own (`checkpoints`).
const CHECKPOINT_EVERY: Duration = Duration::from_millis(200);
/// Longest a checkpoint waits for analyses to stop computing: the log
/// grows by at most this much writing meanwhile.
const CHECKPOINT_DEFER_MAX: Duration = Duration::from_secs(2);

/// The SQLite store.
#[derive(Debug, Clone)]
pub struct SqliteStore {
    /// The checkpointer, stopped at `close`.
    checkpointer: Arc<Mutex<Option<JoinHandle<()>>>>,
    pool: SqlitePool,
    /// For the writes a crash may lose without harm: claims, heartbeats
    /// and progress. A lost claim leaves its job enqueued, and the attempt
    /// it began can write no result (writes are fenced by attempt); and
    /// since the log is written in order, a durable commit after it (the
    /// job's result) makes it durable too. So these do not wait for the
    /// disk, which halves the flushes a job costs its worker.
    /// (`synchronous = NORMAL`: in WAL mode only a power loss can lose
    /// them.)
    relaxed: SqlitePool,
    /// One process owns the file, so a signal goes straight to it.
    signals: Hub,
    /// Analyses computing in this process (`Store::computing`).
    computing: Arc<AtomicUsize>,
}

async fn close(store: &SqliteStore) {
    let checkpointer = store.checkpointer.lock().expect("checkpointer lock").take();
    if let Some(task) = checkpointer {
        task.abort();
        let _ = task.await;
    }
    super::close_pool(&store.relaxed).await;
    super::close_pool(&store.pool).await
}

fn computing(store: &SqliteStore, started: bool) {
    if started {
        store.computing.fetch_add(1, Ordering::Relaxed);
    } else {
        store.computing.fetch_sub(1, Ordering::Relaxed);
    }
}

/// One process: the signal is delivered here and now.
fn publish(store: &SqliteStore, signal: Signal) {
    store.signals.deliver(signal);
}

/// Checkpoints the log every `CHECKPOINT_EVERY`, passively, as SQLite's
/// automatic checkpoints do: what readers still use stays in the log, and
/// the log starts over once all of it is in the file. A failed checkpoint
/// (a full disk) is tried again at the next tick.
///
/// A tick while analyses compute is skipped, up to `CHECKPOINT_DEFER_MAX`:
/// the checkpoint after a big target's submission copies its megabytes into
/// the file, and done during the job that reads the target it took a core
/// and memory bandwidth from the job's pass (a millisecond of a 6 ms job
/// on two cores). Deferred, the same copy runs when the workers rest.
async fn checkpoints(pool: SqlitePool, computing: Arc<AtomicUsize>) {
    let mut every = tokio::time::interval(CHECKPOINT_EVERY);
    every.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    let mut last = Instant::now();
    loop {
        every.tick().await;
        if computing.load(Ordering::Relaxed) > 0 && last.elapsed() < CHECKPOINT_DEFER_MAX {
            continue;
        }
        last = Instant::now();
        if let Err(e) = sqlx::query("PRAGMA wal_checkpoint(PASSIVE)")
            .execute(&pool)
            .await
        {
            tracing::debug!(error = %e, "a checkpoint failed; trying again");
        }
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
            .foreign_keys(true)
            // No commit checkpoints (`checkpoints` does): SQLite's default
            // makes the commit that grows the log past 1000 pages copy the
            // log into the file and flush it before it returns, so a small
            // write after a big one would wait for writes it did not make.
            .pragma("wal_autocheckpoint", "0")
            // Temporary b-trees (the claim's window and IN lists, sorts,
            // an update of several rows) in memory, not in a temporary
            // file opened and deleted per statement (docs/measurements.md):
            // they hold a few rows, as the service's statements are bounded
            // by their LIMITs and pages.
            .pragma("temp_store", "memory");
        let pool = super::ping_when_idle(SqlitePoolOptions::new())
            .max_connections(8)
            .acquire_timeout(Duration::from_secs(15))
            .connect_with(opts.clone())
            .await?;
        super::migrations::Embedded(super::migrations::SQLITE)
            .migrator()
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?
            .run(&pool)
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?;
        let relaxed = super::ping_when_idle(SqlitePoolOptions::new())
            .max_connections(4)
            .acquire_timeout(Duration::from_secs(15))
            .connect_with(opts.synchronous(SqliteSynchronous::Normal))
            .await?;
        let computing = Arc::new(AtomicUsize::new(0));
        let checkpointer = tokio::spawn(checkpoints(relaxed.clone(), computing.clone()));
        Ok(SqliteStore {
            checkpointer: Arc::new(Mutex::new(Some(checkpointer))),
            pool,
            relaxed,
            signals: Hub::default(),
            computing,
        })
    }
}
