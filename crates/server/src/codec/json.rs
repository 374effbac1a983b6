//! The JSON forms of objects, by kind (see openapi.yaml `Object`).

use std::sync::Arc;

use base64::Engine;
use morphspace_core::{Kind, Object, Shape};
use serde_json::{json, Value};

use super::wire::{Bad, Field, ObjectJson};

use crate::error::{ApiError, ApiResult};

/// Decodes one object of `kind` from its JSON form; `field` prefixes errors.
/// The form is taken by value: its number arrays become the object's values
/// without a copy.
/// An object of more than `max_values` numbers is refused with 413 before
/// anything is allocated for it: a PNG by its header, a PLY by its element
/// counts, an OBJ as it is read.
pub fn decode(kind: Kind, v: ObjectJson, field: &str, max_values: usize) -> ApiResult<Object> {
    let object = decode_unchecked(kind, v, field, max_values)?;
    within(object.values().len(), max_values, field)?;
    Ok(object)
}

/// 413 when `count` values are more than `max`.
pub fn within(count: usize, max: usize, field: &str) -> ApiResult<()> {
    if count > max {
        return Err(too_many(count, max, field));
    }
    Ok(())
}

fn too_many(count: usize, max: usize, field: &str) -> ApiError {
    ApiError::too_large(
        field,
        format!("{count} values, more than the {max} an object may hold (--max-object-values)"),
    )
}

/// The problem of an OBJ or PLY file the decoder refused.
fn file_error(e: super::DecodeError, max: usize, field: &str) -> ApiError {
    match e {
        super::DecodeError::TooLarge(n) => too_many(n, max, field),
        super::DecodeError::Invalid(r) => ApiError::invalid(field, r),
    }
}

fn decode_unchecked(
    kind: Kind,
    mut obj: ObjectJson,
    field: &str,
    max_values: usize,
) -> ApiResult<Object> {
    obj.fields.as_ref().ok_or_else(|| {
        ApiError::invalid(field, format!("expected a {kind} object (a JSON object)"))
    })?;
    let at = |k: &str| format!("{field}.{k}");
    let core = |e: morphspace_core::CoreError| ApiError::from(e.within(field));
    match kind {
        Kind::Vector => {
            only(&obj, &["values"], field)?;
            Object::vector(numbers(take(&mut obj, "values", field)?, &at("values"))?).map_err(core)
        }
        Kind::Image => {
            // Landmarks, in either form, follow the pixels.
            let landmarks = match obj.get("landmarks") {
                Some(_) => {
                    let (_, flat) =
                        points(take(&mut obj, "landmarks", field)?, &at("landmarks"), &[2])?;
                    flat.chunks_exact(2).map(|l| [l[0], l[1]]).collect()
                }
                None => Vec::new(),
            };
            if let Some(png) = obj.get("png") {
                only(&obj, &["png", "landmarks"], field)?;
                let b64 = text_of(png)
                    .ok_or_else(|| ApiError::invalid(at("png"), "expected a base64 string"))?;
                let bytes = base64::engine::general_purpose::STANDARD
                    .decode(b64.trim())
                    .map_err(|e| ApiError::invalid(at("png"), format!("not valid base64: {e}")))?;
                let values = super::png::header_values(&bytes)
                    .map_err(|r| ApiError::invalid(at("png"), r))?;
                within(values, max_values, &at("png"))?;
                let image =
                    super::png::decode(&bytes).map_err(|r| ApiError::invalid(at("png"), r))?;
                if landmarks.is_empty() {
                    return Ok(image);
                }
                let ((w, h, c), _) = image.shape().pixels().expect("a PNG decodes to an image");
                return Object::image_with_landmarks(w, h, c, image.into_values(), &landmarks)
                    .map_err(core);
            }
            only(
                &obj,
                &["width", "height", "channels", "pixels", "landmarks"],
                field,
            )?;
            let width = count(req(&obj, "width", field)?, &at("width"))?;
            let height = count(req(&obj, "height", field)?, &at("height"))?;
            let channels = count(req(&obj, "channels", field)?, &at("channels"))?;
            let pixels = numbers(take(&mut obj, "pixels", field)?, &at("pixels"))?;
            Object::image_with_landmarks(width, height, channels, pixels, &landmarks).map_err(core)
        }
        Kind::Polygon => {
            only(&obj, &["points"], field)?;
            let (dim, flat) = points(take(&mut obj, "points", field)?, &at("points"), &[2])?;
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
                only(&obj, &["obj"], field)?;
                let text = text_of(text)
                    .ok_or_else(|| ApiError::invalid(at("obj"), "expected OBJ text"))?;
                let (coords, faces) = super::obj::parse(text, max_values)
                    .map_err(|e| file_error(e, max_values, &at("obj")))?;
                return Object::mesh(3, coords, faces.into()).map_err(core);
            }
            if let Some(text) = obj.get("ply") {
                only(&obj, &["ply"], field)?;
                let text = text_of(text)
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
                let (coords, faces) = super::ply::parse(&bytes, max_values)
                    .map_err(|e| file_error(e, max_values, &at("ply")))?;
                return Object::mesh(3, coords, faces.into()).map_err(core);
            }
            only(&obj, &["vertices", "faces"], field)?;
            let (dim, flat) = points(take(&mut obj, "vertices", field)?, &at("vertices"), &[2, 3])?;
            let faces = faces(req(&obj, "faces", field)?, &at("faces"))?;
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
            landmarks,
        } => {
            let p = width * height * channels;
            let mut v = json!({ "width": width, "height": height, "channels": channels, "pixels": &values[..p] });
            if *landmarks > 0 {
                v["landmarks"] = json!(morphspace_core::object::landmarks_of(shape, values));
            }
            v
        }
        Shape::Polygon { .. } => json!({ "points": values.chunks(2).collect::<Vec<_>>() }),
        Shape::Mesh { dim, faces, .. } => json!({
            "vertices": values.chunks(*dim).collect::<Vec<_>>(),
            "faces": faces.as_ref(),
        }),
    }
}

fn req<'a>(obj: &'a ObjectJson, key: &str, field: &str) -> ApiResult<&'a Field> {
    obj.get(key)
        .ok_or_else(|| ApiError::invalid(format!("{field}.{key}"), "is required"))
}

/// Takes the field `key` out of `obj`, so that its numbers move, not copy.
fn take(obj: &mut ObjectJson, key: &str, field: &str) -> ApiResult<Field> {
    obj.take(key)
        .ok_or_else(|| ApiError::invalid(format!("{field}.{key}"), "is required"))
}

fn only(obj: &ObjectJson, allowed: &[&str], field: &str) -> ApiResult<()> {
    match obj.keys().find(|k| !allowed.contains(k)) {
        Some(k) => Err(ApiError::invalid(
            format!("{field}.{k}"),
            format!("unknown field; expected {}", allowed.join(", ")),
        )),
        None => Ok(()),
    }
}

/// The string of a field, if it is one.
fn text_of(v: &Field) -> Option<&str> {
    match v {
        Field::Other(Value::String(s)) => Some(s),
        _ => None,
    }
}

fn count(v: &Field, field: &str) -> ApiResult<usize> {
    match v {
        Field::Other(x) => x.as_u64().and_then(|x| usize::try_from(x).ok()),
        _ => None,
    }
    .ok_or_else(|| ApiError::invalid(field, "expected a non-negative integer"))
}

/// An array of numbers, taken out of its field.
fn numbers(v: Field, field: &str) -> ApiResult<Vec<f64>> {
    match v {
        Field::Array {
            flat,
            dim: None,
            bad: None,
            ..
        } => Ok(flat),
        Field::Array { bad, dim, .. } => {
            // The first element that is not a number: the misfit, or (in an
            // array of arrays) the first element.
            let i = match (bad, dim) {
                (Some(b), None) => b.index,
                _ => 0,
            };
            Err(ApiError::invalid(
                format!("{field}[{i}]"),
                "expected a number",
            ))
        }
        Field::Other(_) => Err(ApiError::invalid(field, "expected an array of numbers")),
    }
}

/// An array of points of one of the `dims`; all points the same dimension.
fn points(v: Field, field: &str, dims: &[usize]) -> ApiResult<(usize, Vec<f64>)> {
    let Field::Array {
        flat,
        dim,
        len,
        bad,
    } = v
    else {
        return Err(ApiError::invalid(field, "expected an array of points"));
    };
    if len == 0 {
        return Ok((dims[0], Vec::new()));
    }
    let Some(first) = dim else {
        return Err(ApiError::invalid(
            format!("{field}[0]"),
            "expected a point (array of numbers)",
        ));
    };
    if !dims.contains(&first) {
        return Err(ApiError::invalid(
            format!("{field}[0]"),
            format!(
                "expected a point of {} coordinates, got {first}",
                dims_text(dims)
            ),
        ));
    }
    match bad {
        None => Ok((first, flat)),
        Some(Bad {
            index,
            inner: Some(j),
            ..
        }) => Err(ApiError::invalid(
            format!("{field}[{index}][{j}]"),
            "expected a number",
        )),
        Some(Bad {
            index,
            len: Some(n),
            ..
        }) => Err(ApiError::invalid(
            format!("{field}[{index}]"),
            format!("expected {first} coordinates like the first point, got {n}"),
        )),
        Some(Bad { index, .. }) => Err(ApiError::invalid(
            format!("{field}[{index}]"),
            "expected a point (array of numbers)",
        )),
    }
}

fn dims_text(dims: &[usize]) -> String {
    dims.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" or ")
}

fn faces(v: &Field, field: &str) -> ApiResult<Vec<[u32; 3]>> {
    let Field::Array {
        flat,
        dim,
        len,
        bad,
    } = v
    else {
        return Err(ApiError::invalid(field, "expected an array of triangles"));
    };
    if *len == 0 {
        return Ok(Vec::new());
    }
    let bad_face =
        |i: usize| ApiError::invalid(format!("{field}[{i}]"), "expected 3 vertex indices");
    if let Some(b) = bad {
        return Err(bad_face(if *dim == Some(3) { b.index } else { 0 }));
    }
    if *dim != Some(3) {
        return Err(bad_face(0));
    }
    let index = |x: f64| (x >= 0.0 && x.fract() == 0.0 && x <= u32::MAX as f64).then_some(x as u32);
    flat.chunks(3)
        .enumerate()
        .map(|(i, f)| {
            let mut out = [0u32; 3];
            for (o, &x) in out.iter_mut().zip(f) {
                *o = index(x).ok_or_else(|| bad_face(i))?;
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
            landmarks,
        } => {
            json!({ "width": width, "height": height, "channels": channels, "landmarks": landmarks })
        }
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
            // Absent in shapes stored before images had landmarks.
            landmarks: n("landmarks").unwrap_or(0),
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
