//! Request-level limits: a time limit on every request and an optional rate
//! limit per tenant.
//!
//! The rate limit uses `governor`'s keyed GCRA directly rather than
//! `tower_governor`: the key must be the tenant, which is only known after the
//! auth layer, and the refusal must be our problem+json with `Retry-After`.
//! With API keys the key is the tenant; an open service has one tenant, so
//! there it is the client's IP address instead.

use std::net::SocketAddr;
use std::num::NonZeroU32;
use std::sync::Arc;
use std::time::Duration;

use axum::extract::{ConnectInfo, Request, State};
use axum::http::StatusCode;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use governor::clock::{Clock, DefaultClock};
use governor::{DefaultKeyedRateLimiter, Quota, RateLimiter};

use crate::app::AppState;
use crate::auth::Tenant;
use crate::error::ApiError;

/// A keyed GCRA limiter that answers in whole seconds to wait: the one
/// mechanism behind the per-tenant rate limit and the limit on failed
/// authentications per client IP.
pub struct Keyed<K: std::hash::Hash + Eq + Clone> {
    limiter: DefaultKeyedRateLimiter<K>,
    clock: DefaultClock,
}

impl<K: std::hash::Hash + Eq + Clone> Keyed<K> {
    fn with_quota(quota: Quota) -> Self {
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

/// Requests per second per tenant, with a burst allowance.
pub type RateLimit = Keyed<String>;

impl RateLimit {
    /// `None` when `per_second` is 0 (no limit).
    pub fn new(per_second: u32, burst: u32) -> Option<RateLimit> {
        let rate = NonZeroU32::new(per_second)?;
        let burst = NonZeroU32::new(burst.max(1)).expect("at least 1");
        Some(Keyed::with_quota(
            Quota::per_second(rate).allow_burst(burst),
        ))
    }
}

/// Failed authentications per client IP: 10 a minute with a burst of 20,
/// then 429 until the bucket refills. Always on when keys are configured,
/// so that keys cannot be guessed at line rate.
pub type AuthFailures = Keyed<std::net::IpAddr>;

impl Default for AuthFailures {
    fn default() -> Self {
        Keyed::with_quota(
            Quota::per_minute(NonZeroU32::new(10).expect("10"))
                .allow_burst(NonZeroU32::new(20).expect("20")),
        )
    }
}

/// Middleware after auth: refuses with 429 `rate_limited` beyond the quota.
pub async fn rate_limit(State(state): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    let Some(limit) = &state.rate_limit else {
        return next.run(req).await;
    };
    let key = match req.extensions().get::<Tenant>() {
        Some(t) if !t.0.is_empty() => format!("tenant:{}", t.0),
        _ => match req.extensions().get::<ConnectInfo<SocketAddr>>() {
            Some(ConnectInfo(addr)) => format!("ip:{}", addr.ip()),
            None => "open".to_string(),
        },
    };
    match limit.take(&key) {
        Ok(()) => next.run(req).await,
        Err(wait) => ApiError::client(
            StatusCode::TOO_MANY_REQUESTS,
            "rate_limited",
            format!(
                "more than {} requests per second (burst {}); retry after {wait} s",
                state.config.rate_limit,
                state.config.burst()
            ),
        )
        .retry_after(wait)
        .into_response(),
    }
}

/// Middleware: a request that has not produced its response head within
/// `--request-timeout` answers 503 `request_timeout`. This bounds slow
/// uploads as well as slow handlers; a computation already handed to the
/// blocking pool finishes there and is dropped. Streams (job events) are not
/// cut off: their head is sent at once.
pub async fn timeout(State(state): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    let limit = Duration::from_secs_f64(state.config.request_timeout.max(0.001));
    match tokio::time::timeout(limit, next.run(req)).await {
        Ok(resp) => resp,
        Err(_) => ApiError::client(
            StatusCode::SERVICE_UNAVAILABLE,
            "request_timeout",
            format!(
                "the request took longer than {} s (--request-timeout); long analyses belong in jobs",
                state.config.request_timeout
            ),
        )
        .retry_after(1)
        .into_response(),
    }
}
