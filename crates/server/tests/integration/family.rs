//! A space as a whole over HTTP: the morph's property checks, recomputed
//! from their evidence through `/v1/morph`, and the principal modes of the
//! bases against numpy's SVD.

use std::io::Write;
use std::process::{Command, Stdio};

use serde_json::{json, Value};

use crate::common::{floats, random_bases, spawn_app, tool_ready, vector_space, TestApp};

/// A polygon's or vector's values, flat.
fn flat(object: &Value) -> Vec<f64> {
    match (object.get("points"), object.get("values")) {
        (Some(p), _) => p.as_array().unwrap().iter().flat_map(floats).collect(),
        (_, Some(v)) => floats(v),
        _ => panic!("not a polygon or vector: {object}"),
    }
}

fn l2(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The object a piece of evidence names: a base, or the synthesis at weights.
async fn sampled(app: &TestApp, id: &str, drawn: &Value) -> Value {
    if let Some(i) = drawn.get("base") {
        let (s, b) = app
            .get(
                "/v1/spaces/{id}/bases/{index}",
                &format!("/v1/spaces/{id}/bases/{i}"),
            )
            .await;
        assert_eq!(s, 200);
        return b;
    }
    let (s, v) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{id}/synthesize"),
            &json!({ "weights": drawn["weights"] }),
        )
        .await;
    assert_eq!(s, 200, "{v}");
    v["object"].clone()
}

#[tokio::test]
async fn property_checks_hold_for_linear_and_are_recomputed_from_their_evidence() {
    let app = spawn_app(0).await;
    let linear = app.create_space(vector_space(&random_bases(5, 4, 6))).await;
    let id = linear["id"].as_str().unwrap();
    let path = format!("/v1/spaces/{id}/properties");
    let (s, p) = app.get("/v1/spaces/{id}/properties", &path).await;
    assert_eq!(s, 200, "{p}");
    assert_eq!(
        (p["neat"].clone(), p["samples"].clone()),
        (json!(true), json!(24))
    );
    for c in [
        "identity",
        "linearity",
        "distributivity",
        "compositionability",
    ] {
        assert_eq!(p[c]["holds"], true, "{c}: {p}");
        // Rounding, but for compositionability's line search.
        let bound = if c == "compositionability" {
            1e-7
        } else {
            1e-12
        };
        assert!(
            p[c]["largest_residual"].as_f64().unwrap() <= bound,
            "{c}: {p}"
        );
    }
    // Kept with the space: the same answer again.
    assert_eq!(app.get("/v1/spaces/{id}/properties", &path).await.1, p);

    // The intrinsic morph (edge lengths and turning angles, no reference of
    // its own) is not linear: the residual found is recomputed from the
    // evidence, each morph through /v1/morph.
    let bases = [
        json!({"points": [[0, 0], [1, 0], [1, 1], [0, 1]]}),
        json!({"points": [[0, 0], [2, 0], [1.5, 1.5], [0, 0.5]]}),
        json!({"points": [[0, 0], [1, 0.5], [0.5, 1.5], [-0.5, 1]]}),
    ];
    let space = app
        .create_space(json!({ "kind": "polygon", "morph": "intrinsic", "bases": bases }))
        .await;
    let id = space["id"].as_str().unwrap();
    let p = app.properties(id).await;
    assert_eq!(p["identity"]["holds"], true, "{p}");
    assert_eq!(
        (p["linearity"]["holds"].clone(), p["neat"].clone()),
        (json!(false), json!(false)),
        "{p}"
    );
    let scale = (0..3)
        .flat_map(|i| (i + 1..3).map(move |j| (i, j)))
        .map(|(i, j)| l2(&flat(&bases[i]), &flat(&bases[j])))
        .fold(0.0, f64::max);
    let at = &p["linearity"]["at"];
    let (a, b) = (
        sampled(&app, id, &at["a"]).await,
        sampled(&app, id, &at["b"]).await,
    );
    let q = &at["parameters"];
    let (x, y, z) = (
        q["x"].as_f64().unwrap(),
        q["y"].as_f64().unwrap(),
        q["z"].as_f64().unwrap(),
    );
    let (ax, ay) = (
        app.morph("polygon", "intrinsic", &a, &b, x).await,
        app.morph("polygon", "intrinsic", &a, &b, y).await,
    );
    let lhs = app.morph("polygon", "intrinsic", &ax, &ay, z).await;
    let rhs = app
        .morph("polygon", "intrinsic", &a, &b, x + z * (y - x))
        .await;
    let residual = l2(&flat(&lhs), &flat(&rhs)) / scale;
    let reported = p["linearity"]["largest_residual"].as_f64().unwrap();
    assert!(residual > 1e-6, "{residual}");
    assert!(
        (residual - reported).abs() <= 1e-9 * reported,
        "recomputed {residual}, reported {reported}"
    );
    app.stop().await;
}

/// numpy's SVD of the centred bases (rows), as variances s^2 / (n - 1) and
/// the right singular vectors.
fn numpy_pca(bases: &[Vec<f64>]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
    let script = "import json, sys, numpy as np\n\
        X = np.array(json.load(sys.stdin)); X = X - X.mean(axis=0)\n\
        _, s, vt = np.linalg.svd(X, full_matrices=False)\n\
        k = int((s > s[0] * max(X.shape) * np.finfo(float).eps).sum())\n\
        print(json.dumps({'variances': (s[:k] ** 2 / (len(X) - 1)).tolist(), 'directions': vt[:k].tolist()}))";
    let mut child = Command::new("python3")
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .ok()?;
    child
        .stdin
        .take()?
        .write_all(json!(bases).to_string().as_bytes())
        .ok()?;
    let out = child.wait_with_output().ok()?;
    if !out.status.success() {
        return None;
    }
    let v: Value = serde_json::from_slice(&out.stdout).ok()?;
    Some((
        floats(&v["variances"]),
        v["directions"].as_array()?.iter().map(floats).collect(),
    ))
}

#[tokio::test]
async fn principal_modes_are_numpys_svd_of_the_centred_bases() {
    let have = Command::new("python3")
        .args(["-c", "import numpy"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !tool_ready(
        have,
        "numpy (pip install -r clients/python/requirements.txt)",
    ) {
        return;
    }
    let app = spawn_app(0).await;
    // A vector space and an image space (2 x 3 grey) of random bases.
    let vectors = random_bases(11, 5, 7);
    let images = random_bases(12, 4, 6);
    let image_space = json!({ "kind": "image", "bases": images.iter().map(|p| json!({
        "width": 3, "height": 2, "channels": 1, "pixels": p })).collect::<Vec<_>>() });
    for (body, bases, values) in [
        (vector_space(&vectors), &vectors, "values"),
        (image_space, &images, "pixels"),
    ] {
        let space = app.create_space(body).await;
        let id = space["id"].as_str().unwrap();
        let (s, m) = app
            .get("/v1/spaces/{id}/modes", &format!("/v1/spaces/{id}/modes"))
            .await;
        assert_eq!(s, 200, "{m}");
        assert_eq!(m["exact"], true);
        let (variances, directions) = numpy_pca(bases).expect("numpy runs");
        let modes = m["modes"].as_array().unwrap();
        assert_eq!(modes.len(), variances.len());
        assert_eq!(modes.len(), bases.len() - 1);
        let n = bases.len() as f64;
        let mean: Vec<f64> = (0..bases[0].len())
            .map(|j| bases.iter().map(|b| b[j]).sum::<f64>() / n)
            .collect();
        let got_mean = floats(&m["mean"][values]);
        assert!(got_mean
            .iter()
            .zip(&mean)
            .all(|(a, b)| (a - b).abs() < 1e-14));
        let total: f64 = variances.iter().sum();
        for (k, mode) in modes.iter().enumerate() {
            let v = mode["variance"].as_f64().unwrap();
            assert!(
                (v - variances[k]).abs() <= 1e-12 * variances[0],
                "mode {k}: {v} vs {}",
                variances[k]
            );
            assert!((mode["fraction"].as_f64().unwrap() - variances[k] / total).abs() < 1e-12);
            // Up to sign: numpy's signs are its own.
            let dir = floats(&mode["direction"][values]);
            let dot: f64 = dir.iter().zip(&directions[k]).map(|(a, b)| a * b).sum();
            assert!(
                (dot.abs() - 1.0).abs() < 1e-10,
                "mode {k}: |cos| {}",
                dot.abs()
            );
        }
        assert!((modes.last().unwrap()["cumulative"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    }
    // A non-linear space says its modes are not exact.
    let arap = app
        .create_space(json!({ "kind": "polygon", "morph": "arap", "bases": [
            {"points": [[0, 0], [1, 0], [1, 1], [0, 1]]}, {"points": [[0, 0], [2, 0], [1.5, 1.5], [0, 0.5]]}] }))
        .await;
    let id = arap["id"].as_str().unwrap();
    let (_, m) = app
        .get("/v1/spaces/{id}/modes", &format!("/v1/spaces/{id}/modes"))
        .await;
    assert_eq!(
        (m["exact"].clone(), m["modes"].as_array().unwrap().len()),
        (json!(false), 1)
    );
    app.stop().await;
}

#[tokio::test]
async fn synthesis_by_mode_coefficients_is_the_mean_plus_the_modes_in_standard_deviations() {
    let app = spawn_app(0).await;
    let bases = random_bases(21, 4, 5);
    let space = app.create_space(vector_space(&bases)).await;
    let id = space["id"].as_str().unwrap();
    let (_, m) = app
        .get("/v1/spaces/{id}/modes", &format!("/v1/spaces/{id}/modes"))
        .await;
    let mean = floats(&m["mean"]["values"]);
    let modes = m["modes"].as_array().unwrap();
    let c = [1.5, -0.5, 0.25];
    let want: Vec<f64> = (0..mean.len())
        .map(|j| {
            mean[j]
                + modes
                    .iter()
                    .zip(c)
                    .map(|(mode, c)| {
                        c * mode["sd"].as_f64().unwrap() * floats(&mode["direction"]["values"])[j]
                    })
                    .sum::<f64>()
        })
        .collect();
    let path = format!("/v1/spaces/{id}/synthesize");
    let template = "/v1/spaces/{id}/synthesize";
    let (s, one) = app.post(template, &path, &json!({ "modes": c })).await;
    assert_eq!(s, 200, "{one}");
    let got = floats(&one["object"]["values"]);
    assert!(
        got.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-12),
        "{got:?} vs {want:?}"
    );
    assert!((floats(&one["weights"]).iter().sum::<f64>() - 1.0).abs() < 1e-12);
    // In a batch, and with fewer coefficients than modes (the rest 0).
    let (_, batch) = app
        .post(
            template,
            &path,
            &json!({ "points": [{ "modes": c }, { "modes": [] }] }),
        )
        .await;
    assert_eq!(batch["objects"][0]["object"], one["object"]);
    let at_mean = floats(&batch["objects"][1]["object"]["values"]);
    assert!(at_mean
        .iter()
        .zip(&mean)
        .all(|(a, b)| (a - b).abs() < 1e-14));
    // More coefficients than modes, or modes beside weights: 422 naming them.
    for (body, field) in [
        (json!({ "modes": [0, 0, 0, 0] }), "modes"),
        (
            json!({ "points": [{ "modes": [0, 0, 0, 0] }] }),
            "points[0].modes",
        ),
        (json!({ "modes": [0], "weights": [1, 0, 0, 0] }), "weights"),
    ] {
        let (s, p) = app.post(template, &path, &body).await;
        assert_eq!(
            (s.as_u16(), p["field"].as_str().unwrap()),
            (422, field),
            "{p}"
        );
    }
    // A non-linear space: the point the coefficients name is the synthesis
    // at the weights answered.
    let arap = app
        .create_space(json!({ "kind": "polygon", "morph": "arap", "bases": [
            {"points": [[0, 0], [1, 0], [1, 1], [0, 1]]},
            {"points": [[0, 0], [2, 0], [1.5, 1.5], [0, 0.5]]},
            {"points": [[0, 0], [1, 0.5], [0.5, 1.5], [-0.5, 1]]}] }))
        .await;
    let id = arap["id"].as_str().unwrap();
    let path = format!("/v1/spaces/{id}/synthesize");
    let (s, by_modes) = app
        .post(template, &path, &json!({ "modes": [0.7, -0.2] }))
        .await;
    assert_eq!(s, 200, "{by_modes}");
    let (_, by_weights) = app
        .post(template, &path, &json!({ "weights": by_modes["weights"] }))
        .await;
    assert_eq!(by_modes["object"], by_weights["object"]);
    app.stop().await;
}
