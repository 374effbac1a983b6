//! Analyses: an object (or a batch) checked against its space and analysed
//! at once, or submitted as a job.

use std::sync::Arc;

use morphspace_core::analysis::Options;
use morphspace_core::object::Object;
use morphspace_core::{CoreError, Method, Space};
use serde::Deserialize;
use serde_json::{json, Value};

use crate::cache::LoadedSpace;
use crate::codec::json::{decode, within};
use crate::codec::wire::ObjectJson;
use crate::compute::Cost;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::jobs::batch;
use crate::jobs::view::ResultView;
use crate::running::handoff::Handed;
use crate::state::AppState;
use crate::store::{Batch, JobRecord, JobSpec, NewJob, Signal, INLINE_TARGET_MAX};
use crate::tenant::Tenant;

/// Working memory of one entry of a batch's answer (its JSON value), an
/// estimate for the compute pool's memory bound.
const RESULT_BYTES: usize = 1024;

/// Body of the submission: one `object`, or a batch of `objects`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubmitAnalysis {
    object: Option<ObjectJson>,
    objects: Option<Vec<ObjectJson>>,
    method: Option<String>,
    options: Option<Value>,
    /// A one-off endpoint for this job's end (jobs only).
    webhook: Option<OneOffWebhook>,
}

/// A submission's own webhook endpoint.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OneOffWebhook {
    url: String,
    secret: Option<String>,
}

impl OneOffWebhook {
    /// The checked endpoint, with its secret (made when absent).
    fn checked(self, state: &AppState) -> ApiResult<(String, String)> {
        let url = crate::service::webhooks::checked_url(state, &self.url, "webhook.url")?;
        let secret = match self.secret {
            Some(s) => {
                crate::webhooks::check_secret(&s)
                    .map_err(|why| ApiError::invalid("webhook.secret", why))?;
                s
            }
            None => crate::webhooks::new_secret(),
        };
        Ok((url, secret))
    }
}

/// What a submission analyses.
enum Targets {
    One(Object),
    /// Every object's values one after another (zeros for those refused,
    /// which `batch` lists with their problems).
    Many {
        values: Vec<f64>,
        batch: Batch,
    },
}

/// A submission checked against its space: the objects decoded, `auto`
/// resolved, the options parsed and capped.
struct Checked {
    loaded: Arc<LoadedSpace>,
    targets: Targets,
    method: Method,
    options: Options,
}

/// Decodes a batch. An object that is not an object of the space's kind
/// (what the request's schema can say) fails the request, naming it, as a
/// malformed field does; one that is, but does not fit the space (another
/// size, other faces), is refused alone, its problem kept for its entry.
fn decode_batch(space: &Space, objects: Vec<ObjectJson>, max: usize) -> ApiResult<Targets> {
    let (kind, size) = (space.shape().kind(), space.shape().len());
    let mut values = Vec::with_capacity(objects.len() * size);
    let mut batch = Batch {
        total: objects.len(),
        invalid: vec![],
    };
    for (i, o) in objects.into_iter().enumerate() {
        let field = format!("objects[{i}]");
        let object = decode(kind, o, &field, max)?;
        match space.check_object(&object) {
            Ok(()) => values.extend_from_slice(object.values()),
            Err(e) => {
                batch
                    .invalid
                    .push((i, ApiError::from(e.within(&field)).problem()));
                values.resize(values.len() + size, 0.0);
            }
        }
    }
    Ok(Targets::Many { values, batch })
}

/// Validates the object against the space, resolves `auto` and reads the
/// options, as both routes do.
async fn check(
    state: &AppState,
    tenant: &Tenant,
    id: &str,
    body: SubmitAnalysis,
) -> ApiResult<Checked> {
    let loaded = state.tenant_space(id, tenant).await?;
    let space = &loaded.space;
    let max = state.config.max_object_values;
    let size = space.shape().len();
    let (kind, s) = (space.shape().kind(), space.clone());
    let targets = match (body.object, body.objects) {
        (Some(target), None) => {
            let object = state
                .compute
                .run(Cost::new(size * 8, size * 16), move |_| -> ApiResult<_> {
                    let object = decode(kind, target, "object", max)?;
                    s.check_object(&object)
                        .map_err(|e| ApiError::from(e.within("object")))?;
                    Ok(object)
                })
                .await??;
            Targets::One(object)
        }
        (None, Some(objects)) => {
            let most = state.config.max_batch;
            if objects.is_empty() || objects.len() > most {
                return Err(ApiError::invalid(
                    "objects",
                    format!("give 1 to {most} objects (--max-batch)"),
                ));
            }
            // Every object of the space has `size` values: the batch's
            // values are bounded like a space's bases, before any decoding.
            let count = objects.len().saturating_mul(size);
            within(count, state.config.max_space_values, "objects")?;
            state
                .compute
                .run(Cost::new(count * 8, count * 16), move |_| {
                    decode_batch(&s, objects, max)
                })
                .await??
        }
        (Some(_), Some(_)) => {
            return Err(ApiError::invalid(
                "objects",
                "give `object` or `objects` (a batch), not both",
            ))
        }
        (None, None) => {
            return Err(ApiError::invalid(
                "object",
                "give the `object` to analyse, or `objects` for a batch",
            ))
        }
    };
    let name = body.method.as_deref().unwrap_or("auto");
    let method = Method::parse(name).ok_or_else(|| {
        ApiError::invalid(
            "method",
            format!(
                "unknown method `{name}`; expected one of {}",
                Method::NAMES.join(", ")
            ),
        )
    })?;
    let method = space.resolve_method(method)?;
    let mut options = crate::codec::options::parse(method, body.options.as_ref())?;
    // A server-wide cap on a job's time: one tenant's `max_seconds: 1e9`
    // would otherwise hold a worker for good. Asked beyond it is a 422; the
    // default is lowered to it.
    let cap = state.config.max_job_seconds;
    let asked = body.options.as_ref().and_then(|o| o.get("max_seconds"));
    if options.max_seconds > cap {
        if asked.is_some() {
            return Err(ApiError::invalid(
                "options.max_seconds",
                format!("at most {cap} s on this service (--max-job-seconds)"),
            ));
        }
        options.max_seconds = cap;
    }
    Ok(Checked {
        loaded,
        targets,
        method,
        options,
    })
}

/// An analysis answered at once: the result's JSON (a batch's `results`),
/// no job and no row.
///
/// Only for methods whose cost is known before they start: `least_squares`
/// and `projection` (one pass over the bases with the Gram matrix or M of
/// the space, both computed once per space), and `auto` where it resolves
/// to one of them. An iterative method may run for minutes and belongs in
/// the queue, where it is leased, retried and cancelable: a 422 `use_jobs`
/// says so. The computation runs in the compute pool (inline when tiny)
/// under every request limit, and stops if the client goes away.
pub async fn analyze(
    state: &AppState,
    tenant: &Tenant,
    id: &str,
    body: SubmitAnalysis,
) -> ApiResult<Vec<u8>> {
    if body.webhook.is_some() {
        return Err(ApiError::invalid(
            "webhook",
            "an answer given at once has nothing to call back: a webhook is for jobs, POST /v1/spaces/{id}/analyses",
        ));
    }
    let Checked {
        loaded,
        targets,
        method,
        options,
    } = check(state, tenant, id, body).await?;
    if method.is_iterative() {
        return Err(ApiError::of_field(
            ErrorCode::UseJobs,
            "method",
            format!(
                "`{}` is iterative, with no bound on its cost before it starts: submit it as a job, POST /v1/spaces/{id}/analyses",
                method.as_str()
            ),
        ));
    }
    let space = loaded.space.clone();
    let (n, d) = (space.base_count(), space.shape().len());
    // One pass over the bases per object, plus the n x n solve (and M's n
    // morphs the first time `projection` runs on the space).
    let objects = match &targets {
        Targets::One(_) => 1,
        Targets::Many { batch, .. } => batch.total,
    };
    let cost = Cost::new(
        objects * (n * d + n * n) + n * n * d,
        (n + 2) * d * 8 + objects * RESULT_BYTES,
    );
    let body = state
        .compute
        // Serialised here too, off the runtime: a batch's answer is
        // megabytes of numbers to print.
        .run(cost, move |control| -> Result<Vec<u8>, CoreError> {
            Ok(match targets {
                Targets::One(object) => {
                    // As a job reads it (see `Space::target_levels`).
                    let t = object.values();
                    let levels = space.target_levels(method, t);
                    let analysis =
                        space.analyze_with_levels(t, levels.as_ref(), method, &options, control)?;
                    serde_json::to_vec(&ResultView::of(&analysis)).expect("a result serialises")
                }
                Targets::Many { values, batch } => {
                    let (results, _) = batch::entries(
                        &space,
                        &values,
                        &batch.invalid,
                        0..batch.total,
                        method,
                        &options,
                        control,
                    )?;
                    results.into_object("results")
                }
            })
        })
        .await??;
    Ok(body)
}

/// A job submitted: its row (one committed earlier under the same
/// idempotency key, if any), and its one-off endpoint with the secret.
pub struct Submitted {
    pub job: JobRecord,
    pub webhook: Option<(String, String)>,
}

/// Submits a job: validates the object against the space, resolves `auto`,
/// stores the job (under `key`, the request's scoped idempotency key), and
/// wakes a worker.
pub async fn submit(
    state: &AppState,
    tenant: Tenant,
    id: String,
    key: Option<String>,
    mut body: SubmitAnalysis,
) -> ApiResult<Submitted> {
    let webhook = body.webhook.take().map(|w| w.checked(state)).transpose()?;
    let Checked {
        loaded,
        targets,
        method,
        options,
    } = check(state, &tenant, &id, body).await?;
    let job_id = uuid::Uuid::new_v4().to_string();
    let (target, batch) = match targets {
        Targets::One(object) => (object.into_values(), None),
        Targets::Many { values, batch } => (values, Some(batch)),
    };
    let target = Arc::new(target);
    // A big target also waits in memory for this process's worker, which
    // then reads nothing back (`jobs::handoff`); put before the insert, so
    // that a worker claiming the job at once finds it.
    let handed = target.len() > INLINE_TARGET_MAX;
    if handed {
        // Least squares over a space of levels reads a target of levels
        // at a quarter of its bytes: made here, off the job's path, while
        // the target is in hand (a PNG's values are levels).
        let levels = if batch.is_none() {
            let (t, space) = (target.clone(), loaded.space.clone());
            state
                .compute
                .run(Cost::new(t.len(), t.len() * 2), move |_| {
                    space.target_levels(method, &t).map(Arc::new)
                })
                .await?
        } else {
            None
        };
        let handed = Handed {
            values: target.clone(),
            levels,
            levels_made: true,
        };
        state.running.handoff.put(&job_id, handed);
    }
    let job = NewJob {
        id: job_id.clone(),
        space_id: id,
        tenant: tenant.0,
        spec: JobSpec { method, options },
        target,
        batch,
        webhook: webhook
            .as_ref()
            .map(|(url, secret)| json!({"url": url, "secret": secret}).to_string()),
        idempotency_key: key,
    };
    let full = || {
        ApiError::new(
            ErrorCode::QueueFull,
            format!(
                "{} jobs are waiting or running, the most this service accepts; retry later",
                state.config.max_queue
            ),
        )
        .retry_after(5)
    };
    let inserted = crate::jobs::submit::enqueue(state, job).await;
    if handed && !matches!(&inserted, Ok(Some(r)) if r.id == job_id) {
        state.running.handoff.take(&job_id);
    }
    let row = inserted?.ok_or_else(full)?;
    state.store.publish(Signal::Enqueued);
    Ok(Submitted { job: row, webhook })
}
