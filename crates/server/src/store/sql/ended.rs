//! What a job's end writes beside its row, in the transaction that ends it
//! (compiled once per backend, with its `Db` and `QUEUE_ADD`): the
//! tenant's count of unfinished jobs, and the webhook outbox (the event,
//! stored once, and a delivery per endpoint that asked for it). Inserts
//! add to the count the same way ([`count_unfinished`]).
//!
//! Written here rather than by triggers, so that a job's end is one Rust
//! path from the worker to the rows it writes, and its event one typed
//! [`JobEvent`].

use std::collections::BTreeMap;

use sqlx::QueryBuilder;

use super::{Db, QUEUE_ADD};
use crate::clock::unix_now;
use crate::store::JobEvent;

/// The backend's connection.
type Conn = <Db as sqlx::Database>::Connection;

/// The columns of an ended job a `RETURNING` gives [`Ended`].
pub const ENDED: &str = "jobs.id AS id, jobs.tenant AS tenant, jobs.space_id AS space_id, \
     jobs.status AS status, jobs.method AS method, jobs.finished_at AS finished_at, \
     jobs.webhook AS webhook";

crate::store::from_row! {
    /// A job that the statement before ended (from `enqueued` or
    /// `processing`), as [`ENDED`] returns it.
    pub struct Ended {
        pub id: String,
        tenant: String,
        space_id: String,
        status: String,
        method: String,
        finished_at: String,
        webhook: Option<String>,
    }
}

/// Rows a multi-row insert writes at most, so that its bound values stay
/// far below SQLite's 32766.
const ROWS_AT_ONCE: usize = 1000;

/// Adds `delta` to each tenant's count of unfinished jobs, one row per
/// tenant however many jobs it has here (PostgreSQL refuses an upsert that
/// touches one row twice).
pub async fn count_unfinished<'t>(
    conn: &mut Conn,
    tenants: impl IntoIterator<Item = (&'t str, i64)>,
) -> Result<(), sqlx::Error> {
    let mut by_tenant: BTreeMap<&str, i64> = BTreeMap::new();
    for (t, d) in tenants {
        *by_tenant.entry(t).or_default() += d;
    }
    let deltas: Vec<serde_json::Value> = by_tenant
        .into_iter()
        .filter(|&(_, d)| d != 0)
        .map(|(t, d)| serde_json::json!({"t": t, "d": d}))
        .collect();
    if deltas.is_empty() {
        return Ok(());
    }
    sqlx::query(QUEUE_ADD)
        .bind(serde_json::Value::Array(deltas).to_string())
        .execute(&mut *conn)
        .await?;
    Ok(())
}

crate::store::from_row! {
    /// An enabled endpoint of a tenant, and the events it asked for.
    struct Endpoint {
        id: String,
        events: String,
    }
}

/// The one-off endpoint a submission gave, as its job keeps it.
#[derive(serde::Deserialize)]
struct OneOff {
    url: String,
    secret: String,
}

/// Writes what the ends of `ended` write beside their rows: each tenant's
/// count goes down by its jobs that ended, and each end whose event an
/// endpoint asked for (or whose job has its own) is put in the outbox.
pub async fn write(conn: &mut Conn, ended: &[Ended]) -> Result<(), sqlx::Error> {
    if ended.is_empty() {
        return Ok(());
    }
    count_unfinished(conn, ended.iter().map(|e| (e.tenant.as_str(), -1))).await?;
    let mut endpoints: BTreeMap<&str, Vec<Endpoint>> = BTreeMap::new();
    for e in ended {
        if !endpoints.contains_key(e.tenant.as_str()) {
            let of_tenant: Vec<Endpoint> = sqlx::query_as(
                "SELECT id, events FROM webhooks WHERE tenant = $1 AND disabled_at IS NULL ORDER BY seq",
            )
            .bind(&e.tenant)
            .fetch_all(&mut *conn)
            .await?;
            endpoints.insert(&e.tenant, of_tenant);
        }
    }
    let now = unix_now();
    // (event id, tenant, job, event, payload, one-off url and secret)
    let mut events = vec![];
    // (delivery id, endpoint, tenant, event id, event, job, created at)
    let mut deliveries = vec![];
    for e in ended {
        let event = format!("job.{}", e.status);
        let one_off: Option<OneOff> = e
            .webhook
            .as_deref()
            .and_then(|w| serde_json::from_str(w).ok());
        let asked: Vec<&str> = endpoints[e.tenant.as_str()]
            .iter()
            .filter(|w| {
                serde_json::from_str::<Vec<String>>(&w.events).is_ok_and(|all| all.contains(&event))
            })
            .map(|w| w.id.as_str())
            .collect();
        if asked.is_empty() && one_off.is_none() {
            continue;
        }
        let event_id = format!("evt_{}", e.id);
        let payload = JobEvent::ended(&e.id, &e.space_id, &e.status, &e.method, &e.finished_at);
        let payload = serde_json::to_string(&payload).expect("an event serialises");
        let to = asked.into_iter().map(Some);
        let to = to.chain(one_off.is_some().then_some(None));
        for endpoint in to {
            let id = format!("msg_{}", uuid::Uuid::new_v4().simple());
            deliveries.push((id, endpoint, e, event_id.clone(), event.clone()));
        }
        let (url, secret) = one_off.map_or((None, None), |o| (Some(o.url), Some(o.secret)));
        events.push((event_id, e, event, payload, url, secret));
    }
    for chunk in events.chunks(ROWS_AT_ONCE) {
        let mut q = QueryBuilder::<Db>::new(
            "INSERT INTO webhook_events (id, tenant, job_id, event, payload, url, secret, created_unix) ",
        );
        q.push_values(chunk, |mut row, (id, e, event, payload, url, secret)| {
            row.push_bind(id)
                .push_bind(&e.tenant)
                .push_bind(&e.id)
                .push_bind(event)
                .push_bind(payload)
                .push_bind(url)
                .push_bind(secret)
                .push_bind(now);
        });
        q.build().persistent(false).execute(&mut *conn).await?;
    }
    for chunk in deliveries.chunks(ROWS_AT_ONCE) {
        let mut q = QueryBuilder::<Db>::new(
            "INSERT INTO deliveries (id, webhook_id, tenant, event_id, event, job_id, status, next_at, created_unix, created_at) ",
        );
        q.push_values(chunk, |mut row, (id, endpoint, e, event_id, event)| {
            row.push_bind(id)
                .push_bind(*endpoint)
                .push_bind(&e.tenant)
                .push_bind(event_id)
                .push_bind(event)
                .push_bind(&e.id)
                .push_bind("pending")
                .push_bind(now)
                .push_bind(now)
                .push_bind(&e.finished_at);
        });
        q.build().persistent(false).execute(&mut *conn).await?;
    }
    Ok(())
}
