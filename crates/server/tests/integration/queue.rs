//! The job queue: cancel, delete, restarts, concurrency and back-pressure.

//! The service over real HTTP: every endpoint, errors, restart, concurrency.

use crate::common::*;
use serde_json::{json, Value};

#[tokio::test]
async fn cancel_and_delete() {
    let app = spawn_app(0).await; // no workers: jobs stay enqueued
    let space = app.create_space(vector_space(&random_bases(4, 3, 5))).await;
    let id = space["id"].as_str().unwrap();
    let job = app.submit(id, json!({"object": vector(&[0.1; 5])})).await;
    let jid = job["id"].as_str().unwrap();
    let (s, c) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{jid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(s, 202);
    assert_eq!(c["status"], "canceled");
    assert_eq!(c["error"]["code"], "canceled");
    let (s, p) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{jid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (409, Some("job_finished"))
    );
    // Deleting a space cancels its pending jobs.
    let pending = app.submit(id, json!({"object": vector(&[0.2; 5])})).await;
    let r = app
        .client
        .delete(format!("{}/v1/spaces/{id}", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);
    let (s, _) = app
        .get("/v1/spaces/{id}", &format!("/v1/spaces/{id}"))
        .await;
    assert_eq!(s, 404);
    let (_, j) = app
        .get(
            "/v1/jobs/{id}",
            &format!("/v1/jobs/{}", pending["id"].as_str().unwrap()),
        )
        .await;
    assert_eq!(j["status"], "canceled");
    assert_eq!(j["error"]["code"], "space_deleted");
    let r = app
        .client
        .delete(format!("{}/v1/spaces/{id}", app.url))
        .send()
        .await
        .unwrap();
    let (s, _) = app.checked("delete", "/v1/spaces/{id}", r).await;
    assert_eq!(s, 404);
    let (_, list) = app
        .get(
            "/v1/jobs",
            &format!("/v1/jobs?status=canceled&space_id={id}"),
        )
        .await;
    assert_eq!(list["total"], 2);
    app.assert_queue_counted().await;
}

#[tokio::test]
async fn jobs_survive_a_restart_and_precomputation_is_reused() {
    let app = spawn_app(0).await;
    let bases = random_bases(5, 4, 30);
    let l1 = app
        .create_space(json!({"kind": "vector", "distance": "l1", "bases": bases.iter().map(|b| vector(b)).collect::<Vec<_>>()}))
        .await;
    let l2 = app.create_space(vector_space(&bases)).await;
    let target: Vec<f64> = (0..30)
        .map(|k| 0.25 * (bases[0][k] + bases[1][k] + bases[2][k] + bases[3][k]))
        .collect();
    let mut jobs = vec![];
    for s in [&l1, &l2, &l2] {
        jobs.push(
            app.submit(
                s["id"].as_str().unwrap(),
                json!({"object": vector(&target)}),
            )
            .await,
        );
    }
    // The process dies with one job processing.
    let first = jobs[0]["id"].as_str().unwrap().to_string();
    app.sql(
        "UPDATE jobs SET status = 'processing', attempts = 1 WHERE id = $1",
        &[&first],
    )
    .await;
    let (dir, db) = app.stop().await;
    let app = spawn_on(dir, db, 2, None).await;
    // The l1 space's M came back from disk: no line searches at load.
    let stored = app
        .server
        .as_ref()
        .unwrap()
        .state
        .store
        .load_space(l1["id"].as_str().unwrap(), "")
        .await
        .unwrap()
        .unwrap();
    assert!(stored.precomputed.projection.is_some() && stored.precomputed.gram.is_none());
    for (i, j) in jobs.iter().enumerate() {
        let done = app.wait_job(j["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        let w = floats(&done["result"]["weights"]);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // Under l1 the axis projection is not a linear map (a weighted
        // median), so the seed's method is exact only for l2 (the l2 jobs).
        if i > 0 {
            assert!(w.iter().all(|x| (x - 0.25).abs() < 1e-9), "{w:?}");
        }
    }
    let (_, again) = app
        .get(
            "/v1/spaces/{id}",
            &format!("/v1/spaces/{}", l2["id"].as_str().unwrap()),
        )
        .await;
    assert_eq!(again, l2);
    let (_, done) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{first}")).await;
    assert_eq!(done["attempts"], 2);
}

#[tokio::test]
async fn concurrent_submissions_are_all_accounted_for() {
    let app = spawn_app(2).await;
    let bases = random_bases(6, 4, 16);
    let space = app.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    let mut tasks = vec![];
    for i in 0..200 {
        let client = app.client.clone();
        let url = format!("{}/v1/spaces/{id}/analyses", app.url);
        let target: Vec<f64> = (0..16).map(|k| bases[i % 4][k]).collect();
        tasks.push(tokio::spawn(async move {
            let r = client
                .post(url)
                .json(&json!({"object": {"values": target}}))
                .send()
                .await
                .unwrap();
            (r.status(), r.json::<Value>().await.unwrap())
        }));
    }
    let mut ids = vec![];
    for t in tasks {
        let (s, job) = t.await.unwrap();
        assert_eq!(s, 202, "{job}");
        ids.push(job["id"].as_str().unwrap().to_string());
    }
    for (i, jid) in ids.iter().enumerate() {
        let done = app.wait_job(jid).await;
        assert_eq!(done["status"], "succeeded");
        let w = floats(&done["result"]["weights"]);
        assert!((w[i % 4] - 1.0).abs() < 1e-9, "{w:?}");
    }
    let (_, list) = app
        .get(
            "/v1/jobs",
            &format!("/v1/jobs?space_id={id}&status=succeeded&limit=1000"),
        )
        .await;
    assert_eq!(list["total"], 200);
    assert_eq!(list["results"].as_array().unwrap().len(), 200);
    app.assert_queue_counted().await;
}

#[tokio::test]
async fn a_full_queue_answers_429_and_metrics_count_requests() {
    let (_dir, db) = crate::common::temp_database();
    let mut config = morphspace_server::Config::for_database(db);
    config.workers = Some(0);
    config.max_queue = 2;
    let server = morphspace_server::start(config).await.unwrap();
    let client = reqwest::Client::new();
    let url = server.url();
    let space: Value = client
        .post(format!("{url}/v1/spaces"))
        .json(&vector_space(&random_bases(9, 2, 3)))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let submit = || {
        client
            .post(format!(
                "{url}/v1/spaces/{}/analyses",
                space["id"].as_str().unwrap()
            ))
            .json(&json!({"object": vector(&[0.1, 0.2, 0.3])}))
            .send()
    };
    assert_eq!(submit().await.unwrap().status(), 202);
    assert_eq!(submit().await.unwrap().status(), 202);
    let full = submit().await.unwrap();
    assert_eq!(full.status(), 429);
    assert_eq!(full.headers()["retry-after"], "5");
    assert_eq!(full.json::<Value>().await.unwrap()["code"], "queue_full");
    let m = client
        .get(format!("{url}/metrics"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(m.contains("morphspace_http_request_duration_seconds_count{route=\"/v1/spaces/{id}/analyses\",method=\"POST\",status=\"202\"} 2"), "{m}");
    assert!(m.contains("status=\"429\"} 1"));
    assert!(m.contains("morphspace_jobs{status=\"enqueued\"} 2"));
    exposition_parses(&m);
    server.shutdown().await;
}

/// `text` is what the Prometheus project's own parser (its Python client's)
/// reads as the families the service documents, each of its type.
fn exposition_parses(text: &str) {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let have = Command::new("python3")
        .args(["-c", "import prometheus_client"])
        .status()
        .is_ok_and(|s| s.success());
    if !tool_ready(
        have,
        "prometheus_client (pip install -r clients/python/requirements.txt)",
    ) {
        return;
    }
    let script = "import sys\n\
        from prometheus_client.parser import text_string_to_metric_families as parse\n\
        for f in parse(sys.stdin.read()):\n    print(f.name, f.type, len(f.samples))";
    let mut child = Command::new("python3")
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}\n{text}",
        String::from_utf8_lossy(&out.stderr)
    );
    for family in [
        "morphspace_http_request_duration_seconds histogram",
        "morphspace_jobs gauge",
        "morphspace_compute_running gauge",
        "morphspace_derived_views_in_flight gauge",
    ] {
        assert!(
            stdout.lines().any(|l| l.starts_with(&format!("{family} "))),
            "{family} not parsed from\n{text}\nparsed: {stdout}"
        );
    }
}

#[tokio::test]
async fn a_thousand_concurrent_submissions_mixed_with_reads() {
    let app = spawn_app(2).await;
    let bases = random_bases(12, 3, 8);
    let space = app.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    let mut tasks = vec![];
    for i in 0..1000 {
        let client = app.client.clone();
        let (url, id) = (app.url.clone(), id.clone());
        tasks.push(tokio::spawn(async move {
            let r = if i % 2 == 0 {
                client
                    .post(format!("{url}/v1/spaces/{id}/analyses"))
                    .json(&json!({"object": {"values": vec![0.1 * i as f64; 8]}}))
                    .send()
                    .await
            } else if i % 4 == 1 {
                client
                    .get(format!("{url}/v1/jobs?space_id={id}&limit=5"))
                    .send()
                    .await
            } else {
                client
                    .post(format!("{url}/v1/spaces/{id}/synthesize"))
                    .json(&json!({"weights": [0.2, 0.3, 0.5]}))
                    .send()
                    .await
            };
            let r = r.unwrap();
            let status = r.status();
            let body = r.text().await.unwrap();
            (i, status, body)
        }));
    }
    let mut submitted = vec![];
    for t in tasks {
        let (i, status, body) = t.await.unwrap();
        assert!(!status.is_server_error(), "{status}: {body}");
        assert!(!body.contains("database is locked"));
        if i % 2 == 0 {
            assert_eq!(status, 202, "{body}");
            submitted.push(
                serde_json::from_str::<Value>(&body).unwrap()["id"]
                    .as_str()
                    .unwrap()
                    .to_string(),
            );
        } else {
            assert_eq!(status, 200, "{body}");
        }
    }
    assert_eq!(submitted.len(), 500);
    for jid in &submitted {
        assert_eq!(app.wait_job(jid).await["status"], "succeeded");
    }
    let (_, list) = app
        .get(
            "/v1/jobs",
            &format!("/v1/jobs?space_id={id}&status=succeeded&limit=1"),
        )
        .await;
    assert_eq!(list["total"], 500, "every job accounted for");
    app.assert_queue_counted().await;
}

/// A job's end and each insert write the counts and the outbox themselves
/// (`store/sql/ended.rs`): the one trigger left drops the target of a job
/// that ended, and writes neither an event nor a counter.
#[tokio::test]
async fn no_trigger_writes_an_event_or_a_counter() {
    let app = spawn_app(0).await;
    let query = if database::is_sqlite(&app.database) {
        "SELECT name || ': ' || sql FROM sqlite_master WHERE type = 'trigger' ORDER BY name"
    } else {
        "SELECT t.tgname || ': ' || pg_get_functiondef(t.tgfoid)
         FROM pg_trigger t WHERE NOT t.tgisinternal ORDER BY t.tgname"
    };
    let triggers = database::sql(&app.database, query, &[]).await;
    assert_eq!(triggers.len(), 1, "{triggers:?}");
    assert!(
        triggers[0].starts_with("jobs_drop_target: "),
        "{triggers:?}"
    );
    for table in ["webhook_events", "deliveries", "tenant_queue"] {
        assert!(!triggers[0].contains(table), "{triggers:?}");
    }
    app.stop().await;
}
