//! An estimate that admits work must bound the work: the compute pool's
//! working-memory estimate of a request kind against the process's peak
//! resident memory (`VmHWM`, reset through /proc/self/clear_refs) around
//! one such request to the real app, in a process of its own.

use serde_json::json;

use crate::common::{random_bases, spawn_with, status_bytes, temp_database, vector_space};

const MB: f64 = 1024.0 * 1024.0;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_batch_synthesis_stays_within_its_estimate() {
    if !crate::common::in_own_process("estimates::a_batch_synthesis_stays_within_its_estimate") {
        return;
    }
    if std::fs::write("/proc/self/clear_refs", "5").is_err() {
        eprintln!("SKIPPED: /proc/self/clear_refs cannot reset the peak here");
        return;
    }
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.cache_bytes = Some(1 << 30);
    })
    .await;
    let (n, d, m) = (3, 8192, 1000);
    let bases = random_bases(11, n, d);
    let sid = app.create_space(vector_space(&bases)).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let points: Vec<_> = (0..m)
        .map(|k| {
            let a = k as f64 / m as f64;
            json!({"weights": [1.0 - a, a / 3.0, 2.0 * a / 3.0]})
        })
        .collect();
    // A single point first warms the space's cache; then the batch is
    // measured, the first large answer this process makes.
    let warm = json!({ "points": [points[0].clone()] });
    let body = json!({ "points": points });
    for (measured, body) in [(false, &warm), (true, &body)] {
        let before = status_bytes("VmRSS:");
        std::fs::write("/proc/self/clear_refs", "5").unwrap();
        let r = app
            .client
            .post(format!("{}/v1/spaces/{sid}/synthesize", app.url))
            .json(body)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
        // Read and dropped as it comes: the client holds none of it.
        let mut r = r;
        let mut got = 0;
        while let Some(chunk) = r.chunk().await.unwrap() {
            got += chunk.len();
        }
        let peak = status_bytes("VmHWM:");
        if !measured {
            continue;
        }
        let grew = peak.saturating_sub(before);
        let estimate = morphspace_server::routes::synthesis::points_working_bytes(m, n, d) as u64;
        let text = morphspace_server::routes::synthesis::points_text_bytes(m, n, d) as u64;
        eprintln!(
            "{m} points of {d} values: answer {:.0} MB (bound {:.0} MB), peak +{:.0} MB, estimate {:.0} MB",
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
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_modes_stay_within_their_estimate() {
    if !crate::common::in_own_process("estimates::the_modes_stay_within_their_estimate") {
        return;
    }
    if std::fs::write("/proc/self/clear_refs", "5").is_err() {
        eprintln!("SKIPPED: /proc/self/clear_refs cannot reset the peak here");
        return;
    }
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.cache_bytes = Some(1 << 30);
    })
    .await;
    let (n, d) = (16, 131_072);
    let bases = random_bases(12, n, d);
    let sid = app.create_space(vector_space(&bases)).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    drop(bases);
    // Warm the space's cache with a synthesis, then measure the modes:
    // their SVD and their answer, the first this process makes.
    let (s, _) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{sid}/synthesize"),
            &json!({"coordinates": vec![0.0; n - 1]}),
        )
        .await;
    assert_eq!(s, 200);
    let before = status_bytes("VmRSS:");
    std::fs::write("/proc/self/clear_refs", "5").unwrap();
    let mut r = app
        .client
        .get(format!("{}/v1/spaces/{sid}/modes", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let mut got = 0;
    while let Some(chunk) = r.chunk().await.unwrap() {
        got += chunk.len();
    }
    let grew = status_bytes("VmHWM:").saturating_sub(before);
    let estimate = morphspace_server::routes::family::modes_working_bytes(n, d) as u64;
    let text = morphspace_server::routes::family::modes_text_bytes(n, d) as u64;
    eprintln!(
        "modes of {n} bases of {d} values: answer {:.0} MB (bound {:.0} MB), peak +{:.0} MB, estimate {:.0} MB",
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
}
