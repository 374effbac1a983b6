//! The driver's errors as [`StoreError`]s, by each database's own codes
//! (never by message text): what clears by itself is `Unavailable`, a
//! duplicate is a `Conflict`, the rest is `Internal`.

use super::StoreError;

impl From<sqlx::Error> for StoreError {
    /// SQLite by primary result code: busy, locked, read-only, I/O, full,
    /// cannot-open. PostgreSQL by SQLSTATE class: 08 (connection), 53
    /// (insufficient resources: disk full, too many connections), 57P
    /// (shutdown, cannot connect now), 40 (serialization failure, deadlock),
    /// 25006 (read-only transaction), 55P03 (a lock not had within
    /// `lock_timeout`, PostgreSQL's busy timeout). A pool timeout, a closed pool and an
    /// I/O error are unavailable on both.
    fn from(e: sqlx::Error) -> Self {
        const BUSY: i32 = 5;
        const LOCKED: i32 = 6;
        const READONLY: i32 = 8;
        const IOERR: i32 = 10;
        const FULL: i32 = 13;
        const CANTOPEN: i32 = 14;
        let unavailable = |cause: String| StoreError::Unavailable {
            retry_after: 1,
            cause,
        };
        match &e {
            sqlx::Error::PoolTimedOut | sqlx::Error::PoolClosed | sqlx::Error::Io(_) => {
                unavailable(e.to_string())
            }
            sqlx::Error::Database(d) => {
                if d.is_unique_violation() {
                    return StoreError::Conflict(d.message().to_string());
                }
                let code = d.code().map(|c| c.to_string()).unwrap_or_default();
                let transient = if d
                    .try_downcast_ref::<sqlx::postgres::PgDatabaseError>()
                    .is_some()
                {
                    ["08", "53", "57P", "40"]
                        .iter()
                        .any(|p| code.starts_with(p))
                        || code == "25006"
                        || code == "55P03"
                } else {
                    let primary = code.parse::<i32>().ok().map(|c| c & 0xff);
                    matches!(
                        primary,
                        Some(BUSY | LOCKED | READONLY | IOERR | FULL | CANTOPEN)
                    )
                };
                if transient {
                    unavailable(e.to_string())
                } else {
                    StoreError::Internal(e.to_string())
                }
            }
            _ => StoreError::Internal(e.to_string()),
        }
    }
}
