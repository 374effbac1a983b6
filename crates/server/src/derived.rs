//! Views derived from a whole space (`/properties`, `/modes`): computed
//! once however many ask, in a share of the compute pool, and stopped when
//! nobody asks any more.
//!
//! - **Single flight.** One computation per space and view: a request that
//!   finds one in flight waits for it instead of starting another.
//! - **A share of the pool.** At most half of the pool's threads (at least
//!   one) compute derived views at once, so a burst of them leaves the rest
//!   to every other request; each is admitted by its memory estimate like
//!   any computation.
//! - **A bounded wait.** A request waits `--derived-wait` seconds; if the
//!   view is not ready by then it answers 202 with `Location` (the same
//!   URL) and `Retry-After`, and the computation goes on. Asking again
//!   joins it.
//! - **Stopped when nobody asks.** A computation that no request has
//!   waited on or asked for in `--derived-linger` seconds is canceled at
//!   its next poll (the property checks poll before every morph), and one
//!   running longer than `--max-job-seconds` is canceled too.
//!
//! A finished view is not kept here: the space keeps the report or the
//! modes it computed, so the next request only encodes them. A failure is
//! kept for the linger time, so that pollers see it instead of starting the
//! same failing computation again.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use morphspace_core::Control;
use tokio::sync::{watch, Semaphore};

use crate::codec::encoded::Encoded;
use crate::compute::{ComputePool, Cost};
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::metrics::Metrics;

/// What a request gets: the view, or word that it is still being computed.
pub enum Answer {
    Ready(Arc<ApiResult<Encoded>>),
    Computing,
}

type Key = (String, &'static str);

/// One computation in flight, or a failure kept for a while.
struct Flight {
    done: watch::Sender<Option<Arc<ApiResult<Encoded>>>>,
    /// Requests waiting on it now.
    waiters: AtomicUsize,
    /// When a request last asked for it or stopped waiting.
    asked: Mutex<Instant>,
    cancel: Arc<AtomicBool>,
}

impl Flight {
    fn touch(&self) {
        *self.asked.lock().expect("flight lock") = Instant::now();
    }

    fn idle_for(&self) -> Duration {
        self.asked.lock().expect("flight lock").elapsed()
    }
}

/// Counts a request as waiting while it waits.
struct Waiter(Arc<Flight>);

impl Drop for Waiter {
    fn drop(&mut self) {
        self.0.touch();
        self.0.waiters.fetch_sub(1, Ordering::SeqCst);
    }
}

/// The derived views in flight, and their share of the pool.
pub struct Derived {
    flights: Arc<Mutex<HashMap<Key, Arc<Flight>>>>,
    share: Arc<Semaphore>,
    wait: Duration,
    linger: Duration,
    longest: Duration,
    metrics: Metrics,
}

impl Derived {
    /// Views in flight on `threads` pool threads, requests waiting `wait`,
    /// computations going on `linger` with nobody asking and `longest` at most.
    pub fn new(
        threads: usize,
        wait: Duration,
        linger: Duration,
        longest: Duration,
        metrics: Metrics,
    ) -> Derived {
        Derived {
            flights: Default::default(),
            share: Arc::new(Semaphore::new((threads / 2).max(1))),
            wait,
            linger,
            longest,
            metrics,
        }
    }

    /// The view `view` of space `space`: joins its computation in flight or
    /// starts `f` (in `pool`, at `cost`), and waits for it up to the wait.
    pub async fn get<F>(
        &self,
        pool: &ComputePool,
        space: &str,
        view: &'static str,
        cost: Cost,
        f: F,
    ) -> Answer
    where
        F: FnOnce(&Control) -> ApiResult<Encoded> + Send + 'static,
    {
        let key = (space.to_string(), view);
        let flight = {
            let mut flights = self.flights.lock().expect("flights lock");
            match flights.get(&key) {
                Some(f) => f.clone(),
                None => {
                    let flight = Arc::new(Flight {
                        done: watch::channel(None).0,
                        waiters: AtomicUsize::new(0),
                        asked: Mutex::new(Instant::now()),
                        cancel: Arc::new(AtomicBool::new(false)),
                    });
                    flights.insert(key.clone(), flight.clone());
                    self.start(pool, key, flight.clone(), cost, f);
                    flight
                }
            }
        };
        flight.touch();
        flight.waiters.fetch_add(1, Ordering::SeqCst);
        let waiter = Waiter(flight);
        let mut done = waiter.0.done.subscribe();
        let ready = tokio::time::timeout(self.wait, done.wait_for(Option::is_some)).await;
        match ready {
            Ok(Ok(r)) => Answer::Ready(r.clone().expect("waited for Some")),
            _ => Answer::Computing,
        }
    }

    /// Starts the computation and the watchdog that cancels it.
    fn start<F>(&self, pool: &ComputePool, key: Key, flight: Arc<Flight>, cost: Cost, f: F)
    where
        F: FnOnce(&Control) -> ApiResult<Encoded> + Send + 'static,
    {
        let view = key.1;
        self.metrics.derived(view, "started");
        let (pool, share, flights) = (pool.clone(), self.share.clone(), self.flights.clone());
        let metrics = self.metrics.clone();
        let control = Control::with_flag(flight.cancel.clone());
        let computing = flight.clone();
        let task = tokio::spawn(async move {
            let out = match share.acquire_owned().await {
                Ok(permit) => pool
                    .run(cost, move |_| {
                        let out = f(&control);
                        // The share is held while the work runs, also when
                        // its request has gone.
                        drop(permit);
                        out
                    })
                    .await
                    .and_then(|r| r),
                Err(_) => Err(ApiError::Internal("the derived views' share closed".into())),
            };
            let failed = out.is_err();
            computing.done.send_replace(Some(Arc::new(out)));
            metrics.derived(view, if failed { "failed" } else { "computed" });
            if !failed {
                forget(&flights, &key, &computing);
            }
        });
        // The watchdog: cancels what nobody asks for or what runs too long,
        // and forgets a kept failure after the linger time.
        let (flights, metrics) = (self.flights.clone(), self.metrics.clone());
        let (linger, longest) = (self.linger, self.longest);
        tokio::spawn(async move {
            let started = Instant::now();
            let abort = task.abort_handle();
            loop {
                tokio::time::sleep(Duration::from_millis(100).min(linger)).await;
                let finished = flight.done.borrow().is_some();
                let unwanted =
                    flight.waiters.load(Ordering::SeqCst) == 0 && flight.idle_for() >= linger;
                if finished {
                    if unwanted {
                        break;
                    }
                    continue;
                }
                if unwanted || started.elapsed() >= longest {
                    // A computation waiting for its share stops at once; one
                    // running stops at its next poll.
                    flight.cancel.store(true, Ordering::SeqCst);
                    abort.abort();
                    metrics.derived(view, "canceled");
                    if unwanted {
                        break;
                    }
                    let why = ApiError::new(
                        ErrorCode::ComputationTooLong,
                        format!(
                            "computing the {view} of this space took longer than {} s (--max-job-seconds); it was stopped",
                            longest.as_secs_f64()
                        ),
                    );
                    flight.done.send_replace(Some(Arc::new(Err(why))));
                }
            }
            let mut fl = flights.lock().expect("flights lock");
            fl.retain(|_, f| !Arc::ptr_eq(f, &flight));
        });
    }

    /// Views in flight now (for tests and metrics).
    pub fn in_flight(&self) -> usize {
        self.flights.lock().expect("flights lock").len()
    }
}

fn forget(flights: &Mutex<HashMap<Key, Arc<Flight>>>, key: &Key, flight: &Arc<Flight>) {
    let mut fl = flights.lock().expect("flights lock");
    if fl.get(key).is_some_and(|f| Arc::ptr_eq(f, flight)) {
        fl.remove(key);
    }
}
