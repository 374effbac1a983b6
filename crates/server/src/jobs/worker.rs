//! Workers: claim a job, run the core off the async runtime, write the result.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use morphspace_core::{Analysis, Control, CoreError, Method, Progress};
use serde_json::{json, Value};
use tokio::sync::watch;

use crate::app::AppState;
use crate::error::ApiError;
use crate::store::from_blob;
use crate::store::sqlite::ClaimedJob;

/// How often a running job's progress is written (at most).
const PROGRESS_EVERY: Duration = Duration::from_millis(500);
/// How long an idle worker sleeps before looking again without a wake-up.
const IDLE_POLL: Duration = Duration::from_millis(500);

/// The lease owner name of worker `index` of this process.
pub fn owner(state: &AppState, index: usize) -> String {
    format!("{}/{index}", state.instance)
}

/// One worker's loop, until `stop` turns true.
pub async fn run(state: Arc<AppState>, index: usize, mut stop: watch::Receiver<bool>) {
    let me = owner(&state, index);
    loop {
        if *stop.borrow() {
            return;
        }
        match state.store.claim(&me, state.config.lease_seconds).await {
            Ok(Some(job)) => {
                let id = job.id.clone();
                if let Err(e) = run_job(&state, job).await {
                    tracing::warn!(worker = index, job = %id, error = %e, "could not record the job's outcome; it will be retried");
                }
            }
            Ok(None) => {
                tokio::select! {
                    _ = state.wake.notified() => {}
                    _ = tokio::time::sleep(IDLE_POLL) => {}
                    _ = stop.changed() => {}
                }
            }
            Err(e) => {
                tracing::warn!(worker = index, error = %e, "could not claim a job");
                tokio::time::sleep(IDLE_POLL).await;
            }
        }
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn progress_json(p: &Progress) -> Value {
    json!({
        "phase": if p.phase.is_empty() { None } else { Some(p.phase) },
        "evaluations": { "morph": p.morph_evaluations, "distance": p.distance_evaluations },
        "best_distance": finite(p.best_distance),
        "best_weights": if p.best_weights.is_empty() { None } else { Some(&p.best_weights) },
        "step": p.step,
        "temperature": finite(p.temperature),
    })
}

/// The stored result of a succeeded analysis.
fn result_json(a: &Analysis) -> Value {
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

async fn run_job(state: &Arc<AppState>, job: ClaimedJob) -> Result<(), sqlx::Error> {
    let loaded = match state.space(&job.space_id, &job.tenant).await {
        Ok(l) => l,
        Err(e) => {
            let p = match e {
                ApiError::Client { .. } => ApiError::client(
                    axum::http::StatusCode::CONFLICT,
                    "space_deleted",
                    format!("space `{}` no longer exists", job.space_id),
                ),
                other => other,
            };
            let err = serde_json::to_string(&p.problem()).unwrap_or_default();
            state
                .store
                .finish(&job.id, job.attempt, "failed", None, None, Some(&err))
                .await?;
            return Ok(());
        }
    };
    let Some(method) = Method::parse(&job.method) else {
        let err = ApiError::invalid("method", format!("unknown method `{}`", job.method));
        let err = serde_json::to_string(&err.problem()).unwrap_or_default();
        state
            .store
            .finish(&job.id, job.attempt, "failed", None, None, Some(&err))
            .await?;
        return Ok(());
    };
    let cancel = Arc::new(AtomicBool::new(false));
    state
        .running
        .lock()
        .expect("running lock")
        .insert(job.id.clone(), cancel.clone());
    let snapshot = Arc::new(Mutex::new(Progress::default()));
    let snap = snapshot.clone();
    let control = Control::with_flag(cancel.clone()).reporting(move |p| {
        snap.lock().expect("progress lock").clone_from(p);
    });
    let space = loaded.space.clone();
    let target = from_blob(&job.target);
    let options = serde_json::from_str::<Value>(&job.options)
        .map(|v| crate::jobs::options::from_json(&v))
        .unwrap_or_default();
    let panic = state.config.fault_panic_jobs;
    let started = std::time::Instant::now();
    let mut handle = tokio::task::spawn_blocking(move || {
        if panic {
            panic!("injected fault");
        }
        space.analyze(&target, method, &options, &control)
    });
    let mut ticker = tokio::time::interval(PROGRESS_EVERY);
    ticker.tick().await;
    let beat_every =
        std::time::Duration::from_secs_f64((state.config.lease_seconds / 3.0).max(0.05));
    let mut beat = tokio::time::interval(beat_every);
    beat.tick().await;
    let mut last_written = Progress::default();
    let mut lost = false;
    let outcome = loop {
        tokio::select! {
            r = &mut handle => break r,
            _ = ticker.tick() => {
                let p = snapshot.lock().expect("progress lock").clone();
                if p != last_written {
                    let _ = state.store.set_progress(&job.id, job.attempt, &progress_json(&p).to_string()).await;
                    last_written = p;
                }
            }
            _ = beat.tick() => {
                // A lost lease (canceled, or reclaimed by another worker after
                // this one stalled) stops the computation: its result would be
                // refused anyway.
                if let Ok(false) = state.store.heartbeat(&job.id, job.attempt, state.config.lease_seconds).await {
                    lost = true;
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        }
    };
    state.running.lock().expect("running lock").remove(&job.id);
    let progress = progress_json(&snapshot.lock().expect("progress lock")).to_string();
    match outcome {
        Ok(Ok(analysis)) => {
            let last = snapshot.lock().expect("progress lock").clone();
            let progress = progress_json(&Progress {
                phase: analysis.phases.last().map(|p| p.name).unwrap_or(""),
                morph_evaluations: analysis.morph_evaluations,
                distance_evaluations: analysis.distance_evaluations,
                best_distance: analysis.distance,
                best_weights: analysis.weights.clone(),
                ..last
            })
            .to_string();
            let result = result_json(&analysis).to_string();
            state.metrics.morphs("analysis", analysis.morph_evaluations);
            state
                .metrics
                .job(&job.method, "succeeded", started.elapsed().as_secs_f64());
            let took = state
                .store
                .finish(
                    &job.id,
                    job.attempt,
                    "succeeded",
                    Some(&progress),
                    Some(&result),
                    None,
                )
                .await?;
            if !took {
                tracing::info!(job = %job.id, attempt = job.attempt, "result refused: the job was canceled or another attempt owns it");
            }
            persist_projection(state, &loaded).await;
        }
        Ok(Err(CoreError::Canceled)) if lost => {}
        // The cancel route already marked the job canceled; keep the best
        // result so far in its progress.
        Ok(Err(CoreError::Canceled)) => {
            state
                .store
                .set_canceled_progress(&job.id, &progress)
                .await?;
        }
        Ok(Err(e)) => fail(state, &job, &progress, ApiError::from(e)).await?,
        // A panic may be transient (or a bug that always fires): retry with
        // exponential backoff, then fail; it never takes the server down.
        Err(join) => {
            tracing::error!(job = %job.id, attempt = job.attempt, error = %join, "analysis panicked");
            let internal = ApiError::Internal(String::new());
            if job.attempt < state.config.max_attempts {
                let backoff = 2f64.powi(job.attempt as i32 - 1).min(60.0);
                state
                    .store
                    .retry(&job.id, job.attempt, backoff, &problem_json(&internal))
                    .await?;
            } else {
                fail(state, &job, &progress, internal).await?;
            }
        }
    }
    Ok(())
}

/// The problem+json an attempt ended with, as stored with the job.
fn problem_json(e: &ApiError) -> String {
    serde_json::to_string(&e.problem()).unwrap_or_default()
}

/// Ends the attempt `failed` with `error` (fenced by its attempt).
async fn fail(
    state: &AppState,
    job: &ClaimedJob,
    progress: &str,
    error: ApiError,
) -> Result<(), sqlx::Error> {
    state
        .store
        .finish(
            &job.id,
            job.attempt,
            "failed",
            Some(progress),
            None,
            Some(&problem_json(&error)),
        )
        .await
        .map(|_| ())
}

/// Stores M the first time a job built it, so a restart does not rebuild it.
async fn persist_projection(state: &AppState, loaded: &crate::app::LoadedSpace) {
    if loaded.projection_saved.load(Ordering::Relaxed) {
        return;
    }
    if let Some(pm) = loaded.space.cached_projection_matrix() {
        match state
            .store
            .set_projection(&loaded.row.id, &pm.entries(), pm.evaluations)
            .await
        {
            Ok(()) => loaded.projection_saved.store(true, Ordering::Relaxed),
            Err(e) => tracing::warn!(space = %loaded.row.id, error = %e, "could not store M"),
        }
    }
}
