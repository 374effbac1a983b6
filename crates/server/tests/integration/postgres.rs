//! The PostgreSQL backend against a real PostgreSQL (127.0.0.1:5432 with
//! trust auth, or `MORPHSPACE_TEST_POSTGRES`): each test makes a database of
//! its own (`common::database`). Without a server the tests say SKIPPED,
//! unless `MORPHSPACE_REQUIRE_TOOLS=1`.
//!
//! Beside these, the whole suite runs once more on PostgreSQL, with
//! `MORPHSPACE_TEST_DATABASE=postgres` (the README's test command).

use std::process::Child;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use reqwest::Client;
use serde_json::{json, Value};

use crate::common::database::{postgres_database, sql};
use crate::common::{
    random_bases, spawn_with, start_binary, tool_ready, vector, vector_space, Scratch, TestApp,
};

/// A fresh database on the test server, or `None` (and SKIPPED) without one.
pub fn fresh_database() -> Option<(Scratch, String)> {
    let db = postgres_database();
    tool_ready(db.is_some(), "PostgreSQL at 127.0.0.1:5432").then(|| db.unwrap())
}

/// The app on `database` with `workers` workers.
pub async fn start(database: &str, workers: usize) -> TestApp {
    spawn_with(tempfile::tempdir().unwrap(), database.to_string(), |c| {
        c.workers = Some(workers);
    })
    .await
}

#[tokio::test]
async fn a_space_and_its_jobs_live_in_postgres_across_restarts() {
    let Some((_scratch, db)) = fresh_database() else {
        return;
    };
    let app = start(&db, 1).await;
    let bases = random_bases(7, 4, 50);
    let space = app.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    // A target at known weights: least squares finds them.
    let w = [0.1, 0.2, 0.3, 0.4];
    let target: Vec<f64> = (0..50)
        .map(|k| (0..4).map(|i| w[i] * bases[i][k]).sum())
        .collect();
    let job = app.submit(&id, json!({"object": vector(&target)})).await;
    let done = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let got = crate::common::floats(&done["result"]["weights"]);
    for (g, e) in got.iter().zip(w) {
        assert!((g - e).abs() < 1e-9, "{got:?}");
    }
    // An Idempotency-Key replays its first response.
    let send = || {
        app.client
            .post(format!("{}/v1/spaces", app.url))
            .header("idempotency-key", "k1")
            .json(&vector_space(&random_bases(8, 3, 4)))
            .send()
    };
    let (a, b) = (send().await.unwrap(), send().await.unwrap());
    assert_eq!((a.status().as_u16(), b.status().as_u16()), (201, 201));
    assert_eq!(b.headers()["idempotent-replayed"], "true");
    let (_, list) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(list["total"], 2);
    // Cancel an enqueued job (no worker after the restart below would take it).
    app.stop().await;
    let app = start(&db, 0).await;
    let queued = app.submit(&id, json!({"object": vector(&target)})).await;
    let qid = queued["id"].as_str().unwrap();
    let (s, c) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{qid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!((s.as_u16(), c["status"].as_str()), (202, Some("canceled")));
    // The space came back from the database with its bases.
    let (s, base) = app
        .get(
            "/v1/spaces/{id}/bases/{index}",
            &format!("/v1/spaces/{id}/bases/2"),
        )
        .await;
    assert_eq!(s, 200);
    assert_eq!(crate::common::floats(&base["values"]), bases[2]);
    let (s, _) = app.get("/readyz", "/readyz").await;
    assert_eq!(s, 200);
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_thousand_submissions_over_two_replicas_are_each_done_once() {
    let Some((_scratch, db)) = fresh_database() else {
        return;
    };
    let (a, b) = (start(&db, 2).await, start(&db, 2).await);
    let bases = random_bases(3, 3, 20);
    let space = a.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    // Registered on A, read and used on B.
    let (s, seen) = b.get("/v1/spaces/{id}", &format!("/v1/spaces/{id}")).await;
    assert_eq!((s.as_u16(), &seen["id"]), (200, &space["id"]));
    // 1000 submissions, 32 at a time, alternating between the replicas.
    let client = Client::new();
    let urls = [a.url.clone(), b.url.clone()];
    let statuses = Arc::new(Mutex::new(Vec::new()));
    let next = Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let tasks: Vec<_> = (0..32)
        .map(|_| {
            let (client, urls, id, bases) =
                (client.clone(), urls.clone(), id.clone(), bases.clone());
            let (statuses, next) = (statuses.clone(), next.clone());
            tokio::spawn(async move {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if k >= 1000 {
                        return;
                    }
                    let target: Vec<f64> =
                        (0..20).map(|i| bases[k % 3][i] + 1e-3 * k as f64).collect();
                    let r = client
                        .post(format!("{}/v1/spaces/{id}/analyses", urls[k % 2]))
                        .json(&json!({"object": vector(&target)}))
                        .send()
                        .await
                        .unwrap();
                    let status = r.status().as_u16();
                    let v: Value = r.json().await.unwrap();
                    statuses
                        .lock()
                        .unwrap()
                        .push((status, v["id"].as_str().map(String::from)));
                }
            })
        })
        .collect();
    for t in tasks {
        t.await.unwrap();
    }
    let statuses = std::mem::take(&mut *statuses.lock().unwrap());
    assert_eq!(statuses.len(), 1000);
    assert!(
        statuses.iter().all(|(s, _)| *s == 202),
        "no 5xx and no refusal"
    );
    let mut ids: Vec<String> = statuses.into_iter().filter_map(|(_, id)| id).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 1000, "1000 distinct jobs");
    // Every one ends succeeded, claimed once.
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let n = sql(
            &db,
            "SELECT CAST(COUNT(*) AS TEXT) FROM jobs WHERE status = 'succeeded'",
            &[],
        )
        .await
        .remove(0);
        if n == "1000" {
            break;
        }
        assert!(Instant::now() < deadline, "only {n} of 1000 succeeded");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let again = sql(
        &db,
        "SELECT CAST(COUNT(*) AS TEXT) FROM jobs WHERE attempts != 1 OR result IS NULL",
        &[],
    )
    .await;
    assert_eq!(again, ["0"], "each claimed once, with one result");
    let (_, jobs) = a.get("/v1/jobs", "/v1/jobs?limit=1").await;
    assert_eq!(jobs["total"], 1000, "none lost or duplicated");
    crate::common::database::assert_queue_counted(&db).await;
    a.stop().await;
    b.stop().await;
}

/// Server-sent events of a job, read on a task of their own: each with the
/// time it arrived, its event name and its data.
type Events = Arc<Mutex<Vec<(Instant, String, Value)>>>;

fn follow_events(client: &Client, url: String) -> Events {
    let events: Events = Default::default();
    let (client, seen) = (client.clone(), events.clone());
    tokio::spawn(async move {
        let mut r = client.get(url).send().await.unwrap();
        assert_eq!(r.status(), 200);
        let mut buf = String::new();
        while let Ok(Some(chunk)) = r.chunk().await {
            buf.push_str(std::str::from_utf8(&chunk).unwrap());
            while let Some(end) = buf.find("\n\n") {
                let block: String = buf.drain(..end + 2).collect();
                let field = |name: &str| {
                    block
                        .lines()
                        .find_map(|l| l.strip_prefix(name).map(|v| v.trim().to_string()))
                };
                if let (Some(e), Some(d)) = (field("event:"), field("data:")) {
                    let data = serde_json::from_str(&d).unwrap_or(Value::Null);
                    seen.lock().unwrap().push((Instant::now(), e, data));
                }
            }
        }
    });
    events
}

/// The lease owner of a job once a worker has claimed it (the replica's
/// instance and worker; empty once the job has finished).
async fn owner(db: &str, job: &str) -> String {
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let o = sql(
            db,
            "SELECT COALESCE(lease_owner, '') FROM jobs WHERE id = $1 AND started_at IS NOT NULL",
            &[job],
        )
        .await;
        if let Some(o) = o.into_iter().next() {
            return o;
        }
        assert!(Instant::now() < deadline, "job {job} was not claimed");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

async fn post(client: &Client, url: String, body: &Value) -> (u16, Value) {
    let r = client.post(url).json(body).send().await.unwrap();
    let s = r.status().as_u16();
    (s, r.json().await.unwrap_or(Value::Null))
}

struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_processes_share_work_progress_cancels_and_keys() {
    let Some((_scratch, db)) = fresh_database() else {
        return;
    };
    // One worker each; a 6 s lease, so a heartbeat every 2 s: a cancel that
    // arrives within 1 s came by signal, not by the heartbeat.
    let flags = ["--workers", "1", "--lease-seconds", "6"];
    let (a, ua) = start_binary(&db, &flags);
    let mut a = Killed(a);
    let (b, ub) = start_binary(&db, &flags);
    let _b = Killed(b);
    let client = Client::new();
    let (s, space) = post(
        &client,
        format!("{ua}/v1/spaces"),
        &crate::reliability::mesh_space(),
    )
    .await;
    assert_eq!(s, 201, "{space}");
    let sid = space["id"].as_str().unwrap().to_string();
    // Registered on A, synthesised on B.
    let (s, target) = post(
        &client,
        format!("{ub}/v1/spaces/{sid}/synthesize"),
        &json!({"weights": [0.2, 0.5, 0.3]}),
    )
    .await;
    assert_eq!(s, 200, "{target}");
    let object = target["object"].clone();

    // The same Idempotency-Key on A and on B: one job.
    let keyed = |url: &str| {
        client
            .post(format!("{url}/v1/spaces/{sid}/analyses"))
            .header("idempotency-key", "one-job")
            .json(&json!({"object": object, "method": "annealing", "options": {"max_seconds": 0.05, "refine": false}}))
            .send()
    };
    let first: Value = keyed(&ua).await.unwrap().json().await.unwrap();
    let r = keyed(&ub).await.unwrap();
    assert_eq!(r.status(), 202);
    assert_eq!(r.headers()["idempotent-replayed"], "true");
    let second: Value = r.json().await.unwrap();
    assert_eq!(first["id"], second["id"]);

    // Two long jobs: one runs on each replica. Their events are followed
    // on B, and both are canceled through B.
    let long = json!({"object": object, "method": "annealing", "options": {"max_seconds": 60, "max_evaluations": 100_000_000u64, "cooling": 0.99999, "refine": false}});
    let mut long_ids = vec![];
    for _ in 0..2 {
        let (s, j) = post(&client, format!("{ub}/v1/spaces/{sid}/analyses"), &long).await;
        assert_eq!(s, 202, "{j}");
        long_ids.push(j["id"].as_str().unwrap().to_string());
    }
    let owners = [
        owner(&db, &long_ids[0]).await,
        owner(&db, &long_ids[1]).await,
    ];
    let instance = |o: &str| o.rsplit_once('/').unwrap().0.to_string();
    assert_ne!(
        instance(&owners[0]),
        instance(&owners[1]),
        "one on each replica: {owners:?}"
    );
    let events: Vec<Events> = long_ids
        .iter()
        .map(|j| follow_events(&client, format!("{ub}/v1/jobs/{j}/events")))
        .collect();
    tokio::time::sleep(Duration::from_millis(2500)).await;
    for (j, e) in long_ids.iter().zip(&events) {
        let evals: Vec<u64> = e
            .lock()
            .unwrap()
            .iter()
            .filter(|(_, name, _)| name == "progress")
            .filter_map(|(_, _, d)| d["progress"]["evaluations"]["morph"].as_u64())
            .collect();
        assert!(
            evals.len() >= 3 && evals.windows(2).all(|w| w[0] < w[1]),
            "B streams the progress of {j} wherever it runs, every 0.5 s: {evals:?}"
        );
    }
    let canceled_at = Instant::now();
    for j in &long_ids {
        let (s, c) = post(&client, format!("{ub}/v1/jobs/{j}/cancel"), &json!({})).await;
        assert_eq!((s, c["status"].as_str()), (202, Some("canceled")), "{c}");
    }
    // Both workers are free again within 1 s: two short jobs start at once.
    let mut quick = vec![];
    for _ in 0..2 {
        let (s, j) = post(
            &client,
            format!("{ua}/v1/spaces/{sid}/analyses"),
            &json!({"object": object, "method": "annealing", "options": {"max_seconds": 0.05, "refine": false}}),
        )
        .await;
        assert_eq!(s, 202);
        quick.push(j["id"].as_str().unwrap().to_string());
    }
    for j in &quick {
        owner(&db, j).await;
    }
    let freed = canceled_at.elapsed();
    assert!(
        freed < Duration::from_secs(1),
        "the cancels stopped both runs in {freed:?}"
    );
    for e in &events {
        let ended = e
            .lock()
            .unwrap()
            .iter()
            .any(|(_, n, d)| n == "end" && d["status"] == "canceled");
        assert!(ended, "B's stream ended with the cancel");
    }

    // 100 jobs through both; A is killed while it runs some: B finishes
    // every one, A's after their lease expires.
    let quick_job = json!({"object": object, "method": "annealing", "options": {"max_seconds": 0.1, "refine": false}});
    let mut ids = vec![];
    for k in 0..100 {
        let url = if k % 2 == 0 { &ua } else { &ub };
        let (s, j) = post(
            &client,
            format!("{url}/v1/spaces/{sid}/analyses"),
            &quick_job,
        )
        .await;
        assert_eq!(s, 202, "{j}");
        ids.push(j["id"].as_str().unwrap().to_string());
    }
    tokio::time::sleep(Duration::from_millis(1500)).await;
    a.0.kill().unwrap(); // SIGKILL
    a.0.wait().unwrap();
    let killed_at = Instant::now();
    let deadline = killed_at + Duration::from_secs(90);
    loop {
        let v: Value = client
            .get(format!("{ub}/v1/jobs?status=succeeded&limit=1"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        if v["total"] == 100 + 3 {
            break;
        }
        assert!(Instant::now() < deadline, "not all jobs finished: {v}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let mut reclaimed = 0;
    for id in &ids {
        let row = sql(&db, "SELECT status || ' ' || CAST(attempts AS TEXT) || ' ' || CAST(result IS NOT NULL AS TEXT) FROM jobs WHERE id = $1", &[id]).await;
        let parts: Vec<&str> = row[0].split(' ').collect();
        assert_eq!((parts[0], parts[2]), ("succeeded", "true"), "{id}: {row:?}");
        if parts[1] != "1" {
            reclaimed += 1;
        }
    }
    assert!(
        reclaimed > 0,
        "some jobs A held were finished by B after its lease expired"
    );
    eprintln!(
        "{reclaimed} jobs A held when killed were finished by B; all done {:?} after the kill",
        killed_at.elapsed()
    );
    crate::common::database::assert_queue_counted(&db).await;
}
