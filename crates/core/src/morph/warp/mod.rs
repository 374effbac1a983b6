//! Landmarked image morphs: warp plus cross-dissolve, as face research
//! (Psychomorph, WebMorph) and computational-photography courses build
//! averages, continua and caricatures.
//!
//! m(A, B, t) moves the landmarks to p(t) = (1 - t) pA + t pB, warps A and B
//! so that their landmarks land on p(t), and dissolves the two warps with the
//! weights (1 - s, s), s = t clamped to [0, 1]. So for t outside [0, 1] the
//! shape extrapolates (a caricature) while the texture is the nearer image's,
//! warped: extrapolating the dissolve too would push colours out of range
//! and, in a face, exaggerate lighting rather than shape.
//!
//! The warp is backward: every output pixel centre is mapped into A and B
//! and sampled bilinearly there, the border clamped. Two warp fields:
//! - `warp`: piecewise affine over a Delaunay triangulation of the
//!   landmarks plus the image's corners and edge midpoints (which never
//!   move), triangulated once, from the reference image's landmarks (a
//!   space's B0), and used for every pair: the same triangles in every image
//!   is what makes the warps correspond;
//! - `warp_tps`: the thin-plate spline through the same control points,
//!   smooth across triangle edges, evaluated exactly on a grid and
//!   interpolated bilinearly between. The spline's second derivatives grow
//!   (logarithmically) near its control points, so the grid step is a sixth
//!   of the closest two control points' distance, at most [`TPS_GRID`]
//!   pixels and at least 1 (exact at every pixel): under a third of a pixel
//!   from the exact spline in the tests' large motions, for up to
//!   `TPS_GRID^2` times fewer kernel evaluations.
//!
//! Where the warped triangulation folds over (landmarks that cross on the way
//! from A to B), a pixel covered twice takes the first triangle's value and
//! a pixel no triangle covers takes the dissolve of A and B at its own
//! position. Where a side's landmarks are its own (t = 0 for A, t = 1 for
//! B) its warp is the identity and copies the pixels, so m(A, B, 0) = A and
//! m(A, B, 1) = B hold bit for bit.

mod raster;
mod sample;
#[cfg(test)]
mod tests;
mod tps;
mod triangulate;

use std::sync::Arc;

use super::{Morph, Prepared};
use crate::error::{CoreError, Result};
use crate::object::Shape;
use raster::*;
use sample::*;
use tps::*;
use triangulate::*;

/// The most landmarks `warp_tps` takes (face templates use 68 to 189).
pub const MAX_TPS_LANDMARKS: usize = 512;

/// The largest grid step, in pixels, at which the thin-plate map is
/// evaluated exactly (see the module comment).
pub const TPS_GRID: usize = 8;

/// How the landmarks' motion extends to every pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WarpField {
    /// Piecewise affine over the reference's Delaunay triangles.
    Affine,
    /// The thin-plate spline through the control points.
    ThinPlate,
}

/// The landmarked image morph (see the module comment).
#[derive(Debug, Clone)]
pub struct Warp {
    field: WarpField,
    /// The reference's triangles over the control points (landmarks, then
    /// the eight fixed border points); empty until prepared.
    triangles: Arc<[[u32; 3]]>,
}

impl Warp {
    /// The piecewise-affine warp (`warp`).
    pub fn affine() -> Warp {
        Warp {
            field: WarpField::Affine,
            triangles: Arc::from(Vec::new()),
        }
    }

    /// The thin-plate-spline warp (`warp_tps`).
    pub fn thin_plate() -> Warp {
        Warp {
            field: WarpField::ThinPlate,
            triangles: Arc::from(Vec::new()),
        }
    }

    /// The warp of `field` readied for images of `shape` whose reference
    /// (a space's B0) is `reference`: its triangles, from the reference's
    /// landmarks.
    pub fn prepared(field: WarpField, shape: &Shape, reference: &[f64]) -> Result<Warp> {
        let name = field.name();
        let (w, h, c, k) = image_of(shape, name)?;
        if k < 3 {
            return Err(CoreError::invalid(
                "bases[0].landmarks",
                format!("`{name}` needs at least 3 landmarks on every image, got {k}"),
            ));
        }
        // The thin-plate system is dense, (k + 11)^2 numbers solved in
        // (k + 11)^3 steps per morph, and every grid node sums k kernels:
        // 4096 landmarks would be 135 MB and minutes a morph.
        if field == WarpField::ThinPlate && k > MAX_TPS_LANDMARKS {
            return Err(CoreError::invalid(
                "bases[0].landmarks",
                format!("`{name}` takes at most {MAX_TPS_LANDMARKS} landmarks, got {k}; `warp` takes more"),
            ));
        }
        // `delaunay` refuses repeats and degenerate triangles and orients
        // the rest counter-clockwise: the reference passes `check_object`.
        let pts = controls(w, h, w * h * c, reference);
        Ok(Warp {
            field,
            triangles: Arc::from(delaunay(&pts, k, w, h)?),
        })
    }

    /// The triangles over the control points (landmarks first, then the
    /// corners and edge midpoints), once prepared.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// `image` warped alone so that its landmarks land on `to` (the half of
    /// a morph before the dissolve), pixels only.
    pub fn warp_to(&self, shape: &Shape, image: &[f64], to: &[[f64; 2]]) -> Result<Vec<f64>> {
        let (w, h, c, k) = image_of(shape, self.name())?;
        if to.len() != k {
            return Err(CoreError::invalid(
                "landmarks",
                format!("expected {k} landmarks, got {}", to.len()),
            ));
        }
        let p = w * h * c;
        let from = controls(w, h, p, image);
        let mut pt = to.to_vec();
        pt.extend_from_slice(&from[k..]);
        let side = Side {
            pixels: &image[..p],
            controls: &from,
            weight: 1.0,
        };
        let none = Side {
            pixels: &image[..p],
            controls: &from,
            weight: 0.0,
        };
        let mut out = vec![0.0; p];
        let image = Image { w, h, c };
        match self.field {
            WarpField::Affine => affine(&image, &self.triangles, &pt, &[side, none], &mut out),
            WarpField::ThinPlate => thin_plate(&image, &pt, &[side, none], &mut out)?,
        }
        Ok(out)
    }
}

/// The image size and landmark count of a landmarked image shape.
fn image_of(shape: &Shape, what: &str) -> Result<(usize, usize, usize, usize)> {
    match shape {
        Shape::Image {
            width,
            height,
            channels,
            landmarks,
        } => Ok((*width, *height, *channels, *landmarks)),
        other => Err(CoreError::invalid(
            "morph",
            format!("`{what}` morphs landmarked images, not {}", other.kind()),
        )),
    }
}

/// The control points of an image: its landmarks, then the four corners and
/// four edge midpoints, which stay where they are.
fn controls(w: usize, h: usize, pixels: usize, values: &[f64]) -> Vec<[f64; 2]> {
    let (w, h) = (w as f64, h as f64);
    let mut c: Vec<[f64; 2]> = values[pixels..]
        .chunks_exact(2)
        .map(|l| [l[0], l[1]])
        .collect();
    c.extend([
        [0.0, 0.0],
        [0.5 * w, 0.0],
        [w, 0.0],
        [w, 0.5 * h],
        [w, h],
        [0.5 * w, h],
        [0.0, h],
        [0.0, 0.5 * h],
    ]);
    c
}

impl WarpField {
    /// The API name of the morph with this field.
    pub fn name(self) -> &'static str {
        match self {
            WarpField::Affine => "warp",
            WarpField::ThinPlate => "warp_tps",
        }
    }
}

impl Morph for Warp {
    fn name(&self) -> &'static str {
        self.field.name()
    }

    /// Measured (`cargo bench -p morphspace-core --bench core -- warp`):
    /// a gather of two bilinear samples per pixel.
    fn evaluation_seconds(&self, values: usize) -> f64 {
        match self.field {
            WarpField::Affine => 2e-5 + 6e-9 * values as f64,
            WarpField::ThinPlate => 1e-4 + 2e-8 * values as f64,
        }
    }

    fn prepare(&self, shape: &Shape, reference: &[f64]) -> Result<Prepared> {
        Ok(Prepared::Specialised(Arc::new(Warp::prepared(
            self.field, shape, reference,
        )?)))
    }

    /// Every triangle of the reference's triangulation keeps its orientation
    /// and a positive area in this image: landmarks that swap sides would
    /// fold the warp over itself.
    fn check_object(&self, shape: &Shape, values: &[f64]) -> Result<()> {
        let (w, h, c, k) = image_of(shape, self.name())?;
        let pts = controls(w, h, w * h * c, values);
        let least = MIN_AREA * (w * h) as f64;
        for &tri in self.triangles.iter() {
            let [a, b, d] = tri.map(|v| pts[v as usize]);
            if orient(a, b, d) <= least {
                let j = first_landmark(tri, k);
                let name = |v: u32| {
                    if (v as usize) < k {
                        format!("landmark {v}")
                    } else {
                        "a border point".to_string()
                    }
                };
                return Err(CoreError::invalid(
                    format!("landmarks[{j}]"),
                    format!(
                        "the triangle of {}, {} and {} (from the first image's triangulation) is degenerate or folded over here; every image's landmarks must keep the first image's arrangement, and none may lie on another or on a corner or edge midpoint",
                        name(tri[0]),
                        name(tri[1]),
                        name(tri[2])
                    ),
                ));
            }
        }
        Ok(())
    }

    fn morph_into(
        &self,
        shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        let (w, h, c, k) = image_of(shape, self.name())?;
        if self.triangles.is_empty() {
            return Err(CoreError::Morph {
                morph: self.name().into(),
                reason: "not prepared for this shape (use morph::prepare)".into(),
            });
        }
        let p = w * h * c;
        let pa = controls(w, h, p, a);
        let pb = controls(w, h, p, b);
        // Exactly A's or B's landmarks at t = 0 and 1, so that those warps
        // are recognised as the identity.
        let pt: Vec<[f64; 2]> = if t == 0.0 {
            pa.clone()
        } else if t == 1.0 {
            pb.clone()
        } else {
            pa.iter()
                .zip(&pb)
                .map(|(x, y)| [(1.0 - t) * x[0] + t * y[0], (1.0 - t) * x[1] + t * y[1]])
                .collect()
        };
        for (o, q) in out[p..].chunks_exact_mut(2).zip(&pt[..k]) {
            o.copy_from_slice(q);
        }
        let s = t.clamp(0.0, 1.0);
        let image = Image { w, h, c };
        let sides = [
            Side {
                pixels: &a[..p],
                controls: &pa,
                weight: 1.0 - s,
            },
            Side {
                pixels: &b[..p],
                controls: &pb,
                weight: s,
            },
        ];
        match self.field {
            WarpField::Affine => affine(&image, &self.triangles, &pt, &sides, &mut out[..p]),
            WarpField::ThinPlate => thin_plate(&image, &pt, &sides, &mut out[..p])?,
        }
        Ok(())
    }
}
