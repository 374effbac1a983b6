//! Workers: claim a job, run the core off the async runtime, write the result.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use morphspace_core::{Analysis, Control, CoreError, Progress};
use serde_json::Value;
use tokio::sync::{watch, OwnedSemaphorePermit, Semaphore};
use tokio::task::{JoinError, JoinHandle, JoinSet};
use tokio::time::{Interval, MissedTickBehavior};

use super::batch::{self, Tally};
use super::group::Writer;
use super::handoff::Handed;
use super::view::{progress_json, result_json};
use crate::cache::LoadedSpace;
use crate::compute::INLINE_MAX;
use crate::error::ApiError;
use crate::problem::{core_problem, ErrorCode, Problem};
use crate::state::AppState;
use crate::store::{Chunk, ClaimedJob, End, Outcome, Signal, StoreResult};

/// How often a running job's progress is written (at most).
const PROGRESS_EVERY: Duration = Duration::from_millis(500);
/// How long an idle worker waits for a wake-up before it looks again
/// anyway: jobs whose retry backoff ends, or whose lease expires, signal
/// nothing, and signals are hints that can be lost.
const IDLE_POLL: Duration = Duration::from_secs(1);

/// The lease owner name of this process's workers.
pub fn owner(state: &AppState) -> String {
    format!("{}/workers", state.instance)
}

/// Jobs claimed ahead, per worker, while this process's jobs are short.
const PREFETCH_PER_WORKER: usize = 8;
/// Jobs whose typical computation takes less than this are short.
const SHORT_JOB: Duration = Duration::from_millis(2);

/// The typical computation time of this process's recent jobs: an
/// exponentially weighted mean in microseconds, `u64::MAX` until one ran.
/// A hint (updates may race), used only to size claims.
struct Pace(AtomicU64);

impl Pace {
    fn record(&self, took: Duration) {
        let us = took.as_micros().min(1 << 40) as u64;
        let old = self.0.load(Ordering::Relaxed);
        let new = if old == u64::MAX {
            us
        } else {
            (old * 7 + us) / 8
        };
        self.0.store(new, Ordering::Relaxed);
    }

    fn short(&self) -> bool {
        self.0.load(Ordering::Relaxed) < SHORT_JOB.as_micros() as u64
    }
}

/// Claims jobs while workers are free and runs each on a task of its own,
/// until `stop` turns true; then waits for the jobs still running.
///
/// The workers (`--workers`, the cores by default) are slots: a job holds
/// one while it computes and hands it back before its result is written,
/// so the next job's computation overlaps the last one's commit. One claim
/// takes as many jobs as there are free slots, in one statement: the
/// producer/executor split of River and Oban, where claims cost the
/// database per batch, not per job.
///
/// While jobs are short (under `SHORT_JOB` of computation, typically),
/// claiming one batch per free slot would cost more than the jobs: then a
/// claim also takes `PREFETCH_PER_WORKER` jobs per worker ahead, held here
/// until a slot frees. Those jobs are leased (`started_at` is their claim)
/// and wait behind a few milliseconds of work. With long jobs nothing is
/// taken ahead, so no replica hoards work that an idle one could start. A
/// job that waited here for a third of its lease is renewed before it
/// runs, and dropped if another replica took it over meanwhile; jobs taken
/// ahead at shutdown go back to the queue with the rest (`release`).
pub async fn run(state: Arc<AppState>, mut stop: watch::Receiver<bool>) {
    // Targets of jobs that ended while a process died before it dropped
    // them.
    if let Err(e) = state.store.drop_targets(None).await {
        tracing::warn!(error = %e, "could not sweep the targets of ended jobs");
    }
    let me = owner(&state);
    let workers = state.config.worker_count();
    let lease = state.config.lease_seconds;
    let slots = Arc::new(Semaphore::new(workers));
    // One slot beyond the workers', for jobs whose cost is bounded before
    // they start: while long jobs hold every worker slot, a least-squares
    // job still starts at once instead of waiting up to --max-job-seconds.
    let reserve = Arc::new(Semaphore::new(usize::from(workers > 0)));
    let mut reserve_drained = false;
    let pace = Arc::new(Pace(AtomicU64::new(u64::MAX)));
    let mut ahead: VecDeque<(ClaimedJob, Instant)> = VecDeque::new();
    let mut jobs = JoinSet::new();
    let mut drained = false;
    loop {
        while jobs.try_join_next().is_some() {}
        if *stop.borrow() {
            break;
        }
        let first = tokio::select! {
            biased;
            p = slots.clone().acquire_owned() => p.expect("the slots are never closed"),
            r = reserve.clone().acquire_owned(), if !reserve_drained => {
                let r = r.expect("the reserve is never closed");
                match state.store.claim_short(&me, lease).await {
                    Ok(Some(job)) => {
                        state.store.publish(Signal::Changed(job.id.clone()));
                        jobs.spawn(run_and_log(state.clone(), job, r, pace.clone()));
                    }
                    Ok(None) => reserve_drained = true,
                    Err(e) => {
                        tracing::warn!(error = %e, "could not claim a short job");
                        reserve_drained = true;
                    }
                }
                continue;
            }
            _ = state.running.wake.notified(), if reserve_drained => {
                // The wake was for the slots' claim too.
                reserve_drained = false;
                drained = false;
                continue;
            }
            _ = tokio::time::sleep(IDLE_POLL), if reserve_drained => {
                reserve_drained = false;
                continue;
            }
            changed = stop.changed() => {
                if changed.is_err() {
                    break;
                }
                continue;
            }
        };
        let mut free = vec![first];
        while let Ok(p) = slots.clone().try_acquire_owned() {
            free.push(p);
        }
        if ahead.is_empty() {
            // The queue held fewer jobs than the last claim asked for: a
            // job enqueued since then wakes this loop (a wake-up sent
            // while it claimed is kept), so claiming again before one
            // would find nothing. Here that empty claim ran beside the job
            // just started, a database write on its cores.
            if drained {
                drop(free);
                tokio::select! {
                    _ = state.running.wake.notified() => {}
                    _ = tokio::time::sleep(IDLE_POLL) => {}
                    _ = stop.changed() => {}
                }
                drained = false;
                continue;
            }
            let extra = if pace.short() {
                PREFETCH_PER_WORKER * workers
            } else {
                0
            };
            let asked = free.len() + extra;
            match state.store.claim(&me, lease, asked).await {
                Ok(claimed) => {
                    drained = claimed.len() < asked;
                    ahead.extend(claimed.into_iter().map(|j| (j, Instant::now())));
                }
                Err(e) => {
                    drop(free);
                    tracing::warn!(error = %e, "could not claim a job");
                    tokio::select! {
                        _ = tokio::time::sleep(IDLE_POLL) => {}
                        _ = stop.changed() => {}
                    }
                    continue;
                }
            }
            if ahead.is_empty() {
                continue;
            }
        }
        // Jobs small enough run right here; the others take a free slot
        // each. Slots left over go back as they drop.
        let mut free = free.into_iter();
        while let Some((job, claimed)) = ahead.pop_front() {
            if claimed.elapsed().as_secs_f64() > lease / 3.0
                && !matches!(
                    state.store.heartbeat(&job.id, job.attempt, lease).await,
                    Ok(true)
                )
            {
                continue;
            }
            let Some(job) = run_inline(&state, job, &pace, &mut jobs) else {
                continue;
            };
            match free.next() {
                Some(slot) => {
                    state.store.publish(Signal::Changed(job.id.clone()));
                    jobs.spawn(run_and_log(state.clone(), job, slot, pace.clone()));
                }
                None => {
                    ahead.push_front((job, claimed));
                    break;
                }
            }
        }
    }
    while jobs.join_next().await.is_some() {}
}

/// Runs `job` on the claimer's own task when it is smaller than a hand-off
/// to a worker thread: a direct linear method (no iterations, no morphs
/// beyond the cached precomputation) on a cached space of at most
/// `INLINE_MAX` scalar operations, the compute pool's rule for request-time
/// work. Its outcome is written by a task of its own. Hands back a job
/// that is not so small.
fn run_inline(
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
fn recorded(state: &AppState, id: String, written: StoreResult<()>) {
    if let Err(e) = written {
        tracing::warn!(job = %id, error = %e, "could not record the job's outcome; it will be retried");
    }
    state.store.publish(Signal::Changed(id));
}

/// What an attempt's computation ended with (`Err`: it panicked), its last
/// progress, whether its lease was lost meanwhile, and how long it took.
struct Ran {
    computed: Result<Result<Analysis, CoreError>, String>,
    last: Progress,
    lost: bool,
    took: Duration,
}

async fn run_and_log(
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
async fn target_of(state: &AppState, job: &mut ClaimedJob) -> StoreResult<Option<Handed>> {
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
async fn space_of(state: &AppState, job: &ClaimedJob) -> StoreResult<Option<Arc<LoadedSpace>>> {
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
fn lease_beat(state: &AppState) -> Interval {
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
async fn supervise<T>(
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

async fn run_job(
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
        // handing 8 MB back to the system took a millisecond here, as long
        // as the rest of the job's overhead.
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
struct Computing<'a>(&'a AppState);

impl<'a> Computing<'a> {
    fn start(state: &'a AppState) -> Computing<'a> {
        state.store.computing(true);
        Computing(state)
    }
}

impl Drop for Computing<'_> {
    fn drop(&mut self) {
        self.0.store.computing(false);
    }
}

/// A batch job's chunks aim at this much computation each: a crash loses
/// at most about this much work.
const CHUNK_TIME: Duration = Duration::from_secs(1);
/// Entries of the first chunk, which measures the time an entry takes.
const FIRST_CHUNK: usize = 8;
/// Most entries in one chunk.
const CHUNK_MAX: usize = 1024;

/// The length of the next chunk, from the time an entry took so far.
fn chunk_len(per_entry: Option<Duration>) -> usize {
    match per_entry {
        None => FIRST_CHUNK,
        Some(t) => {
            let n = CHUNK_TIME.as_secs_f64() / t.as_secs_f64().max(1e-9);
            (n as usize).clamp(1, CHUNK_MAX)
        }
    }
}

/// How a batch attempt ended.
enum BatchEnd {
    Done,
    Lost,
    Canceled,
    Panicked(String),
}

/// Runs a batch job chunk by chunk: each run of consecutive entries not
/// yet written is computed off the runtime and written with the job's
/// progress in one transaction, fenced by the attempt. An attempt that
/// resumes a job (after a crash, a lost lease or a panic) reads which
/// chunks are written and computes only the rest.
async fn run_batch(
    state: &Arc<AppState>,
    mut job: ClaimedJob,
    values: Arc<Vec<f64>>,
    loaded: Arc<LoadedSpace>,
    slot: OwnedSemaphorePermit,
    pace: &Pace,
) -> StoreResult<()> {
    let batch = job.batch.take().expect("a batch job");
    let total = batch.total;
    let mut written = vec![false; total];
    for (start, count) in state.store.chunk_spans(&job.id).await? {
        for w in written.iter_mut().skip(start).take(count) {
            *w = true;
        }
    }
    let mut done = written.iter().filter(|w| **w).count();
    let invalid = Arc::new(batch.invalid);
    let cancel = Arc::new(AtomicBool::new(false));
    state.running.started(&job.id, cancel.clone());
    let panic = state.config.fault_panic_jobs;
    let started = Instant::now();
    let mut beat = lease_beat(state);
    let mut tally = Tally::default();
    let mut per_entry = None;
    let mut i = 0;
    let end = loop {
        while i < total && written[i] {
            i += 1;
        }
        if i == total {
            break BatchEnd::Done;
        }
        let len = chunk_len(per_entry);
        let stop = (i..total)
            .take(len)
            .take_while(|&k| !written[k])
            .last()
            .map_or(i + 1, |k| k + 1);
        let (space, values, invalid) = (loaded.space.clone(), values.clone(), invalid.clone());
        let (method, options) = (job.spec.method, job.spec.options.clone());
        let control = Control::with_flag(cancel.clone());
        let t = Instant::now();
        let computing = Computing::start(state);
        let handle = tokio::task::spawn_blocking(move || {
            if panic {
                panic!("injected fault");
            }
            batch::entries(
                &space,
                &values,
                &invalid,
                i..stop,
                method,
                &options,
                &control,
            )
        });
        let (computed, lost) = supervise(state, &job, &cancel, handle, &mut beat, None).await;
        drop(computing);
        match computed {
            Err(join) => break BatchEnd::Panicked(join.to_string()),
            Ok(Err(_)) if lost => break BatchEnd::Lost,
            Ok(Err(_)) => break BatchEnd::Canceled,
            Ok(Ok((entries, took))) => {
                per_entry = Some(t.elapsed() / (stop - i) as u32);
                tally.add(took);
                done += entries.len();
                let chunk = Chunk {
                    start: i,
                    count: entries.len(),
                    entries: entries.into_json(),
                };
                let progress = batch::progress_json(done, total, tally);
                if !state
                    .store
                    .write_chunk(&job.id, job.attempt, &chunk, &progress)
                    .await?
                {
                    break BatchEnd::Lost;
                }
                state.store.publish(Signal::Changed(job.id.clone()));
                i = stop;
            }
        }
    };
    state.running.ended(&job.id);
    drop(slot);
    let took = started.elapsed();
    pace.record(took);
    let progress = batch::progress_json(done, total, tally);
    match end {
        BatchEnd::Done => {
            let ran = (tally.morph, took);
            succeed(state, &job, &loaded, ran, progress, Value::Null).await?
        }
        BatchEnd::Lost => {}
        BatchEnd::Canceled => {
            state
                .store
                .set_canceled_progress(&job.id, &progress)
                .await?
        }
        BatchEnd::Panicked(error) => panicked(state, &job, progress, &error).await?,
    }
    Ok(())
}

/// Ends a succeeded attempt, fenced by its attempt: its metrics (`ran`: its
/// morph evaluations and time), its end, and the space's projection matrix
/// if the attempt built it.
async fn succeed(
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
async fn conclude(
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
async fn panicked(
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
    finish(state, job, outcome).await.map(|_| ())
}

/// Most ends of attempts in one statement: a bound on its size (ends
/// carry their results).
const ENDS_MOST: usize = 256;

/// Ends `job`'s attempt with `outcome`, fenced by its attempt, with the
/// ends of this process's other attempts that end meanwhile (see
/// `jobs::group`): whether it took effect, once committed.
async fn finish(state: &AppState, job: &ClaimedJob, outcome: Outcome) -> StoreResult<bool> {
    let end = End {
        id: job.id.clone(),
        attempt: job.attempt,
        outcome,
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
