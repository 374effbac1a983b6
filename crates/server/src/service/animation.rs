//! Animation: frames along a curve through keyframes (seed 5.6), as JSON,
//! APNG, SMIL or glTF, and a linear mesh space as glTF morph targets.

use std::sync::Arc;

use morphspace_core::curve::{Curve, Interpolation};
use morphspace_core::{Shape, Space};
use serde::Deserialize;
use serde_json::json;

use crate::codec::encoded::Encoded;
use crate::codec::{gltf, json::encode, png, svg};
use crate::compute::Cost;
use crate::error::{finite_result, ApiError, ApiResult};
use crate::state::AppState;
use crate::tenant::Tenant;

/// Most frames one request may ask for.
pub const MAX_FRAMES: usize = 1000;
/// Most values (frames x object size) one animation may produce.
pub const MAX_VALUES: usize = 1 << 23;

/// A keyframe: a time and exactly one of weights or coordinates.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Keyframe {
    time: f64,
    weights: Option<Vec<f64>>,
    coordinates: Option<Vec<f64>>,
}

/// Body of an animation request.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnimateBody {
    keyframes: Vec<Keyframe>,
    frames: Option<usize>,
    fps: Option<f64>,
    interpolation: Option<String>,
}

/// Frames of a curve: their times, weights and synthesised values.
struct Frames {
    times: Vec<f64>,
    weights: Vec<Vec<f64>>,
    values: Vec<Vec<f64>>,
    morph_calls: u64,
}

/// The curve, and each key's weights as given (x0 recomputed from
/// coordinates can differ in the last bit; frames at key times use these).
fn curve(space: &Space, body: &AnimateBody) -> ApiResult<(Curve, Vec<Vec<f64>>)> {
    if body.keyframes.is_empty() || body.keyframes.len() > MAX_FRAMES {
        return Err(ApiError::invalid(
            "keyframes",
            format!("give 1 to {MAX_FRAMES} keyframes"),
        ));
    }
    let mut keys = Vec::with_capacity(body.keyframes.len());
    let mut key_weights = Vec::with_capacity(body.keyframes.len());
    for (i, k) in body.keyframes.iter().enumerate() {
        let at = |e: morphspace_core::CoreError| match e {
            morphspace_core::CoreError::Invalid { field, reason } => {
                ApiError::invalid(format!("keyframes[{i}].{field}"), reason)
            }
            other => other.into(),
        };
        if let Some(w) = k.weights.as_ref().or(k.coordinates.as_ref()) {
            let which = if k.weights.is_some() {
                "weights"
            } else {
                "coordinates"
            };
            crate::service::synthesis::bounded(w, &format!("keyframes[{i}].{which}"))?;
        }
        let (coords, weights) = match (&k.weights, &k.coordinates) {
            (Some(w), None) => (space.coordinates_from_weights(w).map_err(at)?, w.clone()),
            (None, Some(c)) => (c.clone(), space.weights_from_coordinates(c).map_err(at)?),
            _ => {
                return Err(ApiError::invalid(
                    format!("keyframes[{i}]"),
                    "give exactly one of `weights` or `coordinates`",
                ))
            }
        };
        keys.push((k.time, coords));
        key_weights.push(weights);
    }
    let interpolation = match body.interpolation.as_deref() {
        None => Interpolation::CatmullRom,
        Some(s) => Interpolation::parse(s).ok_or_else(|| {
            ApiError::invalid(
                "interpolation",
                format!("unknown interpolation `{s}`; expected linear or catmull_rom"),
            )
        })?,
    };
    Ok((Curve::new(keys, interpolation)?, key_weights))
}

/// How many frames: `frames`, or `fps` over the span, or 2 per keyframe gap
/// at 30 per second (at least the keyframes' count).
fn frame_count(curve: &Curve, body: &AnimateBody, size: usize) -> ApiResult<usize> {
    let (t0, t1) = curve.span();
    let count = match (body.frames, body.fps) {
        (Some(_), Some(_)) => {
            return Err(ApiError::invalid(
                "frames",
                "give `frames` or `fps`, not both",
            ))
        }
        (Some(f), None) => f,
        (None, Some(fps)) => {
            if !(fps.is_finite() && fps > 0.0) {
                return Err(ApiError::invalid("fps", "must be a positive number"));
            }
            ((t1 - t0) * fps).round().min(1e9) as usize + 1
        }
        (None, None) => (((t1 - t0) * 30.0).round().min(1e9) as usize + 1).max(2),
    };
    let field = if body.fps.is_some() { "fps" } else { "frames" };
    if count == 0 || count > MAX_FRAMES {
        return Err(ApiError::invalid(
            field,
            format!("the animation would have {count} frames; 1 to {MAX_FRAMES} are allowed"),
        ));
    }
    if count.saturating_mul(size) > MAX_VALUES {
        return Err(ApiError::invalid(
            field,
            format!(
                "{count} frames of {size} values exceed the limit of {MAX_VALUES} values; ask for fewer frames"
            ),
        ));
    }
    Ok(count)
}

fn render(
    space: &Arc<Space>,
    curve: &Curve,
    key_weights: &[Vec<f64>],
    count: usize,
) -> ApiResult<Frames> {
    let times = curve.frame_times(count);
    let mut weights = Vec::with_capacity(times.len());
    let mut values = Vec::with_capacity(times.len());
    let mut morph_calls = 0;
    for &t in &times {
        let w = match curve.times().binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => key_weights[i].clone(),
            Err(_) => morphspace_core::space::weights_from_coordinates(&curve.at(t)),
        };
        let s = space.synthesize(&w)?;
        morph_calls += s.morph_calls;
        values.push(s.values);
        weights.push(w);
    }
    Ok(Frames {
        times,
        weights,
        values,
        morph_calls,
    })
}

/// Frames along the curve through the keyframes, in `format` (`json`, or
/// the space kind's rendition `png`, `svg` or `glb`).
pub async fn animate(
    state: &AppState,
    space: Arc<Space>,
    format: String,
    body: AnimateBody,
) -> ApiResult<Encoded> {
    let (curve, key_weights) = curve(&space, &body)?;
    let count = frame_count(&curve, &body, space.shape().len())?;
    let cost = count * space.base_count() * space.shape().len();
    // Frames as f64 (8 bytes a value) and their encoding (JSON text takes
    // up to 24 bytes a value; PNG, SVG and glTF less).
    let bytes = count * space.shape().len() * 32;
    let (morph_calls, body) = state.compute.run(Cost::new(cost, bytes), move |_| -> ApiResult<_> {
        let frames = render(&space, &curve, &key_weights, count)?;
        for f in &frames.values {
            finite_result(f, "keyframes")?;
        }
        let shape = space.shape();
        let body = match format.as_str() {
            "png" => Encoded::new("image/apng", png::encode_animation(shape, &frames.values, &frames.times)
                    .map_err(ApiError::Internal)?),
            "svg" => Encoded::new("image/svg+xml", svg::polygon_animation(&frames.values, &frames.times).into_bytes()),
            "glb" => Encoded::new(GLB, animation_glb(&space, &frames)),
            _ => Encoded::json(&json!({
                "frames": frames.times.iter().zip(&frames.weights).zip(&frames.values).map(|((t, w), v)| json!({
                    "time": t,
                    "weights": w,
                    "coordinates": w[1..],
                    "object": encode(shape, v),
                })).collect::<Vec<_>>(),
                "morph_calls": frames.morph_calls,
            }))?,
        };
        Ok((frames.morph_calls, body))
    })
    .await??;
    if morph_calls > 0 {
        state.metrics.morphs("animation", morph_calls);
    }
    Ok(body)
}

/// The media type of .glb files.
pub const GLB: &str = "model/gltf-binary";

/// A linear mesh space as glTF: B0 with the targets B1..B(n-1), at `weights`.
fn basis_mesh<'a>(
    space: &'a Space,
    dim: usize,
    faces: &'a [[u32; 3]],
    weights: Vec<f64>,
) -> gltf::MorphMesh<'a> {
    let bases: Vec<&[f64]> = space.bases().iter().map(Vec::as_slice).collect();
    gltf::MorphMesh {
        dim,
        faces,
        base: bases[0],
        targets: bases[1..].to_vec(),
        target_names: (1..bases.len()).map(|i| format!("B{i}")).collect(),
        weights,
    }
}

/// A linear space: B0 with targets B1..B(n-1) and the curve's coordinates
/// as the weights channel. A non-linear one: frame 0 with every frame as a
/// target, switched on in turn (linear blends between consecutive frames).
fn animation_glb(space: &Space, frames: &Frames) -> Vec<u8> {
    let Shape::Mesh { dim, faces, .. } = space.shape() else {
        unreachable!("checked by check_format")
    };
    let t0 = frames.times[0];
    let times: Vec<f64> = frames.times.iter().map(|t| t - t0).collect();
    if space.is_linear() {
        let mesh = basis_mesh(space, *dim, faces, frames.weights[0][1..].to_vec());
        let anim = gltf::WeightsAnimation {
            name: "curve".into(),
            times,
            weights: frames.weights.iter().map(|w| w[1..].to_vec()).collect(),
            interpolation: "LINEAR",
        };
        gltf::write(&mesh, Some(&anim))
    } else {
        let k = frames.values.len();
        let mesh = gltf::MorphMesh {
            dim: *dim,
            faces,
            base: &frames.values[0],
            targets: frames.values.iter().map(Vec::as_slice).collect(),
            target_names: (0..k).map(|i| format!("frame{i}")).collect(),
            weights: one_hot(k, 0),
        };
        let anim = gltf::WeightsAnimation {
            name: "baked".into(),
            times,
            weights: (0..k).map(|i| one_hot(k, i)).collect(),
            interpolation: "LINEAR",
        };
        gltf::write(&mesh, Some(&anim))
    }
}

fn one_hot(n: usize, i: usize) -> Vec<f64> {
    (0..n).map(|j| if j == i { 1.0 } else { 0.0 }).collect()
}

/// A linear mesh space as glTF: B0 with n-1 morph targets; glTF's weights
/// are the space's coordinates.
pub async fn export(state: &AppState, tenant: &Tenant, id: &str) -> ApiResult<Encoded> {
    let loaded = state.tenant_space(id, tenant).await?;
    let space = loaded.space.clone();
    let Shape::Mesh { dim, faces, .. } = space.shape() else {
        return Err(ApiError::invalid(
            "id",
            format!(
                "only mesh spaces export as glTF; this is a {} space",
                space.shape().kind()
            ),
        ));
    };
    if !space.is_linear() {
        return Err(ApiError::invalid(
            "id",
            format!(
                "glTF morph targets blend linearly, and this space morphs by `{}`; export an animation (POST .../animate?format=glb), which bakes its frames",
                space.morph().name()
            ),
        ));
    }
    let (dim, faces) = (*dim, faces.clone());
    let cost = space.base_count() * space.shape().len();
    let bytes = state
        .compute
        .run(Cost::new(cost, cost * 8), move |_| {
            let mesh = basis_mesh(&space, dim, &faces, vec![0.0; space.dimension()]);
            gltf::write(&mesh, None)
        })
        .await?;
    Ok(Encoded::new(GLB, bytes))
}
