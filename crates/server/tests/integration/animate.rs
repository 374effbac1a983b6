//! Animation along curves and glTF export over HTTP: frames at key times
//! equal synthesis there, APNG and SVG animations, and .glb files re-read
//! (and, where Node.js and gltf-validator are installed, validated).

use crate::common::{floats, spawn_app, TestApp};
use morphspace_server::demo;
use serde_json::{json, Value};

async fn synth(app: &TestApp, id: &str, weights: &[f64]) -> Vec<f64> {
    let (s, v) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{id}/synthesize"),
            &json!({ "weights": weights }),
        )
        .await;
    assert_eq!(s, 200, "{v}");
    object_values(&v["object"])
}

fn object_values(o: &Value) -> Vec<f64> {
    for k in ["points", "vertices", "pixels", "values"] {
        if let Some(a) = o.get(k) {
            return a
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|x| {
                    if x.is_array() {
                        floats(x)
                    } else {
                        vec![x.as_f64().unwrap()]
                    }
                })
                .collect();
        }
    }
    panic!("not an object: {o}")
}

#[tokio::test]
async fn frames_at_key_times_equal_synthesis_at_the_keys() {
    let app = spawn_app(0).await;
    for body in [demo::polygon_space(), demo::mesh_space()] {
        let space = app.create_space(body).await;
        let id = space["id"].as_str().unwrap();
        let n = space["base_count"].as_u64().unwrap() as usize;
        let key = |i: usize| -> Vec<f64> {
            let mut w = vec![0.1 / (n - 1) as f64; n];
            w[i] = 0.9;
            w
        };
        let keys = [key(0), key(1), key(2), key(0)];
        for interpolation in ["linear", "catmull_rom"] {
            // Key times 0, 1, 2, 3 and 7 frames: frames 0, 2, 4, 6 fall on them.
            let body = json!({
                "keyframes": keys.iter().enumerate().map(|(i, w)| json!({"time": i as f64, "weights": w})).collect::<Vec<_>>(),
                "frames": 7,
                "interpolation": interpolation,
            });
            let (s, v) = app
                .post(
                    "/v1/spaces/{id}/animate",
                    &format!("/v1/spaces/{id}/animate"),
                    &body,
                )
                .await;
            assert_eq!(s, 200, "{v}");
            let frames = v["frames"].as_array().unwrap();
            assert_eq!(frames.len(), 7);
            for (k, w) in keys.iter().enumerate() {
                let f = &frames[2 * k];
                assert_eq!(f["time"].as_f64().unwrap(), k as f64);
                assert_eq!(floats(&f["weights"]), *w, "{interpolation} key {k}");
                assert_eq!(
                    object_values(&f["object"]),
                    synth(&app, id, w).await,
                    "{interpolation} key {k}: the frame is the synthesis"
                );
            }
            // Between keys the weights still sum to 1.
            for f in frames {
                let sum: f64 = floats(&f["weights"]).iter().sum();
                assert!((sum - 1.0).abs() < 1e-12);
            }
        }
    }
}

#[tokio::test]
async fn image_and_polygon_animations_are_apng_and_svg() {
    let app = spawn_app(0).await;
    let image = app.create_space(demo::image_space()).await;
    let id = image["id"].as_str().unwrap();
    let body = json!({"keyframes": [
        {"time": 0.0, "coordinates": [0.0, 0.0]},
        {"time": 1.0, "coordinates": [1.0, 0.0]},
        {"time": 2.0, "coordinates": [0.0, 1.0]}], "fps": 5});
    let (s, ctype, bytes) = app
        .post_raw(&format!("/v1/spaces/{id}/animate?format=png"), &body)
        .await;
    assert_eq!((s, ctype.as_str()), (200, "image/apng"));
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let actl = dec.info().animation_control.expect("an animated PNG");
    assert_eq!(actl.num_frames, 11, "2 s at 5 fps, both ends");
    let mut buf = vec![0; dec.output_buffer_size().unwrap()];
    dec.next_frame(&mut buf).unwrap();
    // Frame 0 is B0 (the red disc), up to 8-bit rounding.
    let b0 = demo::image_space()["bases"][0]["pixels"].clone();
    for (a, b) in buf.iter().zip(floats(&b0)) {
        assert!((*a as f64 / 255.0 - b).abs() <= 0.5 / 255.0 + 1e-12);
    }

    let poly = app.create_space(demo::polygon_space()).await;
    let id = poly["id"].as_str().unwrap();
    let (s, ctype, bytes) = app.post_raw(&format!("/v1/spaces/{id}/animate?format=svg"), &json!({
        "keyframes": [{"time": 0.0, "weights": [1, 0, 0]}, {"time": 2.0, "weights": [0, 1, 0]}], "frames": 9})).await;
    assert_eq!((s, ctype.as_str()), (200, "image/svg+xml"));
    let svg = String::from_utf8(bytes).unwrap();
    let values = svg
        .split("values=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(values.split(';').count(), 9);
    assert!(svg.contains("dur=\"2s\""), "{svg}");

    // Formats a kind lacks, and bad curves, are 422s naming the field.
    for (path, body, field) in [
        (
            format!("/v1/spaces/{id}/animate?format=png"),
            json!({"keyframes": [{"time": 0, "weights": [1, 0, 0]}]}),
            "format",
        ),
        (
            format!("/v1/spaces/{id}/animate"),
            json!({"keyframes": [{"time": 1, "weights": [1, 0, 0]}, {"time": 1, "weights": [0, 1, 0]}]}),
            "keyframes[1].time",
        ),
        (
            format!("/v1/spaces/{id}/animate"),
            json!({"keyframes": [{"time": 0, "weights": [1, 0]}]}),
            "keyframes[0].weights",
        ),
        (
            format!("/v1/spaces/{id}/animate"),
            json!({"keyframes": [{"time": 0, "weights": [1, 0, 0]}, {"time": 9, "weights": [0, 1, 0]}], "frames": 100000}),
            "frames",
        ),
        (
            format!("/v1/spaces/{id}/animate"),
            json!({"keyframes": [{"time": 0, "weights": [1, 0, 0]}], "interpolation": "cubic"}),
            "interpolation",
        ),
    ] {
        let (s, p) = app.post("/v1/spaces/{id}/animate", &path, &body).await;
        assert_eq!(s, 422, "{p}");
        assert_eq!(p["field"], field, "{p}");
    }
}

/// The JSON chunk and the binary chunk of a .glb.
fn read_glb(bytes: &[u8]) -> (Value, Vec<u8>) {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2);
    assert_eq!(u32_at(8), bytes.len());
    let json_len = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    let doc: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    let bin = bytes[bin_at + 8..bin_at + 8 + u32_at(bin_at)].to_vec();
    (doc, bin)
}

/// The f32 values of accessor `i`.
fn accessor(doc: &Value, bin: &[u8], i: usize) -> Vec<f32> {
    let a = &doc["accessors"][i];
    assert_eq!(a["componentType"], 5126);
    let view = &doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let start = view["byteOffset"].as_u64().unwrap() as usize;
    let width = if a["type"] == "VEC3" { 3 } else { 1 };
    let count = a["count"].as_u64().unwrap() as usize * width;
    bin[start..start + 4 * count]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// Runs the Khronos validator and three.js's GLTFLoader on the files when
/// they are installed; returns each file's report.
fn validate(paths: &[std::path::PathBuf]) -> Vec<Value> {
    let web = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/web");
    let installed = std::path::Path::new(web)
        .join("node_modules/gltf-validator")
        .exists();
    if !crate::common::tool_ready(installed, "gltf-validator (npm ci --prefix tests/web)") {
        return Vec::new();
    }
    let out = std::process::Command::new("node")
        .arg(format!("{web}/validate_glb.mjs"))
        .args(paths)
        .output()
        .expect("node runs");
    let report = String::from_utf8_lossy(&out.stdout);
    eprintln!("{report}");
    assert!(out.status.success(), "gltf-validator: {report}");
    report
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[tokio::test]
async fn a_linear_mesh_space_exports_as_morph_targets_that_equal_its_bases() {
    let app = spawn_app(0).await;
    let space = app.create_space(demo::mesh_space()).await;
    let id = space["id"].as_str().unwrap();
    let r = app.get_raw(&format!("/v1/spaces/{id}/gltf")).await;
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "model/gltf-binary");
    let bytes = r.bytes().await.unwrap().to_vec();
    let (doc, bin) = read_glb(&bytes);
    let prim = &doc["meshes"][0]["primitives"][0];
    let base = accessor(
        &doc,
        &bin,
        prim["attributes"]["POSITION"].as_u64().unwrap() as usize,
    );
    let bases: Vec<Vec<f64>> = demo::mesh_space()["bases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            b["vertices"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(floats)
                .collect()
        })
        .collect();
    for (a, b) in base.iter().zip(&bases[0]) {
        assert_eq!(*a, *b as f32);
    }
    let targets = prim["targets"].as_array().unwrap();
    assert_eq!(targets.len(), bases.len() - 1, "n - 1 morph targets");
    for (t, b) in targets.iter().zip(&bases[1..]) {
        let d = accessor(&doc, &bin, t["POSITION"].as_u64().unwrap() as usize);
        for ((d, b), b0) in d.iter().zip(b).zip(&base) {
            assert!((b0 + d - *b as f32).abs() <= 1e-6, "base + target = B_i");
        }
    }
    // The glTF blend at the space's coordinates is the space's synthesis.
    let coords = [0.3, -0.2, 0.5];
    let mut w = vec![1.0 - coords.iter().sum::<f64>()];
    w.extend(coords);
    let s = synth(&app, id, &w).await;
    for (i, v) in s.iter().enumerate() {
        let mut g = base[i] as f64;
        for (k, t) in targets.iter().enumerate() {
            g += coords[k]
                * accessor(&doc, &bin, t["POSITION"].as_u64().unwrap() as usize)[i] as f64;
        }
        assert!((g - v).abs() < 1e-5, "{i}: {g} vs {v}");
    }

    // An animation: the weights channel carries the curve's coordinates.
    let body = json!({"keyframes": [
        {"time": 0.0, "coordinates": [0, 0, 0]},
        {"time": 1.0, "coordinates": [1, 0, 0]},
        {"time": 2.0, "coordinates": [0, 1, 0.5]}], "frames": 5, "interpolation": "linear"});
    let (s, ctype, anim) = app
        .post_raw(&format!("/v1/spaces/{id}/animate?format=glb"), &body)
        .await;
    assert_eq!((s, ctype.as_str()), (200, "model/gltf-binary"));
    let (adoc, abin) = read_glb(&anim);
    let sampler = &adoc["animations"][0]["samplers"][0];
    let times = accessor(&adoc, &abin, sampler["input"].as_u64().unwrap() as usize);
    assert_eq!(times, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    let weights = accessor(&adoc, &abin, sampler["output"].as_u64().unwrap() as usize);
    assert_eq!(
        &weights[6..9],
        &[1.0, 0.0, 0.0],
        "frame 2 is the second key"
    );
    assert_eq!(&weights[3..6], &[0.5, 0.0, 0.0]);

    // A non-linear space: no morph-target export, but baked animations.
    let arap = app
        .create_space(
            json!({"kind": "mesh", "morph": "arap", "bases": demo::mesh_space()["bases"]}),
        )
        .await;
    let aid = arap["id"].as_str().unwrap();
    let (s, p) = app
        .get("/v1/spaces/{id}/gltf", &format!("/v1/spaces/{aid}/gltf"))
        .await;
    assert_eq!(s, 422, "{p}");
    let (s, _, baked) = app
        .post_raw(&format!("/v1/spaces/{aid}/animate?format=glb"), &body)
        .await;
    assert_eq!(s, 200);
    let (bdoc, _) = read_glb(&baked);
    assert_eq!(
        bdoc["meshes"][0]["primitives"][0]["targets"]
            .as_array()
            .unwrap()
            .len(),
        5
    );

    let dir = tempfile::tempdir().unwrap();
    let paths: Vec<_> = [
        ("space.glb", &bytes),
        ("linear_anim.glb", &anim),
        ("baked.glb", &baked),
    ]
    .iter()
    .map(|(name, b)| {
        let p = dir.path().join(name);
        std::fs::write(&p, b).unwrap();
        p
    })
    .collect();
    let reports = validate(&paths);
    if !reports.is_empty() {
        for (r, (targets, animations)) in reports.iter().zip([(3, 0), (3, 1), (5, 1)]) {
            assert_eq!(r["numErrors"], 0, "{r}");
            assert_eq!(r["numWarnings"], 0, "{r}");
            assert_eq!(
                r["three"]["morphTargets"], targets,
                "three.js sees the targets: {r}"
            );
            assert_eq!(r["three"]["vertices"], 256, "{r}");
            assert_eq!(
                r["three"]["animations"].as_array().unwrap().len(),
                animations
            );
        }
    }
}
