//! `Idempotency-Key` on the POSTs that create things (IETF httpapi
//! idempotency draft): a retry gets the first response again, the same key
//! with a different request is a 422, a retry while the first is still being
//! handled is a 409. Server errors are not kept, so the client may retry them.
//!
//! A key lives `--idempotency-retention` seconds (default 24 h, as the IETF
//! draft suggests); a request cut off before its response was kept frees
//! its key at once, and a key left `in_progress` by a process that died is
//! taken over after the request timeout plus 30 s.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use axum::body::{to_bytes, Body};
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

use crate::clock::unix_now;
use crate::config::Config;
use crate::error::{ApiError, ErrorCode};
use crate::store::{SharedStore, StoredResponse};

/// What the middleware needs: the store and three bounds.
#[derive(Clone)]
pub struct Idempotency {
    store: SharedStore,
    max_body: usize,
    /// See [`in_progress_bound`].
    in_progress: f64,
    retention: f64,
}

impl Idempotency {
    pub fn new(store: SharedStore, config: &Config) -> Idempotency {
        Idempotency {
            store,
            max_body: config.max_body,
            in_progress: in_progress_bound(config),
            retention: config.idempotency_retention,
        }
    }
}

/// A response's extension: the body to keep for replays in place of the
/// one sent, for an answer that shows a secret once.
#[derive(Clone, Debug)]
pub struct ReplayBody(pub Vec<u8>);

/// Header names.
const KEY: &str = "idempotency-key";
const REPLAYED: &str = "idempotent-replayed";
/// Longest accepted key.
const MAX_KEY: usize = 255;

/// Frees the key if the request goes away (a closed socket, the request
/// timeout) before its response was kept: otherwise the key would answer
/// 409 to every retry, for good. The claim itself runs on a task of its own
/// (it may wait for the write lock), so the key is freed whichever of the
/// two ends first: the guard frees a key already claimed, and the claim
/// frees the key it took for a request that is gone.
struct ReleaseOnDrop {
    store: SharedStore,
    key: String,
    claimed: Arc<AtomicBool>,
    wanted: Arc<AtomicBool>,
}

impl ReleaseOnDrop {
    /// The response was kept: nothing to free.
    fn disarm(&self) {
        self.claimed.store(false, Ordering::SeqCst);
    }
}

impl Drop for ReleaseOnDrop {
    fn drop(&mut self) {
        self.wanted.store(false, Ordering::SeqCst);
        if self.claimed.load(Ordering::SeqCst) {
            release(self.store.clone(), self.key.clone());
        }
    }
}

/// Frees the key, retrying a few times over about two seconds: a key left
/// `in_progress` answers 409 until it is stale.
fn release(store: SharedStore, key: String) {
    tokio::spawn(async move {
        let mut wait = std::time::Duration::from_millis(100);
        for attempt in 1..=5 {
            match store.idempotency_release(&key).await {
                Ok(()) => return,
                Err(e) if attempt == 5 => {
                    tracing::warn!(error = %e, "could not release an idempotency key; it is taken over when stale")
                }
                Err(_) => {
                    tokio::time::sleep(wait).await;
                    wait *= 2;
                }
            }
        }
    });
}

/// A request's extension: its `Idempotency-Key`, scoped by tenant, for a
/// handler that commits it with what it creates (a job), so that a retry
/// after an unknown outcome finds that and no second one is made.
#[derive(Clone, Debug)]
pub struct ScopedKey(pub String);

/// Seconds a key may stay `in_progress` before another request with it
/// takes it over: longer than any request may run (the request timeout),
/// with a margin for the write that keeps its response.
pub fn in_progress_bound(config: &Config) -> f64 {
    config.request_timeout + 30.0
}

/// Forgets keys older than the retention period, once a minute, until the
/// process ends.
pub async fn expire_keys(idem: Idempotency) {
    let mut every = tokio::time::interval(std::time::Duration::from_secs(60));
    loop {
        every.tick().await;
        let before = unix_now() - idem.retention;
        match idem.store.idempotency_expire(before).await {
            Ok(n) if n > 0 => tracing::debug!(expired = n, "idempotency keys expired"),
            Ok(_) => {}
            Err(e) => tracing::warn!(error = %e, "could not expire idempotency keys"),
        }
    }
}

/// The middleware, for routes that create resources.
pub async fn idempotent(State(state): State<Idempotency>, req: Request, next: Next) -> Response {
    match handle(state, req, next).await {
        Ok(r) => r,
        Err(e) => e.into_response(),
    }
}

async fn handle(state: Idempotency, req: Request, next: Next) -> Result<Response, ApiError> {
    let Some(key) = req.headers().get(KEY) else {
        return Ok(next.run(req).await);
    };
    let key = key
        .to_str()
        .ok()
        .filter(|k| !k.is_empty() && k.len() <= MAX_KEY)
        .ok_or_else(|| {
            ApiError::invalid(
                "Idempotency-Key",
                format!("must be 1 to {MAX_KEY} visible ASCII characters"),
            )
        })?
        .to_string();
    // Keys are scoped by tenant: two tenants may use the same key.
    let tenant = req
        .extensions()
        .get::<crate::http::auth::Tenant>()
        .map(|t| t.0.clone())
        .unwrap_or_default();
    let key = format!("{tenant}:{key}");
    let (parts, body) = req.into_parts();
    let bytes = to_bytes(body, state.max_body).await.map_err(|_| {
        ApiError::new(
            ErrorCode::PayloadTooLarge,
            "the body exceeds the configured size limit (see --max-body)",
        )
    })?;
    let mut h = Sha256::new();
    h.update(parts.method.as_str().as_bytes());
    h.update(b" ");
    h.update(parts.uri.path().as_bytes());
    h.update(b"\n");
    h.update(&bytes);
    let fingerprint: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    let stale_before = unix_now() - state.in_progress;
    let store = &state.store;
    let guard = ReleaseOnDrop {
        store: store.clone(),
        key: key.clone(),
        claimed: Arc::new(AtomicBool::new(false)),
        wanted: Arc::new(AtomicBool::new(true)),
    };
    let claim = {
        let (store, key, fp) = (store.clone(), key.clone(), fingerprint.clone());
        let (claimed, wanted) = (guard.claimed.clone(), guard.wanted.clone());
        tokio::spawn(async move {
            let took = store.idempotency_claim(&key, &fp, stale_before).await?;
            if took {
                claimed.store(true, Ordering::SeqCst);
                if !wanted.load(Ordering::SeqCst) {
                    release(store, key);
                }
            }
            Ok::<bool, crate::store::StoreError>(took)
        })
    };
    let took = claim
        .await
        .map_err(|e| ApiError::Internal(format!("idempotency claim: {e}")))??;
    if !took {
        let Some(kept) = store.idempotency_kept(&key).await? else {
            return Err(
                ApiError::new(ErrorCode::RequestInProgress, "retry the request").retry_after(1),
            );
        };
        if kept.fingerprint != fingerprint {
            return Err(ApiError::new(
                ErrorCode::IdempotencyKeyReused,
                "this Idempotency-Key was used for a different request",
            ));
        }
        let Some(kept) = kept.response else {
            // A job committed under the key (its response not kept: the
            // database went away after the commit, or the request is still
            // on its way out) is the answer.
            if let Some(job) = store.idempotency_job(&key).await? {
                return Ok(job_replay(&job));
            }
            return Err(ApiError::new(
                ErrorCode::RequestInProgress,
                "a request with this Idempotency-Key is still being handled; retry later",
            )
            .retry_after(1));
        };
        let mut r = Response::new(Body::from(kept.body));
        *r.status_mut() = StatusCode::from_u16(kept.status).unwrap_or(StatusCode::OK);
        let hs = r.headers_mut();
        if let Some(l) = kept.location.and_then(|l| HeaderValue::from_str(&l).ok()) {
            hs.insert(header::LOCATION, l);
        }
        if let Some(c) = kept
            .content_type
            .and_then(|c| HeaderValue::from_str(&c).ok())
        {
            hs.insert(header::CONTENT_TYPE, c);
        }
        hs.insert(REPLAYED, HeaderValue::from_static("true"));
        return Ok(r);
    }
    let mut req = Request::from_parts(parts, Body::from(bytes));
    req.extensions_mut().insert(ScopedKey(key.clone()));
    let resp = next.run(req).await;
    if resp.status().is_server_error() {
        // Not kept, so that the client may retry at once.
        store.idempotency_release(&key).await?;
        guard.disarm();
        return Ok(resp);
    }
    let (mut rparts, rbody) = resp.into_parts();
    let rbytes = to_bytes(rbody, usize::MAX)
        .await
        .map_err(|e| ApiError::Internal(format!("reading the response: {e}")))?;
    let kept_body = match rparts.extensions.remove::<ReplayBody>() {
        Some(ReplayBody(b)) => b,
        None => rbytes.to_vec(),
    };
    let hv = |n: header::HeaderName| {
        rparts
            .headers
            .get(n)
            .and_then(|v| v.to_str().ok())
            .map(str::to_string)
    };
    store
        .idempotency_done(
            &key,
            StoredResponse {
                status: rparts.status.as_u16(),
                location: hv(header::LOCATION),
                content_type: hv(header::CONTENT_TYPE),
                body: kept_body,
            },
        )
        .await?;
    guard.disarm();
    Ok(Response::from_parts(rparts, Body::from(rbytes)))
}

/// The replay of a submission whose job committed but whose response was
/// not kept: 202 with the job as it is now.
fn job_replay(job: &crate::store::JobRecord) -> Response {
    let mut r = (
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/v1/jobs/{}", job.id))],
        axum::Json(crate::jobs::view::JobView::of(job)),
    )
        .into_response();
    r.headers_mut()
        .insert(REPLAYED, HeaderValue::from_static("true"));
    r
}
