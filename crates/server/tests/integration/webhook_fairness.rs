//! Webhooks under one tenant's load: its slow receivers cost only itself
//! (a tenant holds at most half of the delivery slots, an endpoint four
//! attempts at once), an event is stored once however many endpoints take
//! it, and settled deliveries are pruned after the retention.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::extract::State;
use axum::http::StatusCode;
use serde_json::{json, Value};

use crate::common::{random_bases, spawn_with, temp_database, TestApp};

/// A receiver that answers 204 after `delay`; it records when each request
/// arrived and the most it held at once.
#[derive(Clone, Default)]
struct Receiver {
    arrived: Arc<Mutex<Vec<Instant>>>,
    now: Arc<AtomicUsize>,
    most: Arc<AtomicUsize>,
}

async fn receiver(delay: Duration) -> (String, Receiver) {
    let r = Receiver::default();
    let app = axum::Router::new()
        .route(
            "/{*rest}",
            axum::routing::post(move |State(r): State<Receiver>| async move {
                r.arrived.lock().unwrap().push(Instant::now());
                let n = r.now.fetch_add(1, Ordering::SeqCst) + 1;
                r.most.fetch_max(n, Ordering::SeqCst);
                tokio::time::sleep(delay).await;
                r.now.fetch_sub(1, Ordering::SeqCst);
                StatusCode::NO_CONTENT
            }),
        )
        .with_state(r.clone());
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let port = listener.local_addr().unwrap().port();
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    (format!("http://127.0.0.1:{port}"), r)
}

/// A request as `key`'s tenant.
fn call(app: &TestApp, method: reqwest::Method, path: &str, key: &str) -> reqwest::RequestBuilder {
    app.client
        .request(method, format!("{}{path}", app.url))
        .header("Authorization", format!("Bearer {key}"))
}

async fn register(app: &TestApp, key: &str, url: &str) {
    let r = call(app, reqwest::Method::POST, "/v1/webhooks", key)
        .json(&json!({"url": url}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
}

async fn space(app: &TestApp, key: &str) -> String {
    let bases = random_bases(9, 3, 4);
    let body = json!({"kind": "vector", "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()});
    let r = call(app, reqwest::Method::POST, "/v1/spaces", key)
        .json(&body)
        .send()
        .await
        .unwrap();
    r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string()
}

/// Submits a job and waits for it to end; when it was submitted.
async fn job(app: &TestApp, key: &str, sid: &str) -> Instant {
    let submitted = Instant::now();
    let r = call(
        app,
        reqwest::Method::POST,
        &format!("/v1/spaces/{sid}/analyses"),
        key,
    )
    .json(&json!({"object": {"values": [0.1, 0.2, 0.3, 0.4]}}))
    .send()
    .await
    .unwrap();
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    loop {
        let j: Value = call(app, reqwest::Method::GET, &format!("/v1/jobs/{id}"), key)
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        if j["status"] == "succeeded" {
            return submitted;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}

async fn wait_for(r: &Receiver, n: usize, within: Duration) -> Instant {
    let deadline = Instant::now() + within;
    loop {
        if let Some(t) = r.arrived.lock().unwrap().get(n - 1) {
            return *t;
        }
        assert!(Instant::now() < deadline, "{n} deliveries did not arrive");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn one_tenants_slow_receivers_do_not_delay_another_tenants_events() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha-key,beta-key".into());
        c.webhook_allow_private = true;
        c.workers = Some(1);
    })
    .await;
    let slow = Duration::from_secs(3);
    let (slow_url, slow_rx) = receiver(slow).await;
    let (fast_url, fast_rx) = receiver(Duration::ZERO).await;
    let (alpha, beta) = (
        space(&app, "alpha-key").await,
        space(&app, "beta-key").await,
    );
    register(&app, "beta-key", &format!("{fast_url}/beta")).await;
    // Beta alone: the baseline of an event's way to its receiver.
    let submitted = job(&app, "beta-key", &beta).await;
    let baseline = wait_for(&fast_rx, 1, Duration::from_secs(10)).await - submitted;
    // Alpha: 20 endpoints on a receiver that takes 3 s, and 3 jobs (60
    // deliveries); all 16 slots of the replica would be alpha's for 9 s.
    for k in 0..20 {
        register(&app, "alpha-key", &format!("{slow_url}/alpha/{k}")).await;
    }
    for _ in 0..3 {
        job(&app, "alpha-key", &alpha).await;
    }
    wait_for(&slow_rx, 8, Duration::from_secs(10)).await;
    let submitted = job(&app, "beta-key", &beta).await;
    let loaded = wait_for(&fast_rx, 2, Duration::from_secs(60)).await - submitted;
    let held = slow_rx.most.load(Ordering::SeqCst);
    assert!(
        loaded < baseline + slow / 2,
        "beta's event took {loaded:?} with alpha's slow receivers busy, {baseline:?} alone"
    );
    assert!(held <= 8, "alpha held {held} attempts at once");
    eprintln!("beta's event: {baseline:?} alone, {loaded:?} beside alpha's 60 slow deliveries (alpha held {held} at once)");
}

#[tokio::test]
async fn one_endpoint_holds_at_most_four_attempts_at_once() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha-key".into());
        c.webhook_allow_private = true;
        c.workers = Some(1);
    })
    .await;
    let (url, rx) = receiver(Duration::from_millis(500)).await;
    let sid = space(&app, "alpha-key").await;
    register(&app, "alpha-key", &format!("{url}/one")).await;
    for _ in 0..10 {
        job(&app, "alpha-key", &sid).await;
    }
    wait_for(&rx, 10, Duration::from_secs(30)).await;
    let most = rx.most.load(Ordering::SeqCst);
    assert!(
        (1..=4).contains(&most),
        "{most} attempts at once to one endpoint"
    );
}

/// Bytes the tables of deliveries and events take in the database (their
/// rows, not their indexes, whose pages PostgreSQL grows in steps).
async fn outbox_bytes(app: &TestApp) -> f64 {
    let sql = if app.database.starts_with("postgres") {
        "SELECT CAST(pg_relation_size('deliveries') + pg_relation_size('webhook_events') AS TEXT)"
    } else {
        "SELECT CAST(SUM(pgsize) AS TEXT) FROM dbstat WHERE name IN ('deliveries', 'webhook_events')"
    };
    app.sql(sql, &[]).await[0].parse().unwrap()
}

async fn outbox_app(retention: f64) -> TestApp {
    let (dir, db) = temp_database();
    spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha-key".into());
        c.webhook_allow_private = true;
        c.workers = Some(1);
        c.webhook_retention = retention;
    })
    .await
}

#[tokio::test]
async fn an_event_is_stored_once_however_many_endpoints_take_it() {
    let app = outbox_app(259_200.0).await;
    let (url, rx) = receiver(Duration::ZERO).await;
    let sid = space(&app, "alpha-key").await;
    // 40 endpoints with 2 KB URLs.
    let long = "q".repeat(2000);
    for k in 0..40 {
        register(&app, "alpha-key", &format!("{url}/{k}?{long}")).await;
    }
    let before = outbox_bytes(&app).await;
    let jobs = 10;
    for _ in 0..jobs {
        job(&app, "alpha-key", &sid).await;
    }
    wait_for(&rx, 40 * jobs, Duration::from_secs(60)).await;
    let per_job = (outbox_bytes(&app).await - before) / jobs as f64;
    let events = app
        .sql("SELECT CAST(COUNT(*) AS TEXT) FROM webhook_events", &[])
        .await;
    assert_eq!(events, vec![jobs.to_string()], "one event a job");
    // The URLs alone would be 80 KB a job, copied into every delivery.
    assert!(
        per_job < 40_000.0,
        "{per_job} bytes of outbox a job for 40 endpoints"
    );
    eprintln!("{per_job:.0} bytes of outbox a job for 40 endpoints with 2 KB URLs");
}

#[tokio::test]
async fn settled_deliveries_and_their_events_are_pruned_after_the_retention() {
    let app = outbox_app(2.0).await;
    let (url, rx) = receiver(Duration::ZERO).await;
    let sid = space(&app, "alpha-key").await;
    for k in 0..3 {
        register(&app, "alpha-key", &format!("{url}/{k}")).await;
    }
    for _ in 0..3 {
        job(&app, "alpha-key", &sid).await;
    }
    wait_for(&rx, 9, Duration::from_secs(60)).await;
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let left = app
            .sql(
                "SELECT CAST((SELECT COUNT(*) FROM deliveries) + (SELECT COUNT(*) FROM webhook_events) AS TEXT)",
                &[],
            )
            .await;
        if left == vec!["0".to_string()] {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "{left:?} rows left after the retention"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
}
