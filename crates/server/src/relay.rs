//! Acts on the store's signals in this process: wakes an idle worker for a
//! new job, stops a job canceled on any replica, and drops a space deleted
//! on any replica from the cache. After signals may have been missed it
//! looks at the database instead. (Event streams subscribe on their own.)

use std::sync::Arc;

use crate::state::AppState;
use crate::store::signals::Receiver;
use crate::store::Signal;

/// Follows `signals` until the store closes.
pub async fn follow(state: Arc<AppState>, mut signals: Receiver) {
    while let Some(signal) = signals.recv().await {
        match signal {
            // The one claimer (`jobs::worker::run`); a wake-up sent while
            // it claims is kept for its next wait.
            Signal::Enqueued => state.running.wake.notify_one(),
            Signal::Resync => {
                state.running.wake.notify_one();
                state.spaces.recheck().await;
            }
            Signal::Canceled(job) => state.running.signal_cancel(&job),
            Signal::SpaceDeleted(space) => state.spaces.forget(&space),
            Signal::Changed(_) => {}
        }
    }
}
