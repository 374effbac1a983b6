//! Writers do not wait behind a big registration: its bases are written in
//! parts of a few MiB, each a short transaction, and the space's row last.
//! On SQLite (one writer at a time) a registration of hundreds of MB held
//! the write lock for seconds, and another tenant's writes waited and got
//! 503; PostgreSQL is held to the same.

use std::time::{Duration, Instant};

use base64::Engine;
use serde_json::json;

use crate::common::{spawn_with, temp_database, vector};

/// A grey `w x h` PNG whose pixels are all `level`, base64.
fn flat_png(w: u32, h: u32, level: u8) -> String {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().unwrap();
        let mut stream = writer.stream_writer().unwrap();
        let row = vec![level; w as usize];
        for _ in 0..h {
            std::io::Write::write_all(&mut stream, &row).unwrap();
        }
        stream.finish().unwrap();
    }
    base64::engine::general_purpose::STANDARD.encode(out)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn small_writes_take_turns_with_a_big_registration() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.workers = Some(1);
        c.max_space_values = 1 << 26;
        c.max_object_values = 1 << 25;
    })
    .await;
    let small = json!({"kind": "vector", "bases": [vector(&[0.0, 1.0]), vector(&[1.0, 0.0])]});
    let write = || async {
        let t = Instant::now();
        let r = app.post_json("/v1/spaces", &small).await;
        (r.status().as_u16(), t.elapsed())
    };
    // The baseline: small writes alone.
    let mut alone = vec![];
    for _ in 0..10 {
        let (s, took) = write().await;
        assert_eq!(s, 201);
        alone.push(took);
    }
    alone.sort();
    let baseline = alone[alone.len() / 2];
    // Three 4096 x 4096 bases: 400 MB of values to write.
    let big = json!({"kind": "image", "bases": [
        {"png": flat_png(4096, 4096, 0)}, {"png": flat_png(4096, 4096, 128)}, {"png": flat_png(4096, 4096, 255)}]});
    let big_start = Instant::now();
    let registering = {
        let (client, url) = (app.client.clone(), app.url.clone());
        tokio::spawn(async move {
            let r = client
                .post(format!("{url}/v1/spaces"))
                .json(&big)
                .timeout(Duration::from_secs(300))
                .send()
                .await
                .unwrap();
            let status = r.status().as_u16();
            let body: serde_json::Value = r.json().await.unwrap();
            (
                status,
                Instant::now(),
                body["id"].as_str().unwrap_or_default().to_string(),
            )
        })
    };
    let mut during = vec![];
    while !registering.is_finished() {
        let started = Instant::now();
        let (s, took) = write().await;
        during.push((started, s, took));
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let (big_status, big_end, id) = registering.await.unwrap();
    assert_eq!(big_status, 201);
    let big_took = big_end - big_start;
    let worst = during.iter().map(|(_, _, t)| *t).max().unwrap_or_default();
    let failed = during.iter().filter(|(_, s, _)| *s != 201).count();
    eprintln!(
        "{} small writes during a {big_took:?} registration of 400 MB: worst {worst:?}, baseline {baseline:?}, {failed} failed",
        during.len()
    );
    assert_eq!(
        failed, 0,
        "a small write failed beside the big registration"
    );
    // Waiting behind the whole write takes most of the registration;
    // taking turns, a few parts' writes and their flushes.
    assert!(
        worst < big_took / 4,
        "a small write waited {worst:?} beside a {big_took:?} registration (alone {baseline:?})"
    );
    // The space reads back whole: its three bases, in order.
    app.server.as_ref().unwrap().state.spaces.forget(&id);
    let (s, _, png) = app
        .post_raw(
            &format!("/v1/spaces/{id}/synthesize/png"),
            &json!({"weights": [0.0, 0.0, 1.0]}),
        )
        .await;
    assert_eq!(s, 200);
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    let mut pixels = vec![0u8; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut pixels).unwrap();
    assert!(
        pixels.iter().all(|&p| p == 255),
        "the third base reads back as written"
    );
}
