//! A soak: several tenants mixing valid requests (synthesis, registration,
//! jobs, derived views, a batch's event stream, with one tenant's webhooks
//! going to slow receivers) with cut-off, oversized and malformed ones for
//! a while (15 s here; `MORPHSPACE_SOAK_SECONDS=60
//! cargo test -p morphspace-server --test soak -- --nocapture` for the
//! minute the issue asks for). Every valid request succeeds, `/healthz`
//! stays fast, memory comes back, and the database is intact.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::common::{malloc_report, settled_rss, spawn_with, temp_database, vector};
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_mixed_hostile_load_leaves_the_service_healthy() {
    if !crate::common::in_own_process("soak::a_mixed_hostile_load_leaves_the_service_healthy") {
        return;
    }
    let seconds: u64 = std::env::var("MORPHSPACE_SOAK_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db.clone(), |c| {
        c.api_keys = Some("t1,t2,t3".into());
        c.request_timeout = 2.0;
        c.max_object_values = 1 << 20;
        c.max_space_values = 1 << 22;
        c.workers = Some(1);
        // Idle keep-alive connections are closed after a second, so that
        // what the clients left open is gone when memory is measured.
        c.idle_timeout = 1.0;
        // The slow receivers below are on loopback.
        c.webhook_allow_private = true;
        c.derived_wait = 0.5;
    })
    .await;
    // Webhooks with slow receivers: t1's eight endpoints answer after 2 s.
    let slow = {
        let app = axum::Router::new().route(
            "/{*rest}",
            axum::routing::post(|| async {
                tokio::time::sleep(Duration::from_secs(2)).await;
                axum::http::StatusCode::NO_CONTENT
            }),
        );
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let port = listener.local_addr().unwrap().port();
        tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
        format!("http://127.0.0.1:{port}")
    };
    let url = app.url.clone();
    let keys = ["t1", "t2", "t3"];
    // Warm up: one of everything, then the baseline memory.
    let space_of = |k: u64| {
        let bases: Vec<Value> = (0..3)
            .map(|i| {
                vector(
                    &(0..256)
                        .map(|j| ((i * 7 + j) as f64 + k as f64).sin())
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        json!({"kind": "vector", "bases": bases})
    };
    let client = reqwest::Client::new();
    let mut spaces = Vec::new();
    for key in keys {
        let r = client
            .post(format!("{url}/v1/spaces"))
            .bearer_auth(key)
            .json(&space_of(0))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 201);
        let v: Value = r.json().await.unwrap();
        spaces.push(v["id"].as_str().unwrap().to_string());
    }
    for k in 0..8 {
        let r = client
            .post(format!("{url}/v1/webhooks"))
            .bearer_auth("t1")
            .json(&json!({"url": format!("{slow}/hook/{k}")}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 201);
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    // The idle baseline the latency under load is held to.
    let idle = crate::common::idle_health_p99(&client, &url, 50).await;
    // A warm-up round of the same mix fills the caches a running service
    // keeps (SQLite's page caches, pooled buffers); memory is measured from
    // the end of it.
    let mut start_rss = 0;
    let mut outcome = None;
    for (round, secs) in [(0, 3), (1, seconds)] {
        if round == 1 {
            tokio::time::sleep(Duration::from_millis(1500)).await;
            start_rss = settled_rss();
        }
        let deadline = Instant::now() + Duration::from_secs(secs);
        let valid_ok = Arc::new(AtomicUsize::new(0));
        let valid_failed = Arc::new(Mutex::default());
        let hostile = Arc::new(AtomicUsize::new(0));
        // Large bodies are encoded once: the clients share the runtime with
        // the server here, and encoding them per request would measure the
        // clients, not the service.
        let big: Vec<Value> = (0..4).map(|i| vector(&vec![i as f64; 1 << 19])).collect();
        let big = axum::body::Bytes::from(
            serde_json::to_vec(&json!({"kind": "vector", "bases": big})).unwrap(),
        );
        let oversized = axum::body::Bytes::from(
            serde_json::to_vec(&json!({"object": {"values": vec![0.0; (1 << 20) + 1]}})).unwrap(),
        );
        let mut tasks = Vec::new();
        for c in 0..6usize {
            let (url, spaces) = (url.clone(), spaces.clone());
            let (big, oversized) = (big.clone(), oversized.clone());
            let (valid_ok, valid_failed, hostile) =
                (valid_ok.clone(), valid_failed.clone(), hostile.clone());
            tasks.push(tokio::spawn(async move {
                let client = reqwest::Client::new();
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(c as u64);
                let mut k = 0u64;
                while Instant::now() < deadline {
                    k += 1;
                    let t = rng.gen_range(0..3usize);
                    let (key, space) = (keys[t], &spaces[t]);
                    match rng.gen_range(0..8) {
                        // Valid: synthesize, register, analyse.
                        0 | 1 => {
                            let r = client
                                .post(format!("{url}/v1/spaces/{space}/synthesize"))
                                .bearer_auth(key)
                                .json(&json!({"coordinates": [rng.gen_range(-1.0..1.0), 0.5]}))
                                .send()
                                .await;
                            record(
                                r.map(|r| r.status().as_u16()),
                                200,
                                &valid_ok,
                                &valid_failed,
                                "synthesize",
                            );
                        }
                        2 => {
                            let r = client
                                .post(format!("{url}/v1/spaces"))
                                .bearer_auth(key)
                                .json(&space_of(k))
                                .send()
                                .await;
                            record(
                                r.map(|r| r.status().as_u16()),
                                201,
                                &valid_ok,
                                &valid_failed,
                                "register",
                            );
                        }
                        3 => {
                            let r = client
                                .post(format!("{url}/v1/spaces/{space}/analyses"))
                                .bearer_auth(key)
                                .json(&json!({"object": vector(&vec![0.25; 256])}))
                                .send()
                                .await;
                            record(
                                r.map(|r| r.status().as_u16()),
                                202,
                                &valid_ok,
                                &valid_failed,
                                "analyse",
                            );
                        }
                        // Derived views: computed once, 200 or 202.
                        6 => {
                            let view = ["properties", "modes"][rng.gen_range(0..2)];
                            let r = client
                                .get(format!("{url}/v1/spaces/{space}/{view}"))
                                .bearer_auth(key)
                                .send()
                                .await
                                .map(|r| r.status().as_u16());
                            let r = match r {
                                Ok(202) => Ok(200),
                                other => other,
                            };
                            record(r, 200, &valid_ok, &valid_failed, view);
                        }
                        // A small batch job, followed by its event stream
                        // to the end.
                        7 => {
                            let objects = vec![vector(&vec![0.25; 256]); 20];
                            let job = client
                                .post(format!("{url}/v1/spaces/{space}/analyses"))
                                .bearer_auth(key)
                                .json(&json!({"objects": objects}))
                                .send()
                                .await;
                            let id = match job {
                                Ok(r) if r.status() == 202 => r
                                    .json::<Value>()
                                    .await
                                    .ok()
                                    .and_then(|j| j["id"].as_str().map(str::to_string)),
                                _ => None,
                            };
                            let ended = match id {
                                Some(id) => match client
                                    .get(format!("{url}/v1/jobs/{id}/events"))
                                    .bearer_auth(key)
                                    .send()
                                    .await
                                {
                                    Ok(r) => r.text().await.is_ok_and(|t| t.contains("event: end")),
                                    Err(_) => false,
                                },
                                None => false,
                            };
                            record(
                                Ok(if ended { 200 } else { 0 }),
                                200,
                                &valid_ok,
                                &valid_failed,
                                "batch events",
                            );
                        }
                        // Cut off mid-registration by the client.
                        4 => {
                            let _ = client
                                .post(format!("{url}/v1/spaces"))
                                .bearer_auth(key)
                                .header("content-type", "application/json")
                                .body(big.clone())
                                .timeout(Duration::from_millis(rng.gen_range(5..200)))
                                .send()
                                .await;
                            hostile.fetch_add(1, Ordering::Relaxed);
                        }
                        // Oversized, malformed, or with a wrong key: all 4xx.
                        5 => {
                            let r = match rng.gen_range(0..3) {
                                0 => {
                                    client
                                        .post(format!("{url}/v1/spaces/{space}/analyses"))
                                        .bearer_auth(key)
                                        .header("content-type", "application/json")
                                        .body(oversized.clone())
                                        .send()
                                        .await
                                }
                                1 => {
                                    client
                                        .post(format!("{url}/v1/spaces"))
                                        .bearer_auth(key)
                                        .header("content-type", "application/json")
                                        .body("{\"kind\": \"vector\", \"bases\": [")
                                        .send()
                                        .await
                                }
                                _ => {
                                    client
                                        .get(format!("{url}/v1/spaces"))
                                        .bearer_auth("nope")
                                        .send()
                                        .await
                                }
                            };
                            let s = r.map(|r| r.status().as_u16()).unwrap_or(0);
                            assert!((400..500).contains(&s), "a hostile request got {s}");
                            hostile.fetch_add(1, Ordering::Relaxed);
                        }
                        _ => unreachable!("the range is 0..8"),
                    }
                }
            }));
        }
        let mut health = Vec::new();
        while Instant::now() < deadline {
            let t = Instant::now();
            let r = client.get(format!("{url}/healthz")).send().await.unwrap();
            assert_eq!(r.status(), 200);
            health.push(t.elapsed());
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        for t in tasks {
            t.await.unwrap();
        }
        outcome = Some((valid_ok, valid_failed, hostile, health));
    }
    let (valid_ok, valid_failed, hostile, mut health) = outcome.unwrap();
    let p99 = crate::common::p99(&mut health);
    let failed = valid_failed.lock().unwrap().clone();
    eprintln!(
        "soak {seconds} s: {} valid requests ok, {} failed {:?}; {} hostile; /healthz p99 {p99:?} of {}",
        valid_ok.load(Ordering::Relaxed),
        failed.len(),
        failed.iter().take(5).collect::<Vec<_>>(),
        hostile.load(Ordering::Relaxed),
        health.len()
    );
    assert!(failed.is_empty(), "{failed:?}");
    crate::common::assert_within_multiple("/healthz p99 under the soak", p99, idle, 50);
    // Let the queue drain (jobs are small), then memory and the file.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let end_rss = settled_rss();
    let state = app.server.as_ref().unwrap().state.clone();
    eprintln!(
        "cache {:?}, compute running {}",
        state.spaces.usage(),
        state.compute.running()
    );
    eprintln!("{}", malloc_report());
    eprintln!(
        "RSS {:.0} MB at the start, {:.0} MB at the end",
        start_rss as f64 / 1048576.0,
        end_rss as f64 / 1048576.0
    );
    assert!(
        (end_rss as f64) < 1.2 * start_rss as f64 + 8.0 * 1048576.0,
        "{start_rss} -> {end_rss}"
    );
    assert_eq!(crate::common::database::integrity(&db).await, "ok");
}

use std::sync::Mutex;

fn record(
    r: reqwest::Result<u16>,
    want: u16,
    ok: &AtomicUsize,
    failed: &Mutex<Vec<String>>,
    what: &str,
) {
    match r {
        Ok(s) if s == want => {
            ok.fetch_add(1, Ordering::Relaxed);
        }
        other => failed.lock().unwrap().push(format!("{what}: {other:?}")),
    }
}
