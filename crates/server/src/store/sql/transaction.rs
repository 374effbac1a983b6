//! The write transaction (compiled once per backend, with its `Db` and
//! `BEGIN`).
//!
//! `f` runs in a transaction on a task of its own: a request cut off
//! mid-write (a closed socket, `--request-timeout`) drops only its wait for
//! the answer, never the transaction, so a write that has begun commits
//! whole or rolls back whole. A dropped future used to hand its connection
//! back to the pool inside an open transaction, which (on SQLite) held the
//! write lock for every tenant until a restart.
//!
//! On any error it rolls back on the same connection before that goes back
//! to the pool: after SQLITE_FULL or an I/O error a failed COMMIT may leave
//! its transaction open (SQLite says it "might or might not" roll back), and
//! a pooled connection inside a stale transaction served old snapshots to
//! later reads (the storage-fault test caught it). A connection whose
//! rollback fails for another reason than "no transaction is active" is
//! closed instead.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::{write_turn, Db, BEGIN, BULKY_READ};
use crate::store::{StoreError, StoreResult};
use futures_util::future::BoxFuture;

/// Inserts that may race with one another at most: each replica's pool
/// holds 16 connections, so this covers 64 replicas. A tenant further than
/// this below a limit cannot reach it by racing inserts, so its inserts
/// need not take the tenant's lock (which would hold them to one at a
/// time).
pub const RACING: i64 = 1024;

/// The backend's connection.
pub type Conn = <Db as sqlx::Database>::Connection;

/// Lets `conn` go back to the pool after a read of `bytes`, or closes it
/// when they were more than the backend's `BULKY_READ`.
pub fn after_read(conn: &mut sqlx::pool::PoolConnection<Db>, bytes: usize) {
    if BULKY_READ.is_some_and(|most| bytes > most) {
        conn.close_on_drop();
    }
}

/// Marks a write as no longer wanted when its caller's future is dropped.
struct Abandon(Arc<AtomicBool>);

impl Drop for Abandon {
    fn drop(&mut self) {
        self.0.store(false, Ordering::Relaxed);
    }
}

/// Runs `f` in a write transaction on `pool` (see the module's note).
pub async fn write<T: Send + 'static>(
    pool: &sqlx::Pool<Db>,
    f: impl for<'c> FnOnce(&'c mut Conn) -> BoxFuture<'c, Result<T, sqlx::Error>> + Send + 'static,
) -> StoreResult<T> {
    let pool = pool.clone();
    let wanted = Arc::new(AtomicBool::new(true));
    let _abandon = Abandon(wanted.clone());
    let turn = write_turn(&pool);
    let task = tokio::spawn(async move {
        let _turn = match &turn {
            Some(t) => Some(t.lock().await),
            None => None,
        };
        let mut conn = pool.acquire().await?;
        sqlx::query(BEGIN).execute(&mut *conn).await?;
        // A write whose request went away while it waited for the lock is
        // not begun: nobody will hear of it, and it would only keep the
        // writes queued behind it waiting.
        if !wanted.load(Ordering::Relaxed) {
            sqlx::query("ROLLBACK").execute(&mut *conn).await?;
            return Err(sqlx::Error::PoolClosed);
        }
        let result = match f(&mut conn).await {
            Ok(v) => sqlx::query("COMMIT").execute(&mut *conn).await.map(|_| v),
            Err(e) => Err(e),
        };
        if result.is_err() && !roll_back(&mut conn).await {
            let _ = conn.close().await;
        }
        result
    });
    Ok(task
        .await
        .map_err(|e| StoreError::Internal(format!("write task ended: {e}")))??)
}

/// Rolls back whatever transaction `conn` may still hold after an error:
/// whether it is clean (a rollback, or there was none to roll back).
async fn roll_back(conn: &mut Conn) -> bool {
    match sqlx::query("ROLLBACK").execute(&mut *conn).await {
        Ok(_) => true,
        Err(sqlx::Error::Database(d)) if d.message().contains("no transaction is active") => true,
        Err(e) => {
            tracing::warn!(error = %e, "rollback failed; closing the connection");
            false
        }
    }
}

/// A pooled connection that is closed, not pooled, unless its user
/// disarms it: a command dropped midway (its caller went away) may leave a
/// transaction open on it, and closing the connection rolls that back.
struct Armed(Option<sqlx::pool::PoolConnection<Db>>);

impl Drop for Armed {
    fn drop(&mut self) {
        if let Some(mut conn) = self.0.take() {
            conn.close_on_drop();
        }
    }
}

/// Runs `f`, one command that is atomic by itself (a statement, or a batch
/// that begins and commits its own transaction: `ended.rs`). A batch that
/// fails midway is rolled back before its connection goes back to the
/// pool, and one whose caller goes away midway closes its connection,
/// which rolls it back. It takes no turn and no task of its own: the
/// command holds the write lock only while the driver executes it, as any
/// single statement does.
pub async fn command<T>(
    pool: &sqlx::Pool<Db>,
    f: impl for<'c> FnOnce(&'c mut Conn) -> BoxFuture<'c, Result<T, sqlx::Error>>,
) -> StoreResult<T> {
    let mut armed = Armed(Some(pool.acquire().await?));
    let conn = armed.0.as_mut().expect("armed until the end");
    let result = f(conn).await;
    if result.is_ok() || roll_back(conn).await {
        // Clean: back to the pool.
        drop(armed.0.take());
    }
    Ok(result?)
}
