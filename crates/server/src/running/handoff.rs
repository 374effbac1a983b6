//! Targets handed from the request that submitted a job to the worker of
//! this process that runs it, so that a big target is read from memory, not
//! from the database, on the job's critical path.
//!
//! The database keeps every target (a 202 means committed), and a worker
//! that finds none here (another replica took the job, it waited past
//! `KEEP`, or the process restarted) reads it from there. What is here is
//! the same target, under the job's fresh id, so either way the job runs on
//! the same values.

use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use morphspace_core::levels::TargetLevels;

/// Bytes of targets kept at most; beyond, the oldest go first. Queued
/// targets past this are read back from the database.
pub const HANDOFF_BYTES: usize = 512 << 20;

/// How long a target is kept for a job not claimed here: a job enqueued
/// behind many others, or taken by another replica.
pub const KEEP: Duration = Duration::from_secs(60);

/// A target handed over: its values, and its 16-bit levels where the
/// submission made them (a least-squares job over a space of PNGs reads
/// those, see `morphspace_core::levels`).
#[derive(Debug, Clone)]
pub struct Handed {
    pub values: Arc<Vec<f64>>,
    pub levels: Option<Arc<TargetLevels>>,
    /// Whether `levels` is what `Space::target_levels` gave (at
    /// submission), so that the worker does not look again; `false` for a
    /// target read back, whose levels the worker makes.
    pub levels_made: bool,
}

impl Handed {
    fn bytes(&self) -> usize {
        self.values.len() * 8 + self.levels.as_ref().map_or(0, |l| l.bytes())
    }
}

/// The targets, by job id, oldest first.
#[derive(Default)]
pub struct Handoff {
    inner: Mutex<Kept>,
}

#[derive(Default)]
struct Kept {
    by_id: HashMap<String, Handed>,
    order: VecDeque<(Instant, String)>,
    bytes: usize,
}

impl Kept {
    fn forget(&mut self, id: &str) -> Option<Handed> {
        let t = self.by_id.remove(id)?;
        self.bytes -= t.bytes();
        Some(t)
    }

    /// Drops the oldest targets while over `cap` bytes or older than `KEEP`.
    fn trim(&mut self, cap: usize, now: Instant) {
        while let Some((at, id)) = self.order.front() {
            let expired = now.duration_since(*at) > KEEP;
            if !(expired || self.bytes > cap) {
                break;
            }
            let id = id.clone();
            self.order.pop_front();
            self.forget(&id);
        }
        // Ids taken already leave their places in `order` behind.
        if self.order.len() > 2 * self.by_id.len() + 64 {
            let by_id = &self.by_id;
            self.order.retain(|(_, id)| by_id.contains_key(id));
        }
    }
}

impl Handoff {
    /// Keeps `target` for job `id`, within `HANDOFF_BYTES`.
    pub fn put(&self, id: &str, target: Handed) {
        self.put_within(id, target, HANDOFF_BYTES);
    }

    fn put_within(&self, id: &str, target: Handed, cap: usize) {
        let bytes = target.bytes();
        if bytes > cap {
            return;
        }
        let mut k = self.inner.lock().expect("handoff lock");
        let now = Instant::now();
        k.forget(id);
        k.bytes += bytes;
        k.by_id.insert(id.to_string(), target);
        k.order.push_back((now, id.to_string()));
        k.trim(cap, now);
    }

    /// The target kept for job `id`, taken out (`None`: read it from the
    /// database).
    pub fn take(&self, id: &str) -> Option<Handed> {
        let mut k = self.inner.lock().expect("handoff lock");
        let t = k.forget(id);
        k.trim(HANDOFF_BYTES, Instant::now());
        t
    }

    /// Bytes kept now.
    pub fn bytes(&self) -> usize {
        self.inner.lock().expect("handoff lock").bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn target(len: usize, x: f64) -> Handed {
        Handed {
            values: Arc::new(vec![x; len]),
            levels: None,
            levels_made: true,
        }
    }

    #[test]
    fn a_target_is_taken_once_and_the_oldest_go_past_the_cap() {
        let h = Handoff::default();
        let cap = 3 * 800;
        for (i, id) in ["a", "b", "c", "d"].iter().enumerate() {
            h.put_within(id, target(100, i as f64), cap);
        }
        // Four of 800 bytes under a cap of 2400: `a` went first.
        assert_eq!(h.bytes(), cap);
        assert!(h.take("a").is_none());
        assert_eq!(h.take("c").unwrap().values[0], 2.0);
        assert!(h.take("c").is_none());
        assert_eq!(h.bytes(), 1600);
        // One larger than the cap is not kept at all.
        h.put_within("e", target(400, 9.0), cap);
        assert!(h.take("e").is_none());
        assert_eq!(h.take("b").unwrap().values[0], 1.0);
        assert_eq!(h.take("d").unwrap().values[0], 3.0);
        assert_eq!(h.bytes(), 0);
        // Levels count with their values.
        let values = vec![0.0, 1.0, 0.5 + 0.5 / 65535.0];
        let levels = TargetLevels::of(&values).map(Arc::new);
        assert!(levels.is_some());
        let values = Arc::new(values);
        let levels_made = true;
        let f = Handed {
            values,
            levels,
            levels_made,
        };
        h.put_within("f", f, cap);
        assert_eq!(h.bytes(), 3 * 8 + 3 * 2);
        assert!(h.take("f").unwrap().levels.is_some());
    }

    #[test]
    fn taken_ids_do_not_pile_up_in_the_order() {
        let h = Handoff::default();
        for i in 0..10_000 {
            let id = i.to_string();
            h.put(&id, target(1, 0.0));
            h.take(&id);
        }
        let k = h.inner.lock().unwrap();
        assert!(k.order.len() <= 64 + 2, "{}", k.order.len());
        assert_eq!(k.bytes, 0);
    }
}
