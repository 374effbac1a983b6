//! Peak memory per request kind, measured as the process's high-water mark
//! (`VmHWM` of /proc/self/status, reset through /proc/self/clear_refs)
//! around single requests to the real app in this process; and what stays
//! resident after big values went through. Each test runs in a process of
//! its own, so that nothing else runs there while it measures.

use std::time::Duration;

use crate::common::{malloc_report, settled_rss, spawn_with, status_bytes, temp_database};
use base64::Engine;
use serde_json::{json, Value};

/// Resident and peak resident memory in bytes.
fn rss() -> (u64, u64) {
    (status_bytes("VmRSS:"), status_bytes("VmHWM:"))
}

/// Resets the peak to the current resident size; false where the kernel
/// does not allow it.
fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

const MB: f64 = 1024.0 * 1024.0;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn peak_memory_stays_within_a_small_multiple_of_the_request() {
    if !crate::common::in_own_process(
        "memory::peak_memory_stays_within_a_small_multiple_of_the_request",
    ) {
        return;
    }
    if !reset_peak() {
        eprintln!("SKIPPED: /proc/self/clear_refs cannot reset the peak here");
        return;
    }
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(0);
        c.cache_bytes = Some(0); // measure the request, not what the cache keeps
    })
    .await;
    let mut report = Vec::new();
    let mut measure = |name: &str, body_len: usize, values: usize, before: u64, peak: u64| {
        let grew = peak.saturating_sub(before) as f64;
        let decoded = values as f64 * 8.0;
        report.push(format!(
            "{name}: body {:.0} MB, values {:.0} MB, peak +{:.0} MB ({:.1}x body, {:.1}x values)",
            body_len as f64 / MB,
            decoded / MB,
            grew / MB,
            grew / body_len as f64,
            grew / decoded
        ));
        (grew, decoded)
    };

    // 1. A JSON array of zeros near the 64 MiB body limit: two vector bases.
    let n = 15_000_000;
    let zeros = format!("[{}0]", "0,".repeat(n - 1));
    let body =
        format!(r#"{{"kind":"vector","bases":[{{"values":{zeros}}},{{"values":{zeros}}}]}}"#);
    drop(zeros);
    let body_len = body.len();
    let (before, _) = rss();
    reset_peak();
    let r = app
        .client
        .post(format!("{}/v1/spaces", app.url))
        .header("content-type", "application/json")
        .body(body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201, "{}", r.text().await.unwrap());
    let (_, peak) = rss();
    let (grew, decoded) = measure("JSON zeros", body_len, 2 * n, before, peak);
    // The old Value tree took 20x the body (1.3 GB for 64 MiB); the f64s
    // themselves are 4x a body of "0,"s. Bound: the values, their blobs on
    // the way to the database, the body, and slack for the runtime.
    // Measured 2.8x the values here; 3.5x leaves room for allocator noise.
    assert!(grew < 3.5 * decoded, "{grew} for {decoded}");

    // 2. A binary PLY of 2 M vertices (24 MB as floats, base64 in JSON).
    let verts = 2_000_000usize;
    let mut ply = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {verts}\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    for i in 0..verts {
        for k in 0..3 {
            ply.extend_from_slice(&((i * 3 + k) as f32).to_le_bytes());
        }
    }
    let b64 = base64::engine::general_purpose::STANDARD.encode(&ply);
    let body =
        serde_json::to_string(&json!({"kind": "mesh", "bases": [{"ply": b64}, {"ply": b64}]}))
            .unwrap();
    drop(b64);
    tokio::time::sleep(Duration::from_millis(200)).await;
    let body_len = body.len();
    let (before, _) = rss();
    reset_peak();
    let r = app
        .client
        .post(format!("{}/v1/spaces", app.url))
        .header("content-type", "application/json")
        .body(body)
        .send()
        .await
        .unwrap();
    // A point cloud: no faces is a valid mesh only if the core says so;
    // either way the decoding is what is measured.
    let status = r.status().as_u16();
    let (_, peak) = rss();
    let (grew, decoded) = measure("binary PLY", body_len, 2 * verts * 3, before, peak);
    assert!(matches!(status, 201 | 422), "{status}");
    // ply-rs's map per element took 1.5 GB for a 64 MB file.
    assert!(grew < 4.0 * decoded, "{grew} for {decoded}");

    // 3. Four maximal JSON registrations at once (one shared body, so the
    // client side adds nothing): the whole process stays under 4 GiB.
    let zeros = format!("[{}0]", "0,".repeat(n - 1));
    let body = axum::body::Bytes::from(format!(
        r#"{{"kind":"vector","bases":[{{"values":{zeros}}},{{"values":{zeros}}}]}}"#
    ));
    drop(zeros);
    tokio::time::sleep(Duration::from_millis(200)).await;
    let (before, _) = rss();
    reset_peak();
    let sends: Vec<_> = (0..4)
        .map(|_| {
            app.client
                .post(format!("{}/v1/spaces", app.url))
                .header("content-type", "application/json")
                .body(body.clone())
                .send()
        })
        .collect();
    for r in futures_util::future::join_all(sends).await {
        assert_eq!(r.unwrap().status(), 201);
    }
    let (_, peak) = rss();
    measure("4 at once", 4 * body.len(), 4 * 2 * n, before, peak);
    assert!(peak < 4 << 30, "peak {peak}");
    report.push(format!(
        "whole process peak with 4 at once: {:.0} MB",
        peak as f64 / MB
    ));

    for line in &report {
        eprintln!("{line}");
    }
    let (now, _) = rss();
    eprintln!("resident at the end: {:.0} MB", now as f64 / MB);
}

/// Big bases and targets written and read through the store leave nothing
/// resident once their spaces are gone: no cache (`cache_bytes` 0), so each
/// request reads the bases again, and a fresh space each round, so the
/// store's pooled connections each carry some of them. A PostgreSQL
/// connection kept the capacity of the largest message it carried, 8 MB per
/// 4 MB base, until the pool shrank buffers on release.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn big_values_leave_nothing_resident_behind() {
    if !crate::common::in_own_process("memory::big_values_leave_nothing_resident_behind") {
        return;
    }
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.cache_bytes = Some(0);
    })
    .await;
    let d = 1 << 19;
    let round = |k: usize| {
        let app = &app;
        async move {
            let bases: Vec<Value> = (0..4)
                .map(|i| json!({"values": vec![(i + k) as f64 + 0.5; d]}))
                .collect();
            let space = app
                .create_space(json!({"kind": "vector", "bases": bases}))
                .await;
            let id = space["id"].as_str().unwrap();
            let target =
                json!({"object": {"values": vec![2.0 + k as f64; d]}, "method": "least_squares"});
            let job = app.submit(id, target).await;
            let done = app.wait_job(job["id"].as_str().unwrap()).await;
            assert_eq!(done["status"], "succeeded", "{done}");
            let r = app
                .client
                .delete(format!("{}/v1/spaces/{id}", app.url))
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), 204);
        }
    };
    // One round first: what a running service allocates once (pools,
    // thread stacks, the allocator's arenas) is not what is measured.
    round(0).await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    let start = settled_rss();
    for k in 1..=6 {
        round(k).await;
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let end = settled_rss();
    eprintln!("{}", malloc_report());
    eprintln!(
        "resident after 1 round {:.0} MB, after 6 more {:.0} MB (each round: 16 MB of bases, a 4 MB target)",
        start as f64 / MB,
        end as f64 / MB
    );
    assert!(
        (end as f64) < start as f64 + 8.0 * MB,
        "{:.0} MB -> {:.0} MB",
        start as f64 / MB,
        end as f64 / MB
    );
}
