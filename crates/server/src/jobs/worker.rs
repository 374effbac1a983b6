//! Workers: claim a job, run the core off the async runtime, write the result.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use morphspace_core::{Control, CoreError, Progress};
use serde_json::Value;
use tokio::sync::watch;

use super::view::{progress_json, result_json};
use crate::cache::LoadedSpace;
use crate::error::ApiError;
use crate::problem::{core_problem, ErrorCode, Problem};
use crate::state::AppState;
use crate::store::{ClaimedJob, Outcome, Signal, StoreResult};

/// How often a running job's progress is written (at most).
const PROGRESS_EVERY: Duration = Duration::from_millis(500);
/// How long an idle worker waits for a wake-up before it looks again
/// anyway: jobs whose retry backoff ends, or whose lease expires, signal
/// nothing, and signals are hints that can be lost.
const IDLE_POLL: Duration = Duration::from_secs(1);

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
                // There may be more: wake the next idle worker, so one
                // wake-up for a burst of jobs (signals are coalesced) sets
                // every idle worker going, one after another.
                state.running.wake.notify_one();
                state.store.publish(Signal::Changed(job.id.clone()));
                let id = job.id.clone();
                if let Err(e) = run_job(&state, job).await {
                    tracing::warn!(worker = index, job = %id, error = %e, "could not record the job's outcome; it will be retried");
                }
                state.store.publish(Signal::Changed(id));
            }
            Ok(None) => {
                tokio::select! {
                    _ = state.running.wake.notified() => {}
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

async fn run_job(state: &Arc<AppState>, mut job: ClaimedJob) -> StoreResult<()> {
    let loaded = match state.spaces.get(&job.space_id, &job.tenant).await {
        Ok(l) => l,
        Err(e) => {
            let error = match e {
                ApiError::Client { .. } => Problem::new(
                    ErrorCode::SpaceDeleted,
                    format!("space `{}` no longer exists", job.space_id),
                    None,
                ),
                other => other.problem(),
            };
            let outcome = Outcome::Failed {
                progress: None,
                error,
            };
            state.store.finish(&job.id, job.attempt, outcome).await?;
            return Ok(());
        }
    };
    let cancel = Arc::new(AtomicBool::new(false));
    state.running.started(&job.id, cancel.clone());
    let snapshot = Arc::new(Mutex::new(Progress::default()));
    let snap = snapshot.clone();
    let control = Control::with_flag(cancel.clone()).reporting(move |p| {
        snap.lock().expect("progress lock").clone_from(p);
    });
    let space = loaded.space.clone();
    let target = std::mem::take(&mut job.target);
    let (method, options) = (job.spec.method, job.spec.options.clone());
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
                    if state.store.set_progress(&job.id, job.attempt, &progress_json(&p)).await.is_ok() {
                        state.store.publish(Signal::Changed(job.id.clone()));
                    }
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
    state.running.ended(&job.id);
    let progress = progress_json(&snapshot.lock().expect("progress lock"));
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
            });
            let result = result_json(&analysis);
            state.metrics.morphs("analysis", analysis.morph_evaluations);
            state.metrics.job(
                method.as_str(),
                "succeeded",
                started.elapsed().as_secs_f64(),
            );
            let took = state
                .store
                .finish(
                    &job.id,
                    job.attempt,
                    Outcome::Succeeded { progress, result },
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
        Ok(Err(e)) => fail(state, &job, progress, core_problem(&e)).await?,
        // A panic may be transient (or a bug that always fires): retry with
        // exponential backoff, then fail; it never takes the server down.
        Err(join) => {
            tracing::error!(job = %job.id, attempt = job.attempt, error = %join, "analysis panicked");
            let internal = ApiError::Internal(String::new()).problem();
            if job.attempt < state.config.max_attempts {
                let backoff = 2f64.powi(job.attempt as i32 - 1).min(60.0);
                state
                    .store
                    .retry(&job.id, job.attempt, backoff, &internal)
                    .await?;
            } else {
                fail(state, &job, progress, internal).await?;
            }
        }
    }
    Ok(())
}

/// Ends the attempt `failed` with `error` (fenced by its attempt).
async fn fail(
    state: &AppState,
    job: &ClaimedJob,
    progress: Value,
    error: Problem,
) -> StoreResult<()> {
    let outcome = Outcome::Failed {
        progress: Some(progress),
        error,
    };
    state
        .store
        .finish(&job.id, job.attempt, outcome)
        .await
        .map(|_| ())
}

/// Stores M the first time a job built it, so a restart does not rebuild it.
async fn persist_projection(state: &AppState, loaded: &LoadedSpace) {
    if loaded.projection_saved.load(Ordering::Relaxed) {
        return;
    }
    if let Some(pm) = loaded.space.cached_projection_matrix() {
        match state
            .store
            .set_projection(&loaded.record.id, pm.entries(), pm.evaluations)
            .await
        {
            Ok(()) => loaded.projection_saved.store(true, Ordering::Relaxed),
            Err(e) => tracing::warn!(space = %loaded.record.id, error = %e, "could not store M"),
        }
    }
}
