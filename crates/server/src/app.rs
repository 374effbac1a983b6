//! Shared state, the router, and the request plumbing (JSON extractor, logs).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use axum::extract::rejection::JsonRejection;
use axum::extract::{DefaultBodyLimit, FromRequest, Request, State};
use axum::http::StatusCode;
use axum::middleware::{self, Next};
use axum::response::Response;
use axum::routing::{get, post};
use axum::Router;
use morphspace_core::{Kind, Object, Space};
use tokio::sync::Notify;

use crate::codec::json::shape_from_json;
use crate::compute::Cost;
use crate::config::Config;
use crate::error::{ApiError, ApiResult};
use crate::routes;
use crate::store::{from_blob, SpaceRow, Store};

/// A space loaded from the store, with its row.
pub struct LoadedSpace {
    pub row: SpaceRow,
    pub space: Arc<Space>,
    /// Whether the black-box M is on disk (it is built lazily by a job).
    pub projection_saved: AtomicBool,
}

/// State shared by routes and workers.
pub struct AppState {
    pub store: Store,
    pub config: Config,
    /// Loaded spaces, bounded by `--cache-bytes`.
    pub spaces: crate::cache::SpaceCache,
    /// Wakes idle workers when a job is enqueued.
    pub wake: Notify,
    /// Cancel flags of running jobs, by job id.
    pub running: Mutex<HashMap<String, Arc<AtomicBool>>>,
    /// This process's name in job leases (workers add their index).
    pub instance: String,
    /// Counters served at `/metrics`.
    pub metrics: crate::metrics::Metrics,
    /// API keys (digests); empty when the service runs open.
    pub keys: crate::auth::Keys,
    /// The per-tenant rate limit, if one is set.
    pub rate_limit: Option<crate::limits::RateLimit>,
    /// The bounded pool of request-time computations.
    pub compute: crate::compute::ComputePool,
    /// Failed authentications by client IP.
    pub auth_failures: crate::limits::AuthFailures,
    /// The database's key of list cursors.
    cursor_key: Vec<u8>,
}

impl AppState {
    /// New state over an open store.
    pub fn new(store: Store, config: Config, cursor_key: Vec<u8>, keys: crate::auth::Keys) -> Self {
        AppState {
            cursor_key,
            store,
            spaces: crate::cache::SpaceCache::new(config.cache_bytes),
            wake: Notify::new(),
            running: Mutex::new(HashMap::new()),
            instance: uuid::Uuid::new_v4().to_string(),
            metrics: Default::default(),
            keys,
            auth_failures: Default::default(),
            rate_limit: crate::limits::RateLimit::new(config.rate_limit, config.burst()),
            compute: crate::compute::ComputePool::new(
                config.compute_thread_count(),
                config.compute_queue,
                config.max_inflight_bytes,
            ),
            config,
        }
    }

    /// A space of `tenant` by id (404 also for another tenant's): from the
    /// cache, or loaded from the store with its stored precomputation (Gram
    /// matrix, M), so nothing is recomputed. Another tenant's id is refused
    /// before anything is loaded for it.
    pub async fn space(&self, id: &str, tenant: &str) -> ApiResult<Arc<LoadedSpace>> {
        if let Some(s) = self.spaces.get(id) {
            return if s.row.tenant == tenant {
                Ok(s)
            } else {
                Err(ApiError::not_found("space", id))
            };
        }
        let row = self
            .store
            .space(id, tenant)
            .await?
            .ok_or_else(|| ApiError::not_found("space", id))?;
        let size = (row.base_count * row.object_size).max(0) as usize;
        let bases = self.store.bases(id).await?;
        // Rebuilding the space (an `arap` factorisation, a triangulation) is
        // CPU work: it runs in the pool like any other.
        let cost = Cost::new(size * 8, size * 8);
        let loaded = Arc::new(
            self.compute
                .run(cost, move |_| build_loaded(row, bases))
                .await??,
        );
        self.spaces.insert(loaded.clone());
        Ok(loaded)
    }

    /// A space of `tenant`, or 404 (also for another tenant's space).
    pub async fn tenant_space(
        &self,
        id: &str,
        tenant: &crate::auth::Tenant,
    ) -> ApiResult<Arc<LoadedSpace>> {
        self.space(id, &tenant.0).await
    }

    /// Caches a space just created.
    pub fn cache_space(&self, loaded: LoadedSpace) -> Arc<LoadedSpace> {
        let loaded = Arc::new(loaded);
        self.spaces.insert(loaded.clone());
        loaded
    }

    /// Drops a space from the cache.
    pub fn forget_space(&self, id: &str) {
        self.spaces.remove(id);
    }

    /// The list cursors of `tenant`.
    pub fn cursors<'a>(
        &'a self,
        tenant: &'a crate::auth::Tenant,
    ) -> crate::routes::cursor::Cursors<'a> {
        crate::routes::cursor::Cursors {
            key: &self.cursor_key,
            tenant: &tenant.0,
        }
    }

    /// Flags a running job to stop.
    pub fn signal_cancel(&self, job_id: &str) {
        if let Some(f) = self.running.lock().expect("running lock").get(job_id) {
            f.store(true, Ordering::Relaxed);
        }
    }
}

impl LoadedSpace {
    /// Bytes it holds in memory: bases, Gram matrix and M.
    pub fn bytes(&self) -> usize {
        let f = std::mem::size_of::<f64>();
        let n = self.space.base_count();
        self.space
            .bases()
            .iter()
            .map(|b| b.len() * f)
            .sum::<usize>()
            + self.row.gram.as_ref().map_or(0, Vec::len)
            + self.row.projection.as_ref().map_or(0, Vec::len)
            + n * n * f
    }
}

fn build_loaded(row: SpaceRow, bases: Vec<Vec<f64>>) -> ApiResult<LoadedSpace> {
    let broken =
        |what: &str| ApiError::Internal(format!("stored space {} has a bad {what}", row.id));
    let kind = Kind::parse(&row.kind).ok_or_else(|| broken("kind"))?;
    let shape_json: serde_json::Value =
        serde_json::from_str(&row.shape).map_err(|_| broken("shape"))?;
    let shape = shape_from_json(kind, &shape_json).ok_or_else(|| broken("shape"))?;
    let morph = morphspace_core::morph::by_name(&row.morph).ok_or_else(|| broken("morph"))?;
    let distance =
        morphspace_core::distance::by_name(&row.distance).ok_or_else(|| broken("distance"))?;
    let objects = bases
        .into_iter()
        .map(|b| Object::new(shape.clone(), b))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|_| broken("base"))?;
    let space = Space::new(objects, morph, distance).map_err(|_| broken("basis"))?;
    if let Some(g) = &row.gram {
        space.restore_gram(&from_blob(g));
    }
    if let Some(p) = &row.projection {
        space.restore_projection_matrix(
            &from_blob(p),
            row.projection_evaluations.unwrap_or(0) as u64,
        );
    }
    Ok(LoadedSpace {
        projection_saved: AtomicBool::new(row.projection.is_some()),
        row,
        space: Arc::new(space),
    })
}

/// The whole HTTP surface.
pub fn router(state: Arc<AppState>) -> Router {
    let limit = state.config.max_body;
    let idempotent =
        || middleware::from_fn_with_state(state.clone(), crate::idempotency::idempotent);
    let v1 = Router::new()
        .route(
            "/v1/spaces",
            post(routes::spaces::create)
                .route_layer(idempotent())
                .get(routes::spaces::list),
        )
        .route(
            "/v1/spaces/{id}",
            get(routes::spaces::get).delete(routes::spaces::delete),
        )
        .route("/v1/spaces/{id}/bases/{index}", get(routes::spaces::base))
        .route(
            "/v1/spaces/{id}/synthesize",
            post(routes::synthesis::synthesize),
        )
        .route("/v1/spaces/{id}/animate", post(routes::animate::animate))
        .route("/v1/spaces/{id}/gltf", get(routes::animate::export))
        .route(
            "/v1/spaces/{id}/analyses",
            post(routes::analyses::submit).route_layer(idempotent()),
        )
        .route("/v1/morph", post(routes::morph::morph))
        .route("/v1/jobs", get(routes::jobs::list))
        .route("/v1/jobs/{id}", get(routes::jobs::get))
        .route("/v1/jobs/{id}/cancel", post(routes::jobs::cancel))
        .route("/v1/jobs/{id}/events", get(routes::jobs::events))
        // Inside auth: the limit is keyed by tenant.
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            crate::limits::rate_limit,
        ))
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            crate::auth::authenticate,
        ));
    let open = Router::new()
        .route("/", get(routes::ui::index))
        .route("/ui/app.js", get(routes::ui::app_js))
        .route("/ui/viewer.js", get(routes::ui::viewer_js))
        .route("/ui/style.css", get(routes::ui::style))
        .route("/healthz", get(routes::health::healthz))
        .route("/readyz", get(routes::health::readyz))
        .route("/openapi.yaml", get(routes::health::openapi));
    // An operator endpoint (it counts every tenant's jobs): on the API's
    // address only when `--metrics-bind` does not give it one of its own.
    let open = if state.config.metrics_bind.is_none() {
        open.route("/metrics", get(crate::metrics::render))
    } else {
        open
    };
    open.merge(v1)
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            crate::metrics::track,
        ))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(limit))
        .layer(middleware::from_fn_with_state(
            state.clone(),
            crate::limits::timeout,
        ))
        .layer(middleware::from_fn(log_request))
        .with_state(state)
}

async fn not_found() -> ApiError {
    ApiError::client(StatusCode::NOT_FOUND, "route_not_found", "no such route")
}

async fn method_not_allowed() -> ApiError {
    ApiError::client(
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        "this route does not accept that HTTP method",
    )
}

/// One log line per request: method, path, status, latency.
async fn log_request(req: Request, next: Next) -> Response {
    let method = req.method().clone();
    let path = req.uri().path().to_string();
    let start = Instant::now();
    let resp = next.run(req).await;
    tracing::info!(
        %method,
        %path,
        status = resp.status().as_u16(),
        latency_ms = start.elapsed().as_secs_f64() * 1e3,
        "request"
    );
    resp
}

/// `Json<T>` whose rejections are problem+json: 400 malformed, 415 wrong
/// content type, 413 too large, 422 wrong shape (naming the path). The body
/// is read on the runtime but parsed in the compute pool: parsing 64 MiB of
/// JSON is hundreds of milliseconds of CPU that would stall every other
/// request on that runtime thread.
pub struct ApiJson<T>(pub T);

/// Bytes of working memory a JSON body of `len` bytes may take to parse.
/// Objects stream into flat `f64`s (`codec::wire`): at most 4 bytes of f64
/// per byte of text (`0,` is 2 bytes for 8), twice that while a vector
/// grows.
pub fn json_parse_bytes(len: usize) -> usize {
    len.saturating_mul(8)
}

impl<T> FromRequest<Arc<AppState>> for ApiJson<T>
where
    T: serde::de::DeserializeOwned + Send + 'static,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &Arc<AppState>) -> Result<Self, Self::Rejection> {
        if !is_json(req.headers()) {
            return Err(ApiError::client(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported_media_type",
                "send the body as `Content-Type: application/json`",
            ));
        }
        let bytes = axum::body::Bytes::from_request(req, state)
            .await
            .map_err(|rej| {
                if rej.status() == StatusCode::PAYLOAD_TOO_LARGE {
                    ApiError::client(
                        StatusCode::PAYLOAD_TOO_LARGE,
                        "payload_too_large",
                        "the body exceeds the configured size limit (see --max-body)",
                    )
                } else {
                    ApiError::client(StatusCode::BAD_REQUEST, "bad_request", rej.body_text())
                }
            })?;
        let cost = Cost::new(bytes.len() * 8, json_parse_bytes(bytes.len()));
        let parsed = state
            .compute
            .run(cost, move |_| axum::Json::<T>::from_bytes(&bytes))
            .await?;
        match parsed {
            Ok(axum::Json(v)) => Ok(ApiJson(v)),
            Err(rej) => Err(match rej {
                JsonRejection::JsonDataError(e) => ApiError::client(
                    StatusCode::UNPROCESSABLE_ENTITY,
                    "invalid_body",
                    e.body_text().replace(
                        "Failed to deserialize the JSON body into the target type: ",
                        "",
                    ),
                ),
                JsonRejection::JsonSyntaxError(e) => {
                    ApiError::client(StatusCode::BAD_REQUEST, "malformed_json", e.body_text())
                }
                other => {
                    ApiError::client(StatusCode::BAD_REQUEST, "bad_request", other.body_text())
                }
            }),
        }
    }
}

/// `application/json` or any `application/*+json`, as axum's `Json` accepts.
fn is_json(headers: &axum::http::HeaderMap) -> bool {
    let Some(ct) = headers
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
    else {
        return false;
    };
    let essence = ct
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    essence == "application/json"
        || (essence.starts_with("application/") && essence.ends_with("+json"))
}

/// State extractor alias for handlers.
pub type AppS = State<Arc<AppState>>;
