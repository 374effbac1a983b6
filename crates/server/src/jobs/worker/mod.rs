//! Workers: claim a job, run the core off the async runtime, write the result.
//! This file is the claimer (prefetch, pacing, the run loop); `run` runs one
//! job, `chunks` a batch, `outcome` writes the end.

mod chunks;
mod outcome;
mod run;

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use morphspace_core::{Analysis, Control, CoreError, Progress};
use serde_json::Value;
use tokio::sync::{watch, OwnedSemaphorePermit, Semaphore};
use tokio::task::{JoinError, JoinHandle, JoinSet};
use tokio::time::{Interval, MissedTickBehavior};

use crate::cache::LoadedSpace;
use crate::compute::INLINE_MAX;
use crate::error::ApiError;
use crate::jobs::batch::{self, Tally};
use crate::jobs::view::{progress_json, result_json};
use crate::problem::{core_problem, ErrorCode, Problem};
use crate::running::group::Writer;
use crate::running::handoff::Handed;
use crate::state::AppState;
use crate::store::{Chunk, ClaimedJob, End, Outcome, Signal, StoreResult};
use chunks::*;
use outcome::*;
use run::*;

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
