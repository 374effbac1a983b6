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
    /// Database URL: `sqlite://path.db` (created if missing) or
    /// `postgres://user@host/db` (replicas share it).
    #[arg(
        long,
        env = "MORPHSPACE_DATABASE",
        default_value = "sqlite://morphspace.db"
    )]
    pub database: String,
    /// SQLite synchronous mode: `full` makes every 202 a promise that the job
    /// is on disk (its cost: BENCHMARKS.md).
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
    /// Values (f64 numbers) one object may hold; a PNG is checked against it
    /// from its header, before its pixels are decoded. Beyond: 413.
    #[arg(long, env = "MORPHSPACE_MAX_OBJECT_VALUES", default_value_t = 1 << 25)]
    pub max_object_values: usize,
    /// Objects one batch analysis may hold (`objects`, on `/analyze` and
    /// `/analyses`); beyond, 422. A batch's values together are bounded by
    /// `--max-space-values` too.
    #[arg(long, env = "MORPHSPACE_MAX_BATCH", default_value_t = 10_000)]
    pub max_batch: usize,
    /// Values all bases of one space may hold together. Beyond: 413.
    #[arg(long, env = "MORPHSPACE_MAX_SPACE_VALUES", default_value_t = 1 << 27)]
    pub max_space_values: usize,
    /// Bytes of bases and precomputation the in-memory space cache keeps;
    /// the least recently used spaces beyond it are dropped (and reloaded
    /// from the database when asked for). Default: a quarter of the memory
    /// the process may use (its cgroup's limit, or the machine's).
    #[arg(long, env = "MORPHSPACE_CACHE_BYTES")]
    pub cache_bytes: Option<usize>,
    /// Request-time computations run at once (default: the number of cores).
    #[arg(long, env = "MORPHSPACE_COMPUTE_THREADS")]
    pub compute_threads: Option<usize>,
    /// Computations that may wait for a thread; beyond, 503 `compute_busy`.
    #[arg(long, env = "MORPHSPACE_COMPUTE_QUEUE", default_value_t = 64)]
    pub compute_queue: usize,
    /// Estimated working memory, in bytes, of all request-time computations
    /// at once; a request waits for its share, and one larger than all of it
    /// is refused 413. Default: half of the memory the process may use (its
    /// cgroup's limit, or the machine's).
    #[arg(long, env = "MORPHSPACE_MAX_INFLIGHT_BYTES")]
    pub max_inflight_bytes: Option<usize>,
    /// Longest `max_seconds` an analysis may ask for; beyond, 422.
    #[arg(long, env = "MORPHSPACE_MAX_JOB_SECONDS", default_value_t = 3600.0)]
    pub max_job_seconds: f64,
    /// Seconds a request for a derived view (`/properties`, `/modes`) waits
    /// for its computation before it answers 202 with `Location` and
    /// `Retry-After`; the computation goes on, and asking again joins it.
    #[arg(long, env = "MORPHSPACE_DERIVED_WAIT", default_value_t = 20.0)]
    pub derived_wait: f64,
    /// Seconds a derived view's computation goes on with no request waiting
    /// for it or asking again; then it is canceled.
    #[arg(long, env = "MORPHSPACE_DERIVED_LINGER", default_value_t = 30.0)]
    pub derived_linger: f64,
    /// Seconds a connection may take to send a request's headers.
    #[arg(long, env = "MORPHSPACE_HEADER_TIMEOUT", default_value_t = 10.0)]
    pub header_timeout: f64,
    /// Seconds a connection may sit with no request in flight and no bytes
    /// moving before it is closed (keep-alive idle, or a client that stops
    /// reading its response).
    #[arg(long, env = "MORPHSPACE_IDLE_TIMEOUT", default_value_t = 60.0)]
    pub idle_timeout: f64,
    /// Open connections at most (default: the file-descriptor limit less a
    /// reserve for the database and the pool); beyond, new ones are closed.
    #[arg(long, env = "MORPHSPACE_MAX_CONNECTIONS")]
    pub max_connections: Option<usize>,
    /// Serve `/metrics` on this address instead of the API's (an operator
    /// endpoint: it counts every tenant's jobs).
    #[arg(long, env = "MORPHSPACE_METRICS_BIND")]
    pub metrics_bind: Option<String>,
    /// Seconds an Idempotency-Key and its kept response are remembered.
    #[arg(
        long,
        env = "MORPHSPACE_IDEMPOTENCY_RETENTION",
        default_value_t = 86_400.0
    )]
    pub idempotency_retention: f64,
    /// Register the example spaces (polygons, images, a mesh family) if
    /// absent; a demo also delivers webhooks to private addresses (as
    /// --webhook-allow-private), for a receiver on the same machine.
    #[arg(long, env = "MORPHSPACE_DEMO")]
    pub demo: bool,
    /// Deliver webhooks to loopback, private, link-local and other
    /// non-public addresses too (tests, private deployments). Off, they are
    /// refused in the URL and after DNS resolution, also on redirects.
    #[arg(long, env = "MORPHSPACE_WEBHOOK_ALLOW_PRIVATE")]
    pub webhook_allow_private: bool,
    /// Failed delivery attempts in a row after which an endpoint is
    /// disabled (it says so, and its pending deliveries fail).
    #[arg(long, env = "MORPHSPACE_WEBHOOK_DISABLE_AFTER", default_value_t = 100)]
    pub webhook_disable_after: i64,
    /// How long a delivery is retried after its event, in seconds, before
    /// it fails for good.
    #[arg(
        long,
        env = "MORPHSPACE_WEBHOOK_RETRY_SECONDS",
        default_value_t = 86_400.0
    )]
    pub webhook_retry_seconds: f64,
    /// Seconds a settled (delivered or failed) delivery and its event are
    /// kept for the delivery log before they are deleted.
    #[arg(
        long,
        env = "MORPHSPACE_WEBHOOK_RETENTION",
        default_value_t = 259_200.0
    )]
    pub webhook_retention: f64,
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
            max_object_values: 1 << 25,
            max_space_values: 1 << 27,
            max_batch: 10_000,
            cache_bytes: None,
            compute_threads: None,
            compute_queue: 64,
            max_inflight_bytes: None,
            max_job_seconds: 3600.0,
            derived_wait: 20.0,
            derived_linger: 30.0,
            header_timeout: 10.0,
            idle_timeout: 60.0,
            max_connections: None,
            metrics_bind: None,
            idempotency_retention: 86_400.0,
            webhook_allow_private: false,
            webhook_disable_after: 100,
            webhook_retry_seconds: 86_400.0,
            webhook_retention: 259_200.0,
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

    /// Bytes the space cache keeps (`--cache-bytes`, or a quarter of the
    /// process's memory).
    pub fn cache_byte_count(&self) -> usize {
        self.cache_bytes
            .unwrap_or_else(|| (crate::machine::memory_bytes() / 4) as usize)
    }

    /// Working memory of request-time computations at once
    /// (`--max-inflight-bytes`, or half of the process's memory).
    pub fn inflight_byte_count(&self) -> usize {
        self.max_inflight_bytes
            .unwrap_or_else(|| (crate::machine::memory_bytes() / 2) as usize)
    }

    /// Request-time computations run at once.
    pub fn compute_thread_count(&self) -> usize {
        self.compute_threads.unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(2)
        })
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
