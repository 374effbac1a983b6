//! Signed webhooks against a real receiver: an axum server on 127.0.0.1
//! inside the test that records every request and answers 500 to the
//! first ones, so retries must follow. Every signature is verified with
//! the `standardwebhooks` crate. The outbox survives a SIGKILL between a
//! job's end and its delivery; the guard refuses non-public addresses,
//! after DNS too; an endpoint that keeps failing is disabled.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::body::Bytes;
use axum::extract::State;
use axum::http::{HeaderMap, StatusCode};
use serde_json::{json, Value};
use standardwebhooks::Webhook;

use crate::common::{random_bases, spawn_with, start_binary, temp_database, TestApp};

/// What the receiver was sent: headers, body, and when.
#[derive(Clone, Default)]
struct Inbox {
    got: Arc<Mutex<Vec<(HeaderMap, Bytes, Instant)>>>,
    /// Requests answered 500 before it answers 204.
    fail_first: usize,
}

impl Inbox {
    fn len(&self) -> usize {
        self.got.lock().unwrap().len()
    }

    fn get(&self, i: usize) -> (HeaderMap, Bytes, Instant) {
        self.got.lock().unwrap()[i].clone()
    }

    async fn wait_for(&self, n: usize, within: Duration) {
        let deadline = Instant::now() + within;
        while self.len() < n {
            assert!(
                Instant::now() < deadline,
                "{} of {n} deliveries arrived",
                self.len()
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }
}

async fn receiver(fail_first: usize) -> (String, Inbox) {
    let inbox = Inbox {
        got: Default::default(),
        fail_first,
    };
    let app = axum::Router::new()
        .route(
            "/hook",
            axum::routing::post(
                |State(inbox): State<Inbox>, headers: HeaderMap, body: Bytes| async move {
                    let mut got = inbox.got.lock().unwrap();
                    got.push((headers, body, Instant::now()));
                    if got.len() <= inbox.fail_first {
                        StatusCode::INTERNAL_SERVER_ERROR
                    } else {
                        StatusCode::NO_CONTENT
                    }
                },
            ),
        )
        .with_state(inbox.clone());
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let port = listener.local_addr().unwrap().port();
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    (format!("http://127.0.0.1:{port}/hook"), inbox)
}

/// The event of a verified delivery (panics if the signature fails).
fn verified(secret: &str, headers: &HeaderMap, body: &[u8]) -> Value {
    Webhook::new(secret)
        .unwrap()
        .verify(body, headers)
        .expect("the signature verifies");
    serde_json::from_slice(body).unwrap()
}

async fn vector_space(app: &TestApp) -> String {
    let bases = random_bases(5, 3, 6);
    app.create_space(json!({"kind": "vector", "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()}))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string()
}

/// An endpoint's delivery log, checked against the spec.
async fn deliveries(app: &TestApp, hid: &str) -> (StatusCode, Value) {
    app.get(
        "/v1/webhooks/{id}/deliveries",
        &format!("/v1/webhooks/{hid}/deliveries"),
    )
    .await
}

/// A call to a service started as a process: its status and JSON body.
async fn call(client: &reqwest::Client, url: String, body: Option<Value>) -> (u16, Value) {
    let r = match body {
        Some(b) => client.post(url).json(&b),
        None => client.get(url),
    }
    .send()
    .await
    .unwrap();
    (r.status().as_u16(), r.json().await.unwrap())
}

async fn webhook(app: &TestApp, body: Value) -> Value {
    let (s, w) = app.post("/v1/webhooks", "/v1/webhooks", &body).await;
    assert_eq!(s, StatusCode::CREATED, "{w}");
    w
}

#[tokio::test]
async fn job_events_arrive_signed_and_a_failed_attempt_is_retried_with_the_same_id() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.webhook_allow_private = true;
    })
    .await;
    let (url, inbox) = receiver(1).await;
    let (canceled_url, canceled_inbox) = receiver(0).await;
    let hook = webhook(&app, json!({"url": url, "events": ["job.succeeded"]})).await;
    let secret = hook["secret"].as_str().unwrap().to_string();
    assert!(secret.starts_with("whsec_"));
    let other = webhook(
        &app,
        json!({"url": canceled_url, "events": ["job.canceled"]}),
    )
    .await;
    let hid = hook["id"].as_str().unwrap();
    let (_, list) = app.get("/v1/webhooks", "/v1/webhooks").await;
    assert_eq!(list["total"], 2);
    assert!(
        list["results"][0].get("secret").is_none(),
        "the secret is shown once"
    );
    let (s, one) = app
        .get("/v1/webhooks/{id}", &format!("/v1/webhooks/{hid}"))
        .await;
    assert_eq!((s.as_u16(), &one["enabled"]), (200, &json!(true)));

    let sid = vector_space(&app).await;
    let job = app
        .submit(
            &sid,
            json!({"object": {"values": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}}),
        )
        .await;
    let jid = job["id"].as_str().unwrap().to_string();
    assert_eq!(app.wait_job(&jid).await["status"], "succeeded");
    inbox.wait_for(2, Duration::from_secs(10)).await;
    let (h1, b1, t1) = inbox.get(0);
    let (h2, b2, t2) = inbox.get(1);
    let event = verified(&secret, &h1, &b1);
    // The body is the spec's documented WebhookEvent.
    app.spec
        .validate(
            &json!({"$ref": "#/components/schemas/WebhookEvent"}),
            &event,
            "$",
        )
        .unwrap_or_else(|e| panic!("{e}: {event}"));
    // And it is the typed event, byte for byte, that the store wrote.
    let typed: morphspace_server::store::JobEvent = serde_json::from_slice(&b1).unwrap();
    assert_eq!(serde_json::to_vec(&typed).unwrap(), b1.to_vec());
    assert_eq!(verified(&secret, &h2, &b2), event);
    assert_eq!(h1["webhook-id"], h2["webhook-id"], "one id across retries");
    assert_eq!(
        (&event["type"], &event["data"]["id"]),
        (&json!("job.succeeded"), &json!(jid))
    );
    assert_eq!(event["data"]["space_id"], json!(sid));
    assert!(
        t2 - t1 >= Duration::from_millis(450),
        "backoff before the retry: {:?}",
        t2 - t1
    );
    // A changed body does not verify: the check can fail.
    let mut forged = b2.to_vec();
    forged[10] ^= 1;
    assert!(Webhook::new(&secret).unwrap().verify(&forged, &h2).is_err());

    // The attempt is settled after the endpoint answered, so the log may
    // lag the inbox by a moment.
    let deadline = std::time::Instant::now() + Duration::from_secs(10);
    let log = loop {
        let (s, log) = deliveries(&app, hid).await;
        assert_eq!(s, StatusCode::OK);
        if log["results"][0]["status"] != "pending" || std::time::Instant::now() > deadline {
            break log;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    let d = &log["results"][0];
    assert_eq!(
        (
            &d["status"],
            &d["attempts"],
            &d["last_status_code"],
            &d["id"]
        ),
        (
            &json!("delivered"),
            &json!(2),
            &json!(204),
            &json!(h1["webhook-id"].to_str().unwrap())
        ),
        "{log}"
    );

    // A canceled job goes to the endpoint for job.canceled only, and a
    // one-off endpoint of a submission hears of it too.
    let (once_url, once_inbox) = receiver(0).await;
    let long = app
        .submit(&sid, json!({"object": {"values": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}, "method": "annealing",
            "options": {"max_seconds": 30, "max_evaluations": 100000000, "cooling": 0.999999}, "webhook": {"url": once_url}}))
        .await;
    let once_secret = long["webhook"]["secret"].as_str().unwrap().to_string();
    let lid = long["id"].as_str().unwrap();
    let (s, _) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{lid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(s, StatusCode::ACCEPTED);
    canceled_inbox.wait_for(1, Duration::from_secs(10)).await;
    once_inbox.wait_for(1, Duration::from_secs(10)).await;
    let (h, b, _) = canceled_inbox.get(0);
    let secret2 = other["secret"].as_str().unwrap();
    assert_eq!(verified(secret2, &h, &b)["type"], "job.canceled");
    let (h, b, _) = once_inbox.get(0);
    assert_eq!(verified(&once_secret, &h, &b)["data"]["id"], json!(lid));
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert_eq!(
        inbox.len(),
        2,
        "the job.succeeded endpoint heard nothing of the cancel"
    );

    let (s, _) = app
        .client
        .delete(format!("{}/v1/webhooks/{hid}", app.url))
        .send()
        .await
        .map(|r| (r.status(), ()))
        .unwrap();
    assert_eq!(s, StatusCode::NO_CONTENT);
    let (s, _) = app
        .get("/v1/webhooks/{id}", &format!("/v1/webhooks/{hid}"))
        .await;
    assert_eq!(s, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn deliveries_go_only_to_public_addresses_unless_allowed() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| c.workers = Some(1)).await;
    for (url, why) in [
        ("http://127.0.0.1:9/hook", "not a public address"),
        ("http://[::1]/hook", "not a public address"),
        (
            "http://169.254.169.254/latest/meta-data",
            "not a public address",
        ),
        ("http://10.0.0.1/", "not a public address"),
        ("ftp://example.com/", "http or https"),
        ("http://user:pw@example.com/", "credentials"),
        ("/relative", "absolute"),
    ] {
        let (s, p) = app
            .post("/v1/webhooks", "/v1/webhooks", &json!({"url": url}))
            .await;
        assert_eq!(
            (s.as_u16(), &p["field"]),
            (422, &json!("url")),
            "{url}: {p}"
        );
        assert!(p["detail"].as_str().unwrap().contains(why), "{url}: {p}");
    }
    // A name passes registration; it is checked where it resolves, and
    // `localhost` resolves to loopback: the receiver must hear nothing.
    let (url, inbox) = receiver(0).await;
    let named = url.replace("127.0.0.1", "localhost");
    let hook = webhook(&app, json!({"url": named})).await;
    let hid = hook["id"].as_str().unwrap();
    let sid = vector_space(&app).await;
    let job = app
        .submit(
            &sid,
            json!({"object": {"values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]}}),
        )
        .await;
    app.wait_job(job["id"].as_str().unwrap()).await;
    let deadline = Instant::now() + Duration::from_secs(10);
    let d = loop {
        let (_, log) = deliveries(&app, hid).await;
        let d = log["results"][0].clone();
        if d["attempts"].as_i64().unwrap_or(0) >= 1 {
            break d;
        }
        assert!(Instant::now() < deadline, "no attempt: {log}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert_eq!(d["status"], "failed", "refused for good: {d}");
    assert!(
        d["last_error"]
            .as_str()
            .unwrap()
            .starts_with("refused: a private address"),
        "{d}"
    );
    assert_eq!(inbox.len(), 0);
}

#[tokio::test]
async fn an_endpoint_that_keeps_failing_is_disabled_and_says_so() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.webhook_allow_private = true;
        c.webhook_disable_after = 2;
    })
    .await;
    let (url, inbox) = receiver(usize::MAX).await;
    let hook = webhook(&app, json!({"url": url})).await;
    let hid = hook["id"].as_str().unwrap();
    let sid = vector_space(&app).await;
    let job = app
        .submit(
            &sid,
            json!({"object": {"values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]}}),
        )
        .await;
    app.wait_job(job["id"].as_str().unwrap()).await;
    let deadline = Instant::now() + Duration::from_secs(10);
    let w = loop {
        let (_, w) = app
            .get("/v1/webhooks/{id}", &format!("/v1/webhooks/{hid}"))
            .await;
        if w["enabled"] == false {
            break w;
        }
        assert!(Instant::now() < deadline, "not disabled: {w}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert_eq!(inbox.len(), 2);
    let reason = w["disabled_reason"].as_str().unwrap();
    assert!(
        reason.contains("2 failed attempts") && reason.contains("HTTP 500"),
        "{reason}"
    );
    let (_, log) = deliveries(&app, hid).await;
    assert_eq!(log["results"][0]["status"], "failed", "{log}");
    // A disabled endpoint is told of nothing more.
    let job = app
        .submit(
            &sid,
            json!({"object": {"values": [0.0, 0.1, 0.2, 0.3, 0.4, 0.6]}}),
        )
        .await;
    app.wait_job(job["id"].as_str().unwrap()).await;
    tokio::time::sleep(Duration::from_millis(600)).await;
    let (_, log) = deliveries(&app, hid).await;
    assert_eq!(log["results"].as_array().unwrap().len(), 1);
    assert_eq!(inbox.len(), 2);
}

/// The service is SIGKILLed after a job ended and its first attempt was
/// refused; the event is in the outbox, so the restarted service delivers
/// it, with the same `webhook-id`.
#[tokio::test]
async fn a_delivery_survives_a_sigkill_between_the_jobs_end_and_its_delivery() {
    let (_dir, db) = temp_database();
    let client = reqwest::Client::new();
    let flags = ["--workers", "1", "--webhook-allow-private"];
    let (mut child, base) = start_binary(&db, &flags);
    let (url, inbox) = receiver(1).await;
    let (_, hook) = call(
        &client,
        format!("{base}/v1/webhooks"),
        Some(json!({"url": url})),
    )
    .await;
    let secret = hook["secret"].as_str().unwrap().to_string();
    let bases = random_bases(5, 3, 6);
    let body = json!({"kind": "vector", "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()});
    let (_, space) = call(&client, format!("{base}/v1/spaces"), Some(body)).await;
    let sid = space["id"].as_str().unwrap();
    let object = json!({"object": {"values": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}});
    let (s, job) = call(
        &client,
        format!("{base}/v1/spaces/{sid}/analyses"),
        Some(object),
    )
    .await;
    assert_eq!(s, 202);
    let jid = job["id"].as_str().unwrap().to_string();
    inbox.wait_for(1, Duration::from_secs(10)).await;
    // The refused attempt is on record (else its lease would hold the
    // delivery for a minute), and the retry is not yet due.
    let hid = hook["id"].as_str().unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    loop {
        let (_, log) = call(
            &client,
            format!("{base}/v1/webhooks/{hid}/deliveries"),
            None,
        )
        .await;
        if log["results"][0]["attempts"] == 1 {
            break;
        }
        assert!(Instant::now() < deadline, "{log}");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    child.kill().unwrap(); // SIGKILL, before the retry falls due
    child.wait().unwrap();
    assert_eq!(inbox.len(), 1);
    let (mut child, _) = start_binary(&db, &flags);
    inbox.wait_for(2, Duration::from_secs(15)).await;
    child.kill().unwrap();
    child.wait().unwrap();
    let (h1, b1, _) = inbox.get(0);
    let (h2, b2, _) = inbox.get(1);
    assert_eq!(h1["webhook-id"], h2["webhook-id"]);
    let event = verified(&secret, &h2, &b2);
    assert_eq!(verified(&secret, &h1, &b1), event);
    assert_eq!(
        (&event["type"], &event["data"]["id"]),
        (&json!("job.succeeded"), &json!(jid))
    );
}

#[tokio::test]
async fn endpoints_belong_to_their_tenant() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha-key, beta-key".into());
        c.webhook_allow_private = true;
    })
    .await;
    let call = |method: reqwest::Method, path: String, key: &'static str| {
        app.client
            .request(method, format!("{}{path}", app.url))
            .header("Authorization", format!("Bearer {key}"))
    };
    let r = call(reqwest::Method::POST, "/v1/webhooks".into(), "alpha-key")
        .json(&json!({"url": "http://127.0.0.1:9/hook"}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    for path in [
        format!("/v1/webhooks/{id}"),
        format!("/v1/webhooks/{id}/deliveries"),
    ] {
        let r = call(reqwest::Method::GET, path.clone(), "beta-key")
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 404, "{path}");
        let r = call(reqwest::Method::GET, path.clone(), "alpha-key")
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200, "{path}");
    }
    let list: Value = call(reqwest::Method::GET, "/v1/webhooks".into(), "beta-key")
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(list["total"], 0);
    let r = call(
        reqwest::Method::DELETE,
        format!("/v1/webhooks/{id}"),
        "beta-key",
    )
    .send()
    .await
    .unwrap();
    assert_eq!(r.status(), 404);
    let r = call(
        reqwest::Method::DELETE,
        format!("/v1/webhooks/{id}"),
        "alpha-key",
    )
    .send()
    .await
    .unwrap();
    assert_eq!(r.status(), 204);
}
