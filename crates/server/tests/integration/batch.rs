//! Batch analysis: `objects` on `/analyze` and `/analyses`, each entry the
//! result its object's own analysis gives or its problem in place, and a
//! batch job that resumes after a SIGKILL from its last written chunk.

use std::time::{Duration, Instant};

use reqwest::StatusCode;
use serde_json::{json, Value};

use crate::common::{
    floats, lstsq, random_bases, spawn_app, spawn_with, start_binary, temp_database,
};

fn vector_space(bases: &[Vec<f64>], distance: &str) -> Value {
    json!({"kind": "vector", "morph": "linear", "distance": distance,
        "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()})
}

#[tokio::test]
async fn a_batch_answers_each_object_as_its_own_analysis_and_fails_only_the_bad_ones() {
    let app = spawn_app(1).await;
    let bases = random_bases(11, 4, 12);
    let objects: Vec<Vec<f64>> = (0..5)
        .map(|k| random_bases(100 + k, 1, 12).remove(0))
        .collect();
    let bad = json!({"values": [1.0, 2.0]});
    let mut batch: Vec<Value> = objects.iter().map(|o| json!({"values": o})).collect();
    batch.insert(2, bad);
    for (distance, method) in [("l2", "least_squares"), ("l1", "projection")] {
        let id = app.create_space(vector_space(&bases, distance)).await["id"]
            .as_str()
            .unwrap()
            .to_string();
        let path = format!("/v1/spaces/{id}/analyze");
        let (s, now) = app
            .post("/v1/spaces/{id}/analyze", &path, &json!({"objects": batch}))
            .await;
        assert_eq!(s, StatusCode::OK, "{now}");
        let results = now["results"].as_array().unwrap();
        assert_eq!(results.len(), 6);
        // The refused object fails its own entry, naming itself.
        let p = &results[2];
        assert_eq!(
            (&p["code"], &p["status"]),
            (&json!("invalid_field"), &json!(422)),
            "{p}"
        );
        assert!(
            p["field"].as_str().unwrap().starts_with("objects[2]"),
            "{p}"
        );
        // Every other entry is what its own analysis answers, bit for bit.
        for (k, o) in objects.iter().enumerate() {
            let entry = &results[if k < 2 { k } else { k + 1 }];
            let (s, one) = app
                .post(
                    "/v1/spaces/{id}/analyze",
                    &path,
                    &json!({"object": {"values": o}}),
                )
                .await;
            assert_eq!(s, StatusCode::OK);
            assert_eq!(entry, &one, "{method} object {k}");
            assert_eq!(entry["method"], method);
            if method == "least_squares" {
                let (x, r) = lstsq(&bases, o);
                for (g, want) in floats(&entry["coordinates"]).iter().zip(&x) {
                    assert!((g - want).abs() < 1e-9, "{g} against {want}");
                }
                assert!((entry["distance"].as_f64().unwrap() - r).abs() < 1e-9);
            }
        }
        // The same batch as a job holds the same entries.
        let job = app.submit(&id, json!({"objects": batch})).await;
        assert_eq!(job["results"], json!([]), "{job}");
        let done = app.wait_job(job["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        assert_eq!(done["results"], now["results"]);
        assert_eq!(done["result"], Value::Null);
        assert_eq!(
            (&done["progress"]["done"], &done["progress"]["total"]),
            (&json!(6), &json!(6))
        );
        // And the job list shows it too.
        let (_, list) = app
            .get("/v1/jobs", &format!("/v1/jobs?space_id={id}"))
            .await;
        assert_eq!(list["results"][0]["results"], now["results"]);
    }
    // A job over one object keeps `results` null.
    let id = app.create_space(vector_space(&bases, "l2")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let one = app
        .submit(&id, json!({"object": {"values": objects[0]}}))
        .await;
    let one = app.wait_job(one["id"].as_str().unwrap()).await;
    assert_eq!(
        (&one["status"], &one["results"]),
        (&json!("succeeded"), &Value::Null)
    );
    // A batch is 1 to --max-batch objects, of one form.
    let path = format!("/v1/spaces/{id}/analyze");
    // An entry that is not a vector object at all is a malformed request.
    let mut malformed = batch.clone();
    malformed[1] = json!({"values": "many"});
    for (body, field) in [
        (json!({"objects": malformed}), "objects[1].values"),
        (json!({"objects": [batch[0], null]}), "objects[1]"),
        (json!({"objects": []}), "objects"),
        (json!({"objects": batch, "object": batch[0]}), "objects"),
        (json!({"method": "least_squares"}), "object"),
    ] {
        let (s, p) = app.post("/v1/spaces/{id}/analyze", &path, &body).await;
        assert_eq!(
            (s.as_u16(), &p["field"]),
            (422, &json!(field)),
            "{body}: {p}"
        );
    }
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyze",
            &path,
            &json!({"objects": batch, "method": "cyclic"}),
        )
        .await;
    assert_eq!((s.as_u16(), &p["code"]), (422, &json!("use_jobs")), "{p}");
    let (_, jobs) = app.get("/v1/jobs", "/v1/jobs").await;
    assert_eq!(jobs["total"], 3, "the synchronous batches wrote no row");
}

#[tokio::test]
async fn a_batch_is_bounded_by_max_batch_and_the_space_values() {
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| {
        c.max_batch = 3;
        c.max_space_values = 40;
    })
    .await;
    let bases = random_bases(3, 3, 12);
    let id = app.create_space(vector_space(&bases, "l2")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let object = json!({"values": bases[0]});
    for route in ["analyze", "analyses"] {
        let path = format!("/v1/spaces/{id}/{route}");
        let template = format!("/v1/spaces/{{id}}/{route}");
        let (s, p) = app
            .post(
                &template,
                &path,
                &json!({"objects": [object, object, object, object]}),
            )
            .await;
        assert_eq!((s.as_u16(), &p["field"]), (422, &json!("objects")), "{p}");
        assert!(p["detail"].as_str().unwrap().contains("--max-batch"), "{p}");
        // Three objects of 12 values are within both bounds.
        let (s, _) = app
            .post(
                &template,
                &path,
                &json!({"objects": [object, object, object]}),
            )
            .await;
        assert!(s.is_success(), "{route}");
    }
    let (dir, db) = temp_database();
    let app = spawn_with(dir, db, |c| c.max_space_values = 30).await;
    let bases = random_bases(3, 2, 12);
    let id = app.create_space(vector_space(&bases, "l2")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyze",
            &format!("/v1/spaces/{id}/analyze"),
            &json!({"objects": [object, object, object]}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), &p["code"], &p["field"]),
        (413, &json!("too_many_values"), &json!("objects")),
        "{p}"
    );
}

async fn job_of(client: &reqwest::Client, url: &str, id: &str) -> Value {
    client
        .get(format!("{url}/v1/jobs/{id}"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

/// A batch job killed mid-run loses at most its chunk in flight: the
/// restarted service computes only the entries not written, which the
/// second attempt's evaluation count proves, and keeps the written ones.
#[tokio::test]
async fn a_killed_batch_job_resumes_after_its_last_written_chunk() {
    let (_dir, db) = temp_database();
    let client = reqwest::Client::new();
    let flags = ["--workers", "1", "--lease-seconds", "1"];
    let (mut child, url) = start_binary(&db, &flags);
    let space: Value = client
        .post(format!("{url}/v1/spaces"))
        .json(&crate::reliability::mesh_space())
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let sid = space["id"].as_str().unwrap().to_string();
    let mut objects = vec![];
    for k in 0..40 {
        let t = k as f64 / 40.0;
        let target: Value = client
            .post(format!("{url}/v1/spaces/{sid}/synthesize"))
            .json(&json!({"weights": [0.2, 0.8 - 0.5 * t, 0.5 * t]}))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        objects.push(target["object"].clone());
    }
    // A mesh, but not of this space's connectivity: it fails its entry.
    objects[25] = json!({"vertices": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], "faces": [[0, 1, 2]]});
    let r = client
        .post(format!("{url}/v1/spaces/{sid}/analyses"))
        .json(&json!({"objects": objects, "method": "annealing",
            "options": {"max_seconds": 0.1, "refine": false}}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202);
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let deadline = Instant::now() + Duration::from_secs(60);
    let before = loop {
        let j = job_of(&client, &url, &id).await;
        let done = j["progress"]["done"].as_u64().unwrap_or(0);
        if done >= 8 {
            assert!(
                done < 40,
                "the batch ended before the kill: {}",
                j["progress"]
            );
            break j;
        }
        assert!(Instant::now() < deadline, "no chunk written: {j}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // What the killed process left: its last committed progress.
    let left =
        crate::common::database::sql(&db, "SELECT progress FROM jobs WHERE id = $1", &[&id]).await;
    let left: Value = serde_json::from_str(&left[0]).unwrap();
    let written = left["done"].as_u64().unwrap() as usize;
    assert!((8..40).contains(&written), "{left}");
    let (mut child, url) = start_binary(&db, &flags);
    let deadline = Instant::now() + Duration::from_secs(90);
    let done = loop {
        let j = job_of(&client, &url, &id).await;
        if let Some(d) = j["progress"]["done"].as_u64() {
            assert!(
                d as usize >= written,
                "progress went back: {}",
                j["progress"]
            );
        }
        if j["status"] == "succeeded" {
            break j;
        }
        assert!(
            j["status"] == "processing" || j["status"] == "enqueued",
            "{j}"
        );
        assert!(
            Instant::now() < deadline,
            "the batch did not finish: {}",
            j["progress"]
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(done["attempts"], 2, "{done}");
    let results = done["results"].as_array().unwrap();
    assert_eq!(results.len(), 40);
    assert_eq!(results[25]["code"], "invalid_field", "{}", results[25]);
    for (k, r) in results.iter().enumerate().filter(|(k, _)| *k != 25) {
        assert_eq!(
            r["weights"].as_array().map(Vec::len),
            Some(3),
            "entry {k}: {r}"
        );
    }
    // The entries written before the kill are kept as they were...
    let kept = before["results"].as_array().unwrap();
    assert_eq!(&results[..kept.len()], &kept[..]);
    // ...and the second attempt computed only the others: its evaluations
    // (the progress counts this attempt's) are theirs alone.
    let morphs = |rs: &[Value]| -> u64 {
        rs.iter()
            .map(|r| r["evaluations"]["morph"].as_u64().unwrap_or(0))
            .sum()
    };
    assert_eq!(
        done["progress"]["evaluations"]["morph"].as_u64().unwrap(),
        morphs(&results[written..]),
        "attempt 2 computed exactly the entries after the {written} written"
    );
    assert!(morphs(&results[..written]) > 0);
}

/// A batch job of `n` copies of one object of an arap mesh space, each
/// annealed for a tenth of a second: chunks of 8 entries, then of about a
/// second's worth (10). Its id.
async fn annealing_batch(app: &crate::common::TestApp, n: usize) -> String {
    let space = app.create_space(crate::reliability::mesh_space()).await;
    let sid = space["id"].as_str().unwrap().to_string();
    let (_, target) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{sid}/synthesize"),
            &json!({"weights": [0.2, 0.5, 0.3]}),
        )
        .await;
    let job = app
        .submit(
            &sid,
            json!({"objects": vec![target["object"].clone(); n], "method": "annealing",
                "options": {"max_seconds": 0.1, "refine": false}}),
        )
        .await;
    job["id"].as_str().unwrap().to_string()
}

/// Canceling a batch job stops it within its chunk and keeps the entries
/// written before, with the progress that counts them.
#[tokio::test]
async fn a_canceled_batch_keeps_the_entries_it_wrote() {
    let app = spawn_app(1).await;
    let id = annealing_batch(&app, 40).await;
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let (_, j) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{id}")).await;
        if j["progress"]["done"].as_u64().unwrap_or(0) >= 8 {
            break;
        }
        assert!(Instant::now() < deadline, "no chunk written: {j}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let (s, canceled) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{id}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!((s.as_u16(), &canceled["status"]), (202, &json!("canceled")));
    // The worker stops within the entry it computes (a tenth of a second).
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (_, j) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{id}")).await;
    let results = j["results"].as_array().unwrap();
    assert_eq!(j["status"], "canceled");
    assert!((8..40).contains(&results.len()), "{}", results.len());
    assert_eq!(
        j["progress"]["done"],
        json!(results.len()),
        "{}",
        j["progress"]
    );
    for r in results {
        assert_eq!(r["weights"].as_array().map(Vec::len), Some(3), "{r}");
    }
    // And nothing is written after the cancel.
    tokio::time::sleep(Duration::from_millis(1200)).await;
    let (_, later) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{id}")).await;
    assert_eq!(later["results"], j["results"]);
    app.assert_queue_counted().await;
}

/// A page of the job list holds at most `limit` jobs, and fewer where the
/// results of its batch jobs pass 8 MiB: a page of a thousand batch jobs
/// of 10 000 entries each would otherwise read gigabytes. A page cut short
/// still leads to the next, and the pages together list every job once.
#[tokio::test]
async fn a_page_of_batch_jobs_is_bounded_by_the_bytes_of_their_results() {
    const BOUND: usize = 8 << 20;
    let app = spawn_app(1).await;
    let id = app
        .create_space(vector_space(&random_bases(5, 8, 8), "l2"))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let objects = |count: usize, seed: u64| -> Vec<Value> {
        random_bases(seed, count, 8)
            .into_iter()
            .map(|o| json!({"values": o}))
            .collect()
    };
    let mut ids = vec![];
    for (k, count) in [100, 6000, 0, 100, 6000, 6000, 6000, 6000]
        .into_iter()
        .enumerate()
    {
        let body = if count == 0 {
            json!({"object": objects(1, 50)[0]})
        } else {
            json!({"objects": objects(count, 50 + k as u64)})
        };
        let job = app.submit(&id, body).await;
        ids.push(job["id"].as_str().unwrap().to_string());
    }
    // Each job's bytes of results, as the job itself serves them.
    let mut size = std::collections::HashMap::new();
    for job in &ids {
        let done = app.wait_job(job).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        let bytes = match &done["results"] {
            Value::Null => 0,
            r => r.to_string().len(),
        };
        size.insert(job.clone(), bytes);
    }
    let mut listed = vec![];
    let mut cut_short = 0;
    let mut path = format!("/v1/jobs?space_id={id}&limit=1000");
    loop {
        let (s, page) = app.get("/v1/jobs", &path).await;
        assert_eq!(s, StatusCode::OK, "{page}");
        let jobs: Vec<String> = page["results"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["id"].as_str().unwrap().to_string())
            .collect();
        assert!(!jobs.is_empty());
        let bytes: usize = jobs.iter().map(|j| size[j]).sum();
        // Each entry's text is the same in the job and the page; the
        // chunks' brackets and commas make the stored bytes a little more.
        let slack = 4096;
        assert!(
            jobs.len() == 1 || bytes <= BOUND + slack,
            "{bytes} bytes on a page"
        );
        assert_eq!(page["total"], ids.len());
        listed.extend(jobs.iter().cloned());
        match page["next"].as_str() {
            Some(next) => {
                if jobs.len() < 1000 {
                    cut_short += 1;
                    // Cut only where the next job would pass the bound.
                    let following = &ids[listed.len()];
                    assert!(
                        bytes + size[following] > BOUND - slack,
                        "cut at {bytes} bytes"
                    );
                }
                path = format!("/v1/jobs?space_id={id}&limit=1000&from={next}");
            }
            None => break,
        }
    }
    assert_eq!(listed, ids, "every job once, in order");
    assert!(cut_short >= 2, "the pages were cut {cut_short} times");
}

/// A batch job's event stream sends its progress without its results,
/// which come once, in the `end` event: resending every entry so far at
/// each step drew 50 MB per client for an 8 MB result.
#[tokio::test]
async fn progress_events_of_a_batch_carry_progress_and_the_end_carries_the_results() {
    let app = spawn_app(1).await;
    // Three chunks.
    let id = annealing_batch(&app, 24).await;
    let text = app
        .client
        .get(format!("{}/v1/jobs/{id}/events", app.url))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let mut events = vec![];
    for block in text.split("\n\n") {
        let kind = block.lines().find_map(|l| l.strip_prefix("event: "));
        let data = block.lines().find_map(|l| l.strip_prefix("data: "));
        if let (Some(k), Some(d)) = (kind, data) {
            events.push((k.to_string(), serde_json::from_str::<Value>(d).unwrap()));
        }
    }
    let (last, progress) = events.split_last().expect("events");
    assert_eq!(last.0, "end", "{text}");
    assert_eq!(last.1["results"].as_array().map(Vec::len), Some(24));
    let after_a_chunk = progress
        .iter()
        .filter(|(_, j)| j["progress"]["done"].as_u64().unwrap_or(0) >= 8)
        .count();
    assert!(after_a_chunk >= 1, "no progress after a chunk: {text}");
    for (kind, j) in progress {
        assert_eq!(kind, "progress");
        assert_eq!(j["results"], Value::Null, "{j}");
    }
}
