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
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use governor::Quota;

use crate::config::Config;
use crate::error::{ApiError, ErrorCode};
use crate::http::auth::Tenant;
use crate::keyed::Keyed;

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

/// What the limit middleware needs.
#[derive(Clone)]
pub struct RequestLimits {
    /// The per-tenant rate limit, if one is set, with its rate and burst.
    rate: Option<Arc<(RateLimit, u32, u32)>>,
    /// The time limit of a request's response head.
    timeout: Duration,
}

impl RequestLimits {
    pub fn new(config: &Config) -> RequestLimits {
        RequestLimits {
            rate: RateLimit::new(config.rate_limit, config.burst())
                .map(|l| Arc::new((l, config.rate_limit, config.burst()))),
            timeout: Duration::from_secs_f64(config.request_timeout.max(0.001)),
        }
    }
}

/// Middleware after auth: refuses with 429 `rate_limited` beyond the quota.
pub async fn rate_limit(State(limits): State<RequestLimits>, req: Request, next: Next) -> Response {
    let Some((limit, rate, burst)) = limits.rate.as_deref() else {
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
        Err(wait) => ApiError::new(
            ErrorCode::RateLimited,
            format!(
                "more than {} requests per second (burst {}); retry after {wait} s",
                rate, burst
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
pub async fn timeout(State(limits): State<RequestLimits>, req: Request, next: Next) -> Response {
    match tokio::time::timeout(limits.timeout, next.run(req)).await {
        Ok(resp) => resp,
        Err(_) => ApiError::new(ErrorCode::RequestTimeout, format!(
                "the request took longer than {} s (--request-timeout); long analyses belong in jobs",
                limits.timeout.as_secs_f64()
            ),
        )
        .retry_after(1)
        .into_response(),
    }
}
