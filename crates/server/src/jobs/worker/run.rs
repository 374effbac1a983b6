//! Running one claimed job: its target and space, the core in the compute
//! pool (inline when short), under a lease kept alive, supervised.

use super::*;

/// Runs `job` on the claimer's own task when it is smaller than a hand-off
/// to a worker thread: a direct linear method (no iterations, no morphs
/// beyond the cached precomputation) on a cached space of at most
/// `INLINE_MAX` scalar operations, the compute pool's rule for request-time
/// work. Its outcome is written by a task of its own. Hands back a job
/// that is not so small.
pub(super) fn run_inline(
    state: &Arc<AppState>,
    job: ClaimedJob,
    pace: &Pace,
    jobs: &mut JoinSet<()>,
) -> Option<ClaimedJob> {
    if job.spec.method.is_iterative() || job.batch.is_some() || state.config.fault_panic_jobs {
        return Some(job);
    }
    let Some(target) = job.target.as_deref() else {
        return Some(job);
    };
    let Some(loaded) = state.spaces.cached(&job.space_id, &job.tenant) else {
        return Some(job);
    };
    let (n, d) = (loaded.space.base_count(), loaded.space.shape().len());
    if n.saturating_mul(n).saturating_mul(d) > INLINE_MAX {
        return Some(job);
    }
    state.metrics.target("claim");
    let started = Instant::now();
    let computed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // As every path reads a target (`Space::target_levels`).
        let levels = loaded.space.target_levels(job.spec.method, target);
        loaded.space.analyze_with_levels(
            target,
            levels.as_ref(),
            job.spec.method,
            &job.spec.options,
            &Control::default(),
        )
    }))
    .map_err(|_| "the analysis panicked".to_string());
    let took = started.elapsed();
    pace.record(took);
    let state = state.clone();
    jobs.spawn(async move {
        let ran = Ran {
            computed,
            last: Progress::default(),
            lost: false,
            took,
        };
        let written = conclude(&state, &job, &loaded, ran).await;
        recorded(&state, job.id, written);
    });
    None
}

/// Logs an outcome that could not be written (the lease lapses and the job
/// runs again) and tells every replica the job changed.
pub(super) fn recorded(state: &AppState, id: String, written: StoreResult<()>) {
    if let Err(e) = written {
        tracing::warn!(job = %id, error = %e, "could not record the job's outcome; it will be retried");
    }
    state.store.publish(Signal::Changed(id));
}

/// What an attempt's computation ended with (`Err`: it panicked), its last
/// progress, whether its lease was lost meanwhile, and how long it took.
pub(super) struct Ran {
    pub(super) computed: Result<Result<Analysis, CoreError>, String>,
    pub(super) last: Progress,
    pub(super) lost: bool,
    pub(super) took: Duration,
}

pub(super) async fn run_and_log(
    state: Arc<AppState>,
    job: ClaimedJob,
    slot: OwnedSemaphorePermit,
    pace: Arc<Pace>,
) {
    let id = job.id.clone();
    let apart = job.target.is_none();
    let written = run_job(&state, job, slot, &pace).await;
    recorded(&state, id.clone(), written);
    // After the end is committed and told, off the job's path (see
    // `Store::drop_targets`).
    if apart {
        if let Err(e) = state.store.drop_targets(Some(&id)).await {
            tracing::warn!(job = %id, error = %e, "could not drop an ended job's target; the next start sweeps it");
        }
    }
}

/// The job's target: the one its claim read, the one handed over by the
/// request that submitted it here, or the one kept in the database.
/// `None` when it is lost (the job is failed then).
pub(super) async fn target_of(
    state: &AppState,
    job: &mut ClaimedJob,
) -> StoreResult<Option<Handed>> {
    let read = |values| Handed {
        values: Arc::new(values),
        levels: None,
        levels_made: false,
    };
    if let Some(t) = job.target.take() {
        state.metrics.target("claim");
        return Ok(Some(read(t)));
    }
    if let Some(t) = state.running.handoff.take(&job.id) {
        state.metrics.target("handoff");
        return Ok(Some(t));
    }
    if let Some(t) = state.store.job_target(&job.id).await? {
        state.metrics.target("database");
        return Ok(Some(read(t)));
    }
    tracing::error!(job = %job.id, "a job's stored target is missing; failing it");
    finish(state, job, Outcome::unreadable()).await?;
    Ok(None)
}

/// The job's space, or `None` when it is gone (the job is failed then).
pub(super) async fn space_of(
    state: &AppState,
    job: &ClaimedJob,
) -> StoreResult<Option<Arc<LoadedSpace>>> {
    match state.spaces.get(&job.space_id, &job.tenant).await {
        Ok(l) => Ok(Some(l)),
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
            finish(state, job, outcome).await?;
            Ok(None)
        }
    }
}

/// The interval of an attempt's lease renewals.
pub(super) fn lease_beat(state: &AppState) -> Interval {
    let every = Duration::from_secs_f64((state.config.lease_seconds / 3.0).max(0.05));
    let mut beat = tokio::time::interval_at(tokio::time::Instant::now() + every, every);
    beat.set_missed_tick_behavior(MissedTickBehavior::Delay);
    beat
}

/// Waits for a computation while renewing its attempt's lease on `beat`
/// and, given a `snapshot`, writing its progress every `PROGRESS_EVERY`. A
/// lost lease (canceled, or reclaimed by another worker after this one
/// stalled) stops the computation through `cancel`: its result would be
/// refused anyway. Returns the outcome and whether the lease was lost.
pub(super) async fn supervise<T>(
    state: &AppState,
    job: &ClaimedJob,
    cancel: &AtomicBool,
    mut handle: JoinHandle<T>,
    beat: &mut Interval,
    snapshot: Option<&Mutex<Progress>>,
) -> (Result<T, JoinError>, bool) {
    let mut ticker = tokio::time::interval(PROGRESS_EVERY);
    ticker.tick().await;
    let mut last_written = Progress::default();
    let mut lost = false;
    loop {
        tokio::select! {
            r = &mut handle => return (r, lost),
            _ = ticker.tick(), if snapshot.is_some() => {
                let p = snapshot.expect("guarded").lock().expect("progress lock").clone();
                if p != last_written {
                    if state.store.set_progress(&job.id, job.attempt, &progress_json(&p)).await.is_ok() {
                        state.store.publish(Signal::Changed(job.id.clone()));
                    }
                    last_written = p;
                }
            }
            _ = beat.tick() => {
                if let Ok(false) = state.store.heartbeat(&job.id, job.attempt, state.config.lease_seconds).await {
                    lost = true;
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        }
    }
}

pub(super) async fn run_job(
    state: &Arc<AppState>,
    mut job: ClaimedJob,
    slot: OwnedSemaphorePermit,
    pace: &Pace,
) -> StoreResult<()> {
    let Some(loaded) = space_of(state, &job).await? else {
        return Ok(());
    };
    let Some(target) = target_of(state, &mut job).await? else {
        return Ok(());
    };
    if job.batch.is_some() {
        return run_batch(state, job, target.values, loaded, slot, pace).await;
    }
    let cancel = Arc::new(AtomicBool::new(false));
    state.running.started(&job.id, cancel.clone());
    let snapshot = Arc::new(Mutex::new(Progress::default()));
    let snap = snapshot.clone();
    let control = Control::with_flag(cancel.clone()).reporting(move |p| {
        snap.lock().expect("progress lock").clone_from(p);
    });
    let space = loaded.space.clone();
    let (method, options) = (job.spec.method, job.spec.options.clone());
    let panic = state.config.fault_panic_jobs;
    let started = Instant::now();
    let computing = Computing::start(state);
    let handle = tokio::task::spawn_blocking(move || {
        if panic {
            panic!("injected fault");
        }
        // Made at submission when handed over; made here when read back,
        // so that either way the job reads the same (`Space::target_levels`).
        let made = if target.levels_made {
            None
        } else {
            space.target_levels(method, &target.values)
        };
        let levels = target.levels.as_deref().or(made.as_ref());
        let analysis =
            space.analyze_with_levels(&target.values, levels, method, &options, &control);
        // The target comes back to be dropped after the end is written:
        // handing megabytes back to the system costs as much as the rest
        // of the job's overhead, and need not delay its end.
        (analysis, target)
    });
    let mut beat = lease_beat(state);
    let (outcome, lost) = supervise(state, &job, &cancel, handle, &mut beat, Some(&snapshot)).await;
    state.running.ended(&job.id);
    // The computation is over: the slot may take the next job while this
    // one's outcome is written.
    drop(computing);
    drop(slot);
    let took = started.elapsed();
    pace.record(took);
    let last = snapshot.lock().expect("progress lock").clone();
    let (computed, target) = match outcome {
        Ok((computed, target)) => (Ok(computed), Some(target)),
        Err(join) => (Err(join.to_string()), None),
    };
    let ran = Ran {
        computed,
        last,
        lost,
        took,
    };
    let written = conclude(state, &job, &loaded, ran).await;
    drop(target);
    written
}

/// An analysis computing, told to the store while it lives
/// (`Store::computing`), on every way out.
pub(super) struct Computing<'a>(pub(super) &'a AppState);

impl<'a> Computing<'a> {
    pub(super) fn start(state: &'a AppState) -> Computing<'a> {
        state.store.computing(true);
        Computing(state)
    }
}

impl Drop for Computing<'_> {
    fn drop(&mut self) {
        self.0.store.computing(false);
    }
}
