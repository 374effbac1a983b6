//! morphspace-server: the HTTP face of morphspace-core, with state in SQLite
//! (one process) or PostgreSQL (N replicas).
//!
//! Data flows one way: `http::router` sends a request through its layers
//! (`auth`, `limits`, `metrics`, `idempotency`) to a handler in
//! `http::routes`, which decodes the request and calls a use case in
//! `service`; the use case decodes objects with `codec`, computes with the
//! core in the `compute` pool, and persists typed records through the
//! `store` seam; workers (`jobs`) claim
//! jobs from the store, run the core and write the outcome back; `relay`
//! acts on the store's signals from every replica. `state`
//! ties the pieces together; no module below it imports it, save the
//! handlers and the workers.

pub mod cache;
pub mod clock;
pub mod codec;
pub mod compute;
pub mod config;
pub mod cursor;
pub mod demo;
pub mod derived;
pub mod error;
pub mod http;
pub mod jobs;
pub mod keyed;
pub mod machine;
pub mod metrics;
pub mod problem;
pub mod relay;
pub mod running;
pub mod service;
pub mod state;
pub mod store;
pub mod tenant;
pub mod webhooks;

use std::net::SocketAddr;
use std::sync::Arc;

use tokio::sync::watch;
use tokio::task::JoinHandle;

pub use config::Config;
use http::{auth, idempotency, router, serve};
pub use state::AppState;

/// A running service: its address and the means to stop it.
pub struct Server {
    /// The bound address (useful with port 0).
    pub addr: SocketAddr,
    /// The address of `/metrics`, when `--metrics-bind` gave it its own.
    pub metrics_addr: Option<SocketAddr>,
    /// Shared state (tests use its store).
    pub state: Arc<AppState>,
    /// The routes served, with their methods.
    pub routes: Vec<router::Route>,
    stop: watch::Sender<bool>,
    http: JoinHandle<()>,
    /// The claimer, which runs the jobs (`jobs::worker::run`).
    claimer: JoinHandle<()>,
    /// The webhook delivery loop (`webhooks::run`).
    deliveries: JoinHandle<()>,
    expiry: JoinHandle<()>,
    relay: JoinHandle<()>,
    metrics: Option<JoinHandle<()>>,
}

/// Opens the database, runs migrations, binds and starts serving and
/// working. Returns once the socket is listening. Jobs left `processing` by a
/// process that died are reclaimed by any worker once their lease expires.
pub async fn start(mut config: Config) -> Result<Server, Box<dyn std::error::Error + Send + Sync>> {
    // The demo is a local service: the README's walk-through registers a
    // webhook receiver on 127.0.0.1, which the address guard would refuse.
    if config.demo && !config.webhook_allow_private {
        tracing::warn!("--demo: webhooks are delivered to private addresses too");
        config.webhook_allow_private = true;
    }
    return_large_blocks_to_the_system();
    let keys = auth::Keys::parse(config.api_keys.as_deref())?;
    let busy = std::time::Duration::from_secs_f64(config.busy_timeout.max(0.0));
    let durability = match config.synchronous {
        config::Synchronous::Full => store::sqlite::Durability::Full,
        config::Synchronous::Normal => store::sqlite::Durability::Normal,
    };
    // `postgres://` (or `postgresql://`) selects the PostgreSQL backend;
    // anything else is SQLite, the embedded default.
    let postgres = ["postgres://", "postgresql://"]
        .iter()
        .any(|p| config.database.starts_with(p));
    let store: store::SharedStore = if postgres {
        Arc::new(store::postgres::PgStore::open_with(&config.database, busy).await?)
    } else {
        Arc::new(store::sqlite::SqliteStore::open_with(&config.database, durability, busy).await?)
    };
    let listener = tokio::net::TcpListener::bind(&config.bind).await?;
    let addr = listener.local_addr()?;
    let (stop, stopped) = watch::channel(false);
    let cursor_key = store
        .setting("cursor_key")
        .await?
        .ok_or("no cursor_key setting")?;
    let gate = auth::Gate {
        keys: Arc::new(keys),
        failures: Default::default(),
    };
    // Subscribed before anything can publish, so no signal is missed.
    let signals = store.subscribe();
    let state = Arc::new(AppState::new(store, config.clone(), cursor_key, gate));
    let relay = tokio::spawn(relay::follow(state.clone(), signals));
    let claimer = tokio::spawn(jobs::worker::run(state.clone(), stopped.clone()));
    let deliveries = tokio::spawn(webhooks::run(state.clone(), stopped.clone()));
    if state.gate.keys.is_open() {
        tracing::warn!(
            "no API keys configured (--api-keys): the service runs open, one tenant for all"
        );
    }
    if config.demo {
        let added = demo::register(&state, state.gate.keys.first_tenant())
            .await
            .map_err(|e| format!("registering the demo spaces: {e:?}"))?;
        tracing::info!(added, "demo spaces registered");
    }
    let (idem, store) = (state.idempotency.clone(), state.store.clone());
    let expiry = tokio::spawn(async move {
        tokio::join!(idempotency::expire_keys(idem), sweep_base_parts(store));
    });
    let (router, routes) = router::router_and_routes(state.clone());
    let fd_limit = serve::raise_fd_limit();
    let limits = serve::ConnLimits {
        header_timeout: std::time::Duration::from_secs_f64(config.header_timeout.max(0.001)),
        idle_timeout: std::time::Duration::from_secs_f64(config.idle_timeout.max(0.001)),
        max_connections: config
            .max_connections
            .unwrap_or_else(|| serve::default_max_connections(fd_limit)),
        shutdown_grace: std::time::Duration::from_secs_f64(config.shutdown_grace.max(0.0)),
    };
    let http = tokio::spawn(serve::serve(listener, router, limits, stopped.clone()));
    let mut metrics_addr = None;
    let metrics = match &config.metrics_bind {
        Some(bind) => {
            let listener = tokio::net::TcpListener::bind(bind).await?;
            metrics_addr = Some(listener.local_addr()?);
            tracing::info!(addr = %listener.local_addr()?, "metrics on their own address");
            Some(tokio::spawn(serve::serve(
                listener,
                router::metrics_router(state.clone()),
                limits,
                stopped.clone(),
            )))
        }
        None => None,
    };
    tracing::info!(%addr, database = %config.database, workers = config.worker_count(), "morphspace listening on http://{addr}");
    Ok(Server {
        addr,
        metrics_addr,
        state,
        routes,
        stop,
        http,
        claimer,
        deliveries,
        expiry,
        relay,
        metrics,
    })
}

/// Fixes glibc's mmap threshold at 1 MiB. By default it rises with every
/// large block freed (up to 32 MiB), after which bodies, bases and results
/// of many MB come from the heap arenas, and freed they stay resident for
/// good (docs/measurements.md). Blocks of 1 MiB and more are mapped and
/// unmapped on their own instead.
fn return_large_blocks_to_the_system() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator tunables; it is called before the
    // service allocates its large blocks, and any time is allowed.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
}

impl Server {
    /// Base URL, such as `http://127.0.0.1:41234`.
    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// Stops intake, lets in-flight requests finish and running jobs finish
    /// within the grace period, then stops the workers and hands the jobs
    /// they still hold back to the queue.
    pub async fn shutdown(self) {
        let _ = self.stop.send(true);
        let _ = self.http.await;
        if let Some(m) = self.metrics {
            let _ = m.await;
        }
        // Aborted tasks are awaited, so that the connections they hold go
        // back to the pool before it closes: a task still unwinding holds
        // its SQLite handle past `close`.
        self.expiry.abort();
        let _ = self.expiry.await;
        // Attempts in flight are dropped; their leases expire and any
        // replica attempts them again.
        self.deliveries.abort();
        let _ = self.deliveries.await;
        let grace = std::time::Duration::from_secs_f64(self.state.config.shutdown_grace);
        let deadline = tokio::time::Instant::now() + grace;
        let mut claimer = self.claimer;
        if tokio::time::timeout_at(deadline, &mut claimer)
            .await
            .is_err()
        {
            claimer.abort();
            let _ = claimer.await;
        }
        match self
            .state
            .store
            .release(&jobs::worker::owner(&self.state))
            .await
        {
            // Another replica's workers may take them now.
            Ok(n) if n > 0 => self.state.store.publish(store::Signal::Enqueued),
            Ok(_) => {}
            Err(e) => {
                tracing::warn!(error = %e, "could not hand jobs back to the queue; their leases will expire")
            }
        }
        self.relay.abort();
        let _ = self.relay.await;
        self.state.store.close().await;
    }

    /// Serves until SIGTERM or Ctrl-C, then shuts down gracefully.
    pub async fn run_until_signal(self) {
        let ctrl_c = tokio::signal::ctrl_c();
        #[cfg(unix)]
        {
            let mut term =
                tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
                    .expect("install SIGTERM handler");
            tokio::select! {
                _ = ctrl_c => {},
                _ = term.recv() => {},
            }
        }
        #[cfg(not(unix))]
        let _ = ctrl_c.await;
        tracing::info!("shutting down");
        self.shutdown().await;
    }
}

/// Deletes orphaned parts of bases every ten minutes, until the process ends.
async fn sweep_base_parts(store: store::SharedStore) {
    let mut every = tokio::time::interval(std::time::Duration::from_secs(600));
    loop {
        every.tick().await;
        if let Err(e) = store.sweep_base_parts().await {
            tracing::warn!(error = %e, "could not sweep orphaned parts of bases");
        }
    }
}
