//! One typed configuration, from flags and `MORPHSPACE_*` variables.

use clap::{Parser, Subcommand, ValueEnum};

/// Command line of the `morphspace` binary.
#[derive(Debug, Parser)]
#[command(
    name = "morphspace",
    version,
    about = "Spaces of shapes from morphing, over HTTP"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP service.
    Serve(Config),
}

/// Log output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    Text,
    Json,
}

/// SQLite's `synchronous` setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Synchronous {
    /// Every commit is on disk before it returns: a 202 means the job is durable.
    Full,
    /// In WAL mode, commits survive a process crash but the last ones may be
    /// lost on power failure; faster. Offered for measurements and for
    /// deployments that accept it.
    Normal,
}

/// Service configuration; every field has a default that runs out of the box.
#[derive(Debug, Clone, clap::Args)]
pub struct Config {
    /// Address to listen on; port 0 picks a free port (the log says which).
    #[arg(long, env = "MORPHSPACE_BIND", default_value = "127.0.0.1:8080")]
    pub bind: String,
    /// SQLite database URL, created if missing.
    #[arg(
        long,
        env = "MORPHSPACE_DATABASE",
        default_value = "sqlite://morphspace.db"
    )]
    pub database: String,
    /// SQLite synchronous mode: `full` makes every 202 a promise that the job
    /// is on disk (see the README for its cost).
    #[arg(long, env = "MORPHSPACE_SYNCHRONOUS", value_enum, default_value_t = Synchronous::Full)]
    pub synchronous: Synchronous,
    /// Seconds a write waits for another's lock before it answers 503.
    #[arg(long, env = "MORPHSPACE_BUSY_TIMEOUT", default_value_t = 10.0)]
    pub busy_timeout: f64,
    /// Analysis workers (default: the number of cores).
    #[arg(long, env = "MORPHSPACE_WORKERS")]
    pub workers: Option<usize>,
    /// Largest accepted request body in bytes (64 MiB admits large images and meshes).
    #[arg(long, env = "MORPHSPACE_MAX_BODY", default_value_t = 64 * 1024 * 1024)]
    pub max_body: usize,
    /// Seconds a worker's lease on a job lasts; renewed by a heartbeat at a
    /// third of it. An expired lease (a crashed or stuck process) lets any
    /// worker reclaim the job.
    #[arg(long, env = "MORPHSPACE_LEASE_SECONDS", default_value_t = 30.0)]
    pub lease_seconds: f64,
    /// Attempts a job gets when its computation panics before it ends `failed`.
    #[arg(long, env = "MORPHSPACE_MAX_ATTEMPTS", default_value_t = 3)]
    pub max_attempts: i64,
    /// Seconds running jobs get to finish at shutdown before they are handed
    /// back to the queue.
    #[arg(long, env = "MORPHSPACE_SHUTDOWN_GRACE", default_value_t = 10.0)]
    pub shutdown_grace: f64,
    /// Comma-separated API keys; each is a tenant. Unset: the service runs open.
    #[arg(long, env = "MORPHSPACE_API_KEYS", hide_env_values = true)]
    pub api_keys: Option<String>,
    /// Unfinished (enqueued or processing) jobs accepted at most; beyond, a
    /// submission answers 429 with Retry-After.
    #[arg(long, env = "MORPHSPACE_MAX_QUEUE", default_value_t = 10_000)]
    pub max_queue: i64,
    /// Seconds a request may take to produce its response head (reading the
    /// body included) before it answers 503 `request_timeout`.
    #[arg(long, env = "MORPHSPACE_REQUEST_TIMEOUT", default_value_t = 60.0)]
    pub request_timeout: f64,
    /// Requests per second each tenant (or, running open, each client IP)
    /// may make to `/v1`; 0 means no limit. Beyond it: 429 with Retry-After.
    #[arg(long, env = "MORPHSPACE_RATE_LIMIT", default_value_t = 0)]
    pub rate_limit: u32,
    /// Requests a tenant may make at once above the rate (0: equal to the rate).
    #[arg(long, env = "MORPHSPACE_RATE_BURST", default_value_t = 0)]
    pub rate_burst: u32,
    /// Spaces each tenant may keep; beyond, registering answers 403
    /// `space_quota_exceeded`.
    #[arg(long, env = "MORPHSPACE_MAX_SPACES", default_value_t = 10_000)]
    pub max_spaces: i64,
    /// Register the example spaces (polygons, images, a mesh family) if absent.
    #[arg(long, env = "MORPHSPACE_DEMO")]
    pub demo: bool,
    /// Fault injection for tests: every analysis panics.
    #[arg(skip)]
    #[doc(hidden)]
    pub fault_panic_jobs: bool,
    /// Log format.
    #[arg(long, env = "MORPHSPACE_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
}

impl Config {
    /// A configuration for tests and embedding: the given database, a free
    /// port on 127.0.0.1, two workers.
    pub fn for_database(database: impl Into<String>) -> Config {
        Config {
            bind: "127.0.0.1:0".into(),
            database: database.into(),
            workers: Some(2),
            synchronous: Synchronous::Full,
            busy_timeout: 10.0,
            max_body: 64 * 1024 * 1024,
            lease_seconds: 30.0,
            max_attempts: 3,
            shutdown_grace: 10.0,
            fault_panic_jobs: false,
            max_queue: 10_000,
            request_timeout: 60.0,
            rate_limit: 0,
            rate_burst: 0,
            max_spaces: 10_000,
            demo: false,
            api_keys: None,
            log_format: LogFormat::Text,
        }
    }

    /// The burst allowance of the rate limit.
    pub fn burst(&self) -> u32 {
        if self.rate_burst == 0 {
            self.rate_limit
        } else {
            self.rate_burst
        }
    }

    /// Workers to run, at least 0 (0 runs no jobs: an API-only process).
    pub fn worker_count(&self) -> usize {
        self.workers.unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(2)
        })
    }
}
