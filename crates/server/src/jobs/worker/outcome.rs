//! A job's end: its result, failure or panic, written in groups.

use super::*;

/// Ends a succeeded attempt, fenced by its attempt: its metrics (`ran`: its
/// morph evaluations and time), its end, and the space's projection matrix
/// if the attempt built it.
pub(super) async fn succeed(
    state: &AppState,
    job: &ClaimedJob,
    loaded: &LoadedSpace,
    ran: (u64, Duration),
    progress: Value,
    result: Value,
) -> StoreResult<()> {
    let (morphs, took) = ran;
    state.metrics.morphs("analysis", morphs);
    state
        .metrics
        .job(job.spec.method.as_str(), "succeeded", took.as_secs_f64());
    let outcome = Outcome::Succeeded { progress, result };
    if !finish(state, job, outcome).await? {
        tracing::info!(job = %job.id, attempt = job.attempt, "result refused: the job was canceled or another attempt owns it");
    }
    persist_projection(state, loaded).await;
    Ok(())
}

/// Writes an attempt's outcome, fenced by its attempt.
pub(super) async fn conclude(
    state: &AppState,
    job: &ClaimedJob,
    loaded: &LoadedSpace,
    ran: Ran,
) -> StoreResult<()> {
    let Ran {
        computed,
        last,
        lost,
        took,
    } = ran;
    let progress = progress_json(&last);
    match computed {
        Ok(Ok(analysis)) => {
            let progress = progress_json(&Progress {
                phase: analysis.phases.last().map(|p| p.name).unwrap_or(""),
                morph_evaluations: analysis.morph_evaluations,
                distance_evaluations: analysis.distance_evaluations,
                best_distance: analysis.distance,
                best_weights: analysis.weights.clone(),
                ..last
            });
            let result = result_json(&analysis);
            let ran = (analysis.morph_evaluations, took);
            succeed(state, job, loaded, ran, progress, result).await?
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
        Ok(Err(e)) => fail(state, job, progress, core_problem(&e)).await?,
        // A panic may be transient (or a bug that always fires): retry with
        // exponential backoff, then fail; it never takes the server down.
        Err(join) => panicked(state, job, progress, &join).await?,
    }
    Ok(())
}

/// Retries an attempt that panicked, with exponential backoff, or fails
/// its job once it had its attempts.
pub(super) async fn panicked(
    state: &AppState,
    job: &ClaimedJob,
    progress: Value,
    error: &str,
) -> StoreResult<()> {
    tracing::error!(job = %job.id, attempt = job.attempt, error = %error, "analysis panicked");
    let internal = ApiError::Internal(String::new()).problem();
    if job.attempt < state.config.max_attempts {
        let backoff = 2f64.powi(job.attempt as i32 - 1).min(60.0);
        state
            .store
            .retry(&job.id, job.attempt, backoff, &internal)
            .await
            .map(|_| ())
    } else {
        fail(state, job, progress, internal).await
    }
}

/// Ends the attempt `failed` with `error` (fenced by its attempt).
pub(super) async fn fail(
    state: &AppState,
    job: &ClaimedJob,
    progress: Value,
    error: Problem,
) -> StoreResult<()> {
    let outcome = Outcome::Failed {
        progress: Some(progress),
        error,
    };
    finish(state, job, outcome).await.map(|_| ())
}

/// Most ends of attempts in one statement: a bound on its size (ends
/// carry their results).
pub(super) const ENDS_MOST: usize = 256;

/// Ends `job`'s attempt with `outcome`, fenced by its attempt, with the
/// ends of this process's other attempts that end meanwhile (see
/// `jobs::group`): whether it took effect, once committed.
pub(super) async fn finish(
    state: &AppState,
    job: &ClaimedJob,
    outcome: Outcome,
) -> StoreResult<bool> {
    let end = End {
        id: job.id.clone(),
        attempt: job.attempt,
        outcome,
        tenant: job.tenant.clone(),
        space_id: job.space_id.clone(),
        method: job.spec.method.as_str().to_string(),
    };
    let store = state.store.clone();
    let writer = move || Writer {
        most: ENDS_MOST,
        write: Arc::new(move |ends| {
            let store = store.clone();
            Box::pin(async move { store.finish_many(ends).await })
        }),
    };
    state.running.ends.write(end, writer).await
}

/// Stores M the first time a job built it, so a restart does not rebuild it.
pub(super) async fn persist_projection(state: &AppState, loaded: &LoadedSpace) {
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
