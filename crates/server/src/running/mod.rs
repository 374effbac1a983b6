//! What the requests and the workers of one process share about the jobs
//! it runs: their cancel flags, the wake-up of idle workers, big targets
//! handed from the submitting request to this process's worker
//! (`handoff`), and the group writes of submissions and ends (`group`).
//! Below both `state` and `jobs`, so that neither reaches into the other.

pub mod group;
pub mod handoff;

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use tokio::sync::Notify;

use crate::store::{End, JobRecord, NewJob, StoreResult};

/// The jobs running in this process, and the wake-up of idle workers.
#[derive(Default)]
pub struct Running {
    /// Wakes the claimer, idle for want of jobs, when a job is enqueued.
    pub wake: Notify,
    /// Cancel flags of running jobs, by job id.
    flags: Mutex<HashMap<String, Arc<AtomicBool>>>,
    /// Big targets of jobs submitted here, for the worker that runs them.
    pub handoff: handoff::Handoff,
    /// Ends of attempts, written in groups.
    pub ends: group::Group<End, bool>,
    /// Submissions of small jobs, written in groups (`submit::enqueue`).
    pub inserts: group::Group<NewJob, StoreResult<Option<JobRecord>>>,
}

impl Running {
    /// Registers a running job's cancel flag.
    pub fn started(&self, job_id: &str, flag: Arc<AtomicBool>) {
        self.flags
            .lock()
            .expect("running lock")
            .insert(job_id.to_string(), flag);
    }

    /// Forgets a job that ended.
    pub fn ended(&self, job_id: &str) {
        self.flags.lock().expect("running lock").remove(job_id);
    }

    /// Flags a running job to stop.
    pub fn signal_cancel(&self, job_id: &str) {
        if let Some(f) = self.flags.lock().expect("running lock").get(job_id) {
            f.store(true, Ordering::Relaxed);
        }
    }
}
