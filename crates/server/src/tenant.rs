//! The tenant a request acts for: what the service layer scopes every read
//! and write by. A leaf, so that the transport (`http::auth` extracts it
//! from the request), the state and the use cases all name it without
//! naming each other.

/// The tenant a request acts for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tenant(pub String);
