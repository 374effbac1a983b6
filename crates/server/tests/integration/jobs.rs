//! Iterative analyses as jobs over HTTP: cyclic/annealing results, progress,
//! the event stream, cancel of a running job, budgets.

use std::time::{Duration, Instant};

use crate::common::{floats, spawn_app, TestApp};
use serde_json::{json, Value};

/// An arap space of a `n x n` grid strip and three deformations of it.
async fn arap_space(app: &TestApp, n: usize) -> (String, Vec<Vec<[f64; 2]>>) {
    let d = (n - 1) as f64;
    let (bases, faces) = crate::common::bent_strip(n, (2.0, d), d, 0.4, 0.3);
    let space = app
        .create_space(json!({"kind": "mesh", "morph": "arap", "bases": bases.iter().map(|b| json!({"vertices": b, "faces": faces})).collect::<Vec<_>>()}))
        .await;
    (space["id"].as_str().unwrap().to_string(), bases)
}

async fn synthesize(app: &TestApp, id: &str, w: &[f64]) -> Value {
    let (s, v) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{id}/synthesize"),
            &json!({"weights": w}),
        )
        .await;
    assert_eq!(s, 200, "{v}");
    v["object"].clone()
}

fn flat(object: &Value) -> Vec<f64> {
    object["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect()
}

#[tokio::test]
async fn auto_analysis_of_an_arap_space_is_gauss_newton() {
    let app = spawn_app(1).await;
    let (id, _) = arap_space(&app, 6).await;
    let target = synthesize(&app, &id, &[0.2, 0.5, 0.3]).await;
    let job = app.submit(&id, json!({"object": target})).await;
    assert_eq!(job["method"], "gauss_newton");
    let done = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let r = &done["result"];
    let size = flat(&target).iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(r["distance"].as_f64().unwrap() <= 1e-10 * size, "{r}");
    let w = floats(&r["weights"]);
    assert!(
        w.iter()
            .zip([0.2, 0.5, 0.3])
            .all(|(a, b)| (a - b).abs() < 1e-6),
        "{w:?}"
    );
    assert_eq!(r["phases"][0]["name"], "linear_start");
    assert_eq!(r["phases"][1]["name"], "refine");
    assert_eq!(r["phases"].as_array().unwrap().len(), 2, "{r}");
    assert_eq!(r["budget_exhausted"], false);
    assert!(r["method_distance"].as_f64().unwrap() >= r["distance"].as_f64().unwrap());
    assert_eq!(done["progress"]["phase"], "refine");
    // Options are checked per method.
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{id}/analyses"),
            &json!({"object": target, "method": "cyclic", "options": {"cooling": 0.9}}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("options.cooling")),
        "{p}"
    );
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{id}/analyses"),
            &json!({"object": target, "method": "annealing", "options": {"cooling": 2}}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("options.cooling")),
        "{p}"
    );
}

#[tokio::test]
async fn gauss_newton_jobs_recover_the_weights_with_fewer_morphs_than_cyclic() {
    let app = spawn_app(1).await;
    let (id, _) = arap_space(&app, 6).await;
    let target = synthesize(&app, &id, &[0.2, 0.5, 0.3]).await;
    let size = flat(&target).iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut morphs = vec![];
    for method in ["gauss_newton", "cyclic"] {
        let job = app
            .submit(&id, json!({"object": target, "method": method}))
            .await;
        let done = app.wait_job(job["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        let r = &done["result"];
        assert_eq!(r["method"], method);
        assert!(r["distance"].as_f64().unwrap() <= 1e-10 * size, "{r}");
        let w = floats(&r["weights"]);
        assert!(
            w.iter()
                .zip([0.2, 0.5, 0.3])
                .all(|(a, b)| (a - b).abs() < 1e-6),
            "{w:?}"
        );
        morphs.push(r["evaluations"]["morph"].as_u64().unwrap());
        if method == "gauss_newton" {
            assert_eq!(r["phases"][0]["name"], "linear_start", "{r}");
            assert_eq!(r["phases"][1]["name"], "refine", "{r}");
        }
    }
    assert!(morphs[0] * 2 < morphs[1], "{morphs:?}");
    // Its options are its own, and it is iterative: no synchronous answer.
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{id}/analyses"),
            &json!({"object": target, "method": "gauss_newton", "options": {"max_cycles": 3}}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("options.max_cycles")),
        "{p}"
    );
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{id}/analyses"),
            &json!({"object": target, "method": "gauss_newton", "options": {"restarts": 65}}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("options.restarts")),
        "{p}"
    );
    // Off the space, restarts: 0 keeps to the first refinement.
    let mut off = target.clone();
    off["vertices"][0][0] = json!(off["vertices"][0][0].as_f64().unwrap() + 0.3);
    let job = app
        .submit(
            &id,
            json!({"object": off, "method": "gauss_newton", "options": {"restarts": 0}}),
        )
        .await;
    let done = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let names: Vec<_> = done["result"]["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(names, ["linear_start", "refine"], "{done}");
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyze",
            &format!("/v1/spaces/{id}/analyze"),
            &json!({"object": target, "method": "gauss_newton"}),
        )
        .await;
    assert_eq!((s.as_u16(), &p["code"]), (422, &json!("use_jobs")), "{p}");
}

/// Reads server-sent events until the stream closes: (event, data) pairs.
async fn read_events(app: &TestApp, job: &str) -> Vec<(String, Value)> {
    let mut r = app
        .client
        .get(format!("{}/v1/jobs/{job}/events", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert!(r.headers()["content-type"]
        .to_str()
        .unwrap()
        .starts_with("text/event-stream"));
    let mut text = String::new();
    while let Some(chunk) = tokio::time::timeout(Duration::from_secs(30), r.chunk())
        .await
        .expect("events stall")
        .unwrap()
    {
        text.push_str(std::str::from_utf8(&chunk).unwrap());
    }
    text.split("\n\n")
        .filter_map(|block| {
            let mut event = None;
            let mut data = None;
            for line in block.lines() {
                if let Some(e) = line
                    .strip_prefix("event: ")
                    .or_else(|| line.strip_prefix("event:"))
                {
                    event = Some(e.trim().to_string());
                }
                if let Some(d) = line
                    .strip_prefix("data: ")
                    .or_else(|| line.strip_prefix("data:"))
                {
                    data = Some(serde_json::from_str(d.trim()).unwrap());
                }
            }
            Some((event?, data?))
        })
        .collect()
}

#[tokio::test]
async fn progress_moves_the_event_stream_ends_and_time_budgets_stop_a_job() {
    let app = spawn_app(1).await;
    let (id, _) = arap_space(&app, 24).await;
    let target = synthesize(&app, &id, &[0.3, 0.3, 0.4]).await;
    // Annealing with a slow schedule and a 2 s budget.
    let job = app
        .submit(&id, json!({"object": target, "method": "annealing", "options": {"cooling": 0.99999, "max_seconds": 2.0, "seed": 3}}))
        .await;
    let jid = job["id"].as_str().unwrap().to_string();
    let events = {
        let app_ref = &app;
        let poll = async {
            // Progress read twice, a second apart, has moved on.
            let mut seen = vec![];
            for _ in 0..40 {
                let (_, j) = app_ref
                    .get("/v1/jobs/{id}", &format!("/v1/jobs/{jid}"))
                    .await;
                if j["status"] == "processing" && j["progress"].is_object() {
                    seen.push(j["progress"]["evaluations"]["morph"].as_u64().unwrap());
                    if seen.len() == 2 {
                        break;
                    }
                    tokio::time::sleep(Duration::from_millis(700)).await;
                } else {
                    tokio::time::sleep(Duration::from_millis(50)).await;
                }
            }
            seen
        };
        let (events, seen) = tokio::join!(read_events(&app, &jid), poll);
        assert_eq!(seen.len(), 2, "progress was seen twice while processing");
        assert!(seen[1] > seen[0], "progress moved: {seen:?}");
        events
    };
    let (last_name, last) = events.last().unwrap();
    assert_eq!(last_name, "end");
    assert_eq!(last["status"], "succeeded", "{last}");
    let progress: Vec<&Value> = events
        .iter()
        .filter(|(e, _)| e == "progress")
        .map(|(_, d)| d)
        .collect();
    assert!(progress.len() >= 2, "{} progress events", progress.len());
    let r = &last["result"];
    assert_eq!(r["stopped"], "max_seconds");
    assert_eq!(r["budget_exhausted"], true);
    assert!(progress
        .iter()
        .any(|p| p["progress"]["temperature"].is_number()));
    let (_, j) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{jid}")).await;
    assert_eq!(&j, last);
    // A finished job's stream sends the end at once.
    let again = read_events(&app, &jid).await;
    assert_eq!(again.len(), 1);
    assert_eq!(again[0].0, "end");
}

#[tokio::test]
async fn cancel_stops_a_running_job_within_a_second_and_keeps_its_best() {
    let app = spawn_app(1).await;
    let (id, _) = arap_space(&app, 24).await;
    let target = synthesize(&app, &id, &[0.3, 0.3, 0.4]).await;
    let job = app
        .submit(&id, json!({"object": target, "method": "annealing", "options": {"cooling": 0.99999, "refine": false}}))
        .await;
    let jid = job["id"].as_str().unwrap().to_string();
    let start = Instant::now();
    loop {
        let (_, j) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{jid}")).await;
        if j["status"] == "processing" && j["progress"]["best_weights"].is_array() {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "job never showed progress"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let (s, c) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{jid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(s, 202);
    assert_eq!(c["status"], "canceled");
    let canceled_at = Instant::now();
    // The single worker is free again within a second: a quick job runs.
    let quick = app
        .submit(
            &id,
            json!({"object": target, "method": "cyclic", "options": {"max_evaluations": 10}}),
        )
        .await;
    let done = app.wait_job(quick["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded");
    assert!(
        canceled_at.elapsed() < Duration::from_secs(2),
        "{:?}",
        canceled_at.elapsed()
    );
    assert_eq!(done["result"]["stopped"], "max_evaluations");
    assert_eq!(done["result"]["budget_exhausted"], true);
    let (_, j) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{jid}")).await;
    assert_eq!(j["status"], "canceled");
    assert!(j["result"].is_null());
    assert_eq!(floats(&j["progress"]["best_weights"]).len(), 3);
    assert!(j["progress"]["best_distance"].as_f64().unwrap() > 0.0);
    app.assert_queue_counted().await;
}

/// `/analyze` answers at once what a job would hold, and writes no row:
/// least squares recovers known weights (extrapolated too), and the seed's
/// projection gives the same on the l2 space (the seed's equivalence for
/// linear spaces); off the space, `auto` (least squares on l2, projection on
/// l1) equals, bit for bit, the job's result for the same object. Iterative
/// methods, asked or resolved from `auto` on a non-linear space, are a 422
/// `use_jobs` naming `method`; a bad object is a 422 naming its field.
#[tokio::test]
async fn analyze_answers_at_once_for_bounded_methods_and_sends_the_rest_to_jobs() {
    let app = spawn_app(1).await;
    let analyze = |id: String, body: Value| {
        let app = &app;
        async move {
            app.post(
                "/v1/spaces/{id}/analyze",
                &format!("/v1/spaces/{id}/analyze"),
                &body,
            )
            .await
        }
    };
    let bases = crate::common::random_bases(7, 4, 12);
    let w = [0.1, 0.4, -0.2, 0.7];
    let on: Vec<f64> = (0..12)
        .map(|i| (0..4).map(|k| w[k] * bases[k][i]).sum())
        .collect();
    let off: Vec<f64> = on
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.01 * (i as f64).sin())
        .collect();
    let space = |distance: &str| {
        json!({"kind": "vector", "morph": "linear", "distance": distance,
            "bases": bases.iter().map(|b| json!({"values": b})).collect::<Vec<_>>()})
    };
    let l2 = app.create_space(space("l2")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    // The projection's line minimisations treat the morph and the distance
    // as black boxes: exact to their tolerance, not to rounding.
    for (method, tol) in [("least_squares", 1e-9), ("projection", 1e-6)] {
        let (s, r) = analyze(
            l2.clone(),
            json!({"object": {"values": on}, "method": method}),
        )
        .await;
        assert_eq!((s.as_u16(), &r["method"]), (200, &json!(method)), "{r}");
        let got = floats(&r["weights"]);
        for (g, want) in got.iter().zip(w) {
            assert!((g - want).abs() < tol, "{method}: {got:?} against {w:?}");
        }
        assert!(r["distance"].as_f64().unwrap() < tol, "{r}");
    }
    let l1 = app.create_space(space("l1")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    for id in [&l2, &l1] {
        let (s, p) = analyze(
            id.clone(),
            json!({"object": {"values": on}, "method": "annealing"}),
        )
        .await;
        assert_eq!(
            (s.as_u16(), &p["code"], &p["field"]),
            (422, &json!("use_jobs"), &json!("method")),
            "{p}"
        );
        let (s, p) = analyze(id.clone(), json!({"object": {"values": [1.0, 2.0]}})).await;
        assert_eq!(
            (s.as_u16(), &p["field"]),
            (422, &json!("object.values")),
            "{p}"
        );
    }
    let (_, jobs) = app.get("/v1/jobs", "/v1/jobs").await;
    assert_eq!(jobs["total"], 0, "no job and no row");
    for (id, method) in [(&l2, "least_squares"), (&l1, "projection")] {
        let (s, now) = analyze(id.clone(), json!({"object": {"values": off}})).await;
        assert_eq!((s.as_u16(), &now["method"]), (200, &json!(method)), "{now}");
        let job = app.submit(id, json!({"object": {"values": off}})).await;
        let done = app.wait_job(job["id"].as_str().unwrap()).await;
        assert_eq!(done["result"], now);
        assert!(now["distance"].as_f64().unwrap() > 1e-4);
    }
    // `auto` on a non-linear space resolves to an iterative method.
    let (mesh, bases) = arap_space(&app, 4).await;
    let faces = crate::common::bent_strip(4, (2.0, 3.0), 3.0, 0.4, 0.3).1;
    let (s, p) = analyze(
        mesh,
        json!({"object": {"vertices": bases[1], "faces": faces}}),
    )
    .await;
    assert_eq!((s.as_u16(), &p["code"]), (422, &json!("use_jobs")), "{p}");
}

/// Least squares over a space of 16-bit levels reads a target of levels as
/// levels: made at submission when the target is handed over, made by the
/// worker when it reads it back after a restart, and made by `/analyze`
/// too. Every path gives the same analysis bit for bit, and it is the
/// analysis of the values (to rounding, against the core's f64 pass).
#[tokio::test]
async fn a_target_of_levels_gets_one_analysis_whichever_way_it_comes() {
    use morphspace_core::analysis::Options;
    use morphspace_core::{Control, Method, Object, Space};
    let (dir, db) = crate::common::temp_database();
    let app = crate::common::spawn_with(dir, db, |c| c.workers = Some(0)).await;
    let d = 5000;
    let level = |k: usize| (k % 65536) as f64 / 65535.0;
    let bases: Vec<Vec<f64>> = (0..4)
        .map(|b| (0..d).map(|i| level(i * (2 * b + 3) + 17 * b)).collect())
        .collect();
    let space = app.create_space(crate::common::vector_space(&bases)).await;
    let sid = space["id"].as_str().unwrap().to_string();
    let target: Vec<f64> = (0..d).map(|i| level(i * 7919 + 5)).collect();
    let body = json!({"object": {"values": target}, "method": "least_squares"});
    // Enqueued while no worker runs: read back from the database after
    // the restart.
    let stored = app.submit(&sid, body.clone()).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let (s, now) = app
        .post(
            "/v1/spaces/{id}/analyze",
            &format!("/v1/spaces/{sid}/analyze"),
            &body,
        )
        .await;
    assert_eq!(s.as_u16(), 200, "{now}");
    let (dir, db) = app.stop().await;
    let app = crate::common::spawn_on(dir, db, 1, None).await;
    let done = app.wait_job(&stored).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(done["result"], now, "read back, as /analyze reads it");
    // Handed over in memory, with the levels made at submission.
    let job = app.submit(&sid, body.clone()).await;
    let handed = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(handed["result"], now, "handed over, as /analyze reads it");
    let metrics = app.metrics_text();
    assert!(metrics.contains("morphspace_job_targets_total{source=\"handoff\"} 1\n"));
    // The analysis of the values: the core's f64 pass agrees to rounding.
    let core = Space::new(
        bases
            .iter()
            .map(|b| Object::vector(b.clone()).unwrap())
            .collect(),
        std::sync::Arc::new(morphspace_core::morph::Linear),
        std::sync::Arc::new(morphspace_core::distance::L2),
    )
    .unwrap();
    let want = core
        .analyze(
            &target,
            Method::LeastSquares,
            &Options::default(),
            &Control::none(),
        )
        .unwrap();
    let got: Vec<f64> = serde_json::from_value(now["coordinates"].clone()).unwrap();
    assert_eq!(got.len(), want.coordinates.len());
    for (x, y) in got.iter().zip(&want.coordinates) {
        assert!((x - y).abs() <= 1e-9, "{x} against {y}");
    }
}
