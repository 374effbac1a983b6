//! The PostgreSQL dialect of the shared SQL (`store/sql/`): the names
//! those files read from their backend, each with this backend's form.
//! Both backends' `dialect.rs` define the same names; a name missing from
//! one fails that backend's build where the shared file uses it.

use sqlx::PgPool;

pub(super) type Db = sqlx::Postgres;
/// Serialises a tenant's counted inserts (its queue and space limits)
/// across replicas until the transaction ends: under READ COMMITTED two
/// inserts would otherwise both count one below the limit and both go in.
pub(super) const TENANT_LOCK: Option<&str> = Some("SELECT pg_advisory_xact_lock(hashtext($1))");
/// Begins a write transaction.
pub(super) const BEGIN: &str = "BEGIN";
/// A read of more bytes closes its connection instead of pooling it. The
/// connection's read buffer grows to the largest message and stays
/// allocated while any view of it lives, which pooling keeps for good:
/// sqlx's `shrink_buffers` replaces only the buffer's spare capacity, and
/// after a big row there is none. Reconnecting costs a few milliseconds,
/// against the megabytes such a read moves, and it happens once per space
/// per replica (its bases) or per job read back (its target).
pub(super) const BULKY_READ: Option<usize> = Some(1 << 20);

/// PostgreSQL's writers take row locks, not one lock for the database:
/// no turn to wait for (see the SQLite backend's).
pub(super) fn write_turn(_: &PgPool) -> Option<std::sync::Arc<tokio::sync::Mutex<()>>> {
    None
}
pub(super) type Backend = super::PgStore;
/// An empty bytea literal.
pub(super) const EMPTY_BLOB: &str = "''::bytea";
/// The rows of attempts' ends, `v`, from `$1`, a JSON array of objects
/// (see `jobs::finish_many`).
pub(super) const ENDS: &str = "json_to_recordset($1::json)
    AS v(id text, tenant text, attempt bigint, status text, progress text, result text, error text,
         payload text)";
/// How the writes that follow from ended or inserted jobs (`ended.rs`)
/// join the statement that ends or inserts them: as its data-modifying
/// CTEs, one statement.
pub(super) const WRITES_AS_CTE: bool = true;
/// The row of `tenant_queue` a connection adds to: its own (its backend's
/// pid), so that no two transactions in flight update one row and the
/// counts add no lock waits between replicas; `FOLD_COUNTS` folds the rows
/// of connections that are gone into shard 0.
pub(super) const SHARD: &str = "pg_backend_pid()";
/// Whether the JSON array of event names `{events}` holds `{event}`.
pub(super) const ASKED: &str = "{events}::jsonb ? {event}";
/// The text at key `{key}` of the JSON object `{doc}`.
pub(super) const JSON_TEXT: &str = "{doc}::jsonb ->> '{key}'";
/// A new delivery's id: a random UUID's 16 bytes.
pub(super) const NEW_ID: &str = "'msg_' || replace(gen_random_uuid()::text, '-', '')";
/// The rows of new jobs, `v`, from `$1`, a JSON array of objects (see
/// `jobs::insert_many`), and the bytes of a row's hexadecimal target.
pub(super) const NEW_JOBS: &str =
    "json_to_recordset($1::json) AS v(id text, space_id text, method text,
    options text, target text, tenant text, batch_total bigint, batch_invalid text, webhook text,
    idempotency_key text)";
pub(super) const UNHEX: &str = "decode(v.target, 'hex')";
/// The ends' test that a job is still processing (SQLite's needs a hint).
pub(super) const PROCESSING: &str = "jobs.status = 'processing'";
/// Takes the next jobs with the SQLite backend's ranking, without reading
/// the whole queue: the tenants with waiting jobs come from a skip scan of
/// the partial index `jobs_unfinished` (one probe per tenant), and each
/// tenant's first jobs from the same index, so the cost grows with the
/// tenants waiting, not the jobs. Expired leases are taken over first.
/// Rows another replica holds locked are skipped (`FOR UPDATE SKIP
/// LOCKED`), so replicas never wait on one another's claims and never take
/// the same job. The locked rows (`j`) carry the eligibility test
/// themselves: a row claimed and committed by another replica between
/// this one's scan and its lock is rechecked on its new version, and only
/// conditions on `j` are rechecked (without them the benchmark saw jobs
/// claimed twice, one over its own result). A tenant offers 64 jobs more
/// than the batch asks, so that a concurrent claim's locked rows do not
/// leave this one empty-handed.
/// The candidates are ranked and cut before they meet `jobs` again, so
/// that join is a handful of primary-key probes, not a hash of every
/// unfinished row (docs/measurements.md).
/// The claim, with a filter on its candidates (the waiting jobs `j`, and
/// the processing ones taken over): none for the workers' slots, or
/// `SHORT` for the reserved one.
macro_rules! claim_sql {
    ($waiting:literal, $taken:literal) => {
        concat!(
            "WITH RECURSIVE tenants AS (
         (SELECT tenant FROM jobs WHERE status = 'enqueued' ORDER BY tenant LIMIT 1)
         UNION ALL
         SELECT (SELECT j.tenant FROM jobs j WHERE j.status = 'enqueued' AND j.tenant > t.tenant
                 ORDER BY j.tenant LIMIT 1)
         FROM tenants t WHERE t.tenant IS NOT NULL),
     running AS (
         SELECT tenant, COUNT(*) AS n FROM jobs
         WHERE status = 'processing' AND lease_expires >= $1 GROUP BY tenant),
     waiting AS (
         SELECT w.seq, w.tenant, w.k FROM tenants t CROSS JOIN LATERAL (
             SELECT j.seq, j.tenant, ROW_NUMBER() OVER (ORDER BY j.seq) AS k FROM jobs j
             WHERE j.status = 'enqueued' AND j.tenant = t.tenant
               AND (j.not_before IS NULL OR j.not_before <= $1)",
            $waiting,
            "
             ORDER BY j.seq LIMIT $5 + 64) w
         WHERE t.tenant IS NOT NULL
         UNION ALL
         SELECT seq, tenant, 0 FROM jobs
         WHERE status = 'processing' AND (lease_expires IS NULL OR lease_expires < $1)",
            $taken,
            "),
     ranked AS (
         SELECT w.seq, COALESCE(r.n, 0) + w.k AS rank FROM waiting w
         LEFT JOIN running r ON r.tenant = w.tenant
         ORDER BY rank, w.seq
         LIMIT $5 + 64),
     next AS (
         SELECT j.seq FROM ranked c JOIN jobs j ON j.seq = c.seq
         WHERE (j.status = 'enqueued' AND (j.not_before IS NULL OR j.not_before <= $1))
            OR (j.status = 'processing' AND (j.lease_expires IS NULL OR j.lease_expires < $1))
         ORDER BY c.rank, c.seq
         LIMIT $5
         FOR UPDATE OF j SKIP LOCKED)
     UPDATE jobs SET status = 'processing', started_at = $2, attempts = attempts + 1,
         lease_owner = $3, lease_expires = $4
     WHERE seq IN (SELECT seq FROM next)
     RETURNING id, space_id, method, options, target, attempts, tenant, seq, batch_total, batch_invalid"
        )
    };
}
pub(super) const CLAIM: &str = claim_sql!("", "");
/// The reserved slot's claim: only jobs whose cost is bounded before they
/// start (single least-squares or projection analyses).
pub(super) const CLAIM_SHORT: &str = claim_sql!(
    " AND j.method IN ('least_squares', 'projection') AND j.batch_total IS NULL",
    " AND method IN ('least_squares', 'projection') AND batch_total IS NULL"
);
