//! The JSON forms of objects, by kind (see openapi.yaml `Object`).

use std::sync::Arc;

use base64::Engine;
use morphspace_core::{Kind, Object, Shape};
use serde_json::{json, Map, Value};

use crate::error::{ApiError, ApiResult};

/// Decodes one object of `kind` from its JSON form; `field` prefixes errors.
/// An object of more than `max_values` numbers is refused with 413 before
/// anything is allocated for it: a PNG by its header, a PLY by its element
/// counts, an OBJ as it is read.
pub fn decode(kind: Kind, v: &Value, field: &str, max_values: usize) -> ApiResult<Object> {
    let object = decode_unchecked(kind, v, field, max_values)?;
    within(object.values().len(), max_values, field)?;
    Ok(object)
}

/// 413 when `count` values are more than `max`.
pub fn within(count: usize, max: usize, field: &str) -> ApiResult<()> {
    if count > max {
        return Err(ApiError::too_large(
            field,
            format!("{count} values, more than the {max} an object may hold (--max-object-values)"),
        ));
    }
    Ok(())
}

fn decode_unchecked(kind: Kind, v: &Value, field: &str, max_values: usize) -> ApiResult<Object> {
    let obj = v.as_object().ok_or_else(|| {
        ApiError::invalid(field, format!("expected a {kind} object (a JSON object)"))
    })?;
    let at = |k: &str| format!("{field}.{k}");
    let core = |e: morphspace_core::CoreError| ApiError::from(e.within(field));
    match kind {
        Kind::Vector => {
            only(obj, &["values"], field)?;
            Object::vector(numbers(req(obj, "values", field)?, &at("values"))?).map_err(core)
        }
        Kind::Image => {
            if let Some(png) = obj.get("png") {
                only(obj, &["png"], field)?;
                let b64 = png
                    .as_str()
                    .ok_or_else(|| ApiError::invalid(at("png"), "expected a base64 string"))?;
                let bytes = base64::engine::general_purpose::STANDARD
                    .decode(b64.trim())
                    .map_err(|e| ApiError::invalid(at("png"), format!("not valid base64: {e}")))?;
                let values = super::png::header_values(&bytes)
                    .map_err(|r| ApiError::invalid(at("png"), r))?;
                within(values, max_values, &at("png"))?;
                return super::png::decode(&bytes).map_err(|r| ApiError::invalid(at("png"), r));
            }
            only(obj, &["width", "height", "channels", "pixels"], field)?;
            let width = count(req(obj, "width", field)?, &at("width"))?;
            let height = count(req(obj, "height", field)?, &at("height"))?;
            let channels = count(req(obj, "channels", field)?, &at("channels"))?;
            let pixels = numbers(req(obj, "pixels", field)?, &at("pixels"))?;
            Object::image(width, height, channels, pixels).map_err(core)
        }
        Kind::Polygon => {
            only(obj, &["points"], field)?;
            let (dim, flat) = points(req(obj, "points", field)?, &at("points"), &[2])?;
            debug_assert_eq!(dim, 2);
            Object::new(
                Shape::Polygon {
                    points: flat.len() / 2,
                },
                flat,
            )
            .map_err(core)
        }
        Kind::Mesh => {
            if let Some(text) = obj.get("obj") {
                only(obj, &["obj"], field)?;
                let text = text
                    .as_str()
                    .ok_or_else(|| ApiError::invalid(at("obj"), "expected OBJ text"))?;
                let (coords, faces) = super::obj::parse(text, max_values).map_err(|r| match r {
                    super::DecodeError::TooLarge(n) => within(n, max_values, &at("obj"))
                        .err()
                        .unwrap_or_else(|| ApiError::invalid(at("obj"), "too large")),
                    super::DecodeError::Invalid(r) => ApiError::invalid(at("obj"), r),
                })?;
                return Object::mesh(3, coords, faces.into()).map_err(core);
            }
            if let Some(text) = obj.get("ply") {
                only(obj, &["ply"], field)?;
                let text = text
                    .as_str()
                    .ok_or_else(|| ApiError::invalid(at("ply"), "expected PLY text or base64"))?;
                // ASCII PLY as it is; binary PLY as base64.
                let bytes = if text.starts_with("ply") {
                    text.as_bytes().to_vec()
                } else {
                    base64::engine::general_purpose::STANDARD
                        .decode(text.trim())
                        .map_err(|e| {
                            ApiError::invalid(
                                at("ply"),
                                format!("neither PLY text nor base64: {e}"),
                            )
                        })?
                };
                let (coords, faces) =
                    super::ply::parse(&bytes, max_values).map_err(|r| match r {
                        super::DecodeError::TooLarge(n) => within(n, max_values, &at("ply"))
                            .err()
                            .unwrap_or_else(|| ApiError::invalid(at("ply"), "too large")),
                        super::DecodeError::Invalid(r) => ApiError::invalid(at("ply"), r),
                    })?;
                return Object::mesh(3, coords, faces.into()).map_err(core);
            }
            only(obj, &["vertices", "faces"], field)?;
            let (dim, flat) = points(req(obj, "vertices", field)?, &at("vertices"), &[2, 3])?;
            let faces = faces(req(obj, "faces", field)?, &at("faces"))?;
            Object::mesh(dim, flat, faces.into()).map_err(core)
        }
    }
}

/// The JSON form of flat values of `shape`.
pub fn encode(shape: &Shape, values: &[f64]) -> Value {
    match shape {
        Shape::Vector { .. } => json!({ "values": values }),
        Shape::Image {
            width,
            height,
            channels,
        } => json!({ "width": width, "height": height, "channels": channels, "pixels": values }),
        Shape::Polygon { .. } => json!({ "points": values.chunks(2).collect::<Vec<_>>() }),
        Shape::Mesh { dim, faces, .. } => json!({
            "vertices": values.chunks(*dim).collect::<Vec<_>>(),
            "faces": faces.as_ref(),
        }),
    }
}

fn req<'a>(obj: &'a Map<String, Value>, key: &str, field: &str) -> ApiResult<&'a Value> {
    obj.get(key)
        .ok_or_else(|| ApiError::invalid(format!("{field}.{key}"), "is required"))
}

fn only(obj: &Map<String, Value>, allowed: &[&str], field: &str) -> ApiResult<()> {
    match obj.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(ApiError::invalid(
            format!("{field}.{k}"),
            format!("unknown field; expected {}", allowed.join(", ")),
        )),
        None => Ok(()),
    }
}

fn count(v: &Value, field: &str) -> ApiResult<usize> {
    v.as_u64()
        .and_then(|x| usize::try_from(x).ok())
        .ok_or_else(|| ApiError::invalid(field, "expected a non-negative integer"))
}

fn number(v: &Value, field: impl FnOnce() -> String) -> ApiResult<f64> {
    v.as_f64()
        .ok_or_else(|| ApiError::invalid(field(), "expected a number"))
}

fn numbers(v: &Value, field: &str) -> ApiResult<Vec<f64>> {
    let arr = v
        .as_array()
        .ok_or_else(|| ApiError::invalid(field, "expected an array of numbers"))?;
    arr.iter()
        .enumerate()
        .map(|(i, x)| number(x, || format!("{field}[{i}]")))
        .collect()
}

/// An array of points of one of the `dims`; all points the same dimension.
fn points(v: &Value, field: &str, dims: &[usize]) -> ApiResult<(usize, Vec<f64>)> {
    let arr = v
        .as_array()
        .ok_or_else(|| ApiError::invalid(field, "expected an array of points"))?;
    let first = arr
        .first()
        .and_then(Value::as_array)
        .map(Vec::len)
        .unwrap_or(dims[0]);
    if !dims.contains(&first) {
        return Err(ApiError::invalid(
            format!("{field}[0]"),
            format!(
                "expected a point of {} coordinates, got {first}",
                dims_text(dims)
            ),
        ));
    }
    let mut flat = Vec::with_capacity(arr.len() * first);
    for (i, p) in arr.iter().enumerate() {
        let p = p.as_array().ok_or_else(|| {
            ApiError::invalid(
                format!("{field}[{i}]"),
                "expected a point (array of numbers)",
            )
        })?;
        if p.len() != first {
            return Err(ApiError::invalid(
                format!("{field}[{i}]"),
                format!(
                    "expected {first} coordinates like the first point, got {}",
                    p.len()
                ),
            ));
        }
        for (j, x) in p.iter().enumerate() {
            flat.push(number(x, || format!("{field}[{i}][{j}]"))?);
        }
    }
    Ok((first, flat))
}

fn dims_text(dims: &[usize]) -> String {
    dims.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" or ")
}

fn faces(v: &Value, field: &str) -> ApiResult<Vec<[u32; 3]>> {
    let arr = v
        .as_array()
        .ok_or_else(|| ApiError::invalid(field, "expected an array of triangles"))?;
    arr.iter()
        .enumerate()
        .map(|(i, f)| {
            let bad = || ApiError::invalid(format!("{field}[{i}]"), "expected 3 vertex indices");
            let f = f.as_array().filter(|f| f.len() == 3).ok_or_else(bad)?;
            let mut out = [0u32; 3];
            for (o, x) in out.iter_mut().zip(f) {
                *o = x
                    .as_u64()
                    .and_then(|x| u32::try_from(x).ok())
                    .ok_or_else(bad)?;
            }
            Ok(out)
        })
        .collect()
}

/// Shape metadata stored with a space (sizes and faces), as JSON.
pub fn shape_to_json(shape: &Shape) -> Value {
    match shape {
        Shape::Vector { len } => json!({ "len": len }),
        Shape::Image {
            width,
            height,
            channels,
        } => json!({ "width": width, "height": height, "channels": channels }),
        Shape::Polygon { points } => json!({ "points": points }),
        Shape::Mesh {
            dim,
            vertices,
            faces,
        } => json!({ "dim": dim, "vertices": vertices, "faces": faces.as_ref() }),
    }
}

/// The inverse of [`shape_to_json`].
pub fn shape_from_json(kind: Kind, v: &Value) -> Option<Shape> {
    let n = |k: &str| v.get(k).and_then(Value::as_u64).map(|x| x as usize);
    Some(match kind {
        Kind::Vector => Shape::Vector { len: n("len")? },
        Kind::Image => Shape::Image {
            width: n("width")?,
            height: n("height")?,
            channels: n("channels")?,
        },
        Kind::Polygon => Shape::Polygon {
            points: n("points")?,
        },
        Kind::Mesh => {
            let faces: Vec<[u32; 3]> = serde_json::from_value(v.get("faces")?.clone()).ok()?;
            Shape::Mesh {
                dim: n("dim")?,
                vertices: n("vertices")?,
                faces: Arc::from(faces),
            }
        }
    })
}
