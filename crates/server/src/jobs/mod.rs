//! The analysis job runner: workers (the entry point, `worker::run`) and
//! the job view. Nothing here speaks HTTP. What the submitting requests and
//! the workers of a process share (cancel flags, hand-offs, group writes)
//! is `crate::running`.

pub mod batch;
pub mod submit;
pub mod view;
pub mod worker;
