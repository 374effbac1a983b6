//! What a job's end writes beside its row, and an insert beside its jobs,
//! in the same atomic command (compiled once per backend, with its `Db`,
//! `ENDS`, `PROCESSING`, `SHARD`, `ASKED`, `NEW_ID`, `JSON_TEXT` and
//! `WRITES_AS_CTE`): the tenant's count of unfinished jobs, and the
//! webhook outbox (the event once, a delivery per endpoint that asked for
//! it, and one for the job's own endpoint).
//!
//! The event is a typed [`JobEvent`], serialised here and stored as the
//! body every endpoint receives; the statements below only copy it to the
//! endpoints that asked. No trigger writes any of it.
//!
//! Each end or insert is one command to the database, never a
//! transaction of several round trips: on SQLite the write lock is held
//! for as long as the transaction is open, and a lock held across the
//! driver's thread hops made every other writer wait in SQLite's busy
//! handler (docs/webhooks.md). So PostgreSQL runs the writes as
//! data-modifying CTEs of the statement that ends or inserts the jobs,
//! and SQLite, whose `RETURNING` cannot feed another statement, runs them
//! as statements of one batch that its driver executes in one go, between
//! `BEGIN IMMEDIATE` and `COMMIT` (a batch that fails is rolled back by
//! [`super::transaction::command`]).

use serde_json::Value;

use super::{ASKED, ENDS, JSON_TEXT, NEW_ID, PROCESSING, SHARD, WRITES_AS_CTE};
use crate::store::JobEvent;

/// One job to end: which, fenced how, with what, and the event its
/// endpoints receive. As JSON it is one row of the backend's `ENDS`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Ending {
    pub id: String,
    /// The job's tenant: an end never touches another tenant's job.
    pub tenant: String,
    /// `Some`: only this attempt, still processing, ends (a worker's end).
    /// `None`: the job ends if it is enqueued or processing (a cancel).
    pub attempt: Option<i64>,
    pub status: String,
    pub progress: Option<String>,
    pub result: Option<String>,
    pub error: Option<String>,
    /// The serialised [`JobEvent`] of this end.
    pub payload: String,
}

impl Ending {
    /// The end of job `id` (of `space_id`, run by `method`) as `status`,
    /// at `finished_at`: its event is built here.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        id: &str,
        tenant: &str,
        space_id: &str,
        method: &str,
        attempt: Option<i64>,
        status: &str,
        finished_at: &str,
        documents: (Option<String>, Option<String>, Option<String>),
    ) -> Ending {
        let event = JobEvent::ended(id, space_id, status, method, finished_at);
        let (progress, result, error) = documents;
        Ending {
            id: id.to_string(),
            tenant: tenant.to_string(),
            attempt,
            status: status.to_string(),
            progress,
            result,
            error,
            payload: serde_json::to_string(&event).expect("an event serialises"),
        }
    }
}

impl Ending {
    /// The cancel of job `id`: at whichever attempt, if it is unfinished,
    /// with `error`, a problem document.
    pub fn canceled(
        id: &str,
        tenant: &str,
        space_id: &str,
        method: &str,
        finished_at: &str,
        error: String,
    ) -> Ending {
        let status = crate::store::JobStatus::Canceled.as_str();
        let documents = (None, None, Some(error));
        Ending::new(
            id,
            tenant,
            space_id,
            method,
            None,
            status,
            finished_at,
            documents,
        )
    }
}

/// Ends `ends` at `finished_at` on `conn`, with the writes that follow
/// ([`ending_sql`]): the ids of the jobs it ended. `alone`: `conn` is in no
/// transaction (a caller that holds one passes `false`).
pub async fn end(
    conn: &mut super::transaction::Conn,
    ends: &[Ending],
    finished_at: String,
    alone: bool,
) -> Result<Vec<String>, sqlx::Error> {
    static SQL: [std::sync::OnceLock<String>; 2] = [const { std::sync::OnceLock::new() }; 2];
    let sql = SQL[usize::from(alone)].get_or_init(|| ending_sql(alone));
    let json = Value::Array(
        ends.iter()
            .map(|e| serde_json::to_value(e).expect("an end serialises"))
            .collect(),
    )
    .to_string();
    sqlx::query_scalar(sql)
        .bind(json)
        .bind(finished_at)
        .bind(crate::clock::unix_now())
        .fetch_all(conn)
        .await
}

/// Which jobs an end in `v` ends: its own job, of its tenant, at the
/// attempt it names and still processing, or (without an attempt) still
/// unfinished.
fn guard() -> String {
    format!(
        "jobs.id = v.id AND jobs.tenant = v.tenant AND ((v.attempt IS NULL AND jobs.status IN ('enqueued', 'processing'))
         OR (jobs.attempts = v.attempt AND {PROCESSING}))"
    )
}

/// The writes that follow from ended jobs, reading them from `e` (`id`,
/// `tenant`, `webhook`, `event`, `payload`, `finished_at`). `$3` is the
/// time in Unix seconds.
fn outbox(e: &str) -> [String; 4] {
    let asked = |events: &str| {
        ASKED
            .replace("{events}", events)
            .replace("{event}", "e.event")
    };
    let json_text = |key: &str| {
        JSON_TEXT
            .replace("{doc}", "e.webhook")
            .replace("{key}", key)
    };
    [
        format!(
            "INSERT INTO webhook_events (id, tenant, job_id, event, payload, url, secret, created_unix)
             SELECT 'evt_' || e.id, e.tenant, e.id, e.event, e.payload, {}, {}, $3
             FROM {e}
             WHERE e.webhook IS NOT NULL OR EXISTS (SELECT 1 FROM webhooks w
                 WHERE w.tenant = e.tenant AND w.disabled_at IS NULL AND {})",
            json_text("url"),
            json_text("secret"),
            asked("w.events"),
        ),
        format!(
            "INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at)
             SELECT {NEW_ID}, w.id, e.tenant, 'evt_' || e.id, e.event, e.id, 'pending', $3, $3, e.finished_at
             FROM {e} JOIN webhooks w ON w.tenant = e.tenant AND w.disabled_at IS NULL AND {}",
            asked("w.events"),
        ),
        format!(
            "INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at)
             SELECT {NEW_ID}, NULL, e.tenant, 'evt_' || e.id, e.event, e.id, 'pending', $3, $3, e.finished_at
             FROM {e} WHERE e.webhook IS NOT NULL",
        ),
        counted(e, "-"),
    ]
}

/// Adds (`sign` empty) or takes (`-`) one from the count of unfinished
/// jobs of each row of `e`'s tenant, one upsert per tenant. Each backend
/// connection writes its own row of a tenant's count (`SHARD`), so that
/// on PostgreSQL no two transactions in flight update one row.
fn counted(e: &str, sign: &str) -> String {
    format!(
        "INSERT INTO tenant_queue (tenant, shard, unfinished)
         SELECT e.tenant, {SHARD}, {sign}COUNT(*) FROM {e} WHERE true GROUP BY e.tenant
         ON CONFLICT (tenant, shard) DO UPDATE SET unfinished = tenant_queue.unfinished + excluded.unfinished"
    )
}

/// What ends the jobs of `$1` (the [`Ending`]s as JSON) at `$2` (RFC 3339) and
/// `$3` (Unix seconds), with the writes that follow: one statement or
/// batch, whose rows are the ids of the jobs it ended. `alone`: it runs on
/// its own (SQLite's batch then begins and commits its transaction), not
/// inside a transaction.
fn ending_sql(alone: bool) -> String {
    if WRITES_AS_CTE {
        let update = format!(
            "UPDATE jobs SET status = v.status, progress = COALESCE(v.progress, jobs.progress),
                 result = v.result, error = v.error, finished_at = $2,
                 lease_owner = NULL, lease_expires = NULL, target = {}
             FROM {ENDS}
             WHERE {}",
            super::EMPTY_BLOB,
            guard(),
        );
        let writes = outbox("ended AS e");
        return format!(
            "WITH ended AS ({update}
                 RETURNING jobs.id, jobs.tenant, jobs.webhook, 'job.' || jobs.status AS event, v.payload, jobs.finished_at),
             {}
             SELECT id FROM ended",
            ctes(&writes)
        );
    }
    // The ends that will take, read once into a table of this connection
    // before the update, under the write lock its batch holds: the same
    // rows the update then ends. Once, because SQLite evaluates `ENDS` (a
    // `json_extract` per field of every row) in full for each statement
    // that reads it, and a reading per statement made an end cost two
    // thirds more than the update alone. The table has no index, so that
    // the update reads it and finds each job by id (with one, SQLite's
    // planner scanned every job and looked each up in it).
    let mut before = vec![
        "CREATE TEMP TABLE IF NOT EXISTS ending (id TEXT, tenant TEXT, webhook TEXT,
             event TEXT, payload TEXT, finished_at TEXT, status TEXT, progress TEXT, result TEXT,
             error TEXT)"
            .to_string(),
        format!(
            "INSERT INTO temp.ending (id, tenant, webhook, event, payload, finished_at, status,
                 progress, result, error)
             SELECT jobs.id, jobs.tenant, jobs.webhook, 'job.' || v.status, v.payload, $2,
                 v.status, v.progress, v.result, v.error
             FROM {ENDS} JOIN jobs ON {}",
            guard()
        ),
    ];
    before.extend(outbox("temp.ending AS e"));
    let update = format!(
        "UPDATE jobs SET status = e.status, progress = COALESCE(e.progress, jobs.progress),
             result = e.result, error = e.error, finished_at = e.finished_at,
             lease_owner = NULL, lease_expires = NULL, target = {}
         FROM temp.ending AS e WHERE jobs.id = e.id
         RETURNING jobs.id",
        super::EMPTY_BLOB
    );
    // Emptied inside the transaction, so that a batch that fails midway
    // rolls it back empty as well.
    batch(
        alone,
        &before,
        &update,
        &["DELETE FROM temp.ending".to_string()],
    )
}

/// `insert` (an `INSERT INTO jobs ... RETURNING {columns}` of new ids,
/// `ids` an SQL list or subquery of them) with the count of the jobs it
/// inserted: one statement or batch, whose rows are the insert's.
pub fn inserting_sql(insert: &str, columns: &str, ids: &str, alone: bool) -> String {
    if WRITES_AS_CTE {
        format!(
            "WITH inserted AS ({insert}), counted AS ({})
             SELECT {columns} FROM inserted",
            counted("inserted AS e", "")
        )
    } else {
        // After the insert: the ids are new, so the jobs that have them
        // are the ones it inserted.
        let inserted = format!("(SELECT tenant FROM jobs WHERE id IN ({ids})) AS e");
        batch(alone, &[], insert, &[counted(&inserted, "")])
    }
}

/// Statements as the CTEs `w0, w1, ...` of one statement.
fn ctes(writes: &[String]) -> String {
    let ctes: Vec<String> = writes
        .iter()
        .enumerate()
        .map(|(i, w)| format!("w{i} AS ({w})"))
        .collect();
    ctes.join(",\n")
}

/// `main` between `before` and `after`, as one batch: begun and committed
/// by itself when `alone`. A batch is fetched whole (`fetch_all`,
/// `execute`): a fetch of one row stops the driver after the statement
/// that gave it, before the rest and the `COMMIT`.
fn batch(alone: bool, before: &[String], main: &str, after: &[String]) -> String {
    let mut statements: Vec<&str> = vec![];
    if alone {
        statements.push("BEGIN IMMEDIATE");
    }
    statements.extend(before.iter().map(String::as_str));
    statements.push(main);
    statements.extend(after.iter().map(String::as_str));
    if alone {
        statements.push("COMMIT");
    }
    statements.join(";\n")
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_end_is_one_command_that_commits_itself_only_when_alone() {
        let (alone, inside) = (super::ending_sql(true), super::ending_sql(false));
        if super::WRITES_AS_CTE {
            assert!(alone.starts_with("WITH ended AS (UPDATE jobs"), "{alone}");
            assert_eq!(alone, inside);
        } else {
            assert!(alone.starts_with("BEGIN IMMEDIATE;\n"), "{alone}");
            assert!(alone.ends_with(";\nCOMMIT"), "{alone}");
            assert!(!inside.contains("BEGIN") && !inside.contains("COMMIT"));
        }
    }
}
