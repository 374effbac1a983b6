//! The analysis job runner.

pub mod options;
pub mod worker;
