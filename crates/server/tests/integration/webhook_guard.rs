//! What the delivery loop refuses and follows, against a real receiver on
//! 127.0.0.1: a name resolving to loopback is refused once, for good, and
//! its log names no address; redirects are followed up to the documented
//! three and no further.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use serde_json::{json, Value};

use crate::common::{random_bases, spawn_with, temp_database, TestApp};

/// A receiver whose `/r/{n}` answers 307 to `/r/{n-1}`, and `/r/0` 204;
/// it counts the requests that reached `/r/0`.
async fn redirecting_receiver() -> (String, Arc<Mutex<usize>>) {
    let reached = Arc::new(Mutex::new(0usize));
    let app = axum::Router::new()
        .route(
            "/r/{n}",
            axum::routing::post(
                |State(reached): State<Arc<Mutex<usize>>>, Path(n): Path<usize>| async move {
                    if n == 0 {
                        *reached.lock().unwrap() += 1;
                        return StatusCode::NO_CONTENT.into_response();
                    }
                    let to = format!("/r/{}", n - 1);
                    let r: Response =
                        (StatusCode::TEMPORARY_REDIRECT, [(header::LOCATION, to)]).into_response();
                    r
                },
            ),
        )
        .with_state(reached.clone());
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let port = listener.local_addr().unwrap().port();
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    (format!("http://127.0.0.1:{port}"), reached)
}

async fn vector_space(app: &TestApp) -> String {
    let bases = random_bases(5, 3, 6);
    app.create_space(json!({"kind": "vector", "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()}))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string()
}

/// Registers an endpoint, runs one job, waits for the endpoint's one
/// delivery to leave `pending`, and deletes the endpoint.
async fn settled_delivery(app: &TestApp, url: &str, sid: &str) -> Value {
    let (s, hook) = app
        .post("/v1/webhooks", "/v1/webhooks", &json!({"url": url}))
        .await;
    assert_eq!(s, StatusCode::CREATED, "{hook}");
    let hid = hook["id"].as_str().unwrap().to_string();
    let job = app
        .submit(
            sid,
            json!({"object": {"values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]}}),
        )
        .await;
    app.wait_job(job["id"].as_str().unwrap()).await;
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let (_, log) = app
            .get(
                "/v1/webhooks/{id}/deliveries",
                &format!("/v1/webhooks/{hid}/deliveries"),
            )
            .await;
        let d = log["results"][0].clone();
        if d["attempts"].as_i64().unwrap_or(0) >= 1 && d["status"] != "pending" {
            let r = app
                .client
                .delete(format!("{}/v1/webhooks/{hid}", app.url))
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), StatusCode::NO_CONTENT);
            return d;
        }
        assert!(
            Instant::now() < deadline,
            "the delivery is still pending: {log}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// A name that resolves to loopback is refused at once, not retried: the
/// refusal does not depend on the receiver, so a retry would be refused
/// the same. The log says why without naming the address it resolved to.
#[tokio::test]
async fn a_refused_delivery_fails_at_once_and_names_no_address() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| c.workers = Some(1)).await;
    let sid = vector_space(&app).await;
    let d = settled_delivery(&app, "http://localhost:9/hook", &sid).await;
    let error = d["last_error"].as_str().unwrap();
    assert_eq!(
        (&d["status"], &d["attempts"]),
        (&json!("failed"), &json!(1)),
        "{d}"
    );
    assert!(error.starts_with("refused: a private address"), "{d}");
    for leak in ["127.0.0.1", "::1", "resolves"] {
        assert!(!error.contains(leak), "{leak} in {error}");
    }
}

/// Three redirects are followed (the README's figure); a fourth ends the
/// attempt.
#[tokio::test]
async fn three_redirects_are_followed_and_a_fourth_is_not() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.webhook_allow_private = true;
        // One attempt only: a refused chain fails rather than retrying.
        c.webhook_retry_seconds = 0.0;
    })
    .await;
    let (base, reached) = redirecting_receiver().await;
    let sid = vector_space(&app).await;
    let d = settled_delivery(&app, &format!("{base}/r/3"), &sid).await;
    assert_eq!(d["status"], "delivered", "{d}");
    assert_eq!(*reached.lock().unwrap(), 1);
    let d = settled_delivery(&app, &format!("{base}/r/4"), &sid).await;
    assert_eq!(d["status"], "failed", "{d}");
    assert!(
        d["last_error"]
            .as_str()
            .unwrap()
            .contains("more than 3 redirects"),
        "{d}"
    );
    assert_eq!(
        *reached.lock().unwrap(),
        1,
        "the fourth redirect was not followed"
    );
}

/// A one-off endpoint's secret must be a real key (24 bytes or more, not
/// one byte repeated), and is shown once: an idempotent replay of the
/// submission keeps the endpoint and omits the secret.
#[tokio::test]
async fn one_off_secrets_are_strong_and_shown_once() {
    use base64::Engine;
    let app = crate::common::spawn_app(1).await;
    let sid = vector_space(&app).await;
    let object = json!({"values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]});
    let b64 = |k: &[u8]| {
        format!(
            "whsec_{}",
            base64::engine::general_purpose::STANDARD.encode(k)
        )
    };
    let path = format!("/v1/spaces/{sid}/analyses");
    for weak in [
        "whsec_".to_string(),
        "whsec_AA==".into(),
        b64(&[9; 16]),
        b64(&[0; 32]),
    ] {
        let (s, p) = app
            .post(
                "/v1/spaces/{id}/analyses",
                &path,
                &json!({"object": object, "webhook": {"url": "http://localhost:9/h", "secret": weak}}),
            )
            .await;
        assert_eq!(
            (s.as_u16(), &p["field"]),
            (422, &json!("webhook.secret")),
            "{weak}: {p}"
        );
    }
    let body = json!({"object": object, "webhook": {"url": "http://localhost:9/h"}});
    let send = || {
        app.client
            .post(format!("{}{path}", app.url))
            .header("Idempotency-Key", "one-off-once")
            .json(&body)
            .send()
    };
    let first: Value = send().await.unwrap().json().await.unwrap();
    let secret = first["webhook"]["secret"].as_str().unwrap();
    assert!(secret.starts_with("whsec_"), "{first}");
    let r = send().await.unwrap();
    assert_eq!(r.headers()["idempotent-replayed"], "true");
    let replay: Value = r.json().await.unwrap();
    assert_eq!(replay["id"], first["id"]);
    assert_eq!(replay["webhook"], json!({"url": "http://localhost:9/h"}));
    assert!(!replay.to_string().contains(secret), "{replay}");
    app.spec
        .validate(
            &json!({"$ref": "#/components/schemas/SubmittedWebhook"}),
            &replay["webhook"],
            "$",
        )
        .unwrap();
}
