//! Jobs that survive crashes: the real binary killed with SIGKILL mid-run,
//! fenced writes of stale workers, panicking jobs retried then failed.

use std::time::{Duration, Instant};

use crate::common::{spawn_app, spawn_on, start_binary};
use morphspace_server::store::{End, JobFilter, JobStatus, Outcome};
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};

pub fn mesh_space() -> Value {
    let (strip, faces) = crate::common::bent_strip(12, (1.0, 5.0), 10.0, 0.3, 0.2);
    let bases: Vec<Value> = strip
        .iter()
        .map(|b| json!({"vertices": b, "faces": faces}))
        .collect();
    json!({"kind": "mesh", "morph": "arap", "bases": bases})
}

#[tokio::test]
async fn killed_mid_run_and_restarted_every_job_ends_with_one_result() {
    let (_dir, db) = crate::common::temp_database();
    let client = reqwest::Client::new();
    let (mut child, url) = start_binary(&db, &["--workers", "2", "--lease-seconds", "1"]);
    let space: Value = client
        .post(format!("{url}/v1/spaces"))
        .json(&mesh_space())
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let sid = space["id"].as_str().unwrap().to_string();
    let target: Value = client
        .post(format!("{url}/v1/spaces/{sid}/synthesize"))
        .json(&json!({"weights": [0.2, 0.5, 0.3]}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let mut ids = vec![];
    for _ in 0..100 {
        let r = client
            .post(format!("{url}/v1/spaces/{sid}/analyses"))
            .json(&json!({"object": target["object"], "method": "annealing", "options": {"max_seconds": 0.1, "refine": false}}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202);
        ids.push(
            r.json::<Value>().await.unwrap()["id"]
                .as_str()
                .unwrap()
                .to_string(),
        );
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let mut url = url;
    for round in 0..3 {
        tokio::time::sleep(Duration::from_millis(rng.gen_range(300..1500))).await;
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        let (c, u) = start_binary(&db, &["--workers", "2", "--lease-seconds", "1"]);
        child = c;
        url = u;
        let r = client
            .get(format!("{url}/v1/jobs?status=succeeded&limit=1"))
            .send()
            .await
            .unwrap();
        let done: Value = r.json().await.unwrap();
        eprintln!("round {round}: {} succeeded so far", done["total"]);
    }
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let v: Value = client
            .get(format!("{url}/v1/jobs?status=succeeded&limit=1"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        if v["total"] == 100 {
            break;
        }
        assert!(Instant::now() < deadline, "not all jobs finished: {v}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let store = crate::common::database::open_store(&db).await;
    let mut retried = 0;
    for id in &ids {
        let j = store.job(id, "").await.unwrap().unwrap();
        assert_eq!(j.status, JobStatus::Succeeded, "{id}");
        let r = j.result.unwrap();
        assert_eq!(r["weights"].as_array().unwrap().len(), 3);
        assert!(j.finished_at.is_some());
        if j.attempts > 1 {
            retried += 1;
        }
    }
    let every = JobFilter {
        tenant: String::new(),
        status: None,
        space_id: None,
    };
    let page = store.jobs(&every, 0, 1000).await.unwrap();
    assert_eq!(
        (page.jobs.len(), page.total),
        (100, 100),
        "no job lost or duplicated"
    );
    eprintln!("{retried} jobs ran more than once (killed mid-run)");
    crate::common::database::assert_queue_counted(&db).await;
}

#[tokio::test]
async fn a_stale_workers_late_result_is_refused() {
    let app = spawn_app(0).await;
    let space = app
        .create_space(json!({"kind": "vector", "bases": [{"values": [0, 0]}, {"values": [1, 0]}]}))
        .await;
    let job = app
        .submit(
            space["id"].as_str().unwrap(),
            json!({"object": {"values": [0.5, 0.5]}}),
        )
        .await;
    let id = job["id"].as_str().unwrap();
    let store = &app.server.as_ref().unwrap().state.store;
    let first = store.claim("worker-a", 0.05, 1).await.unwrap().remove(0);
    assert_eq!((first.id.as_str(), first.attempt), (id, 1));
    assert!(
        store.claim("worker-b", 0.05, 1).await.unwrap().is_empty(),
        "leased"
    );
    tokio::time::sleep(Duration::from_millis(100)).await; // worker-a stalls past its lease
    assert!(!store.heartbeat(id, 2, 10.0).await.unwrap());
    let second = store.claim("worker-b", 10.0, 1).await.unwrap().remove(0);
    assert_eq!(second.attempt, 2);
    assert!(
        !store.heartbeat(id, 1, 10.0).await.unwrap(),
        "the stale lease cannot be renewed"
    );
    let done = |result: Value| Outcome::Succeeded {
        progress: json!({}),
        result,
    };
    assert!(!store
        .finish(id, 1, done(json!({"stale": true})))
        .await
        .unwrap());
    assert!(store
        .finish(id, 2, done(json!({"weights": [0.5, 0.5]})))
        .await
        .unwrap());
    assert!(
        !store
            .finish(id, 2, done(json!({"again": true})))
            .await
            .unwrap(),
        "one result only"
    );
    let row = store.job(id, "").await.unwrap().unwrap();
    assert_eq!(row.result, Some(json!({"weights": [0.5, 0.5]})));
    assert_eq!(row.status, JobStatus::Succeeded);
}

/// Ends written in one statement (`Store::finish_many`, the group commit of
/// short jobs) are fenced one by one: a canceled job, a stale attempt and
/// a second end of the same attempt are refused beside the ends that take
/// effect, and the documents are stored as written.
#[tokio::test]
async fn ends_written_together_are_each_fenced() {
    let app = spawn_app(0).await;
    let space = app
        .create_space(json!({"kind": "vector", "bases": [{"values": [0, 0]}, {"values": [1, 0]}]}))
        .await;
    let sid = space["id"].as_str().unwrap();
    let mut ids = vec![];
    for k in 0..4 {
        let job = app
            .submit(sid, json!({"object": {"values": [0.1 * k as f64, 0.5]}}))
            .await;
        ids.push(job["id"].as_str().unwrap().to_string());
    }
    let store = &app.server.as_ref().unwrap().state.store;
    let claimed = store.claim("worker-a", 10.0, 4).await.unwrap();
    assert_eq!(claimed.len(), 4);
    let attempt = |id: &str| claimed.iter().find(|c| c.id == id).unwrap().attempt;
    let progress = json!({"phase": "projection", "best_weights": [0.1, 0.2]});
    store
        .set_progress(&ids[3], attempt(&ids[3]), &progress)
        .await
        .unwrap();
    assert!(store.cancel(&ids[1], "").await.unwrap().unwrap().1);
    // Floats that print long, quotes, backslashes and non-ASCII text.
    let result = json!({"weights": [0.1 + 0.2, 1e-300, -0.0], "note": "\"q\" \\ \u{e9}\u{1F600}"});
    let done = |result: &Value| Outcome::Succeeded {
        progress: json!({"phase": "done"}),
        result: result.clone(),
    };
    let failed = Outcome::Failed {
        progress: None,
        error: morphspace_server::problem::Problem::new(
            morphspace_server::problem::ErrorCode::Internal,
            "failed \"here\"",
            None,
        ),
    };
    let end = |id: &String, attempt: i64, outcome: Outcome| End {
        id: id.clone(),
        attempt,
        outcome,
        tenant: String::new(),
        space_id: String::new(),
        method: "least_squares".into(),
    };
    let took = store
        .finish_many(vec![
            end(&ids[0], attempt(&ids[0]), done(&result)),
            end(&ids[1], attempt(&ids[1]), done(&result)),
            end(&ids[2], attempt(&ids[2]) + 1, done(&result)),
            end(&ids[3], attempt(&ids[3]), failed),
            end(&ids[0], attempt(&ids[0]), done(&json!({"again": true}))),
            end(&ids[2], attempt(&ids[2]), done(&json!({"late": true}))),
        ])
        .await
        .unwrap();
    assert_eq!(took, [true, false, false, true, false, true]);
    let row = |id: &String| {
        let id = id.clone();
        async move { store.job(&id, "").await.unwrap().unwrap() }
    };
    let first = row(&ids[0]).await;
    assert_eq!(first.status, JobStatus::Succeeded);
    assert_eq!(first.result, Some(result.clone()));
    let back = first.result.unwrap();
    assert_eq!(back["weights"][0].as_f64(), Some(0.1 + 0.2), "bit for bit");
    assert_eq!(back["weights"][1].as_f64(), Some(1e-300));
    assert_eq!(row(&ids[1]).await.status, JobStatus::Canceled);
    assert_eq!(row(&ids[2]).await.result, Some(json!({"late": true})));
    let fourth = row(&ids[3]).await;
    assert_eq!(fourth.status, JobStatus::Failed);
    assert_eq!(
        fourth.progress,
        Some(progress),
        "a failure without progress keeps the last"
    );
    assert_eq!(fourth.error.unwrap().detail, "failed \"here\"");
    assert!(store.finish_many(vec![]).await.unwrap().is_empty());
    app.assert_queue_counted().await;
}

/// Submissions written in one statement (`Store::insert_jobs`, the group
/// commit of small jobs) keep the queue limit exact: at the limit a group
/// takes exactly the jobs that fit, in order; a big target goes its own
/// way beside the group; targets come back bit for bit, in input order.
#[tokio::test]
async fn submissions_written_together_keep_the_limit_exact() {
    use morphspace_core::{analysis::Options, Method};
    use morphspace_server::store::{JobSpec, NewJob, INLINE_TARGET_MAX};
    let app = spawn_app(0).await;
    let space = app
        .create_space(json!({"kind": "vector", "bases": [{"values": [0, 0]}, {"values": [1, 0]}]}))
        .await;
    let sid = space["id"].as_str().unwrap().to_string();
    let store = &app.server.as_ref().unwrap().state.store;
    let job = |k: usize, tenant: &str, target: Vec<f64>| NewJob {
        id: format!("job_group_{tenant}_{k}"),
        space_id: sid.clone(),
        tenant: tenant.to_string(),
        spec: JobSpec {
            method: Method::LeastSquares,
            options: Options::default(),
        },
        target: std::sync::Arc::new(target),
        batch: None,
        webhook: None,
        idempotency_key: None,
    };
    // Above `RACING` (1024) the group statement serves tenants far below.
    let limit = 1030;
    let first: Vec<NewJob> = (0..1028)
        .map(|k| job(k, "a", vec![k as f64, 1.0]))
        .collect();
    let mut taken = 0;
    for chunk in first.chunks(300) {
        let got = store.insert_jobs(chunk.to_vec(), limit).await.unwrap();
        taken += got.iter().filter(|r| matches!(r, Ok(Some(_)))).count();
    }
    assert_eq!(taken, 1028);
    let odd = vec![-0.0, 5e-324, f64::MAX, 0.1 + 0.2];
    let big = vec![0.25; INLINE_TARGET_MAX + 1];
    let got = store
        .insert_jobs(
            vec![
                job(1028, "a", vec![1.0, 2.0]),
                job(0, "b", odd.clone()),
                job(1029, "a", vec![3.0, 4.0]),
                job(1030, "a", vec![5.0, 6.0]),
                job(1, "b", big.clone()),
                job(1031, "a", vec![7.0, 8.0]),
            ],
            limit,
        )
        .await
        .unwrap();
    let ids: Vec<Option<&str>> = got
        .iter()
        .map(|r| r.as_ref().unwrap().as_ref().map(|r| r.id.as_str()))
        .collect();
    assert_eq!(
        ids,
        [
            Some("job_group_a_1028"),
            Some("job_group_b_0"),
            Some("job_group_a_1029"),
            None,
            Some("job_group_b_1"),
            None
        ],
        "tenant a's queue holds exactly {limit}"
    );
    let total = store
        .jobs(
            &JobFilter {
                tenant: "a".into(),
                status: None,
                space_id: None,
            },
            0,
            1,
        )
        .await
        .unwrap()
        .total;
    assert_eq!(total, limit);
    let mut targets = std::collections::HashMap::new();
    loop {
        let claimed = store.claim("worker-a", 10.0, 500).await.unwrap();
        if claimed.is_empty() {
            break;
        }
        for c in claimed {
            let t = match c.target {
                Some(t) => t,
                None => store.job_target(&c.id).await.unwrap().unwrap(),
            };
            targets.insert(c.id, t);
        }
    }
    assert_eq!(targets.len(), limit as usize + 2);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&targets["job_group_b_0"]), bits(&odd));
    assert_eq!(targets["job_group_b_1"], big);
    assert_eq!(targets["job_group_a_1029"], [3.0, 4.0]);
    assert_eq!(targets["job_group_a_517"], [517.0, 1.0]);
    app.assert_queue_counted().await;
}

#[tokio::test]
async fn a_panicking_job_is_retried_with_backoff_then_fails() {
    let (dir, db) = crate::common::temp_database();
    let mut config = morphspace_server::Config::for_database(db.clone());
    config.fault_panic_jobs = true;
    config.max_attempts = 2;
    let server = morphspace_server::start(config).await.unwrap();
    let client = reqwest::Client::new();
    let url = server.url();
    let space: Value = client
        .post(format!("{url}/v1/spaces"))
        .json(&json!({"kind": "vector", "bases": [{"values": [0, 0]}, {"values": [1, 0]}]}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let job: Value = client
        .post(format!(
            "{url}/v1/spaces/{}/analyses",
            space["id"].as_str().unwrap()
        ))
        .json(&json!({"object": {"values": [0.5, 0.5]}}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let id = job["id"].as_str().unwrap();
    let start = Instant::now();
    let done = loop {
        let j: Value = client
            .get(format!("{url}/v1/jobs/{id}"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        if j["status"] == "failed" {
            break j;
        }
        assert!(start.elapsed() < Duration::from_secs(20), "{j}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert_eq!(done["attempts"], 2);
    assert_eq!(done["error"]["code"], "internal");
    // The first retry waited for its backoff (1 s).
    assert!(
        start.elapsed() >= Duration::from_millis(900),
        "{:?}",
        start.elapsed()
    );
    // The server is still up.
    assert_eq!(
        client
            .get(format!("{url}/healthz"))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
    server.shutdown().await;
    // The database the panicking jobs wrote to opens again and is ready.
    let again = spawn_on(dir, db, 0, None).await;
    let (s, _) = again.get("/readyz", "/readyz").await;
    assert_eq!(s, 200);
    again.assert_queue_counted().await;
    again.stop().await;
}

#[tokio::test]
async fn a_locked_database_answers_503_and_recovers() {
    let (_dir, db) = crate::common::temp_database();
    let mut config = morphspace_server::Config::for_database(db.clone());
    config.busy_timeout = 0.2;
    config.workers = Some(0);
    let server = morphspace_server::start(config).await.unwrap();
    let url = server.url();
    let client = reqwest::Client::new();
    let body = json!({"kind": "vector", "bases": [{"values": [0, 0]}, {"values": [1, 0]}]});
    // Another process holds the write lock (on PostgreSQL, a lock on the
    // spaces table).
    let other = crate::common::database::hold_lock(&db, "spaces").await;
    let r = client
        .post(format!("{url}/v1/spaces"))
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 503);
    assert_eq!(r.headers()["retry-after"], "1");
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["code"], "storage_unavailable");
    assert!(
        !p["detail"].as_str().unwrap().contains("locked"),
        "the cause is logged, not shown"
    );
    // Not ready: a write cannot take the database (it used to say ok here).
    // PostgreSQL has no lock on the whole database: a table locked by
    // another session leaves it ready for every other write.
    let r = client.get(format!("{url}/readyz")).send().await.unwrap();
    let sqlite = crate::common::database::is_sqlite(&db);
    assert_eq!(r.status(), if sqlite { 503 } else { 200 });
    // Reads still work under the lock (WAL), and writes once it clears.
    assert_eq!(
        client
            .get(format!("{url}/v1/spaces"))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
    other.release().await;
    let r = client.get(format!("{url}/readyz")).send().await.unwrap();
    assert_eq!(r.status(), 200);
    let r = client
        .post(format!("{url}/v1/spaces"))
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    server.shutdown().await;
}

/// Claims racing on one queue never take a job twice: eight claimers (on
/// PostgreSQL eight sessions, as replicas are) take batches and finish
/// each job at once, and every job is claimed exactly once, on its first
/// attempt, and ends with its one result.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn racing_batch_claims_take_each_job_once() {
    let app = spawn_app(0).await;
    let space = app
        .create_space(json!({"kind": "vector", "bases": [{"values": [0, 0]}, {"values": [1, 0]}]}))
        .await;
    let mut submitted = std::collections::HashSet::new();
    for k in 0..300 {
        let job = app
            .submit(
                space["id"].as_str().unwrap(),
                json!({"object": {"values": [k as f64 / 300.0, 0]}}),
            )
            .await;
        submitted.insert(job["id"].as_str().unwrap().to_string());
    }
    let store = app.server.as_ref().unwrap().state.store.clone();
    let claimers: Vec<_> = (0..8)
        .map(|c| {
            let store = store.clone();
            tokio::spawn(async move {
                let mut taken = vec![];
                loop {
                    let jobs = store
                        .claim(&format!("c{c}"), 30.0, 1 + c % 4)
                        .await
                        .unwrap();
                    if jobs.is_empty() {
                        return taken;
                    }
                    for j in jobs {
                        let outcome = Outcome::Succeeded {
                            progress: json!({}),
                            result: json!({"by": c}),
                        };
                        assert!(store.finish(&j.id, j.attempt, outcome).await.unwrap());
                        taken.push((j.id, j.attempt));
                    }
                }
            })
        })
        .collect();
    let mut claims = vec![];
    for c in claimers {
        claims.extend(c.await.unwrap());
    }
    assert_eq!(claims.len(), 300, "each job claimed once");
    assert!(claims.iter().all(|(_, attempt)| *attempt == 1));
    let ids: std::collections::HashSet<String> = claims.into_iter().map(|(id, _)| id).collect();
    assert_eq!(ids, submitted);
    let counts = store.job_counts().await.unwrap();
    assert_eq!(counts, vec![(JobStatus::Succeeded, 300)]);
    app.assert_queue_counted().await;
}

/// Text logs to a pipe or a file carry no ANSI colour codes: colour is for
/// a terminal only.
#[test]
fn text_logs_to_a_pipe_have_no_colour_codes() {
    use std::io::BufRead;
    let dir = tempfile::tempdir().unwrap();
    let db = format!("sqlite://{}", dir.path().join("db.sqlite").display());
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_morphspace"))
        .args(["serve", "--bind", "127.0.0.1:0", "--database", &db])
        .args(["--log-format", "text"])
        .env("RUST_LOG", "info")
        .env_remove("NO_COLOR")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("start morphspace");
    let lines = std::io::BufReader::new(child.stdout.take().unwrap()).lines();
    let mut seen = vec![];
    for line in lines.take(50) {
        let line = line.unwrap();
        let started = line.contains("addr");
        seen.push(line);
        if started {
            break;
        }
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(seen.last().is_some_and(|l| l.contains("addr")), "{seen:?}");
    assert!(seen.iter().all(|l| !l.contains('\u{1b}')), "{seen:?}");
}
