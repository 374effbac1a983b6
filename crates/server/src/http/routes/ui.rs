//! The web explorer at `/`: plain files compiled into the binary, so the
//! page needs nothing from the internet (its Content-Security-Policy allows
//! only this origin). The page is open; its API calls carry the user's key.

use axum::http::header;
use axum::response::{IntoResponse, Response};

const INDEX: &str = include_str!("../../../web/index.html");
const APP: &str = include_str!("../../../web/app.js");
const VIEWER: &str = include_str!("../../../web/viewer.js");
const STYLE: &str = include_str!("../../../web/style.css");
const DOCS: &str = include_str!("../../../web/docs.html");
const REDOC: &str = include_str!("../../../web/vendor/redoc.standalone.js");

const CSP: &str = "default-src 'self'; img-src 'self' data: blob:; style-src 'self'; connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'";

/// The API reference's policy: Redoc's bundle injects its styles and runs
/// its search index in a worker made from a blob; scripts still come only
/// from this origin.
const DOCS_CSP: &str = "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; font-src 'self' data:; worker-src 'self' blob:; connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'";

fn asset(content_type: &'static str, body: &'static str) -> Response {
    asset_with(content_type, body, CSP)
}

fn asset_with(content_type: &'static str, body: &'static str, csp: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CONTENT_SECURITY_POLICY, csp),
            (header::CACHE_CONTROL, "no-cache"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response()
}

/// `GET /`.
pub async fn index() -> Response {
    asset("text/html; charset=utf-8", INDEX)
}

/// `GET /ui/app.js`.
pub async fn app_js() -> Response {
    asset("text/javascript; charset=utf-8", APP)
}

/// `GET /ui/viewer.js`.
pub async fn viewer_js() -> Response {
    asset("text/javascript; charset=utf-8", VIEWER)
}

/// `GET /ui/style.css`.
pub async fn style() -> Response {
    asset("text/css; charset=utf-8", STYLE)
}

/// `GET /docs`: the API reference, rendered from `/openapi.yaml` by Redoc.
pub async fn docs() -> Response {
    asset_with("text/html; charset=utf-8", DOCS, DOCS_CSP)
}

/// `GET /docs/redoc.standalone.js`.
pub async fn redoc_js() -> Response {
    asset_with("text/javascript; charset=utf-8", REDOC, DOCS_CSP)
}
