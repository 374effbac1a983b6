//! Derived views (`/properties`, `/modes`) under load: one computation per
//! space however many ask, 202 with `Location` while it runs past the wait,
//! canceled when nobody asks, and never holding the whole compute pool.

use std::time::{Duration, Instant};

use serde_json::{json, Value};

use crate::common::{spawn_with, temp_database, TestApp};

/// A counter or gauge of `/metrics` (0 when absent).
async fn metric(app: &TestApp, line_start: &str) -> f64 {
    let text = app
        .client
        .get(format!("{}/metrics", app.url))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    text.lines()
        .find_map(|l| l.strip_prefix(line_start))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(0.0)
}

const STARTED: &str = "morphspace_derived_views_total{view=\"properties\",event=\"started\"}";
const CANCELED: &str = "morphspace_derived_views_total{view=\"properties\",event=\"canceled\"}";
const RUNNING: &str = "morphspace_compute_running ";

/// The demo's warp space of faces at `K` times its size: its property
/// checks take seconds, a thousand and more warps of its images.
async fn slow_space(app: &TestApp) -> String {
    const K: usize = 4;
    let mut space = morphspace_server::demo::face_space();
    for base in space["bases"].as_array_mut().unwrap() {
        let size = |k: &str| base[k].as_u64().unwrap() as usize;
        let (w, h, c) = (size("width"), size("height"), size("channels"));
        let pixels: Vec<f64> = base["pixels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p.as_f64().unwrap())
            .collect();
        let mut big = Vec::with_capacity(pixels.len() * K * K);
        for y in 0..h * K {
            for x in 0..w * K {
                let at = ((y / K) * w + x / K) * c;
                big.extend_from_slice(&pixels[at..at + c]);
            }
        }
        let scaled: Vec<Value> = base["landmarks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                json!([
                    p[0].as_f64().unwrap() * K as f64,
                    p[1].as_f64().unwrap() * K as f64
                ])
            })
            .collect();
        base["width"] = json!(w * K);
        base["height"] = json!(h * K);
        base["pixels"] = json!(big);
        base["landmarks"] = json!(scaled);
    }
    app.create_space(space).await["id"]
        .as_str()
        .unwrap()
        .to_string()
}

async fn wait_until(what: &str, within: Duration, mut check: impl AsyncFnMut() -> bool) {
    let deadline = Instant::now() + within;
    while !check().await {
        assert!(Instant::now() < deadline, "{what}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

#[tokio::test]
async fn concurrent_requests_share_one_computation_that_leaves_room_for_others() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.compute_threads = Some(2);
        c.derived_wait = 0.3;
        c.derived_linger = 30.0;
    })
    .await;
    let sid = slow_space(&app).await;
    let other = slow_space(&app).await;
    let path = format!("/v1/spaces/{sid}/properties");
    let other_path = format!("/v1/spaces/{other}/properties");
    let asks = [&path, &path, &path, &path, &other_path]
        .map(|p| app.client.get(format!("{}{p}", app.url)).send());
    let answers = futures_util::future::join_all(asks).await;
    let mut location = None;
    for r in answers {
        let r = r.unwrap();
        assert_eq!(r.status(), 202, "the checks take longer than the wait");
        assert!(r.headers().contains_key("retry-after"));
        location = Some(r.headers()["location"].to_str().unwrap().to_string());
        let body: Value = r.json().await.unwrap();
        app.spec
            .validate(
                &json!({"$ref": "#/components/schemas/Computing"}),
                &body,
                "$",
            )
            .unwrap();
    }
    assert!(location.is_some());
    assert_eq!(
        metric(&app, STARTED).await,
        2.0,
        "one computation for the four requests of one space, one for the other's"
    );
    // The two views share one of the pool's two threads: one runs, the
    // other waits for it, and other requests find the second thread (a
    // morph big enough to go to the pool answers).
    assert_eq!(metric(&app, RUNNING).await, 1.0);
    let a: Vec<f64> = (0..100_000).map(|i| i as f64).collect();
    let b: Vec<f64> = a.iter().map(|x| x + 2.0).collect();
    let morph = app
        .morph(
            "vector",
            "linear",
            &json!({"values": a}),
            &json!({"values": b}),
            0.5,
        )
        .await;
    assert_eq!(morph["values"][7], json!(8.0));
    // Asking again joins the same computation, until it answers.
    let mut report = Value::Null;
    wait_until("the checks end", Duration::from_secs(600), async || {
        let (s, body) = app.get("/v1/spaces/{id}/properties", &path).await;
        if s == 200 {
            report = body;
        }
        s == 200
    })
    .await;
    assert_eq!(metric(&app, STARTED).await, 2.0);
    assert!(report["neat"].is_boolean(), "{report}");
    // Kept with the space: the next request only encodes it.
    let (s, again) = app.get("/v1/spaces/{id}/properties", &path).await;
    assert_eq!((s.as_u16(), &again), (200, &report));
}

#[tokio::test]
async fn a_computation_nobody_asks_for_is_canceled() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.compute_threads = Some(2);
        c.derived_wait = 0.2;
        c.derived_linger = 1.0;
    })
    .await;
    let sid = slow_space(&app).await;
    let path = format!("/v1/spaces/{sid}/properties");
    let (s, _) = app.get("/v1/spaces/{id}/properties", &path).await;
    assert_eq!(s, 202);
    assert_eq!(metric(&app, RUNNING).await, 1.0, "computing");
    // Nobody asks again: within the linger time and a poll, it stops.
    wait_until(
        "the unwanted computation stops",
        Duration::from_secs(30),
        async || metric(&app, RUNNING).await == 0.0,
    )
    .await;
    assert_eq!(metric(&app, CANCELED).await, 1.0);
    // Asking again starts afresh.
    let (s, _) = app.get("/v1/spaces/{id}/properties", &path).await;
    assert_eq!(s, 202);
    assert_eq!(metric(&app, STARTED).await, 2.0);
}
