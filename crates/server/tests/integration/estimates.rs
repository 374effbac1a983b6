//! An estimate that admits work must bound the work: the compute pool's
//! working-memory estimate of a request kind against the process's peak
//! resident memory (`VmHWM`, reset through /proc/self/clear_refs) around
//! one such request to the real app, in a process of its own.

use serde_json::{json, Value};

use crate::common::{random_bases, spawn_with, status_bytes, temp_database, vector_space, TestApp};

const MB: f64 = 1024.0 * 1024.0;

/// The app, alone in its process, with a vector space of `n` bases of `d`
/// values whose cache a small synthesis has warmed; `None` where the peak
/// cannot be reset (or in the parent process, which runs the test alone).
async fn measured_app(test: &str, n: usize, d: usize) -> Option<(TestApp, String)> {
    if !crate::common::in_own_process(test) {
        return None;
    }
    if std::fs::write("/proc/self/clear_refs", "5").is_err() {
        eprintln!("SKIPPED: /proc/self/clear_refs cannot reset the peak here");
        return None;
    }
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.cache_bytes = Some(1 << 30);
    })
    .await;
    let sid = app
        .create_space(vector_space(&random_bases(11, n, d)))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let (s, _) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{sid}/synthesize"),
            &json!({"coordinates": vec![0.0; n - 1]}),
        )
        .await;
    assert_eq!(s, 200);
    Some((app, sid))
}

/// Sends `request` (the first large answer of the process), reads its
/// answer as it comes (the client holds none of it), and holds the peak's
/// growth to `estimate` and the answer to its bound `text`. Returns the
/// answer's bytes and the peak's growth.
async fn within_estimate(
    what: &str,
    request: reqwest::RequestBuilder,
    text: usize,
    estimate: usize,
) -> (u64, u64) {
    let before = status_bytes("VmRSS:");
    std::fs::write("/proc/self/clear_refs", "5").unwrap();
    let mut r = request.send().await.unwrap();
    if !r.status().is_success() {
        panic!(
            "{what}: {} {}",
            r.status(),
            r.text().await.unwrap_or_default()
        );
    }
    let mut got = 0;
    while let Some(chunk) = r.chunk().await.unwrap() {
        got += chunk.len();
    }
    let grew = status_bytes("VmHWM:").saturating_sub(before);
    let (text, estimate) = (text as u64, estimate as u64);
    eprintln!(
        "{what}: answer {:.0} MB (bound {:.0} MB), peak +{:.0} MB, estimate {:.0} MB",
        got as f64 / MB,
        text as f64 / MB,
        grew as f64 / MB,
        estimate as f64 / MB
    );
    assert!(
        got as u64 <= text,
        "the answer ({got} bytes) passes its bound ({text})"
    );
    assert!(
        grew <= estimate,
        "the peak grew {:.0} MB, over the estimate of {:.0} MB",
        grew as f64 / MB,
        estimate as f64 / MB
    );
    (got as u64, grew)
}

/// A streamed answer: the process never held it whole.
fn streamed(what: &str, (got, grew): (u64, u64)) {
    assert!(
        grew < got / 2,
        "{what}: the peak grew {:.0} MB for an answer of {:.0} MB: it was held whole",
        grew as f64 / MB,
        got as f64 / MB
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_batch_synthesis_stays_within_its_estimate() {
    let (n, d, m) = (3, 8192, 1000);
    let Some((app, sid)) = measured_app(
        "estimates::a_batch_synthesis_stays_within_its_estimate",
        n,
        d,
    )
    .await
    else {
        return;
    };
    let points: Vec<Value> = (0..m)
        .map(|k| {
            let a = k as f64 / m as f64;
            json!({"weights": [1.0 - a, a / 3.0, 2.0 * a / 3.0]})
        })
        .collect();
    let request = app
        .client
        .post(format!("{}/v1/spaces/{sid}/synthesize", app.url))
        .json(&json!({ "points": points }));
    let what = format!("{m} points of {d} values");
    let measured = within_estimate(
        &what,
        request,
        morphspace_server::service::synthesis::points_text_bytes(m, n, d),
        morphspace_server::service::synthesis::points_working_bytes(m, n, d),
    )
    .await;
    streamed(&what, measured);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_modes_stay_within_their_estimate() {
    let (n, d) = (16, 131_072);
    let Some((app, sid)) =
        measured_app("estimates::the_modes_stay_within_their_estimate", n, d).await
    else {
        return;
    };
    use morphspace_server::http::routes::family::{
        modes_encoding_bytes, modes_text_bytes, modes_working_bytes,
    };
    // Their SVD and their answer.
    let url = format!("{}/v1/spaces/{sid}/modes", app.url);
    let what = format!("modes of {n} bases of {d} values");
    let text = modes_text_bytes(n, d);
    within_estimate(&what, app.client.get(&url), text, modes_working_bytes(n, d)).await;
    // Kept with the space: the second answer is only encoded, and streamed.
    let what = format!("{what}, again");
    let measured = within_estimate(
        &what,
        app.client.get(&url),
        text,
        modes_encoding_bytes(n, d),
    )
    .await;
    streamed(&what, measured);
}

/// Two `side`² RGB images with four landmarks, one of which moves between
/// them, as PNG: the images of a `warp` space.
fn image_space(side: u32) -> Value {
    use base64::Engine;
    let base = |k: u32| {
        let png = crate::common::rgb_png(side, side, |x, y| {
            [(x % 256) as u8, (y % 256) as u8, ((x ^ y ^ k) % 256) as u8]
        });
        let s = side as f64;
        let inner = s * (0.4 + 0.1 * k as f64);
        json!({
            "png": base64::engine::general_purpose::STANDARD.encode(png),
            "landmarks": [[0.2 * s, 0.3 * s], [0.7 * s, 0.2 * s], [0.3 * s, 0.8 * s], [inner, inner + 0.1 * s]],
        })
    };
    json!({"kind": "image", "morph": "warp", "bases": [base(0), base(1)]})
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_image_registration_stays_within_its_estimate() {
    let side = 2048;
    let Some((app, _)) = measured_app(
        "estimates::an_image_registration_stays_within_its_estimate",
        2,
        8,
    )
    .await
    else {
        return;
    };
    let body = image_space(side);
    let values = 2 * (side * side * 3 + 8) as usize;
    let request = app
        .client
        .post(format!("{}/v1/spaces", app.url))
        .json(&body);
    within_estimate(
        &format!("registering two {side}² images"),
        request,
        64 << 10,
        morphspace_server::service::spaces::registration_working_bytes(values),
    )
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_image_synthesis_stays_within_its_estimate() {
    let side = 2048;
    let Some((app, _)) = measured_app(
        "estimates::an_image_synthesis_stays_within_its_estimate",
        2,
        8,
    )
    .await
    else {
        return;
    };
    let space = app.create_space(image_space(side)).await;
    let sid = space["id"].as_str().unwrap();
    let size = (side * side * 3 + 8) as usize;
    // The first synthesis after registration, so its peak is its own.
    let request = app
        .client
        .post(format!("{}/v1/spaces/{sid}/synthesize/png", app.url))
        .json(&json!({"weights": [0.5, 0.5]}));
    within_estimate(
        &format!("one PNG synthesis of two {side}² images"),
        request,
        size * 2,
        morphspace_server::service::synthesis::object_working_bytes(size),
    )
    .await;
}
