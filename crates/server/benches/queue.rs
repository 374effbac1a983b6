//! The job queue end to end, over HTTP, on both backends in one run:
//!
//! - throughput: a burst of tiny least-squares jobs (n = 3, d = 20), from
//!   the first submission until every job has succeeded, with SQLite (one
//!   process) and PostgreSQL with one and with two replicas;
//! - claim latency: the same jobs offered at a steady rate, and the time
//!   from `enqueued_at` to `started_at` of each (p50, p99);
//! - a deep queue: 20000 jobs submitted while no worker runs, the rate of
//!   the first 2000 submissions against the last 2000, then the drain;
//! - scaling: CPU-bound annealing jobs of a fixed number of morphs, one
//!   worker per replica, one replica against two.
//!
//! The load generator, the replicas and PostgreSQL share the machine, so
//! every figure is a lower bound for a deployment that does not.
//!
//! `cargo bench -p morphspace-server --bench queue` (PostgreSQL at
//! `MORPHSPACE_TEST_POSTGRES`, default `postgres://postgres@127.0.0.1:5432/postgres`).

use std::time::{Duration, Instant};

use morphspace_server::{Config, Server};
use serde_json::{json, Value};
use sqlx::{Connection, Executor};

/// Jobs in a burst; `MORPHSPACE_BENCH_BURST` sets another count.
fn burst_jobs() -> usize {
    std::env::var("MORPHSPACE_BENCH_BURST")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}
const CLIENTS: usize = 64;
/// Jobs waiting in the deep-queue run.
const DEEP: usize = 20_000;
const RATE: f64 = 200.0;
const RATE_SECONDS: f64 = 5.0;
const ANNEALING_JOBS: usize = 8;
const ANNEALING_MORPHS: usize = 8000;

fn admin() -> String {
    std::env::var("MORPHSPACE_TEST_POSTGRES")
        .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into())
}

/// A fresh database for one configuration: a SQLite file, or a PostgreSQL
/// database (dropped by [`drop_database`]).
async fn database(backend: &str, dir: &tempfile::TempDir, tag: &str) -> String {
    if backend == "sqlite" {
        return format!(
            "sqlite://{}",
            dir.path().join(format!("{tag}.db")).display()
        );
    }
    let name = format!("morphspace_bench_{tag}_{}", std::process::id());
    let mut c = sqlx::PgConnection::connect(&admin()).await.unwrap();
    c.execute(format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)").as_str())
        .await
        .unwrap();
    c.execute(format!("CREATE DATABASE {name}").as_str())
        .await
        .unwrap();
    format!("{}/{name}", admin().rsplit_once('/').unwrap().0)
}

async fn drop_database(url: &str) {
    if let Some((_, name)) = url
        .strip_prefix("postgres://")
        .and_then(|u| u.rsplit_once('/'))
    {
        let mut c = sqlx::PgConnection::connect(&admin()).await.unwrap();
        c.execute(format!("DROP DATABASE IF EXISTS {name} WITH (FORCE)").as_str())
            .await
            .unwrap();
    }
}

async fn replicas(db: &str, count: usize, workers: usize) -> Vec<Server> {
    let mut out = vec![];
    for _ in 0..count {
        let mut c = Config::for_database(db.to_string());
        c.workers = Some(workers);
        c.max_queue = 1_000_000;
        out.push(morphspace_server::start(c).await.unwrap());
    }
    out
}

/// (enqueued_at, started_at, finished_at) of every job, in seconds.
async fn times(db: &str) -> Vec<(f64, f64, f64)> {
    let sql = "SELECT enqueued_at, started_at, finished_at FROM jobs WHERE status = 'succeeded'";
    let rows: Vec<(String, String, String)> = if db.starts_with("sqlite") {
        let mut c = sqlx::SqliteConnection::connect(db).await.unwrap();
        sqlx::query_as(sql).fetch_all(&mut c).await.unwrap()
    } else {
        let mut c = sqlx::PgConnection::connect(db).await.unwrap();
        sqlx::query_as(sql).fetch_all(&mut c).await.unwrap()
    };
    // `2026-12-16T10:24:44.772Z` (UTC, milliseconds): seconds since the
    // start of the month, enough for differences within one run.
    let t = |s: &str| {
        let num = |r: std::ops::Range<usize>| s[r].parse::<f64>().unwrap();
        let seconds = s[17..].trim_end_matches('Z').parse::<f64>().unwrap();
        num(8..10) * 86400.0 + num(11..13) * 3600.0 + num(14..16) * 60.0 + seconds
    };
    rows.iter().map(|(e, s, f)| (t(e), t(s), t(f))).collect()
}

/// Succeeded jobs, counted over one connection per database kept for the
/// run (a connection per poll would fork a PostgreSQL backend each time and
/// take the CPU from the service being measured).
async fn succeeded(db: &str) -> usize {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    #[derive(Clone)]
    enum Pool {
        Sqlite(sqlx::SqlitePool),
        Postgres(sqlx::PgPool),
    }
    static POOLS: OnceLock<Mutex<HashMap<String, Pool>>> = OnceLock::new();
    let pools = POOLS.get_or_init(Default::default);
    let existing = pools.lock().unwrap().get(db).cloned();
    let pool = match existing {
        Some(p) => p,
        None => {
            let p = if db.starts_with("sqlite") {
                Pool::Sqlite(sqlx::SqlitePool::connect(db).await.unwrap())
            } else {
                Pool::Postgres(sqlx::PgPool::connect(db).await.unwrap())
            };
            pools.lock().unwrap().insert(db.to_string(), p.clone());
            p
        }
    };
    let sql = "SELECT COUNT(*) FROM jobs WHERE status = 'succeeded'";
    let n: i64 = match &pool {
        Pool::Sqlite(p) => sqlx::query_scalar(sql).fetch_one(p).await.unwrap(),
        Pool::Postgres(p) => sqlx::query_scalar(sql).fetch_one(p).await.unwrap(),
    };
    n as usize
}

async fn wait_for(db: &str, n: usize) {
    let deadline = Instant::now() + Duration::from_secs(600);
    while succeeded(db).await < n {
        assert!(Instant::now() < deadline, "jobs did not finish");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

fn tiny_space() -> (Value, Vec<Vec<f64>>) {
    let bases: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            (0..20)
                .map(|i| ((i * 7 + k * 13) as f64 * 0.37).sin())
                .collect()
        })
        .collect();
    let body = json!({"kind": "vector", "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()});
    (body, bases)
}

async fn register(client: &reqwest::Client, url: &str, body: &Value) -> String {
    let r = client
        .post(format!("{url}/v1/spaces"))
        .json(body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string()
}

/// Submits jobs `from..to` of the tiny space `sid` from `CLIENTS`
/// concurrent clients, round robin over `urls`.
async fn submit(urls: &[String], sid: &str, bases: &[Vec<f64>], from: usize, to: usize) {
    let client = reqwest::Client::new();
    let next = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(from));
    let tasks: Vec<_> = (0..CLIENTS)
        .map(|_| {
            let (client, urls, sid, bases, next) = (
                client.clone(),
                urls.to_vec(),
                sid.to_string(),
                bases.to_vec(),
                next.clone(),
            );
            tokio::spawn(async move {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if k >= to {
                        return;
                    }
                    let target: Vec<f64> =
                        bases[k % 3].iter().map(|v| v + 1e-3 * k as f64).collect();
                    let r = client
                        .post(format!("{}/v1/spaces/{sid}/analyses", urls[k % urls.len()]))
                        .json(&json!({"object": {"values": target}}))
                        .send()
                        .await
                        .unwrap();
                    assert_eq!(r.status(), 202);
                    r.bytes().await.unwrap();
                }
            })
        })
        .collect();
    for t in tasks {
        t.await.unwrap();
    }
}

/// Jobs per second of a burst, submit to succeeded.
async fn burst(urls: &[String], db: &str) -> f64 {
    let jobs = burst_jobs();
    let client = reqwest::Client::new();
    let (space, bases) = tiny_space();
    let sid = register(&client, &urls[0], &space).await;
    let t0 = Instant::now();
    submit(urls, &sid, &bases, 0, jobs).await;
    let submitted = t0.elapsed().as_secs_f64();
    wait_for(db, jobs).await;
    let total = t0.elapsed().as_secs_f64();
    // Where a job's time went: waiting for a claim, and from its claim to
    // its committed result.
    let spans = times(db).await;
    let quantiles = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() as f64 - 1.0) * p).round() as usize] * 1e3;
        format!("p50 {:.1} / p99 {:.1} ms", q(0.5), q(0.99))
    };
    eprintln!(
        "  burst: {jobs} submitted in {submitted:.2} s ({:.0}/s), all succeeded after {total:.2} s; \
         enqueued to claimed {}, claimed to result {}",
        jobs as f64 / submitted,
        quantiles(spans.iter().map(|(e, s, _)| s - e).collect()),
        quantiles(spans.iter().map(|(_, s, f)| f - s).collect()),
    );
    jobs as f64 / t0.elapsed().as_secs_f64()
}

/// A deep queue: `DEEP` jobs submitted with no worker running, then
/// drained by `count` replicas of 2 workers. Submissions per second at
/// depths 0-2000 and at the last 2000, and the drain's jobs per second:
/// a cost per job that grew with the backlog would show as a ratio below 1.
async fn deep(backend: &str, count: usize, dir: &tempfile::TempDir) -> (f64, f64, f64) {
    let db = database(backend, dir, &format!("d{count}")).await;
    let idle = replicas(&db, count, 0).await;
    let urls: Vec<String> = idle.iter().map(|s| s.url()).collect();
    let client = reqwest::Client::new();
    let (space, bases) = tiny_space();
    let sid = register(&client, &urls[0], &space).await;
    let rate = |from: usize, to: usize, t: Instant| (to - from) as f64 / t.elapsed().as_secs_f64();
    let t = Instant::now();
    submit(&urls, &sid, &bases, 0, 2000).await;
    let shallow = rate(0, 2000, t);
    submit(&urls, &sid, &bases, 2000, DEEP - 2000).await;
    let t = Instant::now();
    submit(&urls, &sid, &bases, DEEP - 2000, DEEP).await;
    let at_depth = rate(DEEP - 2000, DEEP, t);
    shutdown(idle).await;
    let t = Instant::now();
    let workers = replicas(&db, count, 2).await;
    wait_for(&db, DEEP).await;
    let drain = rate(0, DEEP, t);
    shutdown(workers).await;
    drop_database(&db).await;
    (shallow, at_depth, drain)
}

/// p50 and p99 claim latency (ms) at a steady offered rate.
async fn steady(urls: &[String], db: &str) -> (f64, f64) {
    let client = reqwest::Client::new();
    let (space, bases) = tiny_space();
    let sid = register(&client, &urls[0], &space).await;
    let before = succeeded(db).await;
    let n = (RATE * RATE_SECONDS) as usize;
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / RATE));
    let mut tasks = vec![];
    for k in 0..n {
        tick.tick().await;
        let (client, url, sid) = (client.clone(), urls[k % urls.len()].clone(), sid.clone());
        let target: Vec<f64> = bases[k % 3].iter().map(|v| v - 1e-3 * k as f64).collect();
        tasks.push(tokio::spawn(async move {
            let r = client
                .post(format!("{url}/v1/spaces/{sid}/analyses"))
                .json(&json!({"object": {"values": target}}))
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), 202);
        }));
    }
    for t in tasks {
        t.await.unwrap();
    }
    wait_for(db, before + n).await;
    // Only this run's jobs: the database is fresh but for them.
    let mut recent: Vec<f64> = times(db)
        .await
        .iter()
        .map(|(e, s, _)| (s - e) * 1e3)
        .collect();
    recent.sort_by(f64::total_cmp);
    let q = |p: f64| recent[((recent.len() as f64 - 1.0) * p).round() as usize];
    (q(0.5), q(0.99))
}

/// Seconds for `ANNEALING_JOBS` annealing jobs of a fixed number of morphs.
async fn annealing(urls: &[String], db: &str) -> f64 {
    let client = reqwest::Client::new();
    let n = 12;
    let grid: Vec<[f64; 2]> = (0..n * n)
        .map(|k| [(k % n) as f64 / 5.0, (k / n) as f64 / 10.0])
        .collect();
    let bent: Vec<[f64; 2]> = grid
        .iter()
        .map(|p| {
            [
                p[0] * (0.3 * p[0]).cos() - p[1] * (0.3 * p[0]).sin(),
                p[0] * (0.3 * p[0]).sin() + p[1] * (0.3 * p[0]).cos(),
            ]
        })
        .collect();
    let sheared: Vec<[f64; 2]> = grid.iter().map(|p| [p[0] + 0.2 * p[1], p[1]]).collect();
    let faces = morphspace_server::demo::grid_faces(n);
    let bases: Vec<Value> = [grid, bent, sheared]
        .iter()
        .map(|b| json!({"vertices": b, "faces": faces}))
        .collect();
    let space = json!({"kind": "mesh", "morph": "arap", "bases": bases});
    let sid = register(&client, &urls[0], &space).await;
    let target: Value = client
        .post(format!("{}/v1/spaces/{sid}/synthesize", urls[0]))
        .json(&json!({"weights": [0.2, 0.5, 0.3]}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let before = succeeded(db).await;
    let t0 = Instant::now();
    for k in 0..ANNEALING_JOBS {
        let r = client
            .post(format!("{}/v1/spaces/{sid}/analyses", urls[k % urls.len()]))
            .json(&json!({"object": target["object"], "method": "annealing", "options": {"max_evaluations": ANNEALING_MORPHS, "cooling": 0.99999, "refine": false, "seed": 1}}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202);
    }
    wait_for(db, before + ANNEALING_JOBS).await;
    let took = t0.elapsed().as_secs_f64();
    let mut spans = times(db).await;
    spans.sort_by(|a, b| a.1.total_cmp(&b.1));
    let first = spans.first().map_or(0.0, |s| s.0);
    let runs: Vec<String> = spans
        .iter()
        .map(|(_, s, f)| format!("{:.2}-{:.2}", s - first, f - first))
        .collect();
    eprintln!(
        "  annealing jobs ran (s from the first submission): {}",
        runs.join(" ")
    );
    took
}

async fn shutdown(servers: Vec<Server>) {
    for s in servers {
        s.shutdown().await;
    }
}

#[tokio::main]
async fn main() {
    let dir = tempfile::tempdir().unwrap();
    let pg_up = sqlx::PgConnection::connect(&admin()).await.is_ok();
    let mut configs = vec![("sqlite", 1usize)];
    if pg_up {
        configs.extend([("postgres", 1), ("postgres", 2)]);
    } else {
        eprintln!("no PostgreSQL at {}: SQLite only", admin());
    }
    // `MORPHSPACE_BENCH_ONLY=postgres:2` runs one configuration (to profile it).
    if let Ok(only) = std::env::var("MORPHSPACE_BENCH_ONLY") {
        configs.retain(|(b, n)| format!("{b}:{n}") == only);
    }
    println!("queue: tiny least-squares jobs (n = 3, d = 20), 2 workers per replica");
    println!(
        "{:<22} {:>12} {:>14} {:>14}",
        "backend", "burst jobs/s", "claim p50 ms", "claim p99 ms"
    );
    for (backend, count) in &configs {
        let db = database(backend, &dir, &format!("q{count}")).await;
        let servers = replicas(&db, *count, 2).await;
        let urls: Vec<String> = servers.iter().map(|s| s.url()).collect();
        let rate = burst(&urls, &db).await;
        // A fresh database for the steady run, so the burst's latencies
        // stay out of its quantiles.
        shutdown(servers).await;
        drop_database(&db).await;
        let db = database(backend, &dir, &format!("l{count}")).await;
        let servers = replicas(&db, *count, 2).await;
        let urls: Vec<String> = servers.iter().map(|s| s.url()).collect();
        let (p50, p99) = steady(&urls, &db).await;
        shutdown(servers).await;
        drop_database(&db).await;
        let label = format!("{backend} x{count}");
        println!("{label:<22} {rate:>12.0} {p50:>14.1} {p99:>14.1}   (steady {RATE:.0} jobs/s)");
    }
    println!(
        "deep queue: {DEEP} jobs submitted with no worker, then drained by 2 workers per replica"
    );
    println!(
        "{:<22} {:>16} {:>18} {:>14}",
        "backend", "submit/s 0-2000", "submit/s at depth", "drain jobs/s"
    );
    for (backend, count) in &configs {
        let (shallow, at_depth, drain) = deep(backend, *count, &dir).await;
        let label = format!("{backend} x{count}");
        println!(
            "{label:<22} {shallow:>16.0} {at_depth:>18.0} {drain:>14.0}   (depth ratio {:.2})",
            at_depth / shallow
        );
    }
    println!("scaling: {ANNEALING_JOBS} annealing jobs of {ANNEALING_MORPHS} morphs (arap, 242 faces), 1 worker per replica");
    let backend = if pg_up { "postgres" } else { "sqlite" };
    let mut one = 0.0;
    for count in [1usize, 2] {
        let db = database(backend, &dir, &format!("a{count}")).await;
        let servers = replicas(&db, count, 1).await;
        let urls: Vec<String> = servers.iter().map(|s| s.url()).collect();
        let secs = annealing(&urls, &db).await;
        shutdown(servers).await;
        drop_database(&db).await;
        if count == 1 {
            one = secs;
        }
        println!(
            "{backend} x{count}: {secs:.2} s, speed-up {:.2}x",
            one / secs
        );
    }
}
