//! Object kinds and their flat f64 representation (seed 5.1: the object set Ω).
//!
//! Every object is a [`Shape`] (what the numbers mean) plus a flat vector of
//! f64 values. Morphs and distances work on the flat values; the shape says
//! how many there are and, for meshes, which faces connect the vertices.

use std::sync::Arc;

use crate::error::{CoreError, Result};

/// Largest magnitude accepted for any value. Squares of larger numbers would
/// overflow in the l2 distance and in Gram matrices, so they are refused at the
/// door instead of turning into infinities deep inside an analysis.
pub const MAX_ABS_VALUE: f64 = 1e150;

/// The most landmarks an image carries: the `warp` morph's triangulation and
/// thin-plate systems grow with them, and face templates use 68 to 189.
pub const MAX_LANDMARKS: usize = 4096;

crate::named_enum! {
    /// The four kinds of object.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum Kind {
        /// d numbers.
        Vector = "vector",
        /// width x height x channels, row-major, channels interleaved.
        Image = "image",
        /// A closed 2-D polygon of N points.
        Polygon = "polygon",
        /// V vertices in 2-D or 3-D and triangle faces.
        Mesh = "mesh",
    }
}

/// What the flat values of an object mean.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// `len` numbers.
    Vector { len: usize },
    /// `width * height * channels` numbers, nominally in 0..1, followed by
    /// `2 * landmarks` numbers: the landmarks' x and y in pixel units, where
    /// the image spans [0, width] x [0, height] and pixel (i, j) has its
    /// centre at (i + 0.5, j + 0.5). Landmarks are what the `warp` morph
    /// moves; other morphs treat them as values like the pixels.
    Image {
        width: usize,
        height: usize,
        channels: usize,
        landmarks: usize,
    },
    /// `points` 2-D points, x and y interleaved; the last point connects to
    /// the first.
    Polygon { points: usize },
    /// `vertices` points of `dim` (2 or 3) coordinates, interleaved, and the
    /// triangles that connect them. Faces are shared (`Arc`) because every
    /// object of a space has the same connectivity (seed 5.6).
    Mesh {
        dim: usize,
        vertices: usize,
        faces: Arc<[[u32; 3]]>,
    },
}

impl Shape {
    /// The kind of object this shape describes.
    pub fn kind(&self) -> Kind {
        match self {
            Shape::Vector { .. } => Kind::Vector,
            Shape::Image { .. } => Kind::Image,
            Shape::Polygon { .. } => Kind::Polygon,
            Shape::Mesh { .. } => Kind::Mesh,
        }
    }

    /// Number of f64 values an object of this shape holds.
    pub fn len(&self) -> usize {
        match self {
            Shape::Vector { len } => *len,
            Shape::Image {
                width,
                height,
                channels,
                landmarks,
            } => width * height * channels + 2 * landmarks,
            Shape::Polygon { points } => 2 * points,
            Shape::Mesh { dim, vertices, .. } => dim * vertices,
        }
    }

    /// For an image, `(width, height, channels)` and the number of pixel
    /// values, which come before any landmarks; `None` for other shapes.
    pub fn pixels(&self) -> Option<((usize, usize, usize), usize)> {
        match self {
            Shape::Image {
                width,
                height,
                channels,
                ..
            } => Some(((*width, *height, *channels), width * height * channels)),
            _ => None,
        }
    }

    /// The number of landmarks (0 for any shape but a landmarked image).
    pub fn landmarks(&self) -> usize {
        match self {
            Shape::Image { landmarks, .. } => *landmarks,
            _ => 0,
        }
    }

    /// True when the shape holds no values (never true for a validated shape).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks the shape on its own: sizes that make sense, faces in range.
    pub fn validate(&self) -> Result<()> {
        match self {
            Shape::Vector { len } => {
                if *len == 0 {
                    return Err(CoreError::invalid(
                        "values",
                        "a vector needs at least 1 number",
                    ));
                }
            }
            Shape::Image {
                width,
                height,
                channels,
                landmarks,
            } => {
                if *landmarks > MAX_LANDMARKS {
                    return Err(CoreError::invalid(
                        "landmarks",
                        format!("at most {MAX_LANDMARKS} landmarks, got {landmarks}"),
                    ));
                }
                if *width == 0 || *height == 0 {
                    return Err(CoreError::invalid(
                        if *width == 0 { "width" } else { "height" },
                        "an image needs a width and height of at least 1",
                    ));
                }
                if !matches!(channels, 1 | 3 | 4) {
                    return Err(CoreError::invalid(
                        "channels",
                        format!("must be 1, 3 or 4, got {channels}"),
                    ));
                }
                width
                    .checked_mul(*height)
                    .and_then(|p| p.checked_mul(*channels))
                    .ok_or_else(|| CoreError::invalid("width", "image size overflows"))?;
            }
            Shape::Polygon { points } => {
                if *points < 3 {
                    return Err(CoreError::invalid(
                        "points",
                        format!("a polygon needs at least 3 points, got {points}"),
                    ));
                }
            }
            Shape::Mesh {
                dim,
                vertices,
                faces,
            } => {
                if !matches!(dim, 2 | 3) {
                    return Err(CoreError::invalid(
                        "vertices",
                        format!("vertices must have 2 or 3 coordinates, got {dim}"),
                    ));
                }
                if *vertices < 3 {
                    return Err(CoreError::invalid(
                        "vertices",
                        format!("a mesh needs at least 3 vertices, got {vertices}"),
                    ));
                }
                if faces.is_empty() {
                    return Err(CoreError::invalid("faces", "a mesh needs at least 1 face"));
                }
                for (f, face) in faces.iter().enumerate() {
                    for &v in face {
                        if v as usize >= *vertices {
                            return Err(CoreError::invalid(
                                format!("faces[{f}]"),
                                format!("vertex index {v} is out of range (mesh has {vertices} vertices)"),
                            ));
                        }
                    }
                    if face[0] == face[1] || face[1] == face[2] || face[0] == face[2] {
                        return Err(CoreError::invalid(
                            format!("faces[{f}]"),
                            format!("repeats a vertex: {face:?}"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Explains how `other` differs from `self`, or `None` when both are equal.
    /// Used to name the mismatch when bases of one space disagree.
    pub fn mismatch(&self, other: &Shape) -> Option<(String, String)> {
        if self.kind() != other.kind() {
            return Some((
                "kind".into(),
                format!(
                    "expected kind `{}`, got `{}` (kinds cannot be mixed)",
                    self.kind(),
                    other.kind()
                ),
            ));
        }
        match (self, other) {
            (
                Shape::Image {
                    landmarks, ..
                },
                Shape::Image {
                    landmarks: l2, ..
                },
            ) if self.pixels() == other.pixels() && landmarks != l2 => Some((
                "landmarks".into(),
                format!("expected {landmarks} landmarks, got {l2}; every image of a space has the same landmarks in the same order"),
            )),
            (
                Shape::Image {
                    width,
                    height,
                    channels,
                    ..
                },
                Shape::Image {
                    width: w2,
                    height: h2,
                    channels: c2,
                    ..
                },
            ) if (width, height, channels) != (w2, h2, c2) => Some((
                // The first dimension that differs, so that an RGB PNG on a
                // grey space is reported at `channels`, not at `width`.
                if width != w2 {
                    "width"
                } else if height != h2 {
                    "height"
                } else {
                    "channels"
                }
                .into(),
                format!("expected a {width}x{height} image with {channels} channels, got {w2}x{h2} with {c2}"),
            )),
            (
                Shape::Mesh {
                    dim,
                    vertices,
                    faces,
                },
                Shape::Mesh {
                    dim: d2,
                    vertices: v2,
                    faces: f2,
                },
            ) => {
                if dim != d2 {
                    Some(("vertices".into(), format!("expected {dim}-D vertices, got {d2}-D")))
                } else if vertices != v2 {
                    Some(("vertices".into(), format!("expected {vertices} vertices, got {v2}")))
                } else if faces != f2 {
                    let at = faces
                        .iter()
                        .zip(f2.iter())
                        .position(|(a, b)| a != b)
                        .unwrap_or(faces.len().min(f2.len()));
                    Some((
                        "faces".into(),
                        format!(
                            "faces differ from the first base's (first difference at face {at}); all meshes of a space share one connectivity"
                        ),
                    ))
                } else {
                    None
                }
            }
            _ if self.len() != other.len() => Some((
                match self.kind() {
                    Kind::Polygon => "points".into(),
                    _ => "values".into(),
                },
                format!("expected {} numbers, got {}", self.len(), other.len()),
            )),
            _ => None,
        }
    }
}

/// One object of Ω: a shape and its flat values.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    shape: Shape,
    values: Vec<f64>,
}

impl Object {
    /// Builds and validates an object: the shape must make sense, the value
    /// count match it, and every value be finite and at most [`MAX_ABS_VALUE`].
    pub fn new(shape: Shape, values: Vec<f64>) -> Result<Self> {
        shape.validate()?;
        check_values(&shape, &values)?;
        Ok(Object { shape, values })
    }

    /// A vector object.
    pub fn vector(values: Vec<f64>) -> Result<Self> {
        Object::new(Shape::Vector { len: values.len() }, values)
    }

    /// An image object, row-major with interleaved channels.
    pub fn image(width: usize, height: usize, channels: usize, pixels: Vec<f64>) -> Result<Self> {
        Object::image_with_landmarks(width, height, channels, pixels, &[])
    }

    /// An image object with landmarks in pixel units (see [`Shape::Image`]).
    pub fn image_with_landmarks(
        width: usize,
        height: usize,
        channels: usize,
        mut pixels: Vec<f64>,
        landmarks: &[[f64; 2]],
    ) -> Result<Self> {
        let shape = Shape::Image {
            width,
            height,
            channels,
            landmarks: landmarks.len(),
        };
        shape.validate()?;
        // The pixel count is checked before the landmarks join the values,
        // so that a short pixel array is reported at `pixels`.
        if pixels.len() != width * height * channels {
            return Err(CoreError::invalid(
                "pixels",
                format!(
                    "expected {} numbers, got {}",
                    width * height * channels,
                    pixels.len()
                ),
            ));
        }
        pixels.extend(landmarks.iter().flatten());
        Object::new(shape, pixels)
    }

    /// The landmarks of an image, as points (empty for other kinds).
    pub fn landmarks(&self) -> Vec<[f64; 2]> {
        landmarks_of(&self.shape, &self.values)
    }

    /// A closed polygon from its points.
    pub fn polygon(points: &[[f64; 2]]) -> Result<Self> {
        Object::new(
            Shape::Polygon {
                points: points.len(),
            },
            points.iter().flatten().copied().collect(),
        )
    }

    /// A mesh from interleaved coordinates of dimension `dim`.
    pub fn mesh(dim: usize, coordinates: Vec<f64>, faces: Arc<[[u32; 3]]>) -> Result<Self> {
        if dim == 0 || coordinates.len() % dim != 0 {
            return Err(CoreError::invalid(
                "vertices",
                format!(
                    "{} coordinates do not split into {dim}-D vertices",
                    coordinates.len()
                ),
            ));
        }
        Object::new(
            Shape::Mesh {
                dim,
                vertices: coordinates.len() / dim,
                faces,
            },
            coordinates,
        )
    }

    /// The object's shape.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The object's kind.
    pub fn kind(&self) -> Kind {
        self.shape.kind()
    }

    /// The flat values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Takes the flat values out.
    pub fn into_values(self) -> Vec<f64> {
        self.values
    }

    /// Builds an object of a shape already validated elsewhere (the space's),
    /// checking only the values.
    pub(crate) fn from_parts(shape: Shape, values: Vec<f64>) -> Self {
        debug_assert_eq!(shape.len(), values.len());
        Object { shape, values }
    }
}

/// Checks the value count and that every value is finite and bounded.
pub fn check_values(shape: &Shape, values: &[f64]) -> Result<()> {
    check_values_from(shape, values, 0)
}

/// `check_values` with the magnitudes of `values[..from]` left to the
/// caller: the least-squares pass checks them as it reads them, so that a
/// big target is read once (see `kernels::project_blocks`). The count and
/// the landmarks are checked here all the same.
pub(crate) fn check_values_from(shape: &Shape, values: &[f64], from: usize) -> Result<()> {
    if values.len() != shape.len() {
        let field = match shape.kind() {
            Kind::Vector => "values",
            Kind::Image => "pixels",
            Kind::Polygon => "points",
            Kind::Mesh => "vertices",
        };
        return Err(CoreError::invalid(
            field,
            format!("expected {} numbers, got {}", shape.len(), values.len()),
        ));
    }
    let from = from.min(values.len());
    if let Some(i) = crate::kernels::first_beyond(&values[from..], MAX_ABS_VALUE).map(|i| from + i)
    {
        let field = match shape.pixels() {
            Some((_, p)) if i >= p => format!("landmarks[{}][{}]", (i - p) / 2, (i - p) % 2),
            _ => field_of(shape, i),
        };
        let reason = if values[i].is_finite() {
            format!(
                "{} exceeds the largest accepted magnitude {MAX_ABS_VALUE:e}",
                values[i]
            )
        } else {
            "numbers must be finite".to_string()
        };
        return Err(CoreError::invalid(field, reason));
    }
    if let Some(((w, h, _), p)) = shape.pixels() {
        for (j, l) in values[p..].chunks_exact(2).enumerate() {
            if !(0.0..=w as f64).contains(&l[0]) || !(0.0..=h as f64).contains(&l[1]) {
                return Err(CoreError::invalid(
                    format!("landmarks[{j}]"),
                    format!(
                        "({}, {}) lies outside the {w}x{h} image (landmarks are in pixel units, in [0, {w}] x [0, {h}])",
                        l[0], l[1]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The landmarks of flat image values of `shape`, as points.
pub fn landmarks_of(shape: &Shape, values: &[f64]) -> Vec<[f64; 2]> {
    match shape.pixels() {
        Some((_, p)) => values[p..].chunks_exact(2).map(|l| [l[0], l[1]]).collect(),
        None => Vec::new(),
    }
}

/// The field path of flat value `i` of `shape` (not a landmark).
fn field_of(shape: &Shape, i: usize) -> String {
    match shape.kind() {
        Kind::Vector => format!("values[{i}]"),
        Kind::Image => format!("pixels[{i}]"),
        Kind::Polygon => format!("points[{}][{}]", i / 2, i % 2),
        Kind::Mesh => match shape {
            Shape::Mesh { dim, .. } => format!("vertices[{}][{}]", i / dim, i % dim),
            _ => unreachable!("mesh kind has mesh shape"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_shapes_and_names_the_field() {
        let e = Object::image(2, 2, 2, vec![0.0; 8]).unwrap_err();
        assert!(
            matches!(e, CoreError::Invalid { ref field, .. } if field == "channels"),
            "{e}"
        );
        let e = Object::polygon(&[[0.0, 0.0], [1.0, 0.0]]).unwrap_err();
        assert!(e.to_string().contains("at least 3 points"), "{e}");
        let e = Object::vector(vec![1.0, f64::NAN]).unwrap_err();
        assert_eq!(e, CoreError::invalid("values[1]", "numbers must be finite"));
        let faces: Arc<[[u32; 3]]> = vec![[0, 1, 3]].into();
        let e = Object::mesh(2, vec![0.0; 6], faces).unwrap_err();
        assert!(
            matches!(e, CoreError::Invalid { ref field, .. } if field == "faces[0]"),
            "{e}"
        );
        let e = Object::image(1, 1, 3, vec![0.0, 1.0]).unwrap_err();
        assert!(e.to_string().contains("expected 3 numbers, got 2"), "{e}");
    }

    #[test]
    fn mismatch_names_what_differs() {
        let a = Object::vector(vec![1.0, 2.0]).unwrap();
        let b = Object::vector(vec![1.0, 2.0, 3.0]).unwrap();
        let p = Object::polygon(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
        assert!(a.shape().mismatch(a.shape()).is_none());
        assert!(a
            .shape()
            .mismatch(b.shape())
            .unwrap()
            .1
            .contains("expected 2 numbers, got 3"));
        assert_eq!(a.shape().mismatch(p.shape()).unwrap().0, "kind");
        let f1: Arc<[[u32; 3]]> = vec![[0, 1, 2]].into();
        let f2: Arc<[[u32; 3]]> = vec![[0, 2, 1]].into();
        let m1 = Object::mesh(2, vec![0.0; 6], f1).unwrap();
        let m2 = Object::mesh(2, vec![0.0; 6], f2).unwrap();
        assert_eq!(m1.shape().mismatch(m2.shape()).unwrap().0, "faces");
        let image = |w, h, c| Object::image(w, h, c, vec![0.0; w * h * c]).unwrap();
        let grey = image(4, 4, 1);
        for (other, field) in [
            (image(4, 4, 3), "channels"),
            (image(5, 4, 1), "width"),
            (image(4, 5, 3), "height"),
        ] {
            assert_eq!(grey.shape().mismatch(other.shape()).unwrap().0, field);
        }
    }
}
