//! The bounded pool that request-time CPU work runs on, off the async
//! runtime: decoding bodies, registering spaces, synthesis, encoding.
//!
//! Two bounds keep one client from taking the service down:
//! - at most `slots` computations run at once (default: the cores), the rest
//!   wait in a queue of at most `queue`; beyond it the answer is 503
//!   `compute_busy` with `Retry-After`, never a runtime thread held hostage;
//! - at most `bytes` of estimated working memory are in flight across all
//!   computations; a computation that would not fit waits for memory as it
//!   waits for a slot, and one larger than the whole budget is refused 413.
//!
//! A computation whose request is dropped (the client closed the socket,
//! `--request-timeout` fired) has its [`Control`] canceled, so work that
//! polls it (registration's quality and M) stops at its next poll.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use morphspace_core::Control;
use tokio::sync::Semaphore;

use crate::error::{ApiError, ApiResult, ErrorCode};

/// Work below this many scalar operations runs inline: a thread hand-off
/// would cost more than the work.
pub(crate) const INLINE_MAX: usize = 1 << 16;
/// The memory semaphore counts in units of this many bytes, so that a
/// budget of many GiB fits its `u32` permits.
const BYTE_UNIT: usize = 1 << 16;

/// What a computation is expected to need.
#[derive(Debug, Clone, Copy, Default)]
pub struct Cost {
    /// Scalar operations (decides inline or pool).
    pub ops: usize,
    /// Peak working memory in bytes, beyond the request body itself.
    pub bytes: usize,
}

impl Cost {
    /// A cost of `ops` operations over `bytes` of working memory.
    pub fn new(ops: usize, bytes: usize) -> Cost {
        Cost { ops, bytes }
    }
}

/// The pool's bounds and state; a clone is a handle to the same pool.
#[derive(Clone)]
pub struct ComputePool {
    slots: Arc<Semaphore>,
    slot_count: usize,
    memory: Arc<Semaphore>,
    memory_units: usize,
    waiting: Arc<AtomicUsize>,
    queue: usize,
}

/// Cancels a computation's control when its request goes away before the
/// result was taken.
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Counts a waiter while it waits.
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::Relaxed);
    }
}

impl ComputePool {
    /// A pool running `slots` computations at once with `queue` waiting,
    /// within `bytes` of working memory.
    pub fn new(slots: usize, queue: usize, bytes: usize) -> ComputePool {
        let memory_units = (bytes / BYTE_UNIT).clamp(1, u32::MAX as usize >> 3);
        ComputePool {
            slots: Arc::new(Semaphore::new(slots.max(1))),
            slot_count: slots.max(1),
            memory: Arc::new(Semaphore::new(memory_units)),
            memory_units,
            waiting: Arc::new(AtomicUsize::new(0)),
            queue,
        }
    }

    /// Computations running now.
    pub fn running(&self) -> usize {
        self.slot_count - self.slots.available_permits()
    }

    /// Runs `f` off the runtime within the pool's bounds and returns its
    /// value. `f` gets a [`Control`] that is canceled if this future is
    /// dropped; work that polls it stops early.
    pub async fn run<T: Send + 'static>(
        &self,
        cost: Cost,
        f: impl FnOnce(&Control) -> T + Send + 'static,
    ) -> ApiResult<T> {
        let flag = Arc::new(AtomicBool::new(false));
        let control = Control::with_flag(flag.clone());
        if cost.ops <= INLINE_MAX && cost.bytes <= BYTE_UNIT {
            return Ok(f(&control));
        }
        let units = cost.bytes.div_ceil(BYTE_UNIT).max(1);
        if units > self.memory_units {
            return Err(ApiError::new(ErrorCode::TooMuchMemory, format!(
                    "this request needs about {} MiB of working memory, more than the {} MiB this service gives all requests at once (--max-inflight-bytes)",
                    cost.bytes >> 20,
                    (self.memory_units * BYTE_UNIT) >> 20
                ),
            ));
        }
        let (slot, memory) = {
            if self.waiting.fetch_add(1, Ordering::Relaxed) >= self.queue {
                self.waiting.fetch_sub(1, Ordering::Relaxed);
                return Err(busy());
            }
            let _waiting = Waiting(&self.waiting);
            // Memory first: a large request waits without holding a slot
            // that small ones could use.
            let memory = self
                .memory
                .clone()
                .acquire_many_owned(units as u32)
                .await
                .map_err(|_| busy())?;
            let slot = self
                .slots
                .clone()
                .acquire_owned()
                .await
                .map_err(|_| busy())?;
            (slot, memory)
        };
        let _cancel = CancelOnDrop(flag);
        let task = tokio::task::spawn_blocking(move || {
            let out = f(&control);
            drop((slot, memory));
            out
        });
        task.await
            .map_err(|e| ApiError::Internal(format!("computation panicked: {e}")))
    }
}

fn busy() -> ApiError {
    ApiError::new(
        ErrorCode::ComputeBusy,
        "the service is running as many computations as it queues; retry shortly",
    )
    .retry_after(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn over_the_queue_is_busy_and_a_dropped_request_cancels() {
        let pool = Arc::new(ComputePool::new(1, 1, 1 << 30));
        let heavy = Cost::new(1 << 20, 0);
        let spin = |ctl: &Control| {
            while !ctl.is_canceled() {
                std::thread::sleep(Duration::from_millis(1));
            }
            true
        };
        let (p1, p2) = (pool.clone(), pool.clone());
        let a = tokio::spawn(async move { p1.run(heavy, spin).await });
        tokio::time::sleep(Duration::from_millis(50)).await;
        let b = tokio::spawn(async move { p2.run(heavy, spin).await });
        tokio::time::sleep(Duration::from_millis(50)).await;
        assert_eq!(pool.running(), 1);
        // One running, one queued: a third is refused at once.
        let c = pool.run(heavy, |_| false).await;
        assert!(matches!(
            c,
            Err(ApiError::Client {
                code: ErrorCode::ComputeBusy,
                ..
            })
        ));
        // Dropping the running request cancels its control, so its slot
        // frees and the queued one runs; dropping that one frees the pool.
        a.abort();
        tokio::time::sleep(Duration::from_millis(100)).await;
        assert_eq!(pool.running(), 1, "the queued computation took the slot");
        b.abort();
        tokio::time::sleep(Duration::from_millis(100)).await;
        assert_eq!(pool.running(), 0);
        assert!(pool.run(heavy, |_| true).await.unwrap());
    }

    #[tokio::test]
    async fn more_memory_than_the_budget_is_413() {
        let pool = ComputePool::new(2, 2, 1 << 20);
        let r = pool.run(Cost::new(1 << 20, 8 << 20), |_| ()).await;
        assert!(
            matches!(r, Err(ApiError::Client { code, .. }) if code == ErrorCode::TooMuchMemory)
        );
        assert!(pool
            .run(Cost::new(1 << 20, 512 << 10), |_| ())
            .await
            .is_ok());
    }
}
