//! The Job view: the JSON of a job, its progress and its result, as the
//! API serves them and the worker stores them.

use morphspace_core::{Analysis, Progress};
use serde_json::{json, Value};

use crate::store::{JobRecord, JobStatus};

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The Job view of a record.
pub fn job_json(job: &JobRecord) -> Value {
    json!({
        "id": job.id,
        "type": "analysis",
        "space_id": job.space_id,
        "status": job.status.as_str(),
        "method": job.method.as_str(),
        "progress": job.progress,
        "result": if job.status == JobStatus::Succeeded && job.batch_total.is_none() { job.result.clone() } else { None },
        "results": job.results,
        "error": job.error,
        "attempts": job.attempts,
        "enqueued_at": job.enqueued_at,
        "started_at": job.started_at,
        "finished_at": job.finished_at,
    })
}

/// A running job's progress snapshot.
pub fn progress_json(p: &Progress) -> Value {
    json!({
        "phase": if p.phase.is_empty() { None } else { Some(p.phase) },
        "evaluations": { "morph": p.morph_evaluations, "distance": p.distance_evaluations },
        "best_distance": finite(p.best_distance),
        "best_weights": if p.best_weights.is_empty() { None } else { Some(&p.best_weights) },
        "step": p.step,
        "temperature": finite(p.temperature),
    })
}

/// The result of a succeeded analysis.
pub fn result_json(a: &Analysis) -> Value {
    json!({
        "weights": a.weights,
        "coordinates": a.coordinates,
        "distance": a.distance,
        "method_distance": a.method_distance,
        "evaluations": { "morph": a.morph_evaluations, "distance": a.distance_evaluations },
        "phases": a.phases.iter().map(|p| json!({
            "name": p.name,
            "evaluations": { "morph": p.morph_evaluations, "distance": p.distance_evaluations },
            "distance": finite(p.distance),
            "steps": p.steps,
        })).collect::<Vec<_>>(),
        "stopped": a.stopped.as_str(),
        "budget_exhausted": a.stopped.on_budget(),
        "method": a.method.as_str(),
    })
}
