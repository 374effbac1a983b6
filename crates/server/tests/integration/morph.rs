//! `POST /v1/morph`: one two-object morph, for every morph a space takes.

//! The service over real HTTP: every endpoint, errors, restart, concurrency.

use crate::common::*;
use reqwest::StatusCode;
use serde_json::json;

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
