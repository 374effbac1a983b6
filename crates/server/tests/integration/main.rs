//! The server's integration tests: one binary, a module per resource or
//! concern, every test against the real app over HTTP (127.0.0.1:0, its
//! own SQLite file) through the `common` helpers.

mod agreement;
mod animate;
mod architecture;
mod batch;
mod big_writes;
mod clients;
mod common;
mod contract;
mod cutoff;
mod derived;
mod descriptors;
mod estimates;
mod exactly_once;
mod family;
mod hostile;
mod hostile_load;
mod intrinsic;
mod job_targets;
mod jobs;
mod limits;
mod memory;
mod morph;
mod nonlinear;
mod nul;
mod postgres;
mod postgres_ops;
mod queue;
mod readme;
mod reliability;
mod renditions;
mod reserve;
mod schemathesis;
mod soak;
mod spaces;
mod storage_faults;
mod suite;
mod tenants;
mod warp;
mod web;
mod webhook_fairness;
mod webhook_guard;
mod webhooks;
