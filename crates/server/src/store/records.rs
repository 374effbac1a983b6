//! The typed records that cross the store's seam. Nothing here is a row of
//! a particular database: each backend maps its own columns to these.

use std::sync::Arc;

use morphspace_core::align::Alignment;
use morphspace_core::analysis::Options;
use morphspace_core::{Distance, Kind, Method, Morph, Quality, Shape};
use serde_json::value::RawValue;
use serde_json::Value;

use crate::problem::Problem;

morphspace_core::named_enum! {
    /// How a space's bases were aligned at registration.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Align {
        None = "none",
        Pca = "pca",
    }
}

/// What the service keeps about a space, without its bases or its shape's
/// connectivity: enough to list and describe it.
#[derive(Debug, Clone)]
pub struct SpaceRecord {
    /// The store's order of insertion (list cursors page by it).
    pub seq: i64,
    pub id: String,
    pub tenant: String,
    pub name: Option<String>,
    pub kind: Kind,
    pub morph: Arc<dyn Morph>,
    pub distance: Arc<dyn Distance>,
    pub base_count: usize,
    pub object_size: usize,
    pub quality: Quality,
    pub align: Align,
    /// The transform applied to each base, when `align` is not `none`.
    pub alignment: Option<Vec<Alignment>>,
    pub created_at: String,
}

/// Per-space precomputation kept beside the bases, so that a restart does
/// not redo it.
#[derive(Debug, Clone, Default)]
pub struct Precomputed {
    /// The Gram matrix of the bases (linear l2 spaces), row-major.
    pub gram: Option<Vec<f64>>,
    /// The black-box M (eq. 5.32) and the morph evaluations it took.
    pub projection: Option<(Vec<f64>, u64)>,
}

/// Everything needed to rebuild a space in memory.
#[derive(Debug)]
pub struct StoredSpace {
    pub record: SpaceRecord,
    pub shape: Shape,
    pub bases: Vec<Vec<f64>>,
    pub precomputed: Precomputed,
}

morphspace_core::named_enum! {
    /// A job's status, in the order a job moves through them.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum JobStatus {
        Enqueued = "enqueued",
        Processing = "processing",
        Succeeded = "succeeded",
        Failed = "failed",
        Canceled = "canceled",
    }
}

impl JobStatus {
    /// Succeeded, failed or canceled: it will not change again.
    pub fn is_finished(self) -> bool {
        !matches!(self, JobStatus::Enqueued | JobStatus::Processing)
    }
}

/// What a job is asked to do: a resolved method (never `auto`) and its
/// checked options.
#[derive(Debug, Clone, PartialEq)]
pub struct JobSpec {
    pub method: Method,
    pub options: Options,
}

/// A job to enqueue.
#[derive(Debug, Clone)]
pub struct NewJob {
    pub id: String,
    pub space_id: String,
    pub tenant: String,
    pub spec: JobSpec,
    /// The object to analyse, as the space's flat values; for a batch,
    /// every object's values one after another. Shared with the hand-off
    /// to this process's workers (`jobs::handoff`).
    pub target: Arc<Vec<f64>>,
    /// `Some` for a batch over many objects.
    pub batch: Option<Batch>,
    /// A one-off endpoint told of the job's end, as the outbox reads it
    /// (`store/sql/ended.rs`): `{"url": ..., "secret": ...}`.
    pub webhook: Option<String>,
    /// The submission's `Idempotency-Key`, scoped by tenant: committed
    /// with the job, and at most one job has it.
    pub idempotency_key: Option<String>,
}

/// What a batch job holds beside its targets: how many objects it has, and
/// those refused at submission with their problems (their values in the
/// target are zeros, so every object keeps its offset). A refused object
/// fails its own entry, not the batch.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Batch {
    pub total: usize,
    pub invalid: Vec<(usize, Problem)>,
}

/// A run of consecutive results of a batch job, from entry `start`: each an
/// analysis result or the problem+json of the object that failed.
#[derive(Debug, Clone)]
pub struct Chunk {
    pub start: usize,
    pub count: usize,
    /// The entries, as the text of a JSON array.
    pub entries: String,
}

/// A page of jobs.
#[derive(Debug, Clone)]
pub struct JobPage {
    pub jobs: Vec<JobRecord>,
    /// The sequence number the next page begins at, if there is one.
    pub next: Option<i64>,
    /// How many jobs match, on every page.
    pub total: i64,
}

/// What the service keeps about a job, without its target.
#[derive(Debug, Clone)]
pub struct JobRecord {
    pub seq: i64,
    pub id: String,
    pub space_id: String,
    pub tenant: String,
    pub status: JobStatus,
    pub method: Method,
    /// The last progress snapshot (the worker's JSON document).
    pub progress: Option<Value>,
    /// The result, once succeeded.
    pub result: Option<Value>,
    /// Why it failed or was canceled (or why its last attempt ended).
    pub error: Option<Problem>,
    /// A batch job's object count.
    pub batch_total: Option<i64>,
    /// A batch job's results written so far, in input order, each as the
    /// text it was stored as.
    pub results: Option<Vec<Box<RawValue>>>,
    pub attempts: i64,
    pub enqueued_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
}

/// A job claimed by a worker, with what it needs to run.
#[derive(Debug, Clone)]
pub struct ClaimedJob {
    pub id: String,
    pub space_id: String,
    pub tenant: String,
    pub spec: JobSpec,
    /// `None` for a target of more than `INLINE_TARGET_MAX` values, kept
    /// apart from the job's row and not read by the claim.
    pub target: Option<Vec<f64>>,
    /// `Some` for a batch job.
    pub batch: Option<Batch>,
    /// The attempt number, which fences this attempt's writes.
    pub attempt: i64,
}

/// An attempt's end to write: job `id`'s attempt `attempt` ended with
/// `outcome` (see [`crate::store::Store::finish_many`]).
#[derive(Debug, Clone)]
pub struct End {
    pub id: String,
    pub attempt: i64,
    pub outcome: Outcome,
    /// The job's tenant, space and method (its claim gave them), which its
    /// end's [`JobEvent`] tells.
    pub tenant: String,
    pub space_id: String,
    pub method: String,
}

/// How an attempt ends.
#[derive(Debug, Clone)]
pub enum Outcome {
    Succeeded {
        progress: Value,
        result: Value,
    },
    Failed {
        progress: Option<Value>,
        error: Problem,
    },
}

impl Outcome {
    /// The end of a job whose stored method, options or target do not read
    /// back: failed with an internal error, never run with defaults.
    pub fn unreadable() -> Outcome {
        Outcome::Failed {
            progress: None,
            error: Problem::new(
                crate::problem::ErrorCode::Internal,
                "the stored job does not read back; submit it again",
                None,
            ),
        }
    }
}

/// Filters of the job list; the tenant is always one.
#[derive(Debug, Clone)]
pub struct JobFilter {
    pub tenant: String,
    pub status: Option<JobStatus>,
    pub space_id: Option<String>,
}

/// A kept `Idempotency-Key`.
#[derive(Debug, Clone)]
pub struct KeptResponse {
    pub fingerprint: String,
    /// `None` while its first request is still being handled.
    pub response: Option<StoredResponse>,
}

/// A response kept for replay.
#[derive(Debug, Clone)]
pub struct StoredResponse {
    pub status: u16,
    pub location: Option<String>,
    pub content_type: Option<String>,
    pub body: Vec<u8>,
}

/// A tenant's webhook endpoint.
#[derive(Debug, Clone)]
pub struct WebhookRecord {
    pub id: String,
    pub tenant: String,
    pub url: String,
    /// The events it subscribes to (`job.succeeded`, ...).
    pub events: Vec<String>,
    /// `whsec_` and the base64 of the signing key.
    pub secret: String,
    /// Failed attempts in a row, over all its deliveries.
    pub failures: i64,
    pub disabled_at: Option<String>,
    pub disabled_reason: Option<String>,
    pub created_at: String,
}

/// A delivery of the outbox, as its log shows it.
#[derive(Debug, Clone)]
pub struct DeliveryRecord {
    /// The `webhook-id`, the same for every attempt.
    pub id: String,
    pub event: String,
    pub job_id: String,
    /// `pending`, `delivered` or `failed`.
    pub status: String,
    pub attempts: i64,
    /// The next attempt (seconds since the epoch), while pending.
    pub next_at: Option<f64>,
    pub last_code: Option<i64>,
    pub last_error: Option<String>,
    pub created_at: String,
    pub delivered_at: Option<String>,
}

/// A delivery leased to this replica to attempt.
#[derive(Debug, Clone)]
pub struct DueDelivery {
    pub id: String,
    /// The endpoint (`None` for a job's one-off `webhook`).
    pub webhook_id: Option<String>,
    pub url: String,
    pub secret: String,
    pub payload: String,
    /// Attempts before this one.
    pub attempts: i64,
    /// When the event was written (seconds since the epoch).
    pub created_unix: f64,
}

/// How an attempt at a delivery ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Settled {
    /// A 2xx answer.
    Delivered { code: i64 },
    /// Another answer, or none: try again at `at` (seconds since the
    /// epoch).
    Retry {
        code: Option<i64>,
        error: String,
        at: f64,
    },
    /// Another answer, or none, and no time left to retry.
    Failed { code: Option<i64>, error: String },
}

/// What a job's end tells its webhook endpoints: openapi.yaml's
/// `WebhookEvent`, in its order of keys (the body every endpoint of the
/// event receives, signed).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobEvent {
    /// `job.succeeded`, `job.failed` or `job.canceled`.
    #[serde(rename = "type")]
    pub kind: String,
    /// When the job ended (its `finished_at`).
    pub timestamp: String,
    pub data: JobEventData,
}

/// The ended job, as a [`JobEvent`] carries it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobEventData {
    pub id: String,
    pub space_id: String,
    pub status: String,
    pub method: String,
    pub finished_at: String,
}

impl JobEvent {
    /// The event of a job that ended with `status` at `finished_at`.
    pub fn ended(id: &str, space_id: &str, status: &str, method: &str, finished_at: &str) -> Self {
        JobEvent {
            kind: format!("job.{status}"),
            timestamp: finished_at.to_string(),
            data: JobEventData {
                id: id.to_string(),
                space_id: space_id.to_string(),
                status: status.to_string(),
                method: method.to_string(),
                finished_at: finished_at.to_string(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::JobEvent;

    /// The keys of `value` and, one level down, of its objects.
    fn keys(value: &serde_json::Value) -> Vec<String> {
        let mut out = vec![];
        for (k, v) in value.as_object().expect("an object") {
            out.push(k.clone());
            if let Some(inner) = v.as_object() {
                out.extend(inner.keys().map(|i| format!("{k}.{i}")));
            }
        }
        out.sort();
        out
    }

    #[test]
    fn a_job_event_has_the_specs_webhook_event_fields_and_no_others() {
        let spec: serde_json::Value =
            serde_yaml::from_str(include_str!("../../../../openapi.yaml")).unwrap();
        let schema = &spec["components"]["schemas"]["WebhookEvent"];
        let mut documented = vec![];
        for (k, v) in schema["properties"].as_object().unwrap() {
            documented.push(k.clone());
            if let Some(inner) = v.get("properties").and_then(|p| p.as_object()) {
                documented.extend(inner.keys().map(|i| format!("{k}.{i}")));
            }
        }
        documented.sort();
        let event = JobEvent::ended(
            "j",
            "s",
            "succeeded",
            "least_squares",
            "2026-12-22T00:00:00Z",
        );
        let sent = serde_json::to_value(&event).unwrap();
        assert_eq!(keys(&sent), documented);
        assert_eq!(sent["type"], "job.succeeded");
        assert_eq!(sent["timestamp"], sent["data"]["finished_at"]);
    }
}
