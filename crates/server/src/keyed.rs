//! A keyed GCRA limiter (governor's) that answers in whole seconds to
//! wait: the one mechanism behind the per-tenant rate limit (`limits`) and
//! the limit on failed authentications per client IP (`auth`).

use governor::clock::{Clock, DefaultClock};
use governor::{DefaultKeyedRateLimiter, Quota, RateLimiter};

/// A keyed GCRA limiter that answers in whole seconds to wait: the one
/// mechanism behind the per-tenant rate limit and the limit on failed
/// authentications per client IP.
pub struct Keyed<K: std::hash::Hash + Eq + Clone> {
    limiter: DefaultKeyedRateLimiter<K>,
    clock: DefaultClock,
}

impl<K: std::hash::Hash + Eq + Clone> Keyed<K> {
    /// A limiter allowing `quota` per key.
    pub fn with_quota(quota: Quota) -> Self {
        Keyed {
            limiter: RateLimiter::keyed(quota),
            clock: DefaultClock::default(),
        }
    }

    /// Takes one request for `key`, or the whole seconds to wait (at least 1).
    pub fn take(&self, key: &K) -> Result<(), u32> {
        // The key set grows with clients; forget those whose bucket is full.
        if self.limiter.len() > 10_000 {
            self.limiter.retain_recent();
        }
        self.limiter.check_key(key).map_err(|not| {
            let wait = not.wait_time_from(self.clock.now());
            wait.as_secs_f64().ceil().max(1.0) as u32
        })
    }
}
