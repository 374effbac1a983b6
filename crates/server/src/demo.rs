//! Example spaces drawn by code, registered by `serve --demo` so that a new
//! user sees working spaces at once: polygon shapes with `arap`, procedural
//! images, and a mesh family (a height field) that exports to glTF.

use std::f64::consts::PI;
use std::sync::Arc;

use axum::extract::State;
use serde_json::{json, Value};

use crate::auth::Tenant;
use crate::error::ApiResult;
use crate::extract::ApiJson;
use crate::state::AppState;

/// Vertices of each demo polygon.
const POLYGON_POINTS: usize = 40;

/// A closed polygon of `POLYGON_POINTS` points, counter-clockwise, on the
/// radius function `r(angle)`.
fn radial(r: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    (0..POLYGON_POINTS)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / POLYGON_POINTS as f64;
            [r(a) * a.cos(), r(a) * a.sin()]
        })
        .collect()
}

/// A disc, a five-pointed star and a rounded square: three shapes whose
/// in-betweens `arap` keeps free of the shrinking that linear blends show.
pub fn polygon_space() -> Value {
    let circle = radial(|_| 1.0);
    let star = radial(|a| 0.65 + 0.45 * (5.0 * a).cos());
    let square = radial(|a| {
        let (c, s) = (a.cos().abs(), a.sin().abs());
        1.0 / (c.powi(6) + s.powi(6)).powf(1.0 / 6.0)
    });
    let bases: Vec<Value> = [circle, star, square]
        .iter()
        .map(|p| json!({ "points": p }))
        .collect();
    json!({ "name": "demo: polygon shapes (arap)", "kind": "polygon", "morph": "arap", "bases": bases })
}

/// Side of the demo images.
pub const IMAGE_SIDE: usize = 48;

/// An RGB image drawn by `pixel(x, y) -> [r, g, b]` on the unit square.
fn draw(pixel: impl Fn(f64, f64) -> [f64; 3]) -> Vec<f64> {
    let n = IMAGE_SIDE;
    let mut out = Vec::with_capacity(n * n * 3);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            out.extend_from_slice(&pixel(x, y));
        }
    }
    out
}

/// A red disc, a green diagonal band and a blue ring on white.
pub fn image_space() -> Value {
    let white = [1.0, 1.0, 1.0];
    let disc = draw(|x, y| {
        if (x - 0.5).powi(2) + (y - 0.5).powi(2) < 0.1 {
            [0.85, 0.1, 0.1]
        } else {
            white
        }
    });
    let band = draw(|x, y| {
        if (x - y).abs() < 0.2 {
            [0.1, 0.7, 0.2]
        } else {
            white
        }
    });
    let ring = draw(|x, y| {
        let r = ((x - 0.5).powi(2) + (y - 0.5).powi(2)).sqrt();
        if (r - 0.3).abs() < 0.08 {
            [0.1, 0.2, 0.85]
        } else {
            white
        }
    });
    let base = |p: Vec<f64>| json!({ "width": IMAGE_SIDE, "height": IMAGE_SIDE, "channels": 3, "pixels": p });
    json!({ "name": "demo: images (linear)", "kind": "image", "bases": [base(disc), base(band), base(ring)] })
}

/// Vertices per side of the demo height fields.
pub const MESH_SIDE: usize = 16;

/// Triangles of a `side` x `side` vertex grid, row-major.
pub fn grid_faces(side: usize) -> Vec<[usize; 3]> {
    let mut faces = Vec::with_capacity(2 * (side - 1) * (side - 1));
    for j in 0..side - 1 {
        for i in 0..side - 1 {
            let v = j * side + i;
            faces.push([v, v + 1, v + side + 1]);
            faces.push([v, v + side + 1, v + side]);
        }
    }
    faces
}

/// A 3-D height field over [-1, 1]^2 with the height on y, glTF's and
/// OBJ's up axis, so that exports stand upright in Blender and three.js.
fn height_field(h: impl Fn(f64, f64) -> f64) -> Vec<[f64; 3]> {
    let n = MESH_SIDE;
    (0..n * n)
        .map(|k| {
            let x = 2.0 * (k % n) as f64 / (n - 1) as f64 - 1.0;
            let z = 2.0 * (k / n) as f64 / (n - 1) as f64 - 1.0;
            [x, h(x, z), z]
        })
        .collect()
}

/// A flat sheet, a bump, a saddle and a ripple: a linear mesh space that is
/// exactly glTF's morph-target model.
pub fn mesh_space() -> Value {
    let faces = grid_faces(MESH_SIDE);
    let shapes = [
        height_field(|_, _| 0.0),
        height_field(|x, y| 0.8 * (-2.5 * (x * x + y * y)).exp()),
        height_field(|x, y| 0.4 * (x * x - y * y)),
        height_field(|x, y| 0.15 * (3.0 * x).sin() * (3.0 * y).cos()),
    ];
    let bases: Vec<Value> = shapes
        .iter()
        .map(|v| json!({ "vertices": v, "faces": faces }))
        .collect();
    json!({ "name": "demo: height fields (linear mesh)", "kind": "mesh", "bases": bases })
}

/// Every demo space.
pub fn spaces() -> Vec<Value> {
    vec![polygon_space(), image_space(), mesh_space()]
}

/// Registers the demo spaces that are not there yet (by name, in the open
/// tenant, or the first API key's tenant when keys are set).
pub async fn register(state: &Arc<AppState>, tenant: Tenant) -> ApiResult<usize> {
    let (existing, _) = state.store.spaces(&tenant.0, 0, 10_000).await?;
    let mut added = 0;
    for body in spaces() {
        let name = body["name"].as_str().unwrap_or_default();
        if existing.iter().any(|s| s.name.as_deref() == Some(name)) {
            continue;
        }
        let create = serde_json::from_value(body).map_err(|e| {
            crate::error::ApiError::Internal(format!("demo space does not parse: {e}"))
        })?;
        crate::routes::spaces::create(State(state.clone()), tenant.clone(), ApiJson(create))
            .await?;
        added += 1;
    }
    Ok(added)
}
