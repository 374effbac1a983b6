//! Cooperative cancellation and progress for long computations.
//!
//! Core never spawns threads or sleeps; it polls a [`Control`] between
//! evaluations so that a job runner can stop it and watch it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::error::{CoreError, Result};

/// A snapshot of a running computation.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// The phase running: the method's name, or `refine`.
    pub phase: &'static str,
    /// Morph evaluations so far (all phases).
    pub morph_evaluations: u64,
    /// Distance evaluations so far (all phases).
    pub distance_evaluations: u64,
    /// The smallest distance to the target found so far (infinite before the first).
    pub best_distance: f64,
    /// Weights of the best object so far (empty before the first).
    pub best_weights: Vec<f64>,
    /// The step the phase is in: axis, cycle, sweep or annealing step.
    pub step: u64,
    /// Annealing's current temperature (NaN for other methods).
    pub temperature: f64,
}

impl Default for Progress {
    fn default() -> Self {
        Progress {
            phase: "",
            morph_evaluations: 0,
            distance_evaluations: 0,
            best_distance: f64::INFINITY,
            best_weights: Vec::new(),
            step: 0,
            temperature: f64::NAN,
        }
    }
}

type Reporter = dyn Fn(&Progress) + Send + Sync;

/// A cancel flag plus an optional progress callback, polled between evaluations.
#[derive(Clone, Default)]
pub struct Control {
    cancel: Arc<AtomicBool>,
    reporter: Option<Arc<Reporter>>,
}

impl std::fmt::Debug for Control {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Control")
            .field("canceled", &self.is_canceled())
            .field("reporter", &self.reporter.is_some())
            .finish()
    }
}

impl Control {
    /// A control that never cancels and reports nowhere.
    pub fn none() -> Self {
        Control::default()
    }

    /// A control sharing the given cancel flag.
    pub fn with_flag(cancel: Arc<AtomicBool>) -> Self {
        Control {
            cancel,
            reporter: None,
        }
    }

    /// Adds a progress callback. It is called often (every evaluation), so it
    /// should only store the snapshot; throttling is the caller's business.
    pub fn reporting(mut self, f: impl Fn(&Progress) + Send + Sync + 'static) -> Self {
        self.reporter = Some(Arc::new(f));
        self
    }

    /// Asks the computation to stop at its next poll.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether cancellation was asked for.
    pub fn is_canceled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Reports progress and returns `Canceled` if the caller asked to stop.
    pub fn poll(&self, progress: &Progress) -> Result<()> {
        if let Some(r) = &self.reporter {
            r(progress);
        }
        if self.is_canceled() {
            Err(CoreError::Canceled)
        } else {
            Ok(())
        }
    }
}
