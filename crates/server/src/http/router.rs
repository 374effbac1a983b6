//! The HTTP surface: every route, and the layers around them.

use std::sync::Arc;
use std::time::Instant;

use axum::extract::{DefaultBodyLimit, Request};
use axum::middleware::{self, Next};
use axum::response::Response;
use axum::routing::{get, post};
use axum::Router;

use crate::error::{ApiError, ErrorCode};
use crate::http::{auth, idempotency, limits, routes};
use crate::metrics;
use crate::state::AppState;

/// A route: its path template and the methods it answers.
pub type Route = (&'static str, &'static [&'static str]);

/// A router that records each route with the methods it is declared to
/// answer; a test checks the record against openapi.yaml and, over HTTP,
/// against what the router really answers.
struct Recorded {
    router: Router<Arc<AppState>>,
    table: Vec<Route>,
}

impl Recorded {
    fn new() -> Self {
        Recorded {
            router: Router::new(),
            table: Vec::new(),
        }
    }

    fn at(
        mut self,
        path: &'static str,
        methods: &'static [&'static str],
        handler: axum::routing::MethodRouter<Arc<AppState>>,
    ) -> Self {
        self.router = self.router.route(path, handler);
        self.table.push((path, methods));
        self
    }
}

/// The whole HTTP surface.
pub fn router(state: Arc<AppState>) -> Router {
    router_and_routes(state).0
}

/// The router, and the table of its routes.
pub fn router_and_routes(state: Arc<AppState>) -> (Router, Vec<Route>) {
    let limit = state.config.max_body;
    let idempotent = || middleware::from_fn_with_state(state.clone(), idempotency::idempotent);
    let v1 = Recorded::new()
        .at(
            "/v1/spaces",
            &["get", "post"],
            post(routes::spaces::create)
                .route_layer(idempotent())
                .get(routes::spaces::list),
        )
        .at(
            "/v1/spaces/{id}",
            &["get", "delete"],
            get(routes::spaces::get).delete(routes::spaces::delete),
        )
        .at(
            "/v1/spaces/{id}/bases/{index}",
            &["get"],
            get(routes::spaces::base),
        )
        .at(
            "/v1/spaces/{id}/properties",
            &["get"],
            get(routes::family::properties),
        )
        .at(
            "/v1/spaces/{id}/modes",
            &["get"],
            get(routes::family::modes),
        )
        .at(
            "/v1/spaces/{id}/synthesize",
            &["post"],
            post(routes::synthesis::synthesize),
        )
        .at(
            "/v1/spaces/{id}/synthesize/png",
            &["post"],
            post(routes::synthesis::synthesize),
        )
        .at(
            "/v1/spaces/{id}/synthesize/obj",
            &["post"],
            post(routes::synthesis::synthesize),
        )
        .at(
            "/v1/spaces/{id}/synthesize/svg",
            &["post"],
            post(routes::synthesis::synthesize),
        )
        .at(
            "/v1/spaces/{id}/animate",
            &["post"],
            post(routes::animate::animate),
        )
        .at(
            "/v1/spaces/{id}/animate/png",
            &["post"],
            post(routes::animate::animate),
        )
        .at(
            "/v1/spaces/{id}/animate/svg",
            &["post"],
            post(routes::animate::animate),
        )
        .at(
            "/v1/spaces/{id}/animate/glb",
            &["post"],
            post(routes::animate::animate),
        )
        .at(
            "/v1/spaces/{id}/gltf",
            &["get"],
            get(routes::animate::export),
        )
        .at(
            "/v1/spaces/{id}/analyses",
            &["post"],
            post(routes::analyses::submit).route_layer(idempotent()),
        )
        .at(
            "/v1/spaces/{id}/analyze",
            &["post"],
            post(routes::analyses::analyze),
        )
        .at("/v1/morph", &["post"], post(routes::morph::morph))
        .at("/v1/jobs", &["get"], get(routes::jobs::list))
        .at("/v1/jobs/{id}", &["get"], get(routes::jobs::get))
        .at(
            "/v1/jobs/{id}/cancel",
            &["post"],
            post(routes::jobs::cancel),
        )
        .at("/v1/jobs/{id}/events", &["get"], get(routes::jobs::events))
        .at(
            "/v1/webhooks",
            &["get", "post"],
            post(routes::webhooks::create).get(routes::webhooks::list),
        )
        .at(
            "/v1/webhooks/{id}",
            &["get", "delete"],
            get(routes::webhooks::get).delete(routes::webhooks::delete),
        )
        .at(
            "/v1/webhooks/{id}/deliveries",
            &["get"],
            get(routes::webhooks::deliveries),
        );
    let mut table = v1.table;
    let v1 = v1
        .router
        // Inside auth: the limit is keyed by tenant.
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            limits::rate_limit,
        ))
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            auth::authenticate,
        ));
    let open = Recorded::new()
        .at("/", &["get"], get(routes::ui::index))
        .at("/ui/app.js", &["get"], get(routes::ui::app_js))
        .at("/ui/viewer.js", &["get"], get(routes::ui::viewer_js))
        .at("/ui/style.css", &["get"], get(routes::ui::style))
        .at("/docs", &["get"], get(routes::ui::docs))
        .at(
            "/docs/redoc.standalone.js",
            &["get"],
            get(routes::ui::redoc_js),
        )
        .at("/healthz", &["get"], get(routes::health::healthz))
        .at("/readyz", &["get"], get(routes::health::readyz))
        .at("/openapi.yaml", &["get"], get(routes::health::openapi));
    // An operator endpoint (it counts every tenant's jobs): on the API's
    // address only when `--metrics-bind` does not give it one of its own.
    let open = if state.config.metrics_bind.is_none() {
        open.at("/metrics", &["get"], get(routes::health::metrics))
    } else {
        open
    };
    table.extend(open.table);
    let open = open.router;
    let router = open
        .merge(v1)
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            metrics::track,
        ))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(limit))
        .layer(middleware::from_fn_with_state(
            state.clone(),
            limits::timeout,
        ))
        .layer(middleware::from_fn(crate::http::nul::refuse_nul))
        .layer(middleware::from_fn(log_request))
        .with_state(state);
    (router, table)
}

async fn not_found() -> ApiError {
    ApiError::new(ErrorCode::RouteNotFound, "no such route")
}

async fn method_not_allowed() -> ApiError {
    ApiError::new(
        ErrorCode::MethodNotAllowed,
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

/// The router of `--metrics-bind`'s own address.
pub fn metrics_router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/metrics", get(routes::health::metrics))
        .with_state(state)
}
