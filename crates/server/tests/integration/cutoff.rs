//! Requests cut off mid-way, by the client closing its socket and by the
//! server's own `--request-timeout`: no write is left half-done, the
//! database is never left locked, and other tenants' writes go on.

use std::time::{Duration, Instant};

use crate::common::{png_file, spawn_with, temp_database, vector};
use base64::Engine;
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};

/// A 1024 x 512 RGBA 16-bit PNG, a smooth pattern that differs by `k`
/// (compressible, so the request is small while its values are many).
fn big_png(k: u32) -> String {
    let (w, h) = (1024u32, 512u32);
    let data: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| {
            let v = |a: u32| ((x * a + y * (k + 1)) % 65536) as u16;
            [v(3), v(5), v(7), 65535]
        })
        .flat_map(u16::to_be_bytes)
        .collect();
    let png = png_file(w, h, png::ColorType::Rgba, png::BitDepth::Sixteen, &data);
    base64::engine::general_purpose::STANDARD.encode(png)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cut_off_registrations_leave_no_lock_and_no_half_written_space() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db.clone(), |c| {
        c.api_keys = Some("alpha,beta".into());
        c.request_timeout = 1.5;
        c.workers = Some(1);
    })
    .await;
    // Three bases of 2 Mi values each: 48 MiB of f64 a space.
    let pngs: Vec<String> = (0..3).map(big_png).collect();
    let body = json!({
        "kind": "image",
        "bases": pngs.iter().map(|p| json!({ "png": p })).collect::<Vec<_>>(),
    });
    let body = std::sync::Arc::new(serde_json::to_vec(&body).unwrap());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let cuts: Vec<u64> = (0..20).map(|_| rng.gen_range(50..3000)).collect();
    let mut outcomes = Vec::new();
    // Four at a time, each cut off by the client at its random point (or by
    // the server, at 1.5 s, whichever comes first).
    for chunk in cuts.chunks(4) {
        let tasks: Vec<_> = chunk
            .iter()
            .map(|&ms| {
                let (client, url, body) = (app.client.clone(), app.url.clone(), body.clone());
                tokio::spawn(async move {
                    let r = client
                        .post(format!("{url}/v1/spaces"))
                        .bearer_auth("alpha")
                        .header("content-type", "application/json")
                        .body((*body).clone())
                        .timeout(Duration::from_millis(ms))
                        .send()
                        .await;
                    match r {
                        Ok(r) => r.status().as_u16(),
                        Err(_) => 0,
                    }
                })
            })
            .collect();
        for t in tasks {
            outcomes.push(t.await.unwrap());
        }
    }
    let cut_at = Instant::now();
    assert!(
        outcomes.iter().all(|&s| matches!(s, 0 | 201 | 503)),
        "{outcomes:?}"
    );
    assert!(
        outcomes.contains(&0),
        "some were cut by the client: {outcomes:?}"
    );
    // Another tenant's write goes through at once.
    let r = app
        .client
        .post(format!("{}/v1/spaces", app.url))
        .bearer_auth("beta")
        .json(&json!({"kind": "vector", "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0])]}))
        .send()
        .await
        .unwrap();
    let recovered = cut_at.elapsed();
    let status = r.status();
    assert_eq!(status, 201, "{recovered:?} {}", r.text().await.unwrap());
    eprintln!("outcomes {outcomes:?}; beta's write done {recovered:?} after the last cut-off");
    assert!(
        recovered < Duration::from_secs(2),
        "beta waited {recovered:?}"
    );
    // Writes that had begun when their request went away finish on their
    // own task; give them a moment, then every listed space is whole.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    // Read back after a restart without the short request timeout: the
    // first read of a space loads its 48 MB, which may take longer than
    // 1.5 s with the suite sharing two cores (on PostgreSQL, about twice as
    // long as on SQLite).
    let (dir, db) = app.stop().await;
    let app = spawn_with(dir, db.clone(), |c| {
        c.api_keys = Some("alpha,beta".into());
        c.workers = Some(0);
    })
    .await;
    let r = app
        .client
        .get(format!("{}/v1/spaces?limit=100", app.url))
        .bearer_auth("alpha")
        .send()
        .await
        .unwrap();
    let list: Value = r.json().await.unwrap();
    let spaces = list["results"].as_array().unwrap();
    eprintln!(
        "{} of 20 cut-off registrations were committed",
        spaces.len()
    );
    for s in spaces {
        let id = s["id"].as_str().unwrap();
        assert_eq!(s["base_count"], 3);
        for i in 0..3 {
            let r = app
                .client
                .get(format!("{}/v1/spaces/{id}/bases/{i}", app.url))
                .bearer_auth("alpha")
                .send()
                .await
                .unwrap();
            let status = r.status();
            if status != 200 {
                panic!("space {id} base {i}: {status} {}", r.text().await.unwrap());
            }
            let b: Value = r.json().await.unwrap();
            assert_eq!(b["pixels"].as_array().unwrap().len(), 1024 * 512 * 4);
        }
    }
    // The file agrees: no space without all its bases, and no damage.
    use crate::common::database::{integrity, sql};
    let half = sql(
        &db,
        "SELECT CAST(COUNT(*) AS TEXT) FROM spaces s WHERE s.base_count != (SELECT COUNT(DISTINCT b.idx) FROM base_parts b WHERE b.space_id = s.id)",
        &[],
    )
    .await;
    assert_eq!(half, ["0"]);
    assert_eq!(integrity(&db).await, "ok");
    // And readiness says writes work.
    let r = app.get_raw("/readyz").await;
    assert_eq!(r.status(), 200);
}
