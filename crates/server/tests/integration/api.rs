//! The service over real HTTP: every endpoint, errors, restart, concurrency.

use crate::common::{floats, spawn_app, spawn_on, vector};
use base64::Engine;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reqwest::StatusCode;
use serde_json::{json, Value};

fn random_bases(seed: u64, n: usize, d: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| (0..d).map(|_| rng.gen_range(-1.0..1.0)).collect())
        .collect()
}

/// Independent least squares by SVD of [B1 - B0, ...]: coordinates, residual.
fn lstsq(bases: &[Vec<f64>], c: &[f64]) -> (Vec<f64>, f64) {
    let d = c.len();
    let a = DMatrix::from_fn(d, bases.len() - 1, |r, j| bases[j + 1][r] - bases[0][r]);
    let rhs = DVector::from_iterator(d, c.iter().zip(&bases[0]).map(|(x, y)| x - y));
    let x = a.clone().svd(true, true).solve(&rhs, 1e-12).unwrap();
    let r = (&a * &x - &rhs).norm();
    (x.iter().copied().collect(), r)
}

fn vector_space(bases: &[Vec<f64>]) -> Value {
    json!({ "name": "test", "kind": "vector", "bases": bases.iter().map(|b| vector(b)).collect::<Vec<_>>() })
}

#[tokio::test]
async fn health_and_readiness_answer_ok() {
    let app = spawn_app(0).await;
    let (s, h) = app.get("/healthz", "/healthz").await;
    assert_eq!((s, h), (StatusCode::OK, json!({"status": "ok"})));
    let (s, h) = app.get("/readyz", "/readyz").await;
    assert_eq!((s, h), (StatusCode::OK, json!({"status": "ok"})));
}

#[tokio::test]
async fn register_synthesize_and_analyse_a_vector_space() {
    let app = spawn_app(2).await;
    let bases = random_bases(1, 5, 40);
    let r = app.post_json("/v1/spaces", &vector_space(&bases)).await;
    assert_eq!(r.status(), 201);
    let location = r.headers()["location"].to_str().unwrap().to_string();
    let (_, space) = app.checked("post", "/v1/spaces", r).await;
    let id = space["id"].as_str().unwrap();
    assert_eq!(location, format!("/v1/spaces/{id}"));
    assert_eq!(space["base_count"], 5);
    assert_eq!(space["dimension"], 4);
    assert_eq!(space["object_size"], 40);
    assert_eq!(space["linear"], true);
    assert_eq!(space["quality"]["independent"], true);
    let (s, same) = app.get("/v1/spaces/{id}", &location).await;
    assert_eq!(s, 200);
    assert_eq!(same, space);
    let (_, b3) = app
        .get(
            "/v1/spaces/{id}/bases/{index}",
            &format!("{location}/bases/3"),
        )
        .await;
    assert_eq!(floats(&b3["values"]), bases[3]);

    // Synthesis by weights and by coordinates agree with the weighted sum.
    let w = [0.4, -0.3, 0.5, 0.1, 0.3];
    let want: Vec<f64> = (0..40)
        .map(|k| (0..5).map(|i| w[i] * bases[i][k]).sum())
        .collect();
    let (s, syn) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("{location}/synthesize"),
            &json!({"weights": w}),
        )
        .await;
    assert_eq!(s, 200, "{syn}");
    let got = floats(&syn["object"]["values"]);
    assert!(got.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-12));
    assert_eq!(floats(&syn["coordinates"]), w[1..].to_vec());
    let (_, syn2) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("{location}/synthesize"),
            &json!({"coordinates": &w[1..]}),
        )
        .await;
    let got2 = floats(&syn2["object"]["values"]);
    assert!(got2.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-12));

    // Analysis of a target off the space equals an independent solve.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let target: Vec<f64> = want.iter().map(|x| x + rng.gen_range(-0.2..0.2)).collect();
    let (x_ref, r_ref) = lstsq(&bases, &target);
    for method in ["auto", "least_squares", "projection"] {
        let r = app
            .client
            .post(format!("{location}/analyses").replace("/v1", &format!("{}/v1", app.url)))
            .json(&json!({"object": vector(&target), "method": method}))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202);
        let job_location = r.headers()["location"].to_str().unwrap().to_string();
        let (_, job) = app.checked("post", "/v1/spaces/{id}/analyses", r).await;
        assert_eq!(
            job_location,
            format!("/v1/jobs/{}", job["id"].as_str().unwrap())
        );
        assert_eq!(job["status"], "enqueued");
        let done = app.wait_job(job["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        let res = &done["result"];
        let want_method = if method == "projection" {
            "projection"
        } else {
            "least_squares"
        };
        assert_eq!(res["method"], want_method);
        assert_eq!(done["method"], want_method);
        let tol = if method == "projection" { 1e-6 } else { 1e-9 };
        let x = floats(&res["coordinates"]);
        assert!(
            x.iter()
                .zip(&x_ref)
                .all(|(a, b)| (a - b).abs() < tol * (1.0 + b.abs())),
            "{method}: {x:?} vs {x_ref:?}"
        );
        assert!((res["distance"].as_f64().unwrap() - r_ref).abs() < tol * (1.0 + r_ref));
        assert!((floats(&res["weights"]).iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(done["started_at"].is_string() && done["finished_at"].is_string());
        assert!(done["error"].is_null());
    }
}

#[tokio::test]
async fn images_meshes_and_polygons_in_their_formats() {
    let app = spawn_app(1).await;
    // Images: two RGB PNGs in, a PNG out.
    let png = |rgb: [u8; 3]| {
        let img = image::RgbImage::from_pixel(4, 3, image::Rgb(rgb));
        let mut buf = std::io::Cursor::new(Vec::new());
        img.write_to(&mut buf, image::ImageFormat::Png).unwrap();
        base64::engine::general_purpose::STANDARD.encode(buf.into_inner())
    };
    let space = app
        .create_space(json!({"kind": "image", "bases": [{"png": png([0, 0, 0])}, {"png": png([255, 102, 0])}]}))
        .await;
    assert_eq!(space["object_size"], 4 * 3 * 3);
    let id = space["id"].as_str().unwrap();
    let r = app
        .client
        .post(format!("{}/v1/spaces/{id}/synthesize?format=png", app.url))
        .json(&json!({"weights": [0.5, 0.5]}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "image/png");
    let img = image::load_from_memory(&r.bytes().await.unwrap())
        .unwrap()
        .to_rgb8();
    assert_eq!(img.dimensions(), (4, 3));
    assert_eq!(img.get_pixel(2, 1).0, [128, 51, 0]);
    let (_, syn) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{id}/synthesize"),
            &json!({"weights": [0.0, 1.0]}),
        )
        .await;
    assert!((syn["object"]["pixels"][1].as_f64().unwrap() - 0.4).abs() < 1e-12);

    // Meshes: OBJ in, OBJ out; 2-D JSON meshes also accepted.
    let obj = |z: f64| format!("v 0 0 0\nv 1 0 0\nv 0 1 {z}\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
    let space = app
        .create_space(json!({"kind": "mesh", "bases": [{"obj": obj(0.0)}, {"obj": obj(2.0)}]}))
        .await;
    let id = space["id"].as_str().unwrap();
    let r = app
        .client
        .post(format!("{}/v1/spaces/{id}/synthesize?format=obj", app.url))
        .json(&json!({"coordinates": [0.25]}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["content-type"], "model/obj");
    let text = r.text().await.unwrap();
    assert!(
        text.contains("v 0 1 0.5\n") && text.contains("f 2 4 3\n"),
        "{text}"
    );
    let (_, base) = app
        .get(
            "/v1/spaces/{id}/bases/{index}",
            &format!("/v1/spaces/{id}/bases/1"),
        )
        .await;
    assert_eq!(base["faces"], json!([[0, 1, 2], [1, 3, 2]]));
    let flat = json!({"kind": "mesh", "bases": [
        {"vertices": [[0, 0], [1, 0], [0, 1]], "faces": [[0, 1, 2]]},
        {"vertices": [[0, 0], [2, 0], [0, 1]], "faces": [[0, 1, 2]]}]});
    assert_eq!(app.create_space(flat).await["object_size"], 6);

    // Polygons: SVG out.
    let space = app
        .create_space(json!({"kind": "polygon", "bases": [
            {"points": [[0, 0], [1, 0], [0, 1]]}, {"points": [[0, 0], [2, 0], [0, 2]]}]}))
        .await;
    let id = space["id"].as_str().unwrap();
    let r = app
        .client
        .post(format!("{}/v1/spaces/{id}/synthesize?format=svg", app.url))
        .json(&json!({"weights": [0.5, 0.5]}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["content-type"], "image/svg+xml");
    assert!(r
        .text()
        .await
        .unwrap()
        .contains("points=\"0,0 1.5,0 0,1.5\""));
    // A format of another kind is a 422 naming `format`.
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{id}/synthesize?format=png"),
            &json!({"weights": [0.5, 0.5]}),
        )
        .await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("format"))
    );
}

#[tokio::test]
async fn the_morph_endpoint_extrapolates() {
    let app = spawn_app(0).await;
    for t in [-0.5, 0.0, 0.3, 1.0, 1.5] {
        let (s, v) = app
            .post("/v1/morph", "/v1/morph", &json!({"kind": "vector", "morph": "linear", "a": vector(&[1.0, 2.0]), "b": vector(&[3.0, -2.0]), "t": t}))
            .await;
        assert_eq!(s, 200);
        let got = floats(&v["object"]["values"]);
        assert!(
            (got[0] - (1.0 + 2.0 * t)).abs() < 1e-15 && (got[1] - (2.0 - 4.0 * t)).abs() < 1e-15
        );
    }
    let (s, p) = app
        .post(
            "/v1/morph",
            "/v1/morph",
            &json!({"kind": "vector", "a": vector(&[1.0, 2.0]), "b": vector(&[3.0]), "t": 0.5}),
        )
        .await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("b.values"))
    );
    let (s, p) = app
        .post("/v1/morph", "/v1/morph", &json!({"kind": "vector", "morph": "warp", "a": vector(&[1.0]), "b": vector(&[3.0]), "t": 0.5}))
        .await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("morph"))
    );
}

#[tokio::test]
async fn the_morph_endpoint_takes_every_morph_a_space_of_the_kind_takes() {
    // `arap` on two polygons: the endpoint readies the morph for A as a
    // space readies it for its first base (it triangulates A).
    let app = spawn_app(0).await;
    let a = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    let th: f64 = 0.8;
    let b: Vec<[f64; 2]> = a
        .iter()
        .map(|p| {
            [
                th.cos() * p[0] - th.sin() * p[1] + 3.0,
                th.sin() * p[0] + th.cos() * p[1],
            ]
        })
        .collect();
    let edges = |p: &[f64]| -> Vec<f64> {
        let n = p.len() / 2;
        (0..n)
            .map(|i| {
                let j = (i + 1) % n;
                (p[2 * j] - p[2 * i]).hypot(p[2 * j + 1] - p[2 * i + 1])
            })
            .collect()
    };
    let flat_a: Vec<f64> = a.iter().flatten().copied().collect();
    let flat_b: Vec<f64> = b.iter().flatten().copied().collect();
    for morph in ["arap", "intrinsic", "linear"] {
        for (t, expect) in [(0.0, Some(&flat_a)), (1.0, Some(&flat_b)), (0.5, None)] {
            let (s, v) = app
                .post(
                    "/v1/morph",
                    "/v1/morph",
                    &json!({"kind": "polygon", "morph": morph, "a": {"points": a}, "b": {"points": b}, "t": t}),
                )
                .await;
            assert_eq!(s, 200, "{morph} at {t}: {v}");
            let got: Vec<f64> = v["object"]["points"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(floats)
                .collect();
            match expect {
                Some(e) => {
                    let err = got
                        .iter()
                        .zip(e)
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max);
                    assert!(err < 1e-9, "{morph}: m(A, B, {t}) is off by {err}");
                }
                // A rigid motion morphs rigidly: the edges keep their lengths
                // (not so for the linear morph, which shrinks them).
                None if morph != "linear" => {
                    for (x, y) in edges(&got).iter().zip(edges(&flat_a)) {
                        assert!((x - y).abs() < 1e-6, "{morph}: edge {x} vs {y}");
                    }
                }
                None => assert!(edges(&got)[0] < edges(&flat_a)[0] - 1e-3),
            }
        }
    }
    // A kind the morph does not take names the morph.
    let (s, p) = app
        .post("/v1/morph", "/v1/morph", &json!({"kind": "vector", "morph": "arap", "a": vector(&[1.0]), "b": vector(&[3.0]), "t": 0.5}))
        .await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("morph"))
    );
    app.stop().await;
}

#[tokio::test]
async fn lists_page_with_a_cursor() {
    let app = spawn_app(0).await;
    let mut ids = vec![];
    for i in 0..5 {
        ids.push(app.create_space(vector_space(&random_bases(i, 2, 3))).await["id"].clone());
    }
    let mut seen = vec![];
    let mut from = String::new();
    loop {
        let query = if from.is_empty() {
            "/v1/spaces?limit=2".to_string()
        } else {
            format!("/v1/spaces?limit=2&from={from}")
        };
        let (s, page) = app.get("/v1/spaces", &query).await;
        assert_eq!(s, 200);
        assert_eq!(page["total"], 5);
        assert_eq!(page["limit"], 2);
        seen.extend(
            page["results"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s["id"].clone()),
        );
        match page["next"].as_str() {
            Some(n) => from = n.to_string(),
            None => break,
        }
    }
    assert_eq!(seen, ids);
    let (s, p) = app.get("/v1/spaces", "/v1/spaces?limit=0").await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("limit"))
    );
    let (s, p) = app.get("/v1/jobs", "/v1/jobs?status=done").await;
    assert_eq!(
        (s, p["field"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("status"))
    );
}

#[tokio::test]
async fn bad_input_gets_a_problem_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let db = format!("sqlite://{}", dir.path().join("t.db").display());
    let app = spawn_on(dir, db, 0, Some(4096)).await;
    let cases: Vec<(Value, u16, &str, Option<&str>)> = vec![
        (
            json!({"kind": "vector", "bases": [vector(&[1.0])]}),
            422,
            "invalid_field",
            Some("bases"),
        ),
        (
            json!({"kind": "shape", "bases": []}),
            422,
            "invalid_field",
            Some("kind"),
        ),
        (
            json!({"kind": "vector", "bases": [vector(&[1.0, 2.0]), vector(&[1.0])]}),
            422,
            "invalid_field",
            Some("bases[1].values"),
        ),
        (
            json!({"kind": "vector", "bases": [vector(&[1.0]), {"points": [[0, 0], [1, 0], [1, 1]]}]}),
            422,
            "invalid_field",
            Some("bases[1].points"),
        ),
        (
            json!({"kind": "vector", "bases": [vector(&[1.0]), {"values": [1, "x"]}]}),
            422,
            "invalid_field",
            Some("bases[1].values[1]"),
        ),
        (
            json!({"kind": "image", "bases": [{"width": 1, "height": 1, "channels": 2, "pixels": [0, 0]}, {"png": "!!"}]}),
            422,
            "invalid_field",
            Some("bases[0].channels"),
        ),
        (
            json!({"kind": "image", "bases": [{"png": "aGVsbG8="}, {"png": "aGVsbG8="}]}),
            422,
            "invalid_field",
            Some("bases[0].png"),
        ),
        (
            json!({"kind": "mesh", "bases": [
            {"vertices": [[0, 0], [1, 0], [0, 1]], "faces": [[0, 1, 5]]},
            {"vertices": [[0, 0], [1, 0], [0, 1]], "faces": [[0, 1, 2]]}]}),
            422,
            "invalid_field",
            Some("bases[0].faces[0]"),
        ),
        (
            json!({"kind": "mesh", "bases": [
            {"vertices": [[0, 0], [1, 0], [0, 1]], "faces": [[0, 1, 2]]},
            {"vertices": [[0, 0], [1, 0], [0, 1]], "faces": [[0, 2, 1]]}]}),
            422,
            "invalid_field",
            Some("bases[1].faces"),
        ),
        (
            json!({"kind": "vector", "distance": "cosine", "bases": [vector(&[1.0]), vector(&[2.0])]}),
            422,
            "invalid_field",
            Some("distance"),
        ),
        (
            json!({"kind": "vector", "bases": [vector(&[1.0]), vector(&[2.0])], "extra": 1}),
            422,
            "invalid_body",
            None,
        ),
        (
            json!({"kind": "vector", "bases": [vector(&[1e300]), vector(&[2.0])]}),
            422,
            "invalid_field",
            Some("bases[0].values[0]"),
        ),
    ];
    for (body, status, code, field) in cases {
        let (s, p) = app.post("/v1/spaces", "/v1/spaces", &body).await;
        assert_eq!(s.as_u16(), status, "{body} -> {p}");
        assert_eq!(p["code"], code, "{body} -> {p}");
        assert_eq!(p["field"].as_str(), field, "{body} -> {p}");
    }
    let raw = |body: &'static str, ctype: &'static str| {
        app.client
            .post(format!("{}/v1/spaces", app.url))
            .header("content-type", ctype)
            .body(body)
            .send()
    };
    let (s, p) = app
        .checked(
            "post",
            "/v1/spaces",
            raw("{\"kind\":", "application/json").await.unwrap(),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (400, Some("malformed_json"))
    );
    let (s, p) = app
        .checked("post", "/v1/spaces", raw("{}", "text/plain").await.unwrap())
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (415, Some("unsupported_media_type"))
    );
    let big = json!({"kind": "vector", "bases": [vector(&[0.5; 1000]), vector(&[0.25; 1000])]});
    let (s, p) = app.post("/v1/spaces", "/v1/spaces", &big).await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (413, Some("payload_too_large"))
    );

    // Against an existing space.
    let space = app.create_space(vector_space(&random_bases(3, 3, 4))).await;
    let id = space["id"].as_str().unwrap();
    let syn = format!("/v1/spaces/{id}/synthesize");
    for (body, field) in [
        (json!({"weights": [0.5, 0.5, 0.5]}), "weights"),
        (json!({"weights": [0.5, 0.5]}), "weights"),
        (json!({"coordinates": [0.5]}), "coordinates"),
        (json!({}), "weights"),
        (
            json!({"weights": [1, 0, 0], "coordinates": [0, 0]}),
            "weights",
        ),
    ] {
        let (s, p) = app.post("/v1/spaces/{id}/synthesize", &syn, &body).await;
        assert_eq!(
            (s.as_u16(), p["field"].as_str()),
            (422, Some(field)),
            "{body}: {p}"
        );
    }
    let an = format!("/v1/spaces/{id}/analyses");
    for (body, field) in [
        (json!({"object": vector(&[1.0])}), "object.values"),
        (
            json!({"object": vector(&[1.0; 4]), "method": "magic"}),
            "method",
        ),
        (
            json!({"object": vector(&[1.0; 4]), "options": {"tolerance": 1}}),
            "options.tolerance",
        ),
        (
            json!({"object": {"points": [[0, 0], [1, 1], [2, 0]]}}),
            "object.points",
        ),
    ] {
        let (s, p) = app.post("/v1/spaces/{id}/analyses", &an, &body).await;
        assert_eq!(
            (s.as_u16(), p["field"].as_str()),
            (422, Some(field)),
            "{body}: {p}"
        );
    }
    // least_squares does not apply to an l1 space.
    let l1 = app
        .create_space(json!({"kind": "vector", "distance": "l1", "bases": [vector(&[0.0, 0.0]), vector(&[1.0, 0.0])]}))
        .await;
    let l1 = l1["id"].as_str().unwrap();
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{l1}/analyses"),
            &json!({"object": vector(&[1.0, 1.0]), "method": "least_squares"}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (422, Some("method_not_applicable"))
    );
    // Unknown ids and routes.
    for (t, path) in [
        ("/v1/spaces/{id}", "/v1/spaces/nope".to_string()),
        ("/v1/jobs/{id}", "/v1/jobs/nope".to_string()),
        (
            "/v1/spaces/{id}/bases/{index}",
            format!("/v1/spaces/{id}/bases/3"),
        ),
        (
            "/v1/spaces/{id}/bases/{index}",
            format!("/v1/spaces/{id}/bases/x"),
        ),
    ] {
        let (s, p) = app.get(t, &path).await;
        assert_eq!(
            (s.as_u16(), p["code"].as_str()),
            (404, Some("not_found")),
            "{path}"
        );
    }
    let (s, _) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            "/v1/spaces/nope/synthesize",
            &json!({"weights": [1]}),
        )
        .await;
    assert_eq!(s, 404);
}

#[tokio::test]
async fn cancel_and_delete() {
    let app = spawn_app(0).await; // no workers: jobs stay enqueued
    let space = app.create_space(vector_space(&random_bases(4, 3, 5))).await;
    let id = space["id"].as_str().unwrap();
    let job = app.submit(id, json!({"object": vector(&[0.1; 5])})).await;
    let jid = job["id"].as_str().unwrap();
    let (s, c) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{jid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(s, 202);
    assert_eq!(c["status"], "canceled");
    assert_eq!(c["error"]["code"], "canceled");
    let (s, p) = app
        .post(
            "/v1/jobs/{id}/cancel",
            &format!("/v1/jobs/{jid}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (409, Some("job_finished"))
    );
    // Deleting a space cancels its pending jobs.
    let pending = app.submit(id, json!({"object": vector(&[0.2; 5])})).await;
    let r = app
        .client
        .delete(format!("{}/v1/spaces/{id}", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 204);
    let (s, _) = app
        .get("/v1/spaces/{id}", &format!("/v1/spaces/{id}"))
        .await;
    assert_eq!(s, 404);
    let (_, j) = app
        .get(
            "/v1/jobs/{id}",
            &format!("/v1/jobs/{}", pending["id"].as_str().unwrap()),
        )
        .await;
    assert_eq!(j["status"], "canceled");
    assert_eq!(j["error"]["code"], "space_deleted");
    let r = app
        .client
        .delete(format!("{}/v1/spaces/{id}", app.url))
        .send()
        .await
        .unwrap();
    let (s, _) = app.checked("delete", "/v1/spaces/{id}", r).await;
    assert_eq!(s, 404);
    let (_, list) = app
        .get(
            "/v1/jobs",
            &format!("/v1/jobs?status=canceled&space_id={id}"),
        )
        .await;
    assert_eq!(list["total"], 2);
}

#[tokio::test]
async fn jobs_survive_a_restart_and_precomputation_is_reused() {
    let app = spawn_app(0).await;
    let bases = random_bases(5, 4, 30);
    let l1 = app
        .create_space(json!({"kind": "vector", "distance": "l1", "bases": bases.iter().map(|b| vector(b)).collect::<Vec<_>>()}))
        .await;
    let l2 = app.create_space(vector_space(&bases)).await;
    let target: Vec<f64> = (0..30)
        .map(|k| 0.25 * (bases[0][k] + bases[1][k] + bases[2][k] + bases[3][k]))
        .collect();
    let mut jobs = vec![];
    for s in [&l1, &l2, &l2] {
        jobs.push(
            app.submit(
                s["id"].as_str().unwrap(),
                json!({"object": vector(&target)}),
            )
            .await,
        );
    }
    // The process dies with one job processing.
    let first = jobs[0]["id"].as_str().unwrap().to_string();
    sqlx::query("UPDATE jobs SET status = 'processing', attempts = 1 WHERE id = ?")
        .bind(&first)
        .execute(&app.db().await)
        .await
        .unwrap();
    let (dir, db) = app.stop().await;
    let app = spawn_on(dir, db, 2, None).await;
    // The l1 space's M came back from disk: no line searches at load.
    let stored = app
        .server
        .as_ref()
        .unwrap()
        .state
        .store
        .load_space(l1["id"].as_str().unwrap(), "")
        .await
        .unwrap()
        .unwrap();
    assert!(stored.precomputed.projection.is_some() && stored.precomputed.gram.is_none());
    for (i, j) in jobs.iter().enumerate() {
        let done = app.wait_job(j["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "succeeded", "{done}");
        let w = floats(&done["result"]["weights"]);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // Under l1 the axis projection is not a linear map (a weighted
        // median), so the seed's method is exact only for l2 (the l2 jobs).
        if i > 0 {
            assert!(w.iter().all(|x| (x - 0.25).abs() < 1e-9), "{w:?}");
        }
    }
    let (_, again) = app
        .get(
            "/v1/spaces/{id}",
            &format!("/v1/spaces/{}", l2["id"].as_str().unwrap()),
        )
        .await;
    assert_eq!(again, l2);
    let (_, done) = app.get("/v1/jobs/{id}", &format!("/v1/jobs/{first}")).await;
    assert_eq!(done["attempts"], 2);
}

#[tokio::test]
async fn concurrent_submissions_are_all_accounted_for() {
    let app = spawn_app(2).await;
    let bases = random_bases(6, 4, 16);
    let space = app.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    let mut tasks = vec![];
    for i in 0..200 {
        let client = app.client.clone();
        let url = format!("{}/v1/spaces/{id}/analyses", app.url);
        let target: Vec<f64> = (0..16).map(|k| bases[i % 4][k]).collect();
        tasks.push(tokio::spawn(async move {
            let r = client
                .post(url)
                .json(&json!({"object": {"values": target}}))
                .send()
                .await
                .unwrap();
            (r.status(), r.json::<Value>().await.unwrap())
        }));
    }
    let mut ids = vec![];
    for t in tasks {
        let (s, job) = t.await.unwrap();
        assert_eq!(s, 202, "{job}");
        ids.push(job["id"].as_str().unwrap().to_string());
    }
    for (i, jid) in ids.iter().enumerate() {
        let done = app.wait_job(jid).await;
        assert_eq!(done["status"], "succeeded");
        let w = floats(&done["result"]["weights"]);
        assert!((w[i % 4] - 1.0).abs() < 1e-9, "{w:?}");
    }
    let (_, list) = app
        .get(
            "/v1/jobs",
            &format!("/v1/jobs?space_id={id}&status=succeeded&limit=1000"),
        )
        .await;
    assert_eq!(list["total"], 200);
    assert_eq!(list["results"].as_array().unwrap().len(), 200);
}

#[tokio::test]
async fn registration_work_is_bounded() {
    let app = spawn_app(0).await;
    let bases: Vec<Value> = (0..1000)
        .map(|i| vector(&vec![i as f64 * 1e-3; 500]))
        .collect();
    let (s, p) = app
        .post(
            "/v1/spaces",
            "/v1/spaces",
            &json!({"kind": "vector", "distance": "l1", "bases": bases}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("bases")),
        "{p}"
    );
    assert!(p["detail"].as_str().unwrap().contains("morph evaluations"));
}

#[tokio::test]
async fn idempotency_keys_replay_refuse_reuse_and_report_in_progress() {
    let app = spawn_app(0).await;
    let body = vector_space(&random_bases(7, 3, 4));
    let send = |key: &'static str, body: Value| {
        app.client
            .post(format!("{}/v1/spaces", app.url))
            .header("Idempotency-Key", key)
            .json(&body)
            .send()
    };
    let first = send("k1", body.clone()).await.unwrap();
    assert_eq!(first.status(), 201);
    let loc = first.headers()["location"].clone();
    let first: Value = first.json().await.unwrap();
    let again = send("k1", body.clone()).await.unwrap();
    assert_eq!(again.status(), 201);
    assert_eq!(again.headers()["location"], loc);
    assert_eq!(again.headers()["idempotent-replayed"], "true");
    assert_eq!(again.json::<Value>().await.unwrap(), first);
    let (_, list) = app.get("/v1/spaces", "/v1/spaces").await;
    assert_eq!(list["total"], 1, "the retry created nothing");
    let other = send("k1", vector_space(&random_bases(8, 3, 4)))
        .await
        .unwrap();
    let (s, p) = app.checked("post", "/v1/spaces", other).await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (422, Some("idempotency_key_reused"))
    );
    sqlx::query("INSERT INTO idempotency (key, fingerprint, state, created_at, created_unix) VALUES (':k2', 'x', 'in_progress', 'now', CAST(strftime('%s', 'now') AS REAL))")
        .execute(&app.db().await)
        .await
        .unwrap();
    let busy = send("k2", body.clone()).await.unwrap();
    // A different fingerprint is a reuse; the same one while in progress is a 409.
    assert_eq!(busy.status(), 422);
    let fp_row: (String,) = sqlx::query_as("SELECT fingerprint FROM idempotency WHERE key = ':k1'")
        .fetch_one(&app.db().await)
        .await
        .unwrap();
    sqlx::query("UPDATE idempotency SET fingerprint = ?, state = 'in_progress' WHERE key = ':k2'")
        .bind(&fp_row.0)
        .execute(&app.db().await)
        .await
        .unwrap();
    let busy = send("k2", body).await.unwrap();
    assert_eq!(busy.headers()["retry-after"], "1");
    let (s, p) = app.checked("post", "/v1/spaces", busy).await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (409, Some("request_in_progress"))
    );
}

#[tokio::test]
async fn a_full_queue_answers_429_and_metrics_count_requests() {
    let dir = tempfile::tempdir().unwrap();
    let db = format!("sqlite://{}", dir.path().join("q.db").display());
    let mut config = morphspace_server::Config::for_database(db);
    config.workers = Some(0);
    config.max_queue = 2;
    let server = morphspace_server::start(config).await.unwrap();
    let client = reqwest::Client::new();
    let url = server.url();
    let space: Value = client
        .post(format!("{url}/v1/spaces"))
        .json(&vector_space(&random_bases(9, 2, 3)))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let submit = || {
        client
            .post(format!(
                "{url}/v1/spaces/{}/analyses",
                space["id"].as_str().unwrap()
            ))
            .json(&json!({"object": vector(&[0.1, 0.2, 0.3])}))
            .send()
    };
    assert_eq!(submit().await.unwrap().status(), 202);
    assert_eq!(submit().await.unwrap().status(), 202);
    let full = submit().await.unwrap();
    assert_eq!(full.status(), 429);
    assert_eq!(full.headers()["retry-after"], "5");
    assert_eq!(full.json::<Value>().await.unwrap()["code"], "queue_full");
    let m = client
        .get(format!("{url}/metrics"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(m.contains("morphspace_http_request_duration_seconds_count{route=\"/v1/spaces/{id}/analyses\",method=\"POST\",status=\"202\"} 2"), "{m}");
    assert!(m.contains("status=\"429\"} 1"));
    assert!(m.contains("morphspace_jobs{status=\"enqueued\"} 2"));
    server.shutdown().await;
}

#[tokio::test]
async fn api_keys_make_tenants_that_see_only_their_own() {
    let dir = tempfile::tempdir().unwrap();
    let db = format!("sqlite://{}", dir.path().join("t.db").display());
    let mut config = morphspace_server::Config::for_database(db);
    config.api_keys = Some("alpha-key, beta-key".into());
    config.workers = Some(1);
    let server = morphspace_server::start(config).await.unwrap();
    let url = server.url();
    let c = reqwest::Client::new();
    let as_ = |key: &'static str, rb: reqwest::RequestBuilder| {
        rb.header("Authorization", format!("Bearer {key}"))
    };
    // No key, a wrong key: 401 with WWW-Authenticate; /healthz stays open.
    let r = c.get(format!("{url}/v1/spaces")).send().await.unwrap();
    assert_eq!(r.status(), 401);
    assert_eq!(r.headers()["www-authenticate"], "Bearer");
    assert_eq!(r.json::<Value>().await.unwrap()["code"], "unauthorized");
    assert_eq!(
        as_("gamma", c.get(format!("{url}/v1/jobs")))
            .send()
            .await
            .unwrap()
            .status(),
        401
    );
    assert_eq!(
        c.get(format!("{url}/healthz"))
            .send()
            .await
            .unwrap()
            .status(),
        200
    );
    let body = vector_space(&random_bases(11, 3, 4));
    let a: Value = as_("alpha-key", c.post(format!("{url}/v1/spaces")).json(&body))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let b: Value = as_("beta-key", c.post(format!("{url}/v1/spaces")).json(&body))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let (aid, bid) = (a["id"].as_str().unwrap(), b["id"].as_str().unwrap());
    let job: Value = as_(
        "alpha-key",
        c.post(format!("{url}/v1/spaces/{aid}/analyses"))
            .json(&json!({"object": vector(&[0.1; 4])})),
    )
    .send()
    .await
    .unwrap()
    .json()
    .await
    .unwrap();
    let jid = job["id"].as_str().unwrap();
    // Each other's ids are 404, in every route.
    for path in [
        format!("/v1/spaces/{bid}"),
        format!("/v1/spaces/{bid}/bases/0"),
        format!("/v1/jobs/{jid}"),
    ] {
        let key = if path.contains(bid) {
            "alpha-key"
        } else {
            "beta-key"
        };
        let r = as_(key, c.get(format!("{url}{path}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 404, "{path}");
    }
    let r = as_(
        "beta-key",
        c.post(format!("{url}/v1/spaces/{aid}/synthesize"))
            .json(&json!({"weights": [1, 0, 0]})),
    )
    .send()
    .await
    .unwrap();
    assert_eq!(r.status(), 404);
    let r = as_("beta-key", c.post(format!("{url}/v1/jobs/{jid}/cancel")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);
    let r = as_("beta-key", c.delete(format!("{url}/v1/spaces/{aid}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);
    // Lists show only one's own.
    let la: Value = as_("alpha-key", c.get(format!("{url}/v1/spaces")))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let lb: Value = as_("beta-key", c.get(format!("{url}/v1/jobs")))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(la["total"], 1);
    assert_eq!(la["results"][0]["id"], a["id"]);
    assert_eq!(lb["total"], 0);
    let r = as_("alpha-key", c.get(format!("{url}/v1/spaces/{aid}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    server.shutdown().await;
}

#[tokio::test]
async fn a_thousand_concurrent_submissions_mixed_with_reads() {
    let app = spawn_app(2).await;
    let bases = random_bases(12, 3, 8);
    let space = app.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap().to_string();
    let mut tasks = vec![];
    for i in 0..1000 {
        let client = app.client.clone();
        let (url, id) = (app.url.clone(), id.clone());
        tasks.push(tokio::spawn(async move {
            let r = if i % 2 == 0 {
                client
                    .post(format!("{url}/v1/spaces/{id}/analyses"))
                    .json(&json!({"object": {"values": vec![0.1 * i as f64; 8]}}))
                    .send()
                    .await
            } else if i % 4 == 1 {
                client
                    .get(format!("{url}/v1/jobs?space_id={id}&limit=5"))
                    .send()
                    .await
            } else {
                client
                    .post(format!("{url}/v1/spaces/{id}/synthesize"))
                    .json(&json!({"weights": [0.2, 0.3, 0.5]}))
                    .send()
                    .await
            };
            let r = r.unwrap();
            let status = r.status();
            let body = r.text().await.unwrap();
            (i, status, body)
        }));
    }
    let mut submitted = vec![];
    for t in tasks {
        let (i, status, body) = t.await.unwrap();
        assert!(!status.is_server_error(), "{status}: {body}");
        assert!(!body.contains("database is locked"));
        if i % 2 == 0 {
            assert_eq!(status, 202, "{body}");
            submitted.push(
                serde_json::from_str::<Value>(&body).unwrap()["id"]
                    .as_str()
                    .unwrap()
                    .to_string(),
            );
        } else {
            assert_eq!(status, 200, "{body}");
        }
    }
    assert_eq!(submitted.len(), 500);
    for jid in &submitted {
        assert_eq!(app.wait_job(jid).await["status"], "succeeded");
    }
    let (_, list) = app
        .get(
            "/v1/jobs",
            &format!("/v1/jobs?space_id={id}&status=succeeded&limit=1"),
        )
        .await;
    assert_eq!(list["total"], 500, "every job accounted for");
}
