//! The 3-D `intrinsic` over HTTP, on the demo's twisted bar: a twist keeps
//! the bar's volume halfway where `arap` swells it, the ends are the bases,
//! and the property check reports the morph as it finds it.

use morphspace_server::demo;
use serde_json::{json, Value};

use crate::common::{floats, spawn_app};

fn vertices(object: &Value) -> Vec<[f64; 3]> {
    object["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let p = floats(p);
            [p[0], p[1], p[2]]
        })
        .collect()
}

fn volume(v: &[[f64; 3]], faces: &Value) -> f64 {
    faces
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let [a, b, c] = [0, 1, 2].map(|k| v[f[k].as_u64().unwrap() as usize]);
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum()
}

#[tokio::test]
async fn a_twisted_bar_keeps_its_volume_halfway_and_its_ends() {
    let app = spawn_app(0).await;
    let body = demo::bar_space();
    let space = app.create_space(body.clone()).await;
    assert_eq!(
        (space["morph"].as_str(), space["linear"].as_bool()),
        (Some("intrinsic"), Some(false))
    );
    let (straight, twisted) = (&body["bases"][0], &body["bases"][1]);
    let faces = &straight["faces"];
    // The reference: the straight bar turned a half as far (its own
    // triangles' volume, a little off the straight bar's).
    let half: Vec<[f64; 3]> = vertices(straight)
        .iter()
        .map(|p| {
            let a = 0.125 * std::f64::consts::PI * (p[1] + 1.0);
            [
                p[0] * a.cos() - p[2] * a.sin(),
                p[1],
                p[0] * a.sin() + p[2] * a.cos(),
            ]
        })
        .collect();
    let v0 = volume(&half, faces);
    let mid = app.morph("mesh", "intrinsic", straight, twisted, 0.5).await;
    let arap = app.morph("mesh", "arap", straight, twisted, 0.5).await;
    let (vi, va) = (
        volume(&vertices(&mid), faces) / v0 - 1.0,
        volume(&vertices(&arap), faces) / v0 - 1.0,
    );
    eprintln!("twisted bar halfway: volume intrinsic {vi:+.4}, arap {va:+.4}");
    assert!(
        vi.abs() < 0.01 && va.abs() > 2.0 * vi.abs(),
        "intrinsic {vi:+.4}, arap {va:+.4}"
    );
    for (t, want) in [(0.0, straight), (1.0, twisted)] {
        let end = app.morph("mesh", "intrinsic", straight, twisted, t).await;
        assert_eq!(vertices(&end), vertices(want), "t = {t}");
    }
    // 2-D meshes are refused, naming the morph.
    let flat = json!({"vertices": [[0, 0], [1, 0], [0, 1]], "faces": [[0, 1, 2]]});
    let (s, p) = app
        .post(
            "/v1/morph",
            "/v1/morph",
            &json!({"kind": "mesh", "morph": "intrinsic", "a": flat, "b": flat, "t": 0.5}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("morph")),
        "{p}"
    );
    // What the property check finds, with its identity holding.
    let id = space["id"].as_str().unwrap();
    let p = app.properties(id).await;
    assert_eq!(p["identity"]["holds"], true, "{p}");
    assert_eq!(
        (p["linearity"]["holds"].clone(), p["neat"].clone()),
        (json!(false), json!(false)),
        "{p}"
    );
}
