//! The HTTP accept loop: hyper's HTTP/1 server with the limits a public
//! service needs, which `axum::serve` does not expose.
//!
//! What is cut off, and when (also in the README):
//! - a connection that has not sent a request's headers within
//!   `--header-timeout` seconds (a slowloris trickling one header every few
//!   seconds) is closed; hyper's timer also starts while a keep-alive
//!   connection waits for its next request;
//! - a connection with no handler running and no byte moving either way for
//!   `--idle-timeout` seconds is closed: an idle keep-alive connection, and a
//!   client that stops reading its response (its buffered response is freed);
//! - at `--max-connections` open connections a new one evicts the
//!   connection idle longest (or, with none idle, is closed at once), so
//!   that the process never runs out of file descriptors (`accept` failing
//!   with EMFILE stalled every client, `/healthz` included).
//!
//! Bodies are bounded by `--max-body` and whole requests by
//! `--request-timeout` (both in the router).

use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::extract::ConnectInfo;
use axum::Router;
use hyper_util::rt::{TokioIo, TokioTimer};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::watch;
use tower_service::Service;

/// The limits of the accept loop.
#[derive(Debug, Clone, Copy)]
pub struct ConnLimits {
    pub header_timeout: Duration,
    pub idle_timeout: Duration,
    pub max_connections: usize,
    /// At shutdown, how long open connections get to finish their requests
    /// before they are closed.
    pub shutdown_grace: Duration,
}

/// What one connection's watchdog looks at: when a byte last moved, and how
/// many handlers are running on it.
struct Activity {
    born: Instant,
    last_io_ms: AtomicU64,
    handlers: AtomicUsize,
}

impl Activity {
    fn touch(&self) {
        self.last_io_ms
            .store(self.born.elapsed().as_millis() as u64, Ordering::Relaxed);
    }

    fn quiet_for(&self) -> Duration {
        let now = self.born.elapsed().as_millis() as u64;
        Duration::from_millis(now.saturating_sub(self.last_io_ms.load(Ordering::Relaxed)))
    }
}

/// A TCP stream that records when bytes move.
struct Watched {
    inner: TcpStream,
    activity: Arc<Activity>,
}

impl AsyncRead for Watched {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<std::io::Result<()>> {
        let before = buf.filled().len();
        let r = Pin::new(&mut self.inner).poll_read(cx, buf);
        if buf.filled().len() > before {
            self.activity.touch();
        }
        r
    }
}

impl AsyncWrite for Watched {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<std::io::Result<usize>> {
        let r = Pin::new(&mut self.inner).poll_write(cx, buf);
        if matches!(r, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.touch();
        }
        r
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[std::io::IoSlice<'_>],
    ) -> Poll<std::io::Result<usize>> {
        let r = Pin::new(&mut self.inner).poll_write_vectored(cx, bufs);
        if matches!(r, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.touch();
        }
        r
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

/// Counts a running handler while it runs.
struct Handling(Arc<Activity>);

impl Drop for Handling {
    fn drop(&mut self) {
        self.0.handlers.fetch_sub(1, Ordering::Relaxed);
        self.0.touch();
    }
}

/// The open connections, so that a new one at the cap can evict the one
/// that has been idle longest.
///
/// An evicted connection leaves `open` at once, not when its task ends:
/// left in, it stayed the idlest, and a burst of new connections all
/// "evicted" the same one while the count grew past the cap (1100 idle
/// sockets took every descriptor under a cap of 500). Until its task has
/// closed its socket it is counted in `closing`: open sockets stay within
/// the cap and the `EVICTING_MOST` being closed (the default cap leaves a
/// reserve of 128 descriptors below the limit).
#[derive(Default)]
struct Registry {
    next: u64,
    open: std::collections::HashMap<u64, Arc<Handle>>,
    closing: usize,
}

/// What the accept loop holds of a connection.
struct Handle {
    activity: Arc<Activity>,
    close: tokio::sync::Notify,
    /// Taken out of the registry's `open` to make room (see [`Registry`]).
    evicted: std::sync::atomic::AtomicBool,
}

/// Evicted connections still closing at most: beyond, a new connection is
/// closed at once rather than pushing the count of sockets past the cap.
const EVICTING_MOST: usize = 64;

/// Serves `router` on `listener` until `stop` turns true, then lets open
/// connections finish their requests (graceful shutdown) and returns.
///
/// At `max_connections`, a new connection evicts the open one that has sat
/// idle (no handler running) the longest; with none idle, the new one is
/// closed. So idle sockets, however many a client opens, never lock out a
/// client that has a request to make.
pub async fn serve(
    listener: TcpListener,
    router: Router,
    limits: ConnLimits,
    mut stop: watch::Receiver<bool>,
) {
    let registry = Arc::new(std::sync::Mutex::new(Registry::default()));
    let closed = Arc::new(tokio::sync::Notify::new());
    loop {
        let (stream, peer) = tokio::select! {
            r = listener.accept() => match r {
                Ok(c) => c,
                Err(e) => {
                    // EMFILE and friends: wait a moment rather than spin.
                    tracing::warn!(error = %e, "accept failed");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            _ = stopped(&mut stop) => break,
        };
        let activity = Arc::new(Activity {
            born: Instant::now(),
            last_io_ms: AtomicU64::new(0),
            handlers: AtomicUsize::new(0),
        });
        let handle = Arc::new(Handle {
            activity: activity.clone(),
            close: tokio::sync::Notify::new(),
            evicted: Default::default(),
        });
        let id = {
            let mut reg = registry.lock().expect("connection registry");
            let max = limits.max_connections.max(1);
            if reg.open.len() + reg.closing >= max {
                let victim = (reg.closing < EVICTING_MOST)
                    .then(|| {
                        reg.open
                            .iter()
                            .filter(|(_, h)| h.activity.handlers.load(Ordering::Relaxed) == 0)
                            .max_by_key(|(_, h)| h.activity.quiet_for())
                            .map(|(id, _)| *id)
                    })
                    .flatten();
                match victim.and_then(|v| reg.open.remove(&v)) {
                    Some(v) => {
                        v.evicted.store(true, Ordering::SeqCst);
                        reg.closing += 1;
                        v.close.notify_one();
                    }
                    None => {
                        tracing::warn!(%peer, max, "every connection is busy or closing; closing a new one");
                        continue;
                    }
                }
            }
            reg.next += 1;
            let id = reg.next;
            reg.open.insert(id, handle.clone());
            id
        };
        let _ = stream.set_nodelay(true);
        let router = router.clone();
        let stop = stop.clone();
        let (registry, closed) = (registry.clone(), closed.clone());
        tokio::spawn(async move {
            connection(stream, peer, router, limits, stop, handle.clone()).await;
            let mut reg = registry.lock().expect("connection registry");
            if handle.evicted.load(Ordering::SeqCst) {
                reg.closing -= 1;
            } else {
                reg.open.remove(&id);
            }
            drop(reg);
            closed.notify_waiters();
        });
    }
    // Wait for the open connections to finish (each shuts down gracefully),
    // at most the grace period: an event stream of a job that is handed back
    // to the queue at shutdown would never end, and shutdown would hang.
    let deadline = Instant::now() + limits.shutdown_grace;
    loop {
        let wait = closed.notified();
        {
            let reg = registry.lock().expect("connection registry");
            if reg.open.is_empty() && reg.closing == 0 {
                return;
            }
            if Instant::now() >= deadline {
                for h in reg.open.values() {
                    h.close.notify_one();
                }
            }
        }
        let _ = tokio::time::timeout(Duration::from_millis(100), wait).await;
    }
}

async fn connection(
    stream: TcpStream,
    peer: SocketAddr,
    router: Router,
    limits: ConnLimits,
    mut stop: watch::Receiver<bool>,
    handle: Arc<Handle>,
) {
    let activity = handle.activity.clone();
    let io = TokioIo::new(Watched {
        inner: stream,
        activity: activity.clone(),
    });
    let act = activity.clone();
    let service =
        hyper::service::service_fn(move |mut req: hyper::Request<hyper::body::Incoming>| {
            req.extensions_mut().insert(ConnectInfo(peer));
            act.handlers.fetch_add(1, Ordering::Relaxed);
            let handling = Handling(act.clone());
            let mut router = router.clone();
            async move {
                let resp = router.call(req.map(axum::body::Body::new)).await;
                drop(handling);
                resp
            }
        });
    let mut builder = hyper::server::conn::http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .keep_alive(true);
    let conn = builder.serve_connection(io, service).with_upgrades();
    tokio::pin!(conn);
    let check = (limits.idle_timeout / 4).clamp(Duration::from_millis(50), Duration::from_secs(1));
    let mut ticker = tokio::time::interval(check);
    let mut stopping = false;
    loop {
        tokio::select! {
            r = conn.as_mut() => {
                if let Err(e) = r {
                    tracing::debug!(%peer, error = %e, "connection ended with an error");
                }
                return;
            }
            _ = ticker.tick() => {
                if activity.handlers.load(Ordering::Relaxed) == 0
                    && activity.quiet_for() >= limits.idle_timeout
                {
                    tracing::debug!(%peer, "closing an idle connection");
                    return;
                }
            }
            _ = handle.close.notified() => {
                tracing::debug!(%peer, "closing a connection (room for a new one, or shutdown)");
                return;
            }
            _ = stopped(&mut stop), if !stopping => {
                stopping = true;
                conn.as_mut().graceful_shutdown();
            }
        }
    }
}

/// Resolves once `stop` is true (or its sender is gone).
async fn stopped(stop: &mut watch::Receiver<bool>) {
    let _ = stop.wait_for(|s| *s).await;
}

/// Raises the soft limit on open files to the hard limit, so that the
/// connection cap, not the default 1024, is what bounds clients. Returns the
/// soft limit in force afterwards.
pub fn raise_fd_limit() -> u64 {
    // SAFETY: getrlimit and setrlimit only read and write the struct given.
    unsafe {
        let mut lim = libc::rlimit {
            rlim_cur: 0,
            rlim_max: 0,
        };
        if libc::getrlimit(libc::RLIMIT_NOFILE, &mut lim) != 0 {
            return 1024;
        }
        if lim.rlim_cur < lim.rlim_max {
            let raised = libc::rlimit {
                rlim_cur: lim.rlim_max,
                rlim_max: lim.rlim_max,
            };
            if libc::setrlimit(libc::RLIMIT_NOFILE, &raised) == 0 {
                lim.rlim_cur = lim.rlim_max;
            }
        }
        lim.rlim_cur
    }
}

/// The connection cap for a file-descriptor limit: a reserve of 128 for the
/// database, the pool's files and the process itself.
pub fn default_max_connections(fd_limit: u64) -> usize {
    (fd_limit.saturating_sub(128) as usize).clamp(16, 100_000)
}
