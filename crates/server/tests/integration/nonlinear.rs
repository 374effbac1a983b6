//! Non-linear morphs over HTTP: meshes from OBJ and PLY files, polygons with
//! `arap` and `intrinsic`, and PCA alignment.

use crate::common::{floats, spawn_app};
use serde_json::json;

fn data(name: &str) -> String {
    std::fs::read_to_string(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn edge_lengths(v: &[f64], faces: &[[usize; 3]]) -> Vec<f64> {
    faces
        .iter()
        .flat_map(|f| (0..3).map(move |k| (f[k], f[(k + 1) % 3])))
        .map(|(a, b)| {
            (0..3)
                .map(|c| (v[3 * a + c] - v[3 * b + c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

#[tokio::test]
async fn arap_morphs_meshes_read_from_obj_and_ply_files() {
    let app = spawn_app(0).await;
    let (obj, ply) = (data("strip.obj"), data("strip_turned.ply"));
    let space = app
        .create_space(
            json!({"kind": "mesh", "morph": "arap", "bases": [{"obj": obj}, {"ply": ply}]}),
        )
        .await;
    assert_eq!(space["morph"], "arap");
    assert_eq!(space["linear"], false);
    let id = space["id"].as_str().unwrap();
    let (_, b0) = app
        .get(
            "/v1/spaces/{id}/bases/{index}",
            &format!("/v1/spaces/{id}/bases/0"),
        )
        .await;
    let faces: Vec<[usize; 3]> = serde_json::from_value(b0["faces"].clone()).unwrap();
    let v0: Vec<f64> = b0["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    // The file is turned rigidly, so arap's in-between keeps every edge length
    // while linear interpolation shortens them.
    let (s, mid) = app
        .post(
            "/v1/spaces/{id}/synthesize",
            &format!("/v1/spaces/{id}/synthesize"),
            &json!({"weights": [0.5, 0.5]}),
        )
        .await;
    assert_eq!(s, 200, "{mid}");
    assert_eq!(mid["morph_calls"], 1);
    let vm: Vec<f64> = mid["object"]["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    for (a, b) in edge_lengths(&v0, &faces)
        .iter()
        .zip(edge_lengths(&vm, &faces))
    {
        assert!((a - b).abs() < 1e-9 * a, "{a} vs {b}");
    }
    let (_, lin) = app
        .post("/v1/morph", "/v1/morph", &json!({"kind": "mesh", "morph": "linear", "a": {"obj": obj}, "b": {"ply": ply}, "t": 0.5}))
        .await;
    let vl: Vec<f64> = lin["object"]["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    let shrink = edge_lengths(&v0, &faces)
        .iter()
        .zip(edge_lengths(&vl, &faces))
        .map(|(a, b)| b / a)
        .fold(f64::MAX, f64::min);
    assert!(shrink < 0.8, "linear shrinks edges to {shrink}");
    let (_, am) = app
        .post("/v1/morph", "/v1/morph", &json!({"kind": "mesh", "morph": "arap", "a": {"obj": obj}, "b": {"ply": ply}, "t": 0.5}))
        .await;
    assert_eq!(am["object"], mid["object"]);
    // Non-linear spaces have no linear analysis yet.
    let (s, p) = app
        .post(
            "/v1/spaces/{id}/analyses",
            &format!("/v1/spaces/{id}/analyses"),
            &json!({"object": {"obj": obj}, "method": "projection"}),
        )
        .await;
    assert_eq!(
        (s.as_u16(), p["code"].as_str()),
        (422, Some("method_not_applicable"))
    );
}

#[tokio::test]
async fn polygon_spaces_with_arap_and_intrinsic_and_pca_alignment() {
    let app = spawn_app(0).await;
    let l = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 0.5],
        [0.5, 0.5],
        [0.5, 1.5],
        [0.0, 1.5],
    ];
    let th = 2.0f64;
    let turned: Vec<[f64; 2]> = l
        .iter()
        .map(|p| {
            [
                th.cos() * p[0] - th.sin() * p[1] + 5.0,
                th.sin() * p[0] + th.cos() * p[1] - 2.0,
            ]
        })
        .collect();
    for morph in ["arap", "intrinsic"] {
        let space = app
            .create_space(json!({"kind": "polygon", "morph": morph, "bases": [{"points": l}, {"points": turned}]}))
            .await;
        let id = space["id"].as_str().unwrap();
        let (s, mid) = app
            .post(
                "/v1/spaces/{id}/synthesize",
                &format!("/v1/spaces/{id}/synthesize"),
                &json!({"weights": [0.5, 0.5]}),
            )
            .await;
        assert_eq!(s, 200);
        let pts: Vec<Vec<f64>> = mid["object"]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(floats)
            .collect();
        let side = |p: &[Vec<f64>], i: usize| {
            let j = (i + 1) % p.len();
            ((p[j][0] - p[i][0]).powi(2) + (p[j][1] - p[i][1]).powi(2)).sqrt()
        };
        let lv: Vec<Vec<f64>> = l.iter().map(|p| p.to_vec()).collect();
        for i in 0..l.len() {
            assert!(
                (side(&pts, i) - side(&lv, i)).abs() < 1e-9,
                "{morph}: side {i}"
            );
        }
    }
    // PCA alignment removes the rotation: both bases land on one pose.
    let space = app
        .create_space(json!({"kind": "polygon", "align": "pca", "bases": [{"points": l}, {"points": turned}]}))
        .await;
    assert_eq!(space["align"], "pca");
    let alignment = space["alignment"].as_array().unwrap();
    assert_eq!(alignment.len(), 2);
    assert_eq!(alignment[0]["rotation"].as_array().unwrap().len(), 2);
    let id = space["id"].as_str().unwrap();
    let (_, a) = app
        .get(
            "/v1/spaces/{id}/bases/{index}",
            &format!("/v1/spaces/{id}/bases/0"),
        )
        .await;
    let (_, b) = app
        .get(
            "/v1/spaces/{id}/bases/{index}",
            &format!("/v1/spaces/{id}/bases/1"),
        )
        .await;
    let (a, b): (Vec<f64>, Vec<f64>) = (
        a["points"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(floats)
            .collect(),
        b["points"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(floats)
            .collect(),
    );
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9));
    // Alignment of vectors is refused, naming the field.
    let (s, p) = app
        .post(
            "/v1/spaces",
            "/v1/spaces",
            &json!({"kind": "vector", "align": "pca", "bases": [{"values": [1]}, {"values": [2]}]}),
        )
        .await;
    assert_eq!((s.as_u16(), p["field"].as_str()), (422, Some("align")));
    // A self-crossing polygon cannot be triangulated for arap.
    let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
    let (s, p) = app
        .post("/v1/spaces", "/v1/spaces", &json!({"kind": "polygon", "morph": "arap", "bases": [{"points": bow}, {"points": bow}]}))
        .await;
    assert_eq!(
        (s.as_u16(), p["field"].as_str()),
        (422, Some("bases[0].points")),
        "{p}"
    );
}

/// Eight rotated copies of an outline symmetric about its minor axis (a
/// half-ellipse on its flat side), whose third moment cannot choose the
/// sign of its major axis: with `align: pca` every base takes base 0's pose,
/// so the space has no spread but the one it was given.
#[tokio::test]
async fn pca_alignment_gives_rotated_copies_of_a_symmetric_outline_one_pose() {
    let app = spawn_app(0).await;
    let mut outline: Vec<[f64; 2]> = (0..=20)
        .map(|k| {
            let t = std::f64::consts::PI * k as f64 / 20.0;
            [3.0 * t.cos(), t.sin()]
        })
        .collect();
    outline.extend((1..10).map(|k| [-3.0 + 0.6 * k as f64, 0.0]));
    let bases: Vec<serde_json::Value> = (0..8)
        .map(|k| {
            let th = 0.7 * k as f64 + 0.2;
            let points: Vec<[f64; 2]> = outline
                .iter()
                .map(|p| {
                    [
                        th.cos() * p[0] - th.sin() * p[1] + k as f64,
                        th.sin() * p[0] + th.cos() * p[1] - 2.0,
                    ]
                })
                .collect();
            json!({ "points": points })
        })
        .collect();
    let space = app
        .create_space(json!({"kind": "polygon", "align": "pca", "bases": bases}))
        .await;
    let id = space["id"].as_str().unwrap();
    let mut poses = vec![];
    for i in 0..8 {
        let (_, base) = app
            .get(
                "/v1/spaces/{id}/bases/{index}",
                &format!("/v1/spaces/{id}/bases/{i}"),
            )
            .await;
        let points: Vec<f64> = base["points"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(floats)
            .collect();
        poses.push(points);
    }
    for (i, pose) in poses.iter().enumerate() {
        let off = pose
            .iter()
            .zip(&poses[0])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(off < 1e-9, "base {i} is {off} from base 0's pose");
    }
}
