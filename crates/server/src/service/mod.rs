//! The use cases: what the service does, apart from how it is asked.
//!
//! Each takes the state and typed input (a request body as the service
//! reads it, a tenant, an id) and returns a typed result or an
//! [`ApiError`](crate::error::ApiError). Handlers (`routes`) decode a
//! request, call one of these, and encode the answer; the demo registers
//! its spaces through them too.
//!
//! The error is `ApiError`, not an enum of this layer's own: it is already
//! transport-neutral (a stable [`ErrorCode`](crate::error::ErrorCode), the
//! field it names, a detail, and whether a retry helps), and its one tie
//! to HTTP, the problem+json rendering, is the transport's `IntoResponse`
//! impl in `error.rs`. A second enum would be a field-for-field copy.

pub mod analyses;
pub mod animation;
pub mod jobs;
pub mod morph;
pub mod spaces;
pub mod synthesis;
pub mod webhooks;
