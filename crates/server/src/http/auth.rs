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
pub use crate::tenant::Tenant;

/// Failed authentications, bounded twice: per client address, 10 a minute
/// with a burst of 20 (an IPv6 client counted by its /64, the block one
/// host is given), and over all addresses, 60 a minute with a burst of 100,
/// so that a guesser spread over many addresses is slowed as much as one.
/// Then 429 until the buckets refill. Always on when keys are configured,
/// so that keys cannot be guessed at line rate; valid keys are never
/// counted, so the global bound costs other tenants nothing.
pub struct AuthFailures {
    per_address: Keyed<std::net::IpAddr>,
    global: Keyed<()>,
}

impl Default for AuthFailures {
    fn default() -> Self {
        let quota = |per_minute: u32, burst: u32| {
            governor::Quota::per_minute(NonZeroU32::new(per_minute).expect("positive"))
                .allow_burst(NonZeroU32::new(burst).expect("positive"))
        };
        AuthFailures {
            per_address: Keyed::with_quota(quota(10, 20)),
            global: Keyed::with_quota(quota(60, 100)),
        }
    }
}

impl AuthFailures {
    /// Counts a failed authentication from `ip`, or the seconds to wait
    /// and whose bound it passed.
    pub fn take(&self, ip: Option<std::net::IpAddr>) -> Result<(), (u32, &'static str)> {
        if let Some(ip) = ip {
            self.per_address
                .take(&address_block(ip))
                .map_err(|w| (w, "from this address"))?;
        }
        self.global.take(&()).map_err(|w| (w, "to this service"))
    }
}

/// The block an address's failures are counted by: the address for IPv4,
/// its /64 for IPv6.
fn address_block(ip: std::net::IpAddr) -> std::net::IpAddr {
    match ip {
        std::net::IpAddr::V6(v6) if v6.to_ipv4_mapped().is_none() => {
            let bits = u128::from(v6) & !((1u128 << 64) - 1);
            std::net::IpAddr::V6(bits.into())
        }
        other => other,
    }
}

/// What the auth middleware needs: the keys, and the limits on failed
/// authentications.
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
                if let Err((wait, whom)) = gate.failures.take(ip) {
                    return ApiError::new(
                        ErrorCode::RateLimited,
                        format!("too many failed authentications {whom}; retry after {wait} s"),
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

    #[test]
    fn failures_are_bounded_per_address_block_and_over_all() {
        let f = AuthFailures::default();
        let v6 = |s: &str| Some(s.parse::<std::net::IpAddr>().unwrap());
        // One /64: its addresses share a bucket of 20.
        for i in 0..20 {
            assert!(f.take(v6(&format!("2001:db8::{i:x}"))).is_ok());
        }
        assert_eq!(
            f.take(v6("2001:db8::ffff")).unwrap_err().1,
            "from this address"
        );
        // Many addresses: the global bucket of 100 (20 taken above).
        let mut passed = 0;
        for i in 0..200u32 {
            let ip = std::net::Ipv4Addr::from(0x0a00_0000 + i);
            match f.take(Some(ip.into())) {
                Ok(()) => passed += 1,
                Err((_, whom)) => assert_eq!(whom, "to this service"),
            }
        }
        assert!((80..=81).contains(&passed), "{passed}");
    }
}
