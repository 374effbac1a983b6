//! The transport: the router and its layers (authentication, request
//! limits, idempotency), request extraction and content negotiation, the
//! HTTP/1 server with its connection limits, and the handlers (`routes`),
//! which decode a request, call a use case in `service`, and encode its
//! answer. Nothing below this layer names it.

pub mod auth;
pub mod extract;
pub mod idempotency;
pub mod limits;
pub mod negotiate;
pub mod nul;
pub mod router;
pub mod routes;
pub mod serve;
