//! API keys: with `--api-keys` set, every `/v1` call needs
//! `Authorization: Bearer <key>`, and each key is a tenant that sees only its
//! own spaces and jobs. Keys are kept only as SHA-256 digests and compared in
//! constant time. Without keys the service runs open (one tenant, '').

use std::sync::Arc;

use axum::extract::{FromRequestParts, Request, State};
use axum::http::request::Parts;
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

use crate::app::AppState;
use crate::error::ApiError;

/// The tenant a request acts for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tenant(pub String);

/// The configured keys, as digests.
#[derive(Debug, Clone, Default)]
pub struct Keys(Vec<[u8; 32]>);

impl Keys {
    /// Parses a comma-separated list of keys.
    pub fn parse(list: Option<&str>) -> Keys {
        Keys(
            list.unwrap_or("")
                .split(',')
                .map(str::trim)
                .filter(|k| !k.is_empty())
                .map(digest)
                .collect(),
        )
    }

    /// Whether the service runs open.
    pub fn is_open(&self) -> bool {
        self.0.is_empty()
    }

    /// The tenant of a presented key, checked against every configured key
    /// without an early exit, so that timing tells nothing about which
    /// bytes matched.
    /// The tenant of the first key ('' when the service runs open): where
    /// `serve --demo` puts its spaces.
    pub fn first_tenant(&self) -> Tenant {
        Tenant(self.0.first().map(tenant_id).unwrap_or_default())
    }

    fn tenant_of(&self, key: &str) -> Option<Tenant> {
        let d = digest(key);
        let mut found = None;
        for k in &self.0 {
            let diff = k.iter().zip(&d).fold(0u8, |acc, (a, b)| acc | (a ^ b));
            if diff == 0 {
                found = Some(Tenant(tenant_id(k)));
            }
        }
        found
    }
}

/// A tenant's id: the first 8 bytes of its key's digest, in hex.
fn tenant_id(digest: &[u8; 32]) -> String {
    digest[..8].iter().map(|b| format!("{b:02x}")).collect()
}

fn digest(key: &str) -> [u8; 32] {
    Sha256::digest(key.as_bytes()).into()
}

/// Middleware on `/v1`: resolves the tenant or answers 401.
pub async fn authenticate(
    State(state): State<Arc<AppState>>,
    mut req: Request,
    next: Next,
) -> Response {
    let tenant = if state.keys.is_open() {
        Tenant(String::new())
    } else {
        let presented = req
            .headers()
            .get(header::AUTHORIZATION)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.strip_prefix("Bearer "))
            .map(str::trim);
        match presented.and_then(|k| state.keys.tenant_of(k)) {
            Some(t) => t,
            None => {
                let mut r = ApiError::client(
                    StatusCode::UNAUTHORIZED,
                    "unauthorized",
                    "send a valid API key as `Authorization: Bearer <key>`",
                )
                .into_response();
                r.headers_mut()
                    .insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
                return r;
            }
        }
    };
    req.extensions_mut().insert(tenant);
    next.run(req).await
}

impl<S: Send + Sync> FromRequestParts<S> for Tenant {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, Self::Rejection> {
        parts
            .extensions
            .get::<Tenant>()
            .cloned()
            .ok_or_else(|| ApiError::Internal("no tenant: the auth layer is missing".into()))
    }
}
