//! Request limits over real HTTP: per-tenant rate limit, request timeout,
//! per-tenant space quota.

use std::time::{Duration, Instant};

use crate::common::{spawn_with, temp_database, vector};
use reqwest::StatusCode;
use serde_json::{json, Value};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

fn small_space() -> Value {
    json!({"kind": "vector", "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0])]})
}

#[tokio::test]
async fn each_tenant_has_its_own_rate_limit_with_retry_after() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.api_keys = Some("alpha,beta".into());
        c.rate_limit = 1;
        c.rate_burst = 3;
    })
    .await;
    let get = |key: &'static str| {
        app.client
            .get(format!("{}/v1/spaces", app.url))
            .bearer_auth(key)
            .send()
    };
    for i in 0..3 {
        let r = get("alpha").await.unwrap();
        assert_eq!(r.status(), 200, "request {i} is within the burst");
    }
    let r = get("alpha").await.unwrap();
    assert_eq!(r.headers()["retry-after"], "1");
    let (status, p) = app.checked("get", "/v1/spaces", r).await;
    assert_eq!(status, StatusCode::TOO_MANY_REQUESTS);
    assert_eq!(p["code"], "rate_limited");
    // Another tenant is not held back by alpha's traffic.
    assert_eq!(get("beta").await.unwrap().status(), 200);
    // Unauthenticated calls are refused before they can use anyone's quota.
    let r = app
        .client
        .get(format!("{}/v1/spaces", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 401);
    // Health stays outside the limit.
    for _ in 0..5 {
        let r = app.get_raw("/healthz").await;
        assert_eq!(r.status(), 200);
    }
    // The bucket refills at the rate.
    tokio::time::sleep(Duration::from_millis(1100)).await;
    assert_eq!(get("alpha").await.unwrap().status(), 200);
    app.stop().await;
}

#[tokio::test]
async fn a_slow_upload_is_cut_off_by_the_request_timeout() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.request_timeout = 0.3;
    })
    .await;
    let addr = app.url.trim_start_matches("http://").to_string();
    let mut sock = tokio::net::TcpStream::connect(&addr).await.unwrap();
    // Promise a body and send a byte of it, then stall (a slowloris client).
    sock.write_all(
        b"POST /v1/spaces HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{",
    )
    .await
    .unwrap();
    let start = Instant::now();
    let mut buf = Vec::new();
    let mut chunk = [0u8; 4096];
    // Read until the response's body (a problem+json object) is complete.
    while !String::from_utf8_lossy(&buf).contains("\"code\"") {
        let n = tokio::time::timeout(Duration::from_secs(10), sock.read(&mut chunk))
            .await
            .expect("the server answers instead of waiting for the body")
            .unwrap();
        assert!(n > 0, "closed without an answer");
        buf.extend_from_slice(&chunk[..n]);
    }
    let elapsed = start.elapsed();
    let text = String::from_utf8_lossy(&buf);
    assert!(text.starts_with("HTTP/1.1 503"), "{text}");
    assert!(text.contains("request_timeout"), "{text}");
    assert!(
        text.to_ascii_lowercase().contains("retry-after: 1"),
        "{text}"
    );
    assert!(elapsed >= Duration::from_millis(250), "{elapsed:?}");
    // A normal request on the same service is unaffected.
    let (status, _) = app.post("/v1/spaces", "/v1/spaces", &small_space()).await;
    assert_eq!(status, StatusCode::CREATED);
    app.stop().await;
}

#[tokio::test]
async fn a_tenant_at_its_space_quota_gets_403_and_others_do_not() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.api_keys = Some("alpha,beta".into());
        c.max_spaces = 2;
    })
    .await;
    let create = |key: &'static str| {
        app.client
            .post(format!("{}/v1/spaces", app.url))
            .bearer_auth(key)
            .json(&small_space())
            .send()
    };
    let mut ids = Vec::new();
    for _ in 0..2 {
        let (s, v) = app
            .checked("post", "/v1/spaces", create("alpha").await.unwrap())
            .await;
        assert_eq!(s, StatusCode::CREATED);
        ids.push(v["id"].as_str().unwrap().to_string());
    }
    let (s, p) = app
        .checked("post", "/v1/spaces", create("alpha").await.unwrap())
        .await;
    assert_eq!(s, StatusCode::FORBIDDEN);
    assert_eq!(p["code"], "space_quota_exceeded");
    let (s, _) = app
        .checked("post", "/v1/spaces", create("beta").await.unwrap())
        .await;
    assert_eq!(s, StatusCode::CREATED, "the quota is per tenant");
    // Deleting one frees a place.
    let r = app
        .client
        .delete(format!("{}/v1/spaces/{}", app.url, ids[0]))
        .bearer_auth("alpha")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);
    let (s, _) = app
        .checked("post", "/v1/spaces", create("alpha").await.unwrap())
        .await;
    assert_eq!(s, StatusCode::CREATED);
    app.stop().await;
}
