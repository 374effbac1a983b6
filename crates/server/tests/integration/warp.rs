//! Landmarked images over HTTP: the `warp` demo faces (their average, its
//! landmarks and PNG), the identities through `/v1/morph`, analysis through
//! the black-box morph, and 422s naming `bases[i].landmarks[j]`.

use morphspace_server::demo;
use serde_json::{json, Value};

use crate::common::{floats, png_file, png_pixels, spawn_app, TestApp};

fn landmarks(object: &Value) -> Vec<[f64; 2]> {
    object["landmarks"]
        .as_array()
        .unwrap_or_else(|| {
            panic!(
                "no landmarks: {}",
                &object.to_string()[..200.min(object.to_string().len())]
            )
        })
        .iter()
        .map(|p| {
            let p = floats(p);
            [p[0], p[1]]
        })
        .collect()
}

async fn rejected(app: &TestApp, body: Value) -> Value {
    let (s, p) = app.post("/v1/spaces", "/v1/spaces", &body).await;
    assert_eq!(s, 422, "{p}");
    assert_eq!(p["code"], "invalid_field", "{p}");
    p
}

#[tokio::test]
async fn the_average_face_has_the_mean_landmarks_and_analysis_finds_a_face() {
    let app = spawn_app(1).await;
    let body = demo::face_space();
    let space = app.create_space(body.clone()).await;
    assert_eq!(
        (space["morph"].as_str(), space["linear"].as_bool()),
        (Some("warp"), Some(false))
    );
    let id = space["id"].as_str().unwrap();
    let bases: Vec<Vec<[f64; 2]>> = body["bases"]
        .as_array()
        .unwrap()
        .iter()
        .map(landmarks)
        .collect();
    let path = format!("/v1/spaces/{id}/synthesize");
    let third = 1.0 / 3.0;
    let (s, v) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &path,
            &json!({"weights": [third, third, third]}),
        )
        .await;
    assert_eq!(s, 200, "{v}");
    let mean = landmarks(&v["object"]);
    for (j, p) in mean.iter().enumerate() {
        for k in 0..2 {
            let want = bases.iter().map(|b| b[j][k]).sum::<f64>() / 3.0;
            assert!((p[k] - want).abs() < 1e-9, "landmark {j}: {p:?}");
        }
    }
    // Its PNG is the pixels alone.
    let (s, ctype, png) = app
        .post_raw(
            &format!("/v1/spaces/{id}/synthesize/png"),
            &json!({"weights": [third, third, third]}),
        )
        .await;
    assert_eq!((s, ctype.as_str()), (200, "image/png"));
    let (w, h, _, _) = png_pixels(&png);
    assert_eq!((w, h), (64, 64));

    // Analysis through the black-box morph finds the weights of a face of
    // the space; the landmarks, linear in the weights, pin them down.
    let w = [0.25, 0.45, 0.3];
    let (s, v) = app
        .post("/v1/spaces/{id}/synthesize", &path, &json!({"weights": w}))
        .await;
    assert_eq!(s, 200);
    let job = app
        .submit(id, json!({"object": v["object"], "method": "gauss_newton"}))
        .await;
    let done = app.wait_job(job["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let found = floats(&done["result"]["weights"]);
    for (f, w) in found.iter().zip(w) {
        assert!((f - w).abs() < 1e-6, "found {found:?} for {w:?}");
    }
    assert!(
        done["result"]["distance"].as_f64().unwrap() < 1e-6,
        "{done}"
    );
}

#[tokio::test]
async fn the_warp_morph_keeps_its_ends_and_bad_landmarks_are_named() {
    let app = spawn_app(0).await;
    let faces = demo::face_space()["bases"].clone();
    let (a, b) = (faces[0].clone(), faces[1].clone());
    for (t, want) in [(0.0, &a), (1.0, &b)] {
        let (s, v) = app
            .post(
                "/v1/morph",
                "/v1/morph",
                &json!({"kind": "image", "morph": "warp", "a": a, "b": b, "t": t}),
            )
            .await;
        assert_eq!(s, 200, "{v}");
        assert_eq!(
            floats(&v["object"]["pixels"]),
            floats(&want["pixels"]),
            "t = {t}"
        );
        assert_eq!(landmarks(&v["object"]), landmarks(want));
    }
    // A PNG with landmarks beside it: the PNG's pixels and those landmarks.
    let bytes: Vec<u8> = floats(&a["pixels"])
        .iter()
        .map(|x| (x * 255.0).round() as u8)
        .collect();
    let png = png_file(64, 64, png::ColorType::Rgb, png::BitDepth::Eight, &bytes);
    use base64::Engine;
    let png = json!({"png": base64::engine::general_purpose::STANDARD.encode(&png), "landmarks": a["landmarks"]});
    let (s, v) = app
        .post(
            "/v1/morph",
            "/v1/morph",
            &json!({"kind": "image", "morph": "warp", "a": png, "b": b, "t": 0.0}),
        )
        .await;
    assert_eq!(s, 200, "{v}");
    let got: Vec<u8> = floats(&v["object"]["pixels"])
        .iter()
        .map(|x| (x * 255.0).round() as u8)
        .collect();
    assert_eq!((got, landmarks(&v["object"])), (bytes, landmarks(&a)));

    let with = |i: usize, marks: Value| {
        let mut bases = faces.clone();
        bases[i]["landmarks"] = marks;
        json!({"kind": "image", "morph": "warp", "bases": bases})
    };
    let mut marks = faces[1]["landmarks"].clone();
    // Outside the image.
    marks[3] = json!([64.5, 10.0]);
    let p = rejected(&app, with(1, marks)).await;
    assert_eq!(p["field"], "bases[1].landmarks[3]", "{p}");
    // One too few.
    let mut short = faces[2]["landmarks"].clone();
    short.as_array_mut().unwrap().pop();
    let p = rejected(&app, with(2, short)).await;
    assert_eq!(p["field"], "bases[2].landmarks", "{p}");
    // The mouth's middle (13) above its corners while it is below in the
    // first face: its triangle folds over.
    let mut folded = faces[1]["landmarks"].clone();
    folded[13] = json!([32.0, 30.0]);
    let p = rejected(&app, with(1, folded)).await;
    assert!(
        p["field"]
            .as_str()
            .unwrap()
            .starts_with("bases[1].landmarks["),
        "{p}"
    );
    // Two landmarks on one point, in the first image.
    let mut twice = faces[0]["landmarks"].clone();
    twice[9] = twice[8].clone();
    let p = rejected(&app, with(0, twice)).await;
    assert_eq!(p["field"], "bases[0].landmarks[9]", "{p}");
    // No landmarks at all.
    let mut bare = faces.clone();
    for b in bare.as_array_mut().unwrap() {
        b.as_object_mut().unwrap().remove("landmarks");
    }
    let p = rejected(
        &app,
        json!({"kind": "image", "morph": "warp", "bases": bare}),
    )
    .await;
    assert_eq!(p["field"], "bases[0].landmarks", "{p}");
    // The single morph names `a` and `b`.
    let mut b2 = b.clone();
    b2["landmarks"][13] = json!([32.0, 30.0]);
    let (s, p) = app
        .post(
            "/v1/morph",
            "/v1/morph",
            &json!({"kind": "image", "morph": "warp", "a": a, "b": b2, "t": 0.5}),
        )
        .await;
    assert_eq!(s, 422, "{p}");
    assert!(
        p["field"].as_str().unwrap().starts_with("b.landmarks["),
        "{p}"
    );
}
