//! The worker slot reserved for jobs whose cost is bounded before they
//! start: while one tenant's long jobs hold every worker, another tenant's
//! least-squares job does not wait for them to end.

use std::time::{Duration, Instant};

use serde_json::{json, Value};

use crate::common::{spawn_with, temp_database, vector};

async fn status(app: &crate::common::TestApp, key: &str, id: &str) -> Value {
    app.client
        .get(format!("{}/v1/jobs/{id}", app.url))
        .bearer_auth(key)
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_least_squares_job_does_not_wait_behind_long_jobs_holding_every_worker() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha,beta".into());
        c.workers = Some(2);
    })
    .await;
    let client = &app.client;
    let call = |key: &'static str, path: String, body: Value| {
        client
            .post(format!("{}{path}", app.url))
            .bearer_auth(key)
            .json(&body)
            .send()
    };
    // Alpha's target lies off its space's plane, so annealing never
    // converges and runs for its time.
    let bases = json!([
        vector(&[0.0, 0.0, 0.0]),
        vector(&[1.0, 0.0, 0.0]),
        vector(&[0.0, 1.0, 0.0])
    ]);
    let space = |key, distance| {
        call(
            key,
            "/v1/spaces".into(),
            json!({"kind": "vector", "distance": distance, "bases": bases}),
        )
    };
    let a: Value = space("alpha", "l1").await.unwrap().json().await.unwrap();
    let b: Value = space("beta", "l2").await.unwrap().json().await.unwrap();
    let (a, b) = (a["id"].as_str().unwrap(), b["id"].as_str().unwrap());
    // Four jobs of 6 s each: both worker slots are alpha's for 12 s.
    let long = json!({"object": vector(&[0.3, 0.3, 1.0]), "method": "annealing",
        "options": {"max_seconds": 6.0, "tolerance": 1e-300, "cooling": 0.999999, "max_evaluations": 1_000_000_000u64}});
    let mut alphas = vec![];
    for _ in 0..4 {
        let j: Value = call("alpha", format!("/v1/spaces/{a}/analyses"), long.clone())
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        alphas.push(j["id"].as_str().unwrap().to_string());
    }
    // Wait until alpha holds both slots.
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let mut running = 0;
        for id in &alphas {
            if status(&app, "alpha", id).await["status"] == "processing" {
                running += 1;
            }
        }
        if running == 2 {
            break;
        }
        if Instant::now() > deadline {
            let mut seen = vec![];
            for id in &alphas {
                seen.push(status(&app, "alpha", id).await);
            }
            panic!("alpha's jobs did not start: {seen:?}");
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let ls = json!({"object": vector(&[0.3, 0.3, 1.0]), "method": "least_squares"});
    let j: Value = call("beta", format!("/v1/spaces/{b}/analyses"), ls)
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let id = j["id"].as_str().unwrap().to_string();
    let t0 = Instant::now();
    let done = loop {
        let j = status(&app, "beta", &id).await;
        if j["status"] == "succeeded" {
            break j;
        }
        assert!(Instant::now() < deadline + Duration::from_secs(30), "{j}");
        tokio::time::sleep(Duration::from_millis(10)).await;
    };
    let waited = t0.elapsed();
    // Alpha's first two jobs are still running: beta's did not wait for a
    // worker slot.
    let mut still = 0;
    for id in &alphas[..2] {
        if status(&app, "alpha", id).await["status"] == "processing" {
            still += 1;
        }
    }
    assert_eq!(
        still, 2,
        "beta's job ended after {waited:?}, once alpha's had: {done}"
    );
    eprintln!("beta's least-squares job ended {waited:?} after its submission, beside alpha's two 6 s jobs");
}
