//! Hostile load: registrations abandoned mid-computation while /healthz is
//! watched, a shutdown with an event stream open, and one tenant's batch
//! claim against another's turn.

use std::time::{Duration, Instant};

use crate::common::{spawn_with, temp_database, vector};
use serde_json::{json, Value};

/// An `arap` polygon space of `n` wavy 16-point polygons under l1: about
/// n^2 x 34 morph evaluations to register.
fn heavy_arap_space(n: usize, points: usize) -> Value {
    let bases: Vec<Value> = (0..n)
        .map(|k| {
            let pts: Vec<[f64; 2]> = (0..points)
                .map(|i| {
                    let a = i as f64 * std::f64::consts::TAU / points as f64;
                    let r = 1.0 + k as f64 / n as f64 * (3.0 * a).sin();
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            json!({ "points": pts })
        })
        .collect();
    json!({"kind": "polygon", "morph": "arap", "distance": "l1", "bases": bases})
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn abandoned_registrations_stop_and_health_stays_fast_under_load() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| c.workers = Some(0)).await;
    let state = app.server.as_ref().unwrap().state.clone();
    // 110 bases of 64 points: each registration takes about 3.3 s here,
    // twice the clients' 1.5 s, within the 10 s registration bound (whose
    // estimate is 8.4 s). 100 bases of 16 points no longer outlasted the
    // clients once arap got faster (0.78 s).
    let body = heavy_arap_space(110, 64);
    let idle = crate::common::idle_health_p99(&app.client, &app.url, 50).await;
    // Four heavy registrations at once (two run, two wait for the pool),
    // while /healthz is asked every 20 ms.
    let tasks: Vec<_> = (0..4)
        .map(|_| {
            let r = app
                .client
                .post(format!("{}/v1/spaces", app.url))
                .json(&body)
                .timeout(Duration::from_millis(1500));
            tokio::spawn(async move { r.send().await.map(|r| r.status().as_u16()) })
        })
        .collect();
    tokio::time::sleep(Duration::from_millis(200)).await;
    assert_eq!(
        state.compute.running(),
        2,
        "two registrations run, on the pool"
    );
    let p99 = crate::common::idle_health_p99(&app.client, &app.url, 50).await;
    crate::common::assert_within_multiple("/healthz p99 under 4 registrations", p99, idle, 50);
    // The clients give up at 1.5 s: their computations stop within 1 s.
    for t in tasks {
        let got = t.await.unwrap();
        assert!(got.is_err(), "cut off by the client: {got:?}");
    }
    let cut = Instant::now();
    while state.compute.running() > 0 {
        assert!(
            cut.elapsed() < Duration::from_secs(1),
            "abandoned work still running"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    eprintln!(
        "abandoned registrations stopped {:?} after the cut-off",
        cut.elapsed()
    );
    let (_, list) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(list["total"], 0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn shutdown_ends_within_its_grace_even_with_an_event_stream_open() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.shutdown_grace = 1.0;
    })
    .await;
    let space = app
        .create_space(json!({"kind": "vector", "distance": "l1",
            "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0]), vector(&[0.0, 1.0])]}))
        .await;
    let job = app
        .submit(
            space["id"].as_str().unwrap(),
            json!({"object": vector(&[0.3, 0.3]), "method": "annealing",
                   "options": {"max_seconds": 60.0, "tolerance": 1e-300, "max_evaluations": 1_000_000_000u64}}),
        )
        .await;
    // The job is handed back to the queue at shutdown, so its stream would
    // never see it end.
    let mut stream = app
        .client
        .get(format!(
            "{}/v1/jobs/{}/events",
            app.url,
            job["id"].as_str().unwrap()
        ))
        .send()
        .await
        .unwrap();
    assert_eq!(stream.status(), 200);
    assert!(stream.chunk().await.unwrap().is_some());
    let t = Instant::now();
    let stopped = tokio::time::timeout(Duration::from_secs(8), app.stop()).await;
    eprintln!("shutdown with an open event stream took {:?}", t.elapsed());
    assert!(stopped.is_ok(), "shutdown hung on the open stream");
}

/// One claim of several jobs takes the tenants in turn, counting the jobs
/// each has running: a tenant's k-th waiting job ranks by its running jobs
/// plus k, ties by age. Worked out by hand for three tenants.
#[tokio::test]
async fn a_batch_claim_takes_the_tenants_in_turn() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha,beta,gamma".into());
        c.workers = Some(0);
    })
    .await;
    let client = &app.client;
    let mut ids = std::collections::HashMap::new();
    for (key, jobs) in [("alpha", 6), ("beta", 2), ("gamma", 1)] {
        let space: Value = client
            .post(format!("{}/v1/spaces", app.url))
            .bearer_auth(key)
            .json(&json!({"kind": "vector", "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0])]}))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        for k in 0..jobs {
            let job: Value = client
                .post(format!(
                    "{}/v1/spaces/{}/analyses",
                    app.url,
                    space["id"].as_str().unwrap()
                ))
                .bearer_auth(key)
                .json(&json!({"object": vector(&[0.5, 0.0])}))
                .send()
                .await
                .unwrap()
                .json()
                .await
                .unwrap();
            ids.insert(
                job["id"].as_str().unwrap().to_string(),
                format!("{key}{}", k + 1),
            );
        }
    }
    let store = &app.server.as_ref().unwrap().state.store;
    let claim = |max: usize| {
        let ids = ids.clone();
        async move {
            let mut got: Vec<String> = store
                .claim("batch", 30.0, max)
                .await
                .unwrap()
                .iter()
                .map(|j| ids[&j.id].clone())
                .collect();
            got.sort();
            got
        }
    };
    // Nothing running: every tenant's first, then alpha's second (the oldest
    // of rank 2).
    assert_eq!(claim(4).await, ["alpha1", "alpha2", "beta1", "gamma1"]);
    // Running 2, 1, 1: beta2 ranks 2, alpha3 3 and alpha4 4.
    assert_eq!(claim(3).await, ["alpha3", "alpha4", "beta2"]);
    assert_eq!(claim(10).await, ["alpha5", "alpha6"]);
    assert!(claim(10).await.is_empty());
}
