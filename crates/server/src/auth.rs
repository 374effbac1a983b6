//! API keys: with `--api-keys` set, every `/v1` call needs
//! `Authorization: Bearer <key>`, and each key is a tenant that sees only its
//! own spaces and jobs. Keys are kept only as SHA-256 digests and compared in
//! constant time. Without keys the service runs open (one tenant, '').

use std::num::NonZeroU32;
use std::sync::Arc;

use axum::extract::{FromRequestParts, Request, State};
use axum::http::request::Parts;
use axum::http::{header, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

use crate::error::{ApiError, ErrorCode};
use crate::keyed::Keyed;

/// The tenant a request acts for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tenant(pub String);

/// Failed authentications per client IP: 10 a minute with a burst of 20,
/// then 429 until the bucket refills. Always on when keys are configured,
/// so that keys cannot be guessed at line rate.
pub type AuthFailures = Keyed<std::net::IpAddr>;

impl Default for AuthFailures {
    fn default() -> Self {
        Keyed::with_quota(
            governor::Quota::per_minute(NonZeroU32::new(10).expect("10"))
                .allow_burst(NonZeroU32::new(20).expect("20")),
        )
    }
}

/// What the auth middleware needs: the keys, and the limit on failed
/// authentications per client IP.
#[derive(Clone, Default)]
pub struct Gate {
    pub keys: Arc<Keys>,
    pub failures: Arc<AuthFailures>,
}

/// The configured keys, as digests.
#[derive(Debug, Clone, Default)]
pub struct Keys(Vec<[u8; 32]>);

impl Keys {
    /// Parses a comma-separated list of keys. A list given but holding no
    /// key (`--api-keys ' , '`) is an error: running open by a typo would
    /// expose every tenant's data.
    pub fn parse(list: Option<&str>) -> Result<Keys, String> {
        let Some(list) = list else {
            return Ok(Keys::default());
        };
        let keys: Vec<[u8; 32]> = list
            .split(',')
            .map(str::trim)
            .filter(|k| !k.is_empty())
            .map(digest)
            .collect();
        if keys.is_empty() {
            return Err("--api-keys is set but holds no key; unset it to run open".into());
        }
        Ok(Keys(keys))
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

/// The credentials of an `Authorization: Bearer <token>` header. The scheme
/// is case-insensitive (RFC 9110, 11.1), and any run of spaces may follow it.
fn bearer(value: &str) -> Option<&str> {
    let (scheme, rest) = value.split_once(' ')?;
    scheme
        .eq_ignore_ascii_case("bearer")
        .then(|| rest.trim())
        .filter(|k| !k.is_empty())
}

/// A tenant's id: the first 8 bytes of its key's digest, in hex.
fn tenant_id(digest: &[u8; 32]) -> String {
    digest[..8].iter().map(|b| format!("{b:02x}")).collect()
}

fn digest(key: &str) -> [u8; 32] {
    Sha256::digest(key.as_bytes()).into()
}

/// Middleware on `/v1`: resolves the tenant or answers 401.
pub async fn authenticate(State(gate): State<Gate>, mut req: Request, next: Next) -> Response {
    let tenant = if gate.keys.is_open() {
        Tenant(String::new())
    } else {
        let presented = req
            .headers()
            .get(header::AUTHORIZATION)
            .and_then(|v| v.to_str().ok())
            .and_then(bearer);
        match presented.and_then(|k| gate.keys.tenant_of(k)) {
            Some(t) => t,
            None => {
                // Guessing keys is rate-limited per client IP, whether or not
                // a rate limit is configured for tenants.
                let ip = req
                    .extensions()
                    .get::<axum::extract::ConnectInfo<std::net::SocketAddr>>()
                    .map(|c| c.0.ip());
                if let Some(wait) = ip.and_then(|ip| gate.failures.take(&ip).err()) {
                    return ApiError::new(ErrorCode::RateLimited, format!("too many failed authentications from this address; retry after {wait} s"),
                    )
                    .retry_after(wait)
                    .into_response();
                }
                let mut r = ApiError::new(
                    ErrorCode::Unauthorized,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bearer_scheme_is_case_insensitive_and_an_empty_key_list_is_an_error() {
        assert_eq!(bearer("Bearer k1"), Some("k1"));
        assert_eq!(bearer("bearer  k1 "), Some("k1"));
        assert_eq!(bearer("BEARER k1"), Some("k1"));
        assert_eq!(bearer("Basic k1"), None);
        assert_eq!(bearer("Bearer "), None);
        assert!(Keys::parse(Some(" , ")).is_err());
        assert!(Keys::parse(None).unwrap().is_open());
        assert!(!Keys::parse(Some("a,b")).unwrap().is_open());
    }
}
