//! `spawn_app` and helpers: the real app on 127.0.0.1:0 with a database of
//! its own, driven over HTTP; responses checked against openapi.yaml.
//!
//! The database is a fresh SQLite file, or, with
//! `MORPHSPACE_TEST_DATABASE=postgres`, a fresh database on the test
//! PostgreSQL (see [`database`]): the whole suite runs on either backend.

pub mod database;
mod png_files;
pub use png_files::*;
pub mod spec;
pub mod tls_cluster;

pub use database::{temp_database, Scratch};

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use morphspace_server::{Config, Server};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reqwest::{Client, Response, StatusCode};
use serde_json::{json, Value};

/// A running app, its client and its temp directory and database (kept
/// alive).
pub struct TestApp {
    pub server: Option<Server>,
    pub url: String,
    pub client: Client,
    pub dir: Scratch,
    pub database: String,
    pub spec: spec::Spec,
}

/// Starts the app with `workers` workers on a fresh database.
pub async fn spawn_app(workers: usize) -> TestApp {
    let (dir, database) = temp_database();
    spawn_on(dir, database, workers, None).await
}

/// Whether an external tool a test drives is there. Without it the test is
/// skipped, unless `MORPHSPACE_REQUIRE_TOOLS=1` (set by tests/run.sh), where
/// it fails. A skip is said on stderr, which cargo captures, and added to
/// the file [`SKIPS`], which tests/run.sh prints in its summary.
pub fn tool_ready(ready: bool, what: &str) -> bool {
    if !ready {
        assert!(
            std::env::var("MORPHSPACE_REQUIRE_TOOLS").as_deref() != Ok("1"),
            "{what} is missing"
        );
        let test = std::thread::current()
            .name()
            .unwrap_or("a test")
            .to_string();
        eprintln!("SKIPPED {test}: {what} is missing");
        use std::io::Write;
        if let Ok(mut f) = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(SKIPS)
        {
            let _ = writeln!(f, "{test}: {what} is missing");
        }
    }
    ready
}

/// Where skipped tests are listed, one line each (see [`tool_ready`]).
pub const SKIPS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../target/skipped-tests.txt"
);

/// Whether this process should run the test `name` itself: true in a
/// process of its own, started here for it (the test binary again, filtered
/// to that one test). Tests that measure the process (its RSS, its peak
/// memory) need one where no other test runs; in the shared test binary
/// they re-run themselves alone and check that run's exit status.
pub fn in_own_process(name: &str) -> bool {
    const ALONE: &str = "MORPHSPACE_TEST_ALONE";
    if std::env::var(ALONE).as_deref() == Ok(name) {
        return true;
    }
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args([name, "--exact", "--test-threads=1", "--nocapture"])
        .env(ALONE, name)
        .status()
        .unwrap();
    assert!(status.success(), "{name} failed in its own process");
    false
}

/// Three 2-D mesh bases on an `n x n` vertex grid whose vertex (i, j) sits
/// at (sx i / dx, j / dy): the grid, the grid bent by `bend` radians per unit
/// of x, and the grid sheared by `shear`; with the grid's faces.
pub fn bent_strip(
    n: usize,
    (sx, dx): (f64, f64),
    dy: f64,
    bend: f64,
    shear: f64,
) -> (Vec<Vec<[f64; 2]>>, Vec<[usize; 3]>) {
    let grid: Vec<[f64; 2]> = (0..n * n)
        .map(|k| [sx * (k % n) as f64 / dx, (k / n) as f64 / dy])
        .collect();
    let bent = grid
        .iter()
        .map(|p| {
            [
                p[0] * (bend * p[0]).cos() - p[1] * (bend * p[0]).sin(),
                p[0] * (bend * p[0]).sin() + p[1] * (bend * p[0]).cos(),
            ]
        })
        .collect();
    let sheared = grid.iter().map(|p| [p[0] + shear * p[1], p[1]]).collect();
    (
        vec![grid, bent, sheared],
        morphspace_server::demo::grid_faces(n),
    )
}

/// Starts the app on the given database (for restarts).
pub async fn spawn_on(
    dir: Scratch,
    database: String,
    workers: usize,
    max_body: Option<usize>,
) -> TestApp {
    spawn_with(dir, database, |c| {
        c.workers = Some(workers);
        if let Some(m) = max_body {
            c.max_body = m;
        }
    })
    .await
}

/// Starts the app on the given database with a configuration changed by `configure`.
pub async fn spawn_with(
    dir: impl Into<Scratch>,
    database: String,
    configure: impl FnOnce(&mut Config),
) -> TestApp {
    let dir = dir.into();
    let mut config = Config::for_database(database.clone());
    configure(&mut config);
    let server = morphspace_server::start(config).await.expect("app starts");
    TestApp {
        url: server.url(),
        server: Some(server),
        client: Client::new(),
        dir,
        database,
        spec: spec::Spec::load(),
    }
}

impl TestApp {
    /// The in-process server's `/metrics` text, counters only (no gauges
    /// read from the store).
    pub fn metrics_text(&self) -> String {
        let server = self.server.as_ref().expect("an in-process server");
        server.state.metrics.render(&Default::default())
    }

    /// Stops the app and hands back its directory and database for a restart.
    pub async fn stop(mut self) -> (Scratch, String) {
        if let Some(s) = self.server.take() {
            s.shutdown().await;
        }
        (self.dir, self.database)
    }

    /// Runs `sql` (with `$n` parameters bound to `args`) on the app's
    /// database behind the store's back, for checks and faults; the first
    /// column of each row it returns, as text.
    pub async fn sql(&self, sql: &str, args: &[&str]) -> Vec<String> {
        database::sql(&self.database, sql, args).await
    }

    /// Asserts that the queue counters that submissions read (`tenant_queue`,
    /// kept by triggers) agree, tenant by tenant, with a count of the jobs
    /// themselves.
    pub async fn assert_queue_counted(&self) {
        database::assert_queue_counted(&self.database).await;
    }

    /// POSTs `body` as JSON to `path`.
    pub async fn post_json(&self, path: &str, body: &Value) -> Response {
        self.client
            .post(format!("{}{path}", self.url))
            .json(body)
            .send()
            .await
            .unwrap()
    }

    /// POSTs JSON and returns status and body (JSON or problem+json),
    /// checked against the spec for `template`.
    pub async fn post(&self, template: &str, path: &str, body: &Value) -> (StatusCode, Value) {
        let r = self.post_json(path, body).await;
        self.checked("post", template, r).await
    }

    /// GETs and returns status and JSON body, checked against the spec.
    pub async fn get(&self, template: &str, path: &str) -> (StatusCode, Value) {
        let r = self.get_raw(path).await;
        self.checked("get", template, r).await
    }

    /// GETs `path` without checking the body (HTML, files, health).
    pub async fn get_raw(&self, path: &str) -> Response {
        self.client
            .get(format!("{}{path}", self.url))
            .send()
            .await
            .unwrap()
    }

    /// POSTs JSON to `path` and returns status, content type and bytes
    /// (for non-JSON answers: PNG, SVG, glTF).
    pub async fn post_raw(&self, path: &str, body: &Value) -> (u16, String, Vec<u8>) {
        let r = self.post_json(path, body).await;
        let status = r.status().as_u16();
        let ctype = r.headers()["content-type"].to_str().unwrap().to_string();
        (status, ctype, r.bytes().await.unwrap().to_vec())
    }

    /// Validates a JSON response against the spec and returns it.
    pub async fn checked(&self, method: &str, template: &str, r: Response) -> (StatusCode, Value) {
        let status = r.status();
        let ctype = r
            .headers()
            .get("content-type")
            .map(|v| v.to_str().unwrap().to_string())
            .unwrap_or_default();
        let body: Value = if status == StatusCode::NO_CONTENT {
            Value::Null
        } else {
            let text = r.text().await.unwrap();
            serde_json::from_str(&text)
                .unwrap_or_else(|_| panic!("{method} {template}: not JSON ({status}): {text}"))
        };
        if status.is_client_error() || status.is_server_error() {
            assert_eq!(
                ctype, "application/problem+json",
                "{method} {template} {status}"
            );
        }
        self.spec
            .check(method, template, status.as_u16(), &ctype, &body);
        (status, body)
    }

    /// One `/v1/morph` of `kind` by `morph`, asserting 200; the object.
    pub async fn morph(&self, kind: &str, morph: &str, a: &Value, b: &Value, t: f64) -> Value {
        let body = json!({ "kind": kind, "morph": morph, "a": a, "b": b, "t": t });
        let (s, v) = self.post("/v1/morph", "/v1/morph", &body).await;
        assert_eq!(s, StatusCode::OK, "{v}");
        v["object"].clone()
    }

    /// The property check of space `id` (asserting 200).
    pub async fn properties(&self, id: &str) -> Value {
        let (s, p) = self
            .get(
                "/v1/spaces/{id}/properties",
                &format!("/v1/spaces/{id}/properties"),
            )
            .await;
        assert_eq!(s, StatusCode::OK, "{p}");
        p
    }

    /// Registers a space and returns its JSON (asserting 201).
    pub async fn create_space(&self, body: Value) -> Value {
        let (s, v) = self.post("/v1/spaces", "/v1/spaces", &body).await;
        assert_eq!(s, StatusCode::CREATED, "{v}");
        v
    }

    /// Submits an analysis and returns the job (asserting 202).
    pub async fn submit(&self, space_id: &str, body: Value) -> Value {
        let (s, v) = self
            .post(
                "/v1/spaces/{id}/analyses",
                &format!("/v1/spaces/{space_id}/analyses"),
                &body,
            )
            .await;
        assert_eq!(s, StatusCode::ACCEPTED, "{v}");
        v
    }

    /// Polls a job until it leaves enqueued/processing (at most 30 s).
    pub async fn wait_job(&self, job_id: &str) -> Value {
        for _ in 0..600 {
            let (s, j) = self
                .get("/v1/jobs/{id}", &format!("/v1/jobs/{job_id}"))
                .await;
            assert_eq!(s, StatusCode::OK);
            if !matches!(j["status"].as_str(), Some("enqueued" | "processing")) {
                return j;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        panic!("job {job_id} did not finish in 30 s");
    }
}

/// Starts the `morphspace` binary on `db` and returns it with its base URL,
/// read from its JSON start-up log line; `flags` are added to `serve`'s.
pub fn start_binary(db: &str, flags: &[&str]) -> (Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_morphspace"))
        .args([
            "serve",
            "--bind",
            "127.0.0.1:0",
            "--database",
            db,
            "--log-format",
            "json",
        ])
        .args(flags)
        .env("RUST_LOG", "info")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start morphspace");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let deadline = Instant::now() + Duration::from_secs(30);
    let url = loop {
        assert!(Instant::now() < deadline, "no start-up line");
        let line = lines.next().expect("log line").unwrap();
        let v: Value = serde_json::from_str(&line).unwrap_or(Value::Null);
        if let Some(addr) = v["fields"]["addr"].as_str() {
            break format!("http://{addr}");
        }
    };
    // Keep draining the log so that the child never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    (child, url)
}

/// A vector object.
pub fn vector(values: &[f64]) -> Value {
    json!({ "values": values })
}

/// Values of a JSON number array.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A `/proc/self/status` memory field (`VmRSS:`, `VmHWM:`) in bytes; 0
/// where there is none.
/// Resident memory once the allocator has handed back what it keeps free
/// (glibc keeps freed pages; that is not a leak).
pub fn settled_rss() -> u64 {
    // SAFETY: malloc_trim only walks the allocator's own free lists.
    unsafe {
        libc::malloc_trim(0);
    }
    status_bytes("VmRSS:")
}

/// What glibc's allocator holds: in use, free, and mapped apart (the large
/// blocks, each of which a live value holds).
pub fn malloc_report() -> String {
    // SAFETY: mallinfo2 only reads the allocator's counters.
    let mi = unsafe { libc::mallinfo2() };
    format!(
        "malloc: in use {} MB, free {} MB, mmapped {} MB",
        mi.uordblks >> 20,
        mi.fordblks >> 20,
        mi.hblkhd >> 20
    )
}

pub fn status_bytes(key: &str) -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<u64>().ok())
        .unwrap_or(0)
        * 1024
}

/// `n` random bases of `d` values from `seed`.
pub fn random_bases(seed: u64, n: usize, d: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| (0..d).map(|_| rng.gen_range(-1.0..1.0)).collect())
        .collect()
}

/// Independent least squares by nalgebra's SVD of [B1 - B0, ...]: the
/// coordinates nearest to `c` and the residual norm.
pub fn lstsq(bases: &[Vec<f64>], c: &[f64]) -> (Vec<f64>, f64) {
    let d = c.len();
    let a = DMatrix::from_fn(d, bases.len() - 1, |r, j| bases[j + 1][r] - bases[0][r]);
    let rhs = DVector::from_iterator(d, c.iter().zip(&bases[0]).map(|(x, y)| x - y));
    let x = a.clone().svd(true, true).solve(&rhs, 1e-12).unwrap();
    let r = (&a * &x - &rhs).norm();
    (x.iter().copied().collect(), r)
}

/// A vector space's registration body.
pub fn vector_space(bases: &[Vec<f64>]) -> Value {
    json!({ "name": "test", "kind": "vector", "bases": bases.iter().map(|b| vector(b)).collect::<Vec<_>>() })
}

/// The 99th percentile of `samples`.
pub fn p99(samples: &mut [Duration]) -> Duration {
    samples.sort();
    samples[(samples.len() * 99 / 100).min(samples.len() - 1)]
}

/// `/healthz`'s p99 over `n` requests one after another, 20 ms apart: the
/// idle baseline that a latency under load is held to, measured in the same
/// run (a test never asserts an absolute latency).
pub async fn idle_health_p99(client: &Client, url: &str, n: usize) -> Duration {
    let mut samples = Vec::with_capacity(n);
    for _ in 0..n {
        let t = Instant::now();
        let r = client.get(format!("{url}/healthz")).send().await.unwrap();
        assert_eq!(r.status(), 200);
        samples.push(t.elapsed());
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    p99(&mut samples)
}

/// Holds `got` to `factor` times `baseline`, the baseline taken as at least
/// 1 ms (the resolution of a loopback request's scheduling): both figures
/// are in the message.
pub fn assert_within_multiple(what: &str, got: Duration, baseline: Duration, factor: u32) {
    let bound = baseline.max(Duration::from_millis(1)) * factor;
    eprintln!("{what}: {got:?}, bound {bound:?} ({factor} x baseline {baseline:?})");
    assert!(
        got <= bound,
        "{what}: {got:?} is over {factor} x the baseline of {baseline:?} measured in this run"
    );
}

/// A port free on 127.0.0.1 when asked (for a process that binds it itself).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .unwrap()
        .port()
}
