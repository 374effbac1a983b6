//! The store's own format for what it keeps as documents: shapes, analysis
//! options, basis quality and alignments. It is versioned (`"v": 1`) and
//! independent of the public JSON codec, so that a change of the API's JSON
//! never breaks stored rows, and a stored row that does not read is an
//! error (`Corrupt`), never a silent default.
//!
//! Version 1 has the fields the service wrote before the format had a
//! version of its own; a document without `v` is read as version 1.

use std::sync::Arc;

use morphspace_core::align::Alignment;
use morphspace_core::analysis::Options;
use morphspace_core::{Kind, Quality, Shape};
use serde::{Deserialize, Serialize};

use super::StoreError;

/// The version written now.
const VERSION: u32 = 1;

fn version_one() -> u32 {
    1
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeDoc {
    #[serde(default = "version_one")]
    v: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    len: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    width: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    height: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    channels: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    landmarks: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    points: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dim: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    vertices: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    faces: Option<Vec<[u32; 3]>>,
}

fn corrupt(what: &str, why: impl std::fmt::Display) -> StoreError {
    StoreError::Corrupt(format!("stored {what}: {why}"))
}

fn check_version(what: &str, v: u32) -> Result<(), StoreError> {
    if v == VERSION {
        Ok(())
    } else {
        Err(corrupt(what, format!("unknown format version {v}")))
    }
}

/// A shape as the store keeps it.
pub fn shape_to_doc(shape: &Shape) -> String {
    let mut d = ShapeDoc {
        v: VERSION,
        len: None,
        width: None,
        height: None,
        channels: None,
        landmarks: None,
        points: None,
        dim: None,
        vertices: None,
        faces: None,
    };
    match shape {
        Shape::Vector { len } => d.len = Some(*len),
        Shape::Image {
            width,
            height,
            channels,
            landmarks,
        } => {
            d.width = Some(*width);
            d.height = Some(*height);
            d.channels = Some(*channels);
            // Written only when there are landmarks, so that the documents of
            // images without stay as they were.
            d.landmarks = (*landmarks > 0).then_some(*landmarks);
        }
        Shape::Polygon { points } => d.points = Some(*points),
        Shape::Mesh {
            dim,
            vertices,
            faces,
        } => {
            d.dim = Some(*dim);
            d.vertices = Some(*vertices);
            d.faces = Some(faces.to_vec());
        }
    }
    serde_json::to_string(&d).expect("a shape serialises")
}

/// The inverse of [`shape_to_doc`], for a space of `kind`.
pub fn shape_from_doc(kind: Kind, doc: &str) -> Result<Shape, StoreError> {
    let d: ShapeDoc = serde_json::from_str(doc).map_err(|e| corrupt("shape", e))?;
    check_version("shape", d.v)?;
    let need =
        |x: Option<usize>, name: &str| x.ok_or_else(|| corrupt("shape", format!("no {name}")));
    Ok(match kind {
        Kind::Vector => Shape::Vector {
            len: need(d.len, "len")?,
        },
        Kind::Image => Shape::Image {
            width: need(d.width, "width")?,
            height: need(d.height, "height")?,
            channels: need(d.channels, "channels")?,
            landmarks: d.landmarks.unwrap_or(0),
        },
        Kind::Polygon => Shape::Polygon {
            points: need(d.points, "points")?,
        },
        Kind::Mesh => Shape::Mesh {
            dim: need(d.dim, "dim")?,
            vertices: need(d.vertices, "vertices")?,
            faces: Arc::from(d.faces.ok_or_else(|| corrupt("shape", "no faces"))?),
        },
    })
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptionsDoc {
    #[serde(default = "version_one")]
    v: u32,
    tolerance: f64,
    max_evaluations: u64,
    max_seconds: f64,
    max_cycles: u64,
    refine: bool,
    initial_temperature: Option<f64>,
    cooling: f64,
    seed: u64,
    range: [f64; 2],
    /// Absent in rows written before gauss_newton had restarts.
    #[serde(default = "default_restarts")]
    restarts: u64,
}

fn default_restarts() -> u64 {
    Options::default().restarts
}

/// Analysis options as the store keeps them (every field, defaults filled).
pub fn options_to_doc(o: &Options) -> String {
    serde_json::to_string(&OptionsDoc {
        v: VERSION,
        tolerance: o.tolerance,
        max_evaluations: o.max_evaluations,
        max_seconds: o.max_seconds,
        max_cycles: o.max_cycles,
        refine: o.refine,
        initial_temperature: o.initial_temperature,
        cooling: o.cooling,
        seed: o.seed,
        range: [o.range.0, o.range.1],
        restarts: o.restarts,
    })
    .expect("options serialise")
}

/// The inverse of [`options_to_doc`]: a missing or mistyped field is an
/// error, so a corrupt row never runs with defaults.
pub fn options_from_doc(doc: &str) -> Result<Options, StoreError> {
    let d: OptionsDoc = serde_json::from_str(doc).map_err(|e| corrupt("options", e))?;
    check_version("options", d.v)?;
    Ok(Options {
        tolerance: d.tolerance,
        max_evaluations: d.max_evaluations,
        max_seconds: d.max_seconds,
        max_cycles: d.max_cycles,
        refine: d.refine,
        initial_temperature: d.initial_temperature,
        cooling: d.cooling,
        seed: d.seed,
        range: (d.range[0], d.range[1]),
        restarts: d.restarts,
    })
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct QualityDoc {
    #[serde(default = "version_one")]
    v: u32,
    singular_values: Vec<Option<f64>>,
    /// `null` where the ratio is not a number (no non-zero singular value).
    condition_ratio: Option<f64>,
    rank: usize,
    independent: bool,
}

/// A basis quality as the store keeps it.
pub fn quality_to_doc(q: &Quality) -> String {
    let finite = |x: f64| x.is_finite().then_some(x);
    serde_json::to_string(&QualityDoc {
        v: VERSION,
        singular_values: q.singular_values.iter().map(|&x| finite(x)).collect(),
        condition_ratio: finite(q.condition_ratio),
        rank: q.rank,
        independent: q.independent,
    })
    .expect("quality serialises")
}

/// The inverse of [`quality_to_doc`].
pub fn quality_from_doc(doc: &str) -> Result<Quality, StoreError> {
    let d: QualityDoc = serde_json::from_str(doc).map_err(|e| corrupt("quality", e))?;
    check_version("quality", d.v)?;
    Ok(Quality {
        singular_values: d
            .singular_values
            .into_iter()
            .map(|x| x.unwrap_or(f64::NAN))
            .collect(),
        condition_ratio: d.condition_ratio.unwrap_or(f64::NAN),
        rank: d.rank,
        independent: d.independent,
    })
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AlignmentDoc {
    rotation: Vec<Vec<f64>>,
    translation: Vec<f64>,
}

/// Alignments as the store keeps them (a list, one per base).
pub fn alignment_to_doc(a: &[Alignment]) -> String {
    let docs: Vec<AlignmentDoc> = a
        .iter()
        .map(|t| AlignmentDoc {
            rotation: t.rotation.clone(),
            translation: t.translation.clone(),
        })
        .collect();
    serde_json::to_string(&docs).expect("alignments serialise")
}

/// The inverse of [`alignment_to_doc`].
pub fn alignment_from_doc(doc: &str) -> Result<Vec<Alignment>, StoreError> {
    let docs: Vec<AlignmentDoc> = serde_json::from_str(doc).map_err(|e| corrupt("alignment", e))?;
    Ok(docs
        .into_iter()
        .map(|d| Alignment {
            rotation: d.rotation,
            translation: d.translation,
        })
        .collect())
}

/// f64 values as a little-endian blob (bit-exact round trip).
pub fn to_blob(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// `bytes` in lower-case hexadecimal, as the databases' `decode(.., 'hex')`
/// and `unhex` read it back.
pub fn hex(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut out = Vec::with_capacity(bytes.len() * 2);
    for b in bytes {
        out.push(DIGITS[(b >> 4) as usize]);
        out.push(DIGITS[(b & 15) as usize]);
    }
    String::from_utf8(out).expect("hex digits are ASCII")
}

/// The bytes of [`to_blob`] without a copy where the machine is
/// little-endian (as every target we build for is): registering a space of
/// hundreds of MB no longer doubles its memory on the way to the database.
pub fn blob_view(values: &[f64]) -> std::borrow::Cow<'_, [u8]> {
    if cfg!(target_endian = "little") {
        std::borrow::Cow::Borrowed(bytemuck::cast_slice(values))
    } else {
        std::borrow::Cow::Owned(to_blob(values))
    }
}

/// The inverse of [`to_blob`]; a length that is not a multiple of 8 is
/// corrupt.
pub fn from_blob(bytes: &[u8]) -> Result<Vec<f64>, StoreError> {
    if bytes.len() % 8 != 0 {
        return Err(corrupt("values", format!("{} bytes", bytes.len())));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
        .collect())
}

/// `job_targets.encoding` of values stored as [`to_blob`] makes them.
pub const F64: &str = "f64";
/// `job_targets.encoding` of values k / 65535 stored as the 16-bit levels
/// k, little-endian: what every PNG decodes to (`codec::png`).
pub const LEVELS16: &str = "u16/65535";

/// A big target as it is stored: as 16-bit levels when every value is
/// exactly k / 65535 for an integer k in 0..=65535 (2 bytes a value, not 8:
/// an image target's commit writes and flushes a quarter of the bytes),
/// else as f64s. Exact either way: a value is stored as its level only if
/// the level reads back to the same bits.
pub fn target_blob(values: &[f64]) -> (Vec<u8>, &'static str) {
    let mut levels = Vec::with_capacity(values.len() * 2);
    for &v in values {
        let k = (v * 65535.0).round();
        // The check is on the level as it reads back, `k as u16` (so -0.0,
        // whose level reads back as +0.0, stays f64).
        let level = k as u16;
        if !(0.0..=65535.0).contains(&k) || (level as f64 / 65535.0).to_bits() != v.to_bits() {
            return (to_blob(values), F64);
        }
        levels.extend_from_slice(&level.to_le_bytes());
    }
    (levels, LEVELS16)
}

/// The inverse of [`target_blob`].
pub fn target_from_blob(bytes: &[u8], encoding: &str) -> Result<Vec<f64>, StoreError> {
    match encoding {
        F64 => from_blob(bytes),
        LEVELS16 if bytes.len() % 2 == 0 => Ok(bytes
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]) as f64 / 65535.0)
            .collect()),
        _ => Err(corrupt(
            "target",
            format!("{} bytes as `{encoding}`", bytes.len()),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_of_png_levels_are_stored_in_two_bytes_a_value_and_read_back_exactly() {
        // As `codec::png::decode` makes them.
        let levels: Vec<f64> = [0u16, 1, 2, 32767, 65534, 65535]
            .iter()
            .map(|&x| x as f64 / 65535.0)
            .collect();
        let (blob, enc) = target_blob(&levels);
        assert_eq!((blob.len(), enc), (12, LEVELS16));
        let back = target_from_blob(&blob, enc).unwrap();
        assert!(back
            .iter()
            .zip(&levels)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        // Anything else, even one value off by an ulp, or -0.0, stays f64.
        let mut off = levels.clone();
        off[3] = f64::from_bits(off[3].to_bits() + 1);
        for other in [
            off,
            vec![-0.0],
            vec![1.5],
            vec![-1.0 / 65535.0],
            vec![f64::NAN],
        ] {
            let (blob, enc) = target_blob(&other);
            assert_eq!(enc, F64);
            let back = target_from_blob(&blob, enc).unwrap();
            assert!(back
                .iter()
                .zip(&other)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
        assert!(target_from_blob(&[0; 3], LEVELS16).is_err());
        assert!(target_from_blob(&[0; 8], "zstd").is_err());
    }

    #[test]
    fn the_blob_view_is_the_blob() {
        let v = [1.5, -0.0, f64::MIN_POSITIVE, 1e300];
        assert_eq!(blob_view(&v).as_ref(), to_blob(&v).as_slice());
        assert_eq!(from_blob(&to_blob(&v)).unwrap(), v);
        assert!(from_blob(&[0; 7]).is_err());
    }

    #[test]
    fn shapes_round_trip_and_documents_of_before_the_version_read_as_version_one() {
        let shapes = [
            Shape::Vector { len: 3 },
            Shape::Image {
                width: 2,
                height: 3,
                channels: 4,
                landmarks: 0,
            },
            Shape::Image {
                width: 2,
                height: 3,
                channels: 1,
                landmarks: 5,
            },
            Shape::Polygon { points: 5 },
            Shape::Mesh {
                dim: 3,
                vertices: 3,
                faces: Arc::from(vec![[0, 1, 2]]),
            },
        ];
        for s in shapes {
            assert_eq!(shape_from_doc(s.kind(), &shape_to_doc(&s)).unwrap(), s);
        }
        // As the public codec wrote them before this format existed.
        assert_eq!(
            shape_from_doc(Kind::Mesh, r#"{"dim":2,"vertices":3,"faces":[[0,1,2]]}"#).unwrap(),
            Shape::Mesh {
                dim: 2,
                vertices: 3,
                faces: Arc::from(vec![[0, 1, 2]]),
            }
        );
        assert!(shape_from_doc(Kind::Vector, r#"{"v":2,"len":3}"#).is_err());
        assert!(shape_from_doc(Kind::Image, r#"{"len":3}"#).is_err());
    }

    #[test]
    fn options_round_trip_and_a_corrupt_row_is_an_error_not_the_defaults() {
        let o = Options {
            seed: 7,
            initial_temperature: Some(0.5),
            range: (-2.0, 3.0),
            restarts: 5,
            ..Options::default()
        };
        assert_eq!(options_from_doc(&options_to_doc(&o)).unwrap(), o);
        // A row written before restarts existed reads with the default.
        let mut old: serde_json::Value = serde_json::from_str(&options_to_doc(&o)).unwrap();
        old.as_object_mut().unwrap().remove("restarts");
        let read = options_from_doc(&old.to_string()).unwrap();
        assert_eq!(read.restarts, Options::default().restarts);
        assert!(options_from_doc(r#"{"tolerance":1e-8}"#).is_err());
        assert!(options_from_doc("not json").is_err());
    }

    #[test]
    fn quality_keeps_a_ratio_that_is_not_a_number() {
        let q = Quality {
            singular_values: vec![2.0, 0.0],
            condition_ratio: f64::NAN,
            rank: 1,
            independent: false,
        };
        let back = quality_from_doc(&quality_to_doc(&q)).unwrap();
        assert!(back.condition_ratio.is_nan());
        assert_eq!(back.singular_values, q.singular_values);
        assert_eq!((back.rank, back.independent), (1, false));
    }
}
