//! The PostgreSQL backend against a real PostgreSQL (127.0.0.1:5432 with
//! trust auth, or `MORPHSPACE_TEST_POSTGRES`): each test makes a database of
//! its own. Without a server the tests say SKIPPED, unless
//! `MORPHSPACE_REQUIRE_TOOLS=1`.

use serde_json::json;

use crate::common::{random_bases, spawn_with, tool_ready, vector, vector_space, TestApp};

/// A fresh, empty database on the test server, or `None` without one.
async fn fresh_database() -> Option<String> {
    let admin = std::env::var("MORPHSPACE_TEST_POSTGRES")
        .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into());
    use sqlx::{Connection, Executor};
    let mut conn = match sqlx::PgConnection::connect(&admin).await {
        Ok(c) => c,
        Err(_) => return None,
    };
    let name = format!("morphspace_test_{}", uuid::Uuid::new_v4().simple());
    conn.execute(format!("CREATE DATABASE {name}").as_str())
        .await
        .unwrap();
    let (base, _) = admin.rsplit_once('/').unwrap();
    Some(format!("{base}/{name}"))
}

/// Drops a database [`fresh_database`] made.
async fn drop_database(url: &str) {
    use sqlx::{Connection, Executor};
    let (base, name) = url.rsplit_once('/').unwrap();
    let mut conn = sqlx::PgConnection::connect(&format!("{base}/postgres"))
        .await
        .unwrap();
    conn.execute(format!("DROP DATABASE {name} WITH (FORCE)").as_str())
        .await
        .unwrap();
}

async fn start(database: &str, workers: usize) -> TestApp {
    spawn_with(tempfile::tempdir().unwrap(), database.to_string(), |c| {
        c.workers = Some(workers);
    })
    .await
}

#[tokio::test]
async fn a_space_and_its_jobs_live_in_postgres_across_restarts() {
    let db = fresh_database().await;
    if !tool_ready(db.is_some(), "PostgreSQL at 127.0.0.1:5432") {
        return;
    }
    let db = db.unwrap();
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
    let (dir, _) = app.stop().await;
    drop(dir);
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
    drop_database(&db).await;
}

#[tokio::test]
async fn two_replicas_share_spaces_and_finish_every_job_once() {
    let db = fresh_database().await;
    if !tool_ready(db.is_some(), "PostgreSQL at 127.0.0.1:5432") {
        return;
    }
    let db = db.unwrap();
    let (a, b) = (start(&db, 2).await, start(&db, 2).await);
    let bases = random_bases(3, 3, 20);
    let space = a.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    // Registered on A, read and used on B.
    let (s, seen) = b.get("/v1/spaces/{id}", &format!("/v1/spaces/{id}")).await;
    assert_eq!((s.as_u16(), &seen["id"]), (200, &space["id"]));
    let mut ids = vec![];
    for k in 0..40 {
        let app = if k % 2 == 0 { &a } else { &b };
        let target: Vec<f64> = (0..20).map(|i| bases[k % 3][i] + 0.01 * k as f64).collect();
        let job = app.submit(&id, json!({"object": vector(&target)})).await;
        ids.push(job["id"].as_str().unwrap().to_string());
    }
    for (k, job) in ids.iter().enumerate() {
        let reader = if k % 2 == 0 { &b } else { &a };
        let done = reader.wait_job(job).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        assert_eq!(done["attempts"], 1, "claimed once: {done}");
    }
    let (_, jobs) = a.get("/v1/jobs", "/v1/jobs?limit=100").await;
    assert_eq!(jobs["total"], 40, "none lost or duplicated");
    a.stop().await;
    b.stop().await;
    drop_database(&db).await;
}
