//! Tenants and idempotency keys.

//! The service over real HTTP: every endpoint, errors, restart, concurrency.

use crate::common::*;
use serde_json::{json, Value};

#[tokio::test]
async fn idempotency_keys_replay_refuse_reuse_and_report_in_progress() {
    let app = spawn_app(0).await;
    let body = vector_space(&random_bases(7, 3, 4));
    let send = |key: &'static str, body: Value| {
        app.client
            .post(format!("{}/v1/spaces", app.url))
            .header("Idempotency-Key", key)
            .json(&body)
            .send()
    };
    let first = send("k1", body.clone()).await.unwrap();
    assert_eq!(first.status(), 201);
    let loc = first.headers()["location"].clone();
    let first: Value = first.json().await.unwrap();
    let again = send("k1", body.clone()).await.unwrap();
    assert_eq!(again.status(), 201);
    assert_eq!(again.headers()["location"], loc);
    assert_eq!(again.headers()["idempotent-replayed"], "true");
    assert_eq!(again.json::<Value>().await.unwrap(), first);
    let (_, list) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(list["total"], 1, "the retry created nothing");
    let other = send("k1", vector_space(&random_bases(8, 3, 4)))
        .await
        .unwrap();
    let (s, p) = app.checked("post", "/v1/spaces", other).await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (422, Some("idempotency_key_reused"))
    );
    let now = morphspace_server::clock::unix_now();
    app.sql(&format!("INSERT INTO idempotency (key, fingerprint, state, created_at, created_unix) VALUES (':k2', 'x', 'in_progress', 'now', {now})"), &[])
        .await;
    let busy = send("k2", body.clone()).await.unwrap();
    // A different fingerprint is a reuse; the same one while in progress is a 409.
    assert_eq!(busy.status(), 422);
    let fingerprint = app
        .sql("SELECT fingerprint FROM idempotency WHERE key = ':k1'", &[])
        .await
        .remove(0);
    app.sql(
        "UPDATE idempotency SET fingerprint = $1, state = 'in_progress' WHERE key = ':k2'",
        &[&fingerprint],
    )
    .await;
    let busy = send("k2", body).await.unwrap();
    assert_eq!(busy.headers()["retry-after"], "1");
    let (s, p) = app.checked("post", "/v1/spaces", busy).await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (409, Some("request_in_progress"))
    );
}

#[tokio::test]
async fn api_keys_make_tenants_that_see_only_their_own() {
    let (_dir, db) = crate::common::temp_database();
    let mut config = morphspace_server::Config::for_database(db);
    config.api_keys = Some("alpha-key, beta-key".into());
    config.workers = Some(1);
    let server = morphspace_server::start(config).await.unwrap();
    let url = server.url();
    let c = reqwest::Client::new();
    let as_ = |key: &'static str, rb: reqwest::RequestBuilder| {
        rb.header("Authorization", format!("Bearer {key}"))
    };
    // No key, a wrong key: 401 with WWW-Authenticate; /healthz stays open.
    let r = c.get(format!("{url}/v1/spaces")).send().await.unwrap();
    assert_eq!(r.status(), 401);
    assert_eq!(r.headers()["www-authenticate"], "Bearer");
    assert_eq!(r.json::<Value>().await.unwrap()["code"], "unauthorized");
    assert_eq!(
        as_("gamma", c.get(format!("{url}/v1/jobs")))
            .send()
            .await
            .unwrap()
            .status(),
        401
    );
    assert_eq!(
        c.get(format!("{url}/healthz"))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
    let body = vector_space(&random_bases(11, 3, 4));
    let a: Value = as_("alpha-key", c.post(format!("{url}/v1/spaces")).json(&body))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let b: Value = as_("beta-key", c.post(format!("{url}/v1/spaces")).json(&body))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let (aid, bid) = (a["id"].as_str().unwrap(), b["id"].as_str().unwrap());
    let job: Value = as_(
        "alpha-key",
        c.post(format!("{url}/v1/spaces/{aid}/analyses"))
            .json(&json!({"object": vector(&[0.1; 4])})),
    )
    .send()
    .await
    .unwrap()
    .json()
    .await
    .unwrap();
    let jid = job["id"].as_str().unwrap();
    // Each other's ids are 404, in every route.
    for path in [
        format!("/v1/spaces/{bid}"),
        format!("/v1/spaces/{bid}/bases/0"),
        format!("/v1/jobs/{jid}"),
    ] {
        let key = if path.contains(bid) {
            "alpha-key"
        } else {
            "beta-key"
        };
        let r = as_(key, c.get(format!("{url}{path}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 404, "{path}");
    }
    let r = as_(
        "beta-key",
        c.post(format!("{url}/v1/spaces/{aid}/synthesize"))
            .json(&json!({"weights": [1, 0, 0]})),
    )
    .send()
    .await
    .unwrap();
    assert_eq!(r.status(), 404);
    let r = as_("beta-key", c.post(format!("{url}/v1/jobs/{jid}/cancel")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);
    let r = as_("beta-key", c.delete(format!("{url}/v1/spaces/{aid}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);
    // Lists show only one's own.
    let la: Value = as_("alpha-key", c.get(format!("{url}/v1/spaces")))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let lb: Value = as_("beta-key", c.get(format!("{url}/v1/jobs")))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(la["total"], 1);
    assert_eq!(la["results"][0]["id"], a["id"]);
    assert_eq!(lb["total"], 0);
    let r = as_("alpha-key", c.get(format!("{url}/v1/spaces/{aid}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    server.shutdown().await;
}

/// Guessing keys from many addresses is bounded as from one: 1000 wrong
/// keys from 50 loopback addresses (20 each, within each address's own
/// burst) mostly meet 429, and a valid key still passes.
#[tokio::test]
async fn failed_authentications_are_bounded_over_all_addresses() {
    let (dir, db) = crate::common::temp_database();
    let app = crate::common::spawn_with(dir, db, |c| c.api_keys = Some("right-key".into())).await;
    let (mut unauthorized, mut limited) = (0, 0);
    let start = std::time::Instant::now();
    for a in 0..50u8 {
        let client = reqwest::Client::builder()
            .local_address(std::net::IpAddr::from([127, 0, 1, a + 1]))
            .build()
            .unwrap();
        for k in 0..20 {
            let r = client
                .get(format!("{}/v1/spaces", app.url))
                .header("Authorization", format!("Bearer guess-{a}-{k}"))
                .send()
                .await
                .unwrap();
            match r.status().as_u16() {
                401 => unauthorized += 1,
                429 => {
                    assert!(r.headers().contains_key("retry-after"));
                    limited += 1
                }
                s => panic!("a wrong key got {s}"),
            }
        }
    }
    // The global bucket holds 100 and refills at 1 a second.
    let seconds = start.elapsed().as_secs_f64();
    assert!(
        unauthorized <= 101 + seconds.ceil() as usize,
        "{unauthorized} of 1000 wrong keys were answered 401 (the rest 429: {limited})"
    );
    let r = app
        .client
        .get(format!("{}/v1/spaces", app.url))
        .header("Authorization", "Bearer right-key")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200, "a valid key is not limited");
}
