//! An Idempotency-Key makes one job, whatever happens between the job's
//! commit and its answer: the key is written in the job's own row, so a
//! retry after an unknown outcome finds the committed job.

use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use serde_json::{json, Value};

use crate::common::database::{postgres_database, sql};
use crate::common::{random_bases, spawn_app, spawn_with, tool_ready, vector, vector_space};

/// One keyed submission: its status, the job's id (on a 202) and whether
/// it was a replay.
async fn keyed(
    client: &reqwest::Client,
    url: &str,
    key: &str,
    body: &Value,
) -> Option<(u16, Option<String>, bool)> {
    let r = client
        .post(url)
        .header("Idempotency-Key", key)
        .json(body)
        .send()
        .await
        .ok()?;
    let status = r.status().as_u16();
    let replayed = r.headers().contains_key("idempotent-replayed");
    let v: Value = r.json().await.ok()?;
    Some((status, v["id"].as_str().map(str::to_string), replayed))
}

/// What a client sees when the database lost the response after the job
/// committed (the key left in progress with no response, or freed as a
/// failed request's is): the retry finds the job, on both backends.
#[tokio::test]
async fn a_retry_after_a_lost_answer_finds_the_committed_job() {
    let app = spawn_app(1).await;
    let bases = random_bases(3, 3, 5);
    let sid = app.create_space(vector_space(&bases)).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let url = format!("{}/v1/spaces/{sid}/analyses", app.url);
    let body = json!({"object": vector(&bases[1])});
    for (k, lose) in [
        "UPDATE idempotency SET state = 'in_progress', status = NULL, body = NULL WHERE key LIKE $1",
        "DELETE FROM idempotency WHERE key LIKE $1",
    ]
    .into_iter()
    .enumerate()
    {
        let key = format!("lost-{k}");
        let (s, first, _) = keyed(&app.client, &url, &key, &body).await.unwrap();
        assert_eq!(s, 202);
        app.sql(lose, &[&format!("%:{key}")]).await;
        let (s, again, replayed) = keyed(&app.client, &url, &key, &body).await.unwrap();
        assert_eq!((s, &again), (202, &first), "{lose}");
        assert!(replayed || k == 1, "a replay says so");
        let n = app
            .sql(
                "SELECT CAST(COUNT(*) AS TEXT) FROM jobs WHERE space_id = $1",
                &[&sid],
            )
            .await;
        assert_eq!(n, vec![(k + 1).to_string()], "{lose}: one job per key");
    }
    app.assert_queue_counted().await;
}

/// Keyed submissions while the service's PostgreSQL sessions are
/// terminated in a loop: every key, retried until it is answered 202, has
/// exactly one job, the one its answer names.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn terminated_sessions_never_make_a_key_two_jobs() {
    let db = postgres_database();
    if !tool_ready(db.is_some(), "PostgreSQL at 127.0.0.1:5432") {
        return;
    }
    let (scratch, db) = db.unwrap();
    let app = spawn_with(scratch, db.clone(), |c| {
        c.workers = Some(1);
        // A key a killed session left in progress is taken over after
        // the request timeout and 30 s.
        c.request_timeout = 3.0;
    })
    .await;
    let bases = random_bases(7, 3, 5);
    let sid = app.create_space(vector_space(&bases)).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let (_, name) = db.rsplit_once('/').unwrap();
    let name = name.to_string();
    let stop = Arc::new(AtomicBool::new(false));
    let kills = Arc::new(AtomicUsize::new(0));
    let killer = {
        let (stop, kills, db) = (stop.clone(), kills.clone(), db.clone());
        tokio::spawn(async move {
            while !stop.load(Ordering::SeqCst) {
                let killed = sql(
                    &db,
                    "SELECT CAST(pg_terminate_backend(pid) AS TEXT) FROM pg_stat_activity
                     WHERE datname = $1 AND pid <> pg_backend_pid() AND backend_type = 'client backend'",
                    &[&name],
                )
                .await;
                kills.fetch_add(killed.len(), Ordering::SeqCst);
                tokio::time::sleep(Duration::from_millis(15)).await;
            }
        })
    };
    let url = format!("{}/v1/spaces/{sid}/analyses", app.url);
    let keys: Vec<String> = (0..160).map(|k| format!("kill-{k}")).collect();
    let client = reqwest::Client::new();
    let answered: Vec<(String, String, usize)> =
        futures_util::future::join_all(keys.chunks(20).map(|group| {
            let (client, url, bases) = (client.clone(), url.clone(), bases.clone());
            let group = group.to_vec();
            async move {
                let mut out = vec![];
                for (k, key) in group.iter().enumerate() {
                    let body = json!({"object": vector(&bases[k % 3])});
                    let deadline = Instant::now() + Duration::from_secs(120);
                    let mut tries = 0;
                    let id = loop {
                        tries += 1;
                        if let Some((202, Some(id), _)) = keyed(&client, &url, key, &body).await {
                            break id;
                        }
                        assert!(Instant::now() < deadline, "{key} never answered 202");
                        tokio::time::sleep(Duration::from_millis(50)).await;
                    };
                    out.push((key.clone(), id, tries));
                }
                out
            }
        }))
        .await
        .into_iter()
        .flatten()
        .collect();
    stop.store(true, Ordering::SeqCst);
    killer.await.unwrap();
    let kills = kills.load(Ordering::SeqCst);
    let retried = answered.iter().filter(|(_, _, t)| *t > 1).count();
    assert!(kills > 20, "only {kills} sessions were terminated");
    // Every key's answer names the one job that has its key.
    let jobs: HashMap<String, String> = app
        .sql(
            "SELECT idempotency_key || ' ' || id FROM jobs WHERE space_id = $1",
            &[&sid],
        )
        .await
        .into_iter()
        .map(|l| {
            let (k, id) = l.rsplit_once(' ').unwrap();
            (k.rsplit_once(':').unwrap().1.to_string(), id.to_string())
        })
        .collect();
    let total = app
        .sql("SELECT CAST(COUNT(*) AS TEXT) FROM jobs", &[])
        .await;
    assert_eq!(
        total,
        vec![keys.len().to_string()],
        "{} keys made {} jobs ({kills} sessions terminated, {retried} keys retried)",
        keys.len(),
        total[0]
    );
    let ids: HashSet<&String> = answered.iter().map(|(_, id, _)| id).collect();
    assert_eq!(ids.len(), keys.len());
    for (key, id, _) in &answered {
        assert_eq!(jobs.get(key), Some(id), "{key}");
    }
    eprintln!(
        "{} keys, {kills} sessions terminated, {retried} keys retried: one job each",
        keys.len()
    );
}
