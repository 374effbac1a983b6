//! A big target: kept apart from its job's row, handed over in memory to
//! this process's worker, and dropped after the job's end.

use serde_json::json;

/// A big target lives apart from its job row (every update of a row
/// rewrites it whole on SQLite), in 16-bit levels when its values are all
/// k / 65535 (as PNG images are) and as f64s otherwise. It survives a
/// restart there and is read back bit for bit by the worker; submitted to
/// the process that runs it, it is handed over in memory; and it goes after
/// its job ends.
#[tokio::test]
async fn a_big_target_is_kept_apart_from_its_job_row_handed_over_and_dropped_after_its_end() {
    let (dir, db) = crate::common::temp_database();
    let app = crate::common::spawn_with(dir, db, |c| c.workers = Some(0)).await;
    let d = 5000;
    let bases = crate::common::random_bases(21, 3, d);
    let space = app.create_space(crate::common::vector_space(&bases)).await;
    let sid = space["id"].as_str().unwrap().to_string();
    let noisy = crate::common::random_bases(22, 1, d).remove(0);
    let levels: Vec<f64> = (0..d)
        .map(|i| ((i * 7919) % 65536) as f64 / 65535.0)
        .collect();
    let small = crate::common::random_bases(23, 1, 3).remove(0);
    let mut jobs = vec![];
    for (target, encoding, bytes) in [(&noisy, "f64", 8 * d), (&levels, "u16/65535", 2 * d)] {
        let body = json!({"object": {"values": target}, "method": "least_squares"});
        let id = app.submit(&sid, body.clone()).await["id"]
            .as_str()
            .unwrap()
            .to_string();
        assert_eq!(
            app.sql(
                "SELECT encoding || ' ' || CAST(length(data) AS TEXT) FROM job_targets WHERE job_id = $1",
                &[&id]
            )
            .await,
            vec![format!("{encoding} {bytes}")]
        );
        assert_eq!(
            app.sql(
                "SELECT CAST(length(target) AS TEXT) FROM jobs WHERE id = $1",
                &[&id]
            )
            .await,
            vec!["0".to_string()],
            "the job row holds no copy"
        );
        let (_, now) = app
            .post(
                "/v1/spaces/{id}/analyze",
                &format!("/v1/spaces/{sid}/analyze"),
                &body,
            )
            .await;
        jobs.push((id, body, now));
    }
    let (dir, db) = app.stop().await;
    let app = crate::common::spawn_on(dir, db, 1, None).await;
    for (id, _, now) in &jobs {
        let done = app.wait_job(id).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        assert_eq!(
            &done["result"], now,
            "the worker read the target back bit for bit"
        );
    }
    let targets = || async {
        app.sql("SELECT CAST(COUNT(*) AS TEXT) FROM job_targets", &[])
            .await
            .remove(0)
    };
    let dropped = || async {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
        while targets().await != "0" {
            assert!(
                std::time::Instant::now() < deadline,
                "the target outlived its job"
            );
            tokio::time::sleep(std::time::Duration::from_millis(20)).await;
        }
    };
    dropped().await;
    // Submitted to the process that runs it: handed over in memory, the
    // same values (the same result), and dropped from the database after.
    let (_, body, now) = &jobs[1];
    let job = app.submit(&sid, body.clone()).await;
    let done = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(&done["result"], now, "the hand-off holds the same target");
    dropped().await;
    let metrics = app.metrics_text();
    for (source, n) in [("database", 2), ("handoff", 1)] {
        let line = format!("morphspace_job_targets_total{{source=\"{source}\"}} {n}\n");
        assert!(metrics.contains(&line), "{line} in\n{metrics}");
    }
    // Small targets stay in the row, as before.
    let small_space = app
        .create_space(crate::common::vector_space(&crate::common::random_bases(
            24, 2, 3,
        )))
        .await;
    let ssid = small_space["id"].as_str().unwrap();
    let job = app.submit(ssid, json!({"object": {"values": small}})).await;
    assert_eq!(
        app.wait_job(job["id"].as_str().unwrap()).await["status"],
        "succeeded"
    );
    assert_eq!(targets().await, "0");
}
