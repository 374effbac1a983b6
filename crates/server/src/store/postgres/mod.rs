//! The PostgreSQL backend through sqlx, for N replicas on one database.
//! Split by aggregate like the SQLite backend: `spaces`, `jobs` and
//! `idempotency` each own their SQL; this file holds the pool, the
//! migrations (run under sqlx's advisory lock, so concurrent starts are
//! safe) and the signals between replicas (`NOTIFY` out, `LISTEN` in).
//! Commits are durable as the server is
//! configured (`synchronous_commit` on by default).

use std::str::FromStr;
use std::time::Duration;

use sqlx::postgres::{PgConnectOptions, PgListener, PgPoolOptions, PgSslMode};
use sqlx::{Connection, PgConnection, PgPool};
use tokio::sync::mpsc;

use super::signals::{self, Hub};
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

/// The PostgreSQL store.
#[derive(Debug, Clone)]
pub struct PgStore {
    pool: PgPool,
    /// For the writes a crash may lose without harm: claims, heartbeats
    /// and progress. A lost claim leaves its job enqueued, and the attempt
    /// it began can write no result (writes are fenced by attempt); and
    /// since the log is written in order, a durable commit after it (the
    /// job's result) makes it durable too. So these do not wait for the
    /// disk, which halves the flushes a job costs its worker.
    /// (`synchronous_commit = off`.)
    relaxed: PgPool,
    /// This process's receivers; fed by the listener with every replica's
    /// signals, this one's included.
    signals: Hub,
    /// Signals waiting to go out with `NOTIFY`.
    outbox: mpsc::Sender<Signal>,
}

/// The channel every replica listens on.
const CHANNEL: &str = "morphspace";
/// Signals waiting to go out; beyond this (the database is unreachable) new
/// ones are dropped, which only costs latency.
const OUTBOX: usize = 65_536;

/// Lets the signals queued so far go out (the hand-back of a shutdown's
/// jobs, say), for at most a second, then closes the pool.
async fn close(store: &PgStore) {
    let deadline = tokio::time::Instant::now() + Duration::from_secs(1);
    while store.outbox.capacity() < store.outbox.max_capacity()
        && tokio::time::Instant::now() < deadline
    {
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    super::close_pool(&store.relaxed).await;
    super::close_pool(&store.pool).await
}

/// Queues `signal` for `NOTIFY`; it comes back through `LISTEN`, here as on
/// every other replica.
/// PostgreSQL keeps its own house (checkpoints run in the server's
/// processes, paced by it): nothing to defer here.
fn computing(_: &PgStore, _: bool) {}

fn publish(store: &PgStore, signal: Signal) {
    let _ = store.outbox.try_send(signal);
}

/// Folds the queue counters of backends that are gone into shard 0 of
/// their tenants (migrations/postgres/0009), so that a tenant's count
/// sums about as many rows as there are live connections. A row moves with
/// its value, so the sum is unchanged whenever this runs, also beside
/// writers; rows of live backends are left to them, so it waits for no
/// writer's lock. Two replicas folding at once may deadlock each other;
/// PostgreSQL then rolls one back, nothing moves, and its next round folds.
const FOLD_COUNTS: &str = "WITH gone AS (
        DELETE FROM tenant_queue q
        WHERE q.shard <> 0 AND NOT EXISTS (SELECT 1 FROM pg_stat_activity a WHERE a.pid = q.shard)
        RETURNING tenant, unfinished)
    INSERT INTO tenant_queue (tenant, shard, unfinished)
    SELECT tenant, 0, SUM(unfinished) FROM gone GROUP BY tenant
    ON CONFLICT (tenant, shard) DO UPDATE SET unfinished = tenant_queue.unfinished + EXCLUDED.unfinished";

/// How often [`fold_counts`] runs: a pool replaces its connections at
/// least every 30 minutes (sqlx's `max_lifetime`), so rows of gone
/// backends pile up slowly.
const FOLD_EVERY: Duration = Duration::from_secs(60);

/// Runs [`FOLD_COUNTS`] at start and every [`FOLD_EVERY`] while `pool` is
/// open.
async fn fold_counts(pool: PgPool) {
    loop {
        if let Err(e) = sqlx::query(FOLD_COUNTS).execute(&pool).await {
            tracing::debug!(error = %e, "cannot fold the queue counters now; the next round will");
        }
        tokio::time::sleep(FOLD_EVERY).await;
        if pool.is_closed() {
            return;
        }
    }
}

/// Sends queued signals: all that are waiting go out together, repeats
/// dropped, in as few `NOTIFY`s as the payload limit allows. Under load one
/// `NOTIFY` carries many signals, so signalling does not cost a round trip
/// per job.
async fn send_signals(pool: PgPool, mut outbox: mpsc::Receiver<Signal>) {
    let mut batch = Vec::new();
    while outbox.recv_many(&mut batch, 4096).await > 0 {
        for payload in signals::pack(&batch) {
            if let Err(e) = sqlx::query("SELECT pg_notify($1, $2)")
                .bind(CHANNEL)
                .bind(&payload)
                .execute(&pool)
                .await
            {
                if matches!(e, sqlx::Error::PoolClosed) {
                    return;
                }
                tracing::debug!(error = %e, "a signal was lost; the fallback polls will find the change");
            }
        }
        batch.clear();
    }
}

/// Hands every replica's signals to this process's hub. A lost connection
/// is remade (after a second, so a database that is down is not hammered)
/// and answered with `Resync`, since signals sent meanwhile are gone.
async fn receive_signals(pool: PgPool, hub: Hub) {
    loop {
        let mut listener = match PgListener::connect_with(&pool).await {
            Ok(l) => l,
            Err(sqlx::Error::PoolClosed) => return,
            Err(e) => {
                tracing::debug!(error = %e, "cannot listen for signals yet");
                tokio::time::sleep(Duration::from_secs(1)).await;
                continue;
            }
        };
        if let Err(e) = listener.listen(CHANNEL).await {
            tracing::debug!(error = %e, "cannot listen for signals yet");
            tokio::time::sleep(Duration::from_secs(1)).await;
            continue;
        }
        hub.deliver(Signal::Resync);
        loop {
            match listener.try_recv().await {
                Ok(Some(n)) => signals::unpack(n.payload()).for_each(|s| hub.deliver(s)),
                // Reconnected by sqlx: what came meanwhile is lost.
                Ok(None) => hub.deliver(Signal::Resync),
                Err(sqlx::Error::PoolClosed) => return,
                Err(e) => {
                    tracing::warn!(error = %e, "the signal listener lost its connection; reconnecting");
                    hub.deliver(Signal::Resync);
                    tokio::time::sleep(Duration::from_secs(1)).await;
                    break;
                }
            }
        }
    }
}

impl PgStore {
    /// Connects to `url` (`postgres://user@host/db`; `sslmode` is honoured
    /// from the URL) with a 10 s lock timeout, and runs the migrations.
    pub async fn open(url: &str) -> StoreResult<PgStore> {
        PgStore::open_with(url, Duration::from_secs(10)).await
    }

    /// Connects with `busy` as `lock_timeout`: as on SQLite, a write that
    /// waits longer than that for a lock another session holds fails as
    /// unavailable (503) instead of holding its request until the request
    /// timeout.
    pub async fn open_with(url: &str, busy: Duration) -> StoreResult<PgStore> {
        let lock_timeout = format!("{}ms", busy.as_millis().max(1));
        // `random_page_cost` as for data on SSDs or in memory, for this
        // service's sessions only: at the default 4 (spinning disks) the
        // claim's per-tenant scan walks the primary key through every
        // finished job instead of the partial index of unfinished ones
        // (docs/measurements.md).
        let mut opts = PgConnectOptions::from_str(url)?.options([
            ("lock_timeout", lock_timeout.as_str()),
            ("random_page_cost", "1.1"),
        ]);
        // TLS is off unless asked for (`?sslmode=require`, `verify-full`,
        // or PGSSLMODE): libpq's `prefer` would try a handshake on every
        // connection, which on the loopback or a private network costs CPU
        // for nothing, and falls back silently where it mattered.
        if !url.contains("sslmode=") && std::env::var_os("PGSSLMODE").is_none() {
            opts = opts.ssl_mode(PgSslMode::Disable);
        }
        // One connection first, on its own: a pool that cannot connect
        // says only that it timed out, not why.
        let server = format!(
            "{}:{}/{}",
            opts.get_host(),
            opts.get_port(),
            opts.get_database().unwrap_or("")
        );
        PgConnection::connect_with(&opts)
            .await
            .map_err(|e| StoreError::Unavailable {
                retry_after: 1,
                cause: format!("cannot connect to PostgreSQL at {server}: {e}"),
            })?
            .close()
            .await?;
        let pool = super::ping_when_idle(PgPoolOptions::new())
            .max_connections(16)
            .acquire_timeout(Duration::from_secs(5))
            .connect_with(opts.clone())
            .await?;
        let relaxed = super::ping_when_idle(PgPoolOptions::new())
            .max_connections(8)
            .acquire_timeout(Duration::from_secs(5))
            // A generic plan for the claim, planned once per connection:
            // a custom plan costs as much to plan as the claim to run, and
            // is the same plan (docs/measurements.md). The pool's other
            // statements are single-row updates and reads by key, and the
            // start's sweep of targets, which has no parameters: none has a
            // plan that depends on its parameters.
            .connect_lazy_with(opts.options([
                ("synchronous_commit", "off"),
                ("plan_cache_mode", "force_generic_plan"),
            ]));
        super::migrations::Embedded(super::migrations::POSTGRES)
            .migrator()
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?
            .run(&pool)
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?;
        let hub = Hub::default();
        let (outbox, queued) = mpsc::channel(OUTBOX);
        tokio::spawn(send_signals(pool.clone(), queued));
        tokio::spawn(receive_signals(pool.clone(), hub.clone()));
        tokio::spawn(fold_counts(pool.clone()));
        Ok(PgStore {
            pool,
            relaxed,
            signals: hub,
            outbox,
        })
    }
}
