//! The analysis job runner.

pub mod worker;
