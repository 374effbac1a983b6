//! Spaces: registration of every kind and format, synthesis and analysis
//! end to end, lists, bounds, and bad input named by field.

//! The service over real HTTP: every endpoint, errors, restart, concurrency.

use crate::common::*;
use base64::Engine;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reqwest::StatusCode;
use serde_json::{json, Value};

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
    let png =
        |rgb: [u8; 3]| base64::engine::general_purpose::STANDARD.encode(rgb_png(4, 3, |_, _| rgb));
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
    let (w, h, color, samples) = png_pixels(&r.bytes().await.unwrap());
    assert_eq!((w, h, color), (4, 3, png::ColorType::Rgb));
    let (x, y, width) = (2usize, 1usize, 4usize);
    let at = 3 * (y * width + x);
    assert_eq!(samples[at..at + 3], [128, 51, 0]);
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
    let (dir, db) = crate::common::temp_database();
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

/// A batch of points answers one object per point, in order, each the same
/// as its own single synthesis (bit for bit, on a linear and on an `arap`
/// space); a bad point is a 422 naming `points[i]`; a batch is JSON only
/// and mixing it with a single point's fields is a 422.
#[tokio::test]
async fn a_batch_of_points_answers_each_object_in_order() {
    let app = spawn_app(0).await;
    let (strip, faces) = bent_strip(5, (1.0, 4.0), 4.0, 0.3, 0.2);
    let mesh = app
        .create_space(json!({"kind": "mesh", "morph": "arap",
            "bases": strip.iter().map(|b| json!({"vertices": b, "faces": faces})).collect::<Vec<_>>()}))
        .await;
    let vector = app
        .create_space(vector_space(&random_bases(3, strip.len(), 6)))
        .await;
    let n = strip.len();
    let points: Vec<Value> = (0..7)
        .map(|k| {
            let t = k as f64 / 3.0 - 0.5;
            if k % 2 == 0 {
                let mut w = vec![(1.0 - t) / (n - 1) as f64; n];
                w[0] = t;
                json!({"weights": w})
            } else {
                json!({"coordinates": vec![t / n as f64; n - 1]})
            }
        })
        .collect();
    for space in [&mesh, &vector] {
        let id = space["id"].as_str().unwrap();
        let path = format!("/v1/spaces/{id}/synthesize");
        let (s, batch) = app
            .post(
                "/v1/spaces/{id}/synthesize",
                &path,
                &json!({"points": points}),
            )
            .await;
        assert_eq!(s, StatusCode::OK, "{batch}");
        let objects = batch["objects"].as_array().unwrap();
        assert_eq!(objects.len(), points.len());
        for (p, o) in points.iter().zip(objects) {
            let (_, one) = app.post("/v1/spaces/{id}/synthesize", &path, p).await;
            assert_eq!(o, &one);
        }
        let mut bad = points.clone();
        bad[3] = json!({"weights": [0.5, 0.5]});
        let (s, p) = app
            .post("/v1/spaces/{id}/synthesize", &path, &json!({"points": bad}))
            .await;
        assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{p}");
        assert!(p["field"].as_str().unwrap().starts_with("points[3]"), "{p}");
        let (s, p) = app
            .post(
                "/v1/spaces/{id}/synthesize",
                &path,
                &json!({"points": points, "weights": points[0]["weights"]}),
            )
            .await;
        assert_eq!(
            (s, &p["field"]),
            (StatusCode::UNPROCESSABLE_ENTITY, &json!("points")),
            "{p}"
        );
        let (s, p) = app
            .post("/v1/spaces/{id}/synthesize", &path, &json!({"points": []}))
            .await;
        assert_eq!(
            (s, &p["field"]),
            (StatusCode::UNPROCESSABLE_ENTITY, &json!("points")),
            "{p}"
        );
    }
    let id = mesh["id"].as_str().unwrap();
    let path = format!("/v1/spaces/{id}/synthesize?format=obj");
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &path,
            &json!({"points": points}),
        )
        .await;
    assert_eq!(
        (s, &p["field"]),
        (StatusCode::UNPROCESSABLE_ENTITY, &json!("format")),
        "{p}"
    );
}
