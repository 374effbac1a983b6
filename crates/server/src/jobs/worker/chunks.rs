//! A batch job in chunks: each chunk's entries computed, then written with
//! the job's progress, so a crash loses at most one chunk.

use super::*;

/// A batch job's chunks aim at this much computation each: a crash loses
/// at most about this much work.
pub(super) const CHUNK_TIME: Duration = Duration::from_secs(1);
/// Entries of the first chunk, which measures the time an entry takes.
pub(super) const FIRST_CHUNK: usize = 8;
/// Most entries in one chunk.
pub(super) const CHUNK_MAX: usize = 1024;

/// The length of the next chunk, from the time an entry took so far.
pub(super) fn chunk_len(per_entry: Option<Duration>) -> usize {
    match per_entry {
        None => FIRST_CHUNK,
        Some(t) => {
            let n = CHUNK_TIME.as_secs_f64() / t.as_secs_f64().max(1e-9);
            (n as usize).clamp(1, CHUNK_MAX)
        }
    }
}

/// How a batch attempt ended.
pub(super) enum BatchEnd {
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
pub(super) async fn run_batch(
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
