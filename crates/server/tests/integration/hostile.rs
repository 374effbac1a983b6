//! Hostile clients over real HTTP: slow headers, idle sockets, bombs,
//! non-finite results, stuck idempotency keys and a tenant that would
//! starve the others.

use std::time::{Duration, Instant};

use crate::common::{spawn_with, temp_database, vector};
use base64::Engine;
use serde_json::{json, Value};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// Reads until the server closes the socket, or `limit` passes; returns
/// when it closed.
async fn closed_within(sock: &mut TcpStream, limit: Duration) -> Option<Duration> {
    let start = Instant::now();
    let mut buf = [0u8; 4096];
    loop {
        match tokio::time::timeout_at(
            tokio::time::Instant::from_std(start + limit),
            sock.read(&mut buf),
        )
        .await
        {
            Ok(Ok(0)) | Ok(Err(_)) => return Some(start.elapsed()),
            Ok(Ok(_)) => continue,
            Err(_) => return None,
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn slow_headers_and_idle_sockets_are_cut_off_and_never_lock_out_a_client() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.header_timeout = 1.0;
        c.idle_timeout = 1.0;
        c.max_connections = Some(20);
    })
    .await;
    let addr = app.url.trim_start_matches("http://").to_string();
    // A slowloris: one header line every 300 ms, never the end of the head.
    let mut slow = TcpStream::connect(&addr).await.unwrap();
    slow.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
        .await
        .unwrap();
    let trickle = tokio::spawn(async move {
        let start = Instant::now();
        for i in 0..20 {
            tokio::time::sleep(Duration::from_millis(300)).await;
            if slow
                .write_all(format!("X-{i}: y\r\n").as_bytes())
                .await
                .is_err()
            {
                return Some(start.elapsed());
            }
            let mut b = [0u8; 1];
            if let Ok(Ok(0)) =
                tokio::time::timeout(Duration::from_millis(1), slow.read(&mut b)).await
            {
                return Some(start.elapsed());
            }
        }
        None
    });
    // An idle keep-alive connection after one request.
    let mut idle = TcpStream::connect(&addr).await.unwrap();
    idle.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
        .await
        .unwrap();
    let mut head = vec![0u8; 256];
    let n = idle.read(&mut head).await.unwrap();
    assert!(String::from_utf8_lossy(&head[..n]).starts_with("HTTP/1.1 200"));
    let idle_closed = closed_within(&mut idle, Duration::from_secs(4)).await;
    let slow_closed = trickle.await.unwrap();
    eprintln!("slowloris cut after {slow_closed:?}, idle keep-alive after {idle_closed:?}");
    assert!(
        slow_closed.is_some_and(|d| d < Duration::from_secs(3)),
        "{slow_closed:?}"
    );
    assert!(
        idle_closed.is_some_and(|d| d < Duration::from_secs(3)),
        "{idle_closed:?}"
    );
    // 40 sockets that never send a byte, twice the cap: a client with a
    // request still gets through at once, evicting the idlest.
    let idle = crate::common::idle_health_p99(&app.client, &app.url, 10).await;
    let mut hoard = Vec::new();
    for _ in 0..40 {
        hoard.push(TcpStream::connect(&addr).await.unwrap());
    }
    tokio::time::sleep(Duration::from_millis(100)).await;
    let start = Instant::now();
    let r = app.get_raw("/healthz").await;
    assert_eq!(r.status(), 200);
    let took = start.elapsed();
    crate::common::assert_within_multiple("/healthz with 40 idle sockets held", took, idle, 200);
    let mut closed = 0;
    for s in hoard.iter_mut() {
        if closed_within(s, Duration::from_millis(50)).await.is_some() {
            closed += 1;
        }
    }
    assert!(
        closed >= 20,
        "only {closed} of 40 idle sockets were closed at the cap"
    );
}

/// A grey PNG of `w x h` zeros: a few hundred KB that decodes to w h values.
fn grey_png(w: u32, h: u32) -> String {
    png_of_zeros(w, h, png::ColorType::Grayscale)
}

/// A PNG of `w x h` zero pixels of `color`, base64.
fn png_of_zeros(w: u32, h: u32, color: png::ColorType) -> String {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(color);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().unwrap();
        let mut stream = writer.stream_writer().unwrap();
        let row = vec![0u8; w as usize * color.samples()];
        for _ in 0..h {
            std::io::Write::write_all(&mut stream, &row).unwrap();
        }
        stream.finish().unwrap();
    }
    base64::engine::general_purpose::STANDARD.encode(out)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn decompression_bombs_and_oversized_objects_are_413_before_decoding() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.max_object_values = 1 << 20;
        c.max_space_values = 3 << 20;
    })
    .await;
    // 8000 x 8000: 64 M values from a small file.
    let bomb = grey_png(8000, 8000);
    eprintln!("bomb PNG: {} base64 bytes", bomb.len());
    let start = Instant::now();
    let (s, p) = app
        .post(
            "/v1/spaces",
            "/v1/spaces",
            &json!({"kind": "image", "bases": [{"png": bomb}, {"png": bomb}]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (413, Some("too_many_values")),
        "{p}"
    );
    assert_eq!(p["field"], "bases[0]");
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "{:?}",
        start.elapsed()
    );
    // Each base within its bound, four together beyond the space's.
    let ok = grey_png(1024, 1024);
    let (s, p) = app
        .post(
            "/v1/spaces",
            "/v1/spaces",
            &json!({"kind": "image", "bases": [{"png": ok}, {"png": ok}, {"png": ok}, {"png": ok}]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (413, Some("too_many_values")),
        "{p}"
    );
    assert_eq!(p["field"], "bases[3]");
    // A PLY whose header declares more vertices than its bytes hold.
    let ply = "ply\nformat ascii 1.0\nelement vertex 900000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
    let (s, p) = app
        .post(
            "/v1/spaces",
            "/v1/spaces",
            &json!({"kind": "mesh", "bases": [{"ply": ply}, {"ply": ply}]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("bases[0].ply")),
        "{p}"
    );
    // An honest one beyond the object bound (400 000 vertices, 1.2 M values).
    let mut big = "ply\nformat ascii 1.0\nelement vertex 400000\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_string();
    big.push_str(&"0 0 0\n".repeat(400_000));
    let (s, p) = app
        .post(
            "/v1/spaces",
            "/v1/spaces",
            &json!({"kind": "mesh", "bases": [{"ply": big}, {"ply": big}]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (413, Some("bases[0].ply")),
        "{p}"
    );
    // An analysis target beyond the object bound.
    let space = app
        .create_space(json!({"kind": "vector", "bases": [vector(&[0.0]), vector(&[1.0])]}))
        .await;
    let id = space["id"].as_str().unwrap();
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{id}/analyses"),
            &json!({"object": {"values": vec![0.0; (1 << 20) + 1]}}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (413, Some("object")),
        "{p}"
    );
}

#[tokio::test]
async fn non_finite_results_are_422_naming_the_input() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |_| {}).await;
    // An RGB PNG on a grey space differs in its channels, and is named so.
    let grey = |v: f64| json!({"width": 4, "height": 4, "channels": 1, "pixels": vec![v; 16]});
    let images = app
        .create_space(json!({"kind": "image", "bases": [grey(0.25), grey(0.75)]}))
        .await;
    let iid = images["id"].as_str().unwrap();
    let rgb = png_of_zeros(4, 4, png::ColorType::Rgb);
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyze",
            &format!("/v1/spaces/{iid}/analyze"),
            &json!({"object": {"png": rgb}}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("object.channels")),
        "{p}"
    );
    let space = app
        .create_space(
            json!({"kind": "vector", "bases": [vector(&[1e150, 0.0]), vector(&[-1e150, 1.0])]}),
        )
        .await;
    let id = space["id"].as_str().unwrap();
    let path = format!("/v1/spaces/{id}/synthesize");
    // Within the weight bound, but the object is beyond the value bound.
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &path,
            &json!({"coordinates": [1e6]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (422, Some("non_finite_result")),
        "{p}"
    );
    assert_eq!(p["field"], "coordinates");
    // Beyond the weight bound: named before any work.
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &path,
            &json!({"coordinates": [1e300]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("coordinates[0]")),
        "{p}"
    );
    let (s, p) = app
        .post(
            "/v1/morph",
            "/v1/morph",
            &json!({"kind": "vector", "a": vector(&[0.0]), "b": vector(&[1.0]), "t": 1e308}),
        )
        .await;
    assert_eq!((s.as_u16(), p["field"].as_str()), (422, Some("t")), "{p}");
    let (s, p) = app
        .post(
            "/v1/morph",
            "/v1/morph",
            &json!({"kind": "vector", "a": vector(&[-1e150]), "b": vector(&[1e150]), "t": 1e6}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (422, Some("non_finite_result")),
        "{p}"
    );
    // An ordinary request still works.
    let (s, _) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &path,
            &json!({"coordinates": [0.5]}),
        )
        .await;
    assert_eq!(s.as_u16(), 200);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_cut_off_requests_idempotency_key_is_released_and_a_stale_one_taken_over() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |_| {}).await;
    let body = json!({"kind": "vector", "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0])]});
    // A request cut off while its key's claim waits for the write lock
    // (held here by another connection), and later the lock clears: the
    // key must not stay `in_progress` with nobody to finish it.
    let other = crate::common::database::hold_lock(&app.database, "idempotency").await;
    let cut = app
        .client
        .post(format!("{}/v1/spaces", app.url))
        .header("Idempotency-Key", "cut")
        .json(&body)
        .timeout(Duration::from_millis(300))
        .send()
        .await;
    assert!(cut.is_err(), "the client gave up");
    other.release().await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    let send = |key: &'static str| {
        app.client
            .post(format!("{}/v1/spaces", app.url))
            .header("Idempotency-Key", key)
            .json(&body)
            .send()
    };
    let r = send("cut").await.unwrap();
    assert_eq!(
        r.status(),
        201,
        "the key was freed: {}",
        r.text().await.unwrap()
    );
    // A key left in progress by a process that died is taken over once it
    // is older than the request timeout (60 s) plus 30 s.
    let then = morphspace_server::clock::unix_now() - 91.0;
    app.sql(&format!("INSERT INTO idempotency (key, fingerprint, state, created_at, created_unix) VALUES (':dead', 'x', 'in_progress', 'then', {then})"), &[])
        .await;
    let r = send("dead").await.unwrap();
    assert_eq!(r.status(), 201);
    // Expiry forgets keys older than the retention.
    let gone = app
        .server
        .as_ref()
        .unwrap()
        .state
        .store
        .idempotency_expire(f64::MAX)
        .await
        .unwrap();
    assert_eq!(gone, 2);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn one_tenants_queue_of_long_jobs_does_not_starve_another() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha,beta".into());
        c.workers = Some(2);
        c.max_job_seconds = 30.0;
    })
    .await;
    let client = &app.client;
    let create = |key: &'static str| {
        client
            .post(format!("{}/v1/spaces", app.url))
            .bearer_auth(key)
            .json(&json!({"kind": "vector", "morph": "linear", "distance": "l1",
                          "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0]), vector(&[0.0, 1.0])]}))
            .send()
    };
    let a: Value = create("alpha").await.unwrap().json().await.unwrap();
    let b: Value = create("beta").await.unwrap().json().await.unwrap();
    let submit = |key: &'static str, space: &Value, options: Value| {
        client
            .post(format!(
                "{}/v1/spaces/{}/analyses",
                app.url,
                space["id"].as_str().unwrap()
            ))
            .bearer_auth(key)
            .json(
                &json!({"object": vector(&[0.3, 0.3]), "method": "annealing", "options": options}),
            )
            .send()
    };
    // Above the server's cap: 422 naming the option.
    let r = submit("alpha", &a, json!({"max_seconds": 1e9}))
        .await
        .unwrap();
    assert_eq!(r.status(), 422);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["field"], "options.max_seconds");
    // Beta's job alone: the baseline its wait is held to.
    let beta_job = || async {
        let job: Value = submit("beta", &b, json!({}))
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        let t0 = Instant::now();
        let url = format!("{}/v1/jobs/{}", app.url, job["id"].as_str().unwrap());
        loop {
            let j: Value = client
                .get(&url)
                .bearer_auth("beta")
                .send()
                .await
                .unwrap()
                .json()
                .await
                .unwrap();
            if j["status"] == "succeeded" {
                break t0.elapsed();
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "beta's job still {}",
                j["status"]
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    };
    let alone = beta_job().await;
    // 50 jobs of about a second each (annealing runs until its time is up
    // with an unreachable tolerance and a huge budget).
    let long =
        json!({"max_seconds": 1.0, "tolerance": 1e-300, "max_evaluations": 1_000_000_000u64});
    for _ in 0..50 {
        assert_eq!(
            submit("alpha", &a, long.clone()).await.unwrap().status(),
            202
        );
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let done = beta_job().await;
    // Fair claiming gives beta the next free worker: it waits at most for
    // one of alpha's jobs to end (each is 1 s by its own max_seconds), plus
    // its own time alone, generously.
    let bound = Duration::from_millis(1500) + alone * 20;
    eprintln!("beta's job done {done:?} behind alpha's 50 one-second jobs (alone {alone:?}, bound {bound:?})");
    assert!(
        done <= bound,
        "beta waited {done:?} behind alpha's jobs; alone it took {alone:?}, bound {bound:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn small_leaks_are_closed_cursors_metrics_bearer_and_key_guessing() {
    // An explicitly empty key list is a start-up error, not an open service.
    let (dir, db) = temp_database();
    let mut config = morphspace_server::Config::for_database(db.clone());
    config.api_keys = Some(" , ".into());
    assert!(morphspace_server::start(config).await.is_err());
    let app = spawn_with(dir, db, |c| {
        c.api_keys = Some("alpha,beta".into());
        c.metrics_bind = Some("127.0.0.1:0".into());
    })
    .await;
    let client = &app.client;
    let url = &app.url;
    // The scheme is case-insensitive.
    for scheme in ["Bearer", "bearer", "BEARER"] {
        let r = client
            .get(format!("{url}/v1/spaces"))
            .header("authorization", format!("{scheme} alpha"))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200, "{scheme}");
    }
    // Cursors: alpha writes 3 spaces, beta 5 in between, alpha pages.
    let create = |key: &'static str| {
        client
            .post(format!("{url}/v1/spaces"))
            .bearer_auth(key)
            .json(&json!({"kind": "vector", "bases": [vector(&[0.0]), vector(&[1.0])]}))
            .send()
    };
    assert_eq!(create("alpha").await.unwrap().status(), 201);
    for _ in 0..5 {
        assert_eq!(create("beta").await.unwrap().status(), 201);
    }
    assert_eq!(create("alpha").await.unwrap().status(), 201);
    assert_eq!(create("alpha").await.unwrap().status(), 201);
    let page: Value = client
        .get(format!("{url}/v1/spaces?limit=1"))
        .bearer_auth("alpha")
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let next = page["next"].as_str().unwrap().to_string();
    assert!(next.parse::<i64>().is_err(), "opaque: {next}");
    let p2: Value = client
        .get(format!("{url}/v1/spaces?limit=5&from={next}"))
        .bearer_auth("alpha")
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(p2["results"].as_array().unwrap().len(), 2);
    // Under beta the same cursor means nothing of alpha's.
    let r = client
        .get(format!("{url}/v1/spaces?limit=5&from={next}"))
        .bearer_auth("beta")
        .send()
        .await
        .unwrap();
    let status = r.status().as_u16();
    let body: Value = r.json().await.unwrap();
    assert!(
        status == 422
            || body["results"]
                .as_array()
                .is_some_and(|r| r.iter().all(|s| s["id"] != p2["results"][0]["id"]))
    );
    // /metrics is served on its own address only.
    assert_eq!(app.get_raw("/metrics").await.status(), 404);
    let metrics = app.server.as_ref().unwrap().metrics_addr.unwrap();
    let r = client
        .get(format!("http://{metrics}/metrics"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    // Guessing keys: after a burst of failures, 429 with Retry-After.
    let mut limited = None;
    for i in 0..40 {
        let r = client
            .get(format!("{url}/v1/spaces"))
            .bearer_auth(format!("guess-{i}"))
            .send()
            .await
            .unwrap();
        if r.status() == 429 {
            assert!(r.headers().contains_key("retry-after"));
            limited = Some(i);
            break;
        }
        assert_eq!(r.status(), 401);
    }
    assert!(limited.is_some_and(|i| i >= 20), "{limited:?}");
    // A valid key still works from that address.
    let r = client
        .get(format!("{url}/v1/spaces"))
        .bearer_auth("alpha")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
}
