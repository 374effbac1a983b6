//! Requests per second for synthesis and synchronous analysis on a small
//! space (n = 8, d = 64) beside the trivial `/healthz` of the same server, in
//! the same run. The load
//! generator (keep-alive clients) shares the machine with the server, the
//! same for both endpoints, so the ratio is what the figures are for.
//!
//! `cargo bench -p morphspace-server --bench http`

use std::time::{Duration, Instant};

use morphspace_server::config::Synchronous;
use morphspace_server::Config;
use serde_json::json;

const CLIENTS: usize = 32;
const SECONDS: f64 = 4.0;

async fn load(url: String, body: Option<serde_json::Value>) -> f64 {
    let client = reqwest::Client::new();
    let deadline = Instant::now() + Duration::from_secs_f64(SECONDS);
    let mut tasks = vec![];
    for _ in 0..CLIENTS {
        let (client, url, body) = (client.clone(), url.clone(), body.clone());
        tasks.push(tokio::spawn(async move {
            let mut n = 0u64;
            while Instant::now() < deadline {
                let r = match &body {
                    Some(b) => client.post(&url).json(b).send().await,
                    None => client.get(&url).send().await,
                };
                let r = r.expect("request");
                assert!(r.status().is_success(), "{}", r.status());
                r.bytes().await.expect("body");
                n += 1;
            }
            n
        }));
    }
    let mut total = 0;
    for t in tasks {
        total += t.await.unwrap();
    }
    total as f64 / SECONDS
}

/// Registers a vector space of `bases` and returns its id.
async fn vector_space(client: &reqwest::Client, url: &str, bases: &[serde_json::Value]) -> String {
    let space: serde_json::Value = client
        .post(format!("{url}/v1/spaces"))
        .json(&json!({ "kind": "vector", "bases": bases }))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    space["id"].as_str().unwrap().to_string()
}

fn main() {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .unwrap();
    rt.block_on(async {
        let dir = tempfile::tempdir().unwrap();
        let mut config = Config::for_database(format!("sqlite://{}", dir.path().join("bench.db").display()));
        config.workers = Some(0);
        let server = morphspace_server::start(config).await.unwrap();
        let url = server.url();
        let bases: Vec<_> = (0..8)
            .map(|i| json!({ "values": (0..64).map(|k| ((i * 64 + k) as f64 * 0.37).sin()).collect::<Vec<_>>() }))
            .collect();
        let client = reqwest::Client::new();
        let id = vector_space(&client, &url, &bases).await;
        let id = id.as_str();
        let body = json!({ "weights": [0.3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1] });
        // Warm up both paths, then measure each endpoint in turn.
        load(format!("{url}/healthz"), None).await;
        let trivial = load(format!("{url}/healthz"), None).await;
        let synth = load(format!("{url}/v1/spaces/{id}/synthesize"), Some(body)).await;
        println!("clients {CLIENTS}, {SECONDS} s each");
        println!("GET /healthz                        {trivial:>10.0} req/s");
        println!("POST /v1/spaces/{{id}}/synthesize     {synth:>10.0} req/s");
        println!("ratio synthesize / trivial          {:>10.2}", synth / trivial);
        // Synchronous analysis of a digit-sized object (d = 64) beside a
        // synthesis on the same space: loaded, and one keep-alive client
        // in sequence (the latency a REST client sees).
        let object = json!({ "object": { "values": (0..64).map(|k| (k as f64 * 0.11).cos()).collect::<Vec<_>>() } });
        let analyze = load(format!("{url}/v1/spaces/{id}/analyze"), Some(object.clone())).await;
        println!("POST /v1/spaces/{{id}}/analyze        {analyze:>10.0} req/s");
        println!("time ratio analyze / synthesize     {:>10.2}", synth / analyze);
        let one = |path: &'static str, body: serde_json::Value| {
            let (client, url) = (client.clone(), format!("{url}/v1/spaces/{id}/{path}"));
            async move {
                let n = 2000;
                let t0 = Instant::now();
                for _ in 0..n {
                    let r = client.post(&url).json(&body).send().await.unwrap();
                    assert!(r.status().is_success(), "{}", r.status());
                    r.bytes().await.unwrap();
                }
                t0.elapsed().as_secs_f64() / n as f64 * 1e6
            }
        };
        let weights = json!({ "weights": [0.3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1] });
        let s1 = one("synthesize", weights).await;
        let a1 = one("analyze", object).await;
        println!("one client: synthesize {s1:.0} us, analyze {a1:.0} us, ratio {:.2}", a1 / s1);
        // Animation: 60 frames per request along a Catmull-Rom curve, as
        // objects per second beside one object per synthesis request.
        let keys = json!({ "keyframes": [
            { "time": 0.0, "coordinates": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0] },
            { "time": 1.0, "coordinates": [0.5, 0.1, 0.0, 0.2, 0.0, 0.0, 0.1] },
            { "time": 2.0, "coordinates": [0.0, 0.3, 0.3, 0.0, 0.1, 0.1, 0.0] }], "frames": 60 });
        let anim = 60.0 * load(format!("{url}/v1/spaces/{id}/animate"), Some(keys)).await;
        println!("POST .../animate, 60 frames         {anim:>10.0} objects/s");
        println!("ratio animate / synthesize objects  {:>10.2}", anim / synth);
        server.shutdown().await;

        // Durability: analysis submissions per second (no workers, so only
        // the inserts count) with synchronous FULL beside NORMAL.
        for sync in [Synchronous::Full, Synchronous::Normal] {
            let dir = tempfile::tempdir().unwrap();
            let mut config = Config::for_database(format!("sqlite://{}", dir.path().join("sync.db").display()));
            config.workers = Some(0);
            config.synchronous = sync;
            config.max_queue = i64::MAX;
            let server = morphspace_server::start(config).await.unwrap();
            let url = server.url();
            let id = vector_space(&client, &url, &bases).await;
            let id = id.as_str();
            let object = json!({ "object": { "values": vec![0.25; 64] } });
            let rate = load(format!("{url}/v1/spaces/{id}/analyses"), Some(object)).await;
            println!("POST analyses, synchronous={sync:?}   {rate:>10.0} req/s");
            server.shutdown().await;
        }
    });
}
