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

use std::sync::Arc;

use super::{Morph, Prepared};
use crate::error::{CoreError, Result};
use crate::object::Shape;

/// The most landmarks `warp_tps` takes (face templates use 68 to 189).
pub const MAX_TPS_LANDMARKS: usize = 512;

/// The largest grid step, in pixels, at which the thin-plate map is
/// evaluated exactly (see the module comment).
pub const TPS_GRID: usize = 8;

/// The thin-plate grid step for control points `pts`: a sixth of their
/// closest distance, in 1..=`TPS_GRID` pixels.
fn grid_step(pts: &[[f64; 2]]) -> usize {
    let mut closest = f64::INFINITY;
    for (i, p) in pts.iter().enumerate() {
        for q in &pts[..i] {
            closest = closest.min((p[0] - q[0]).hypot(p[1] - q[1]));
        }
    }
    ((closest / 6.0).floor() as usize).clamp(1, TPS_GRID)
}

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

/// Twice the signed area of triangle (a, b, c), positive when counter-clockwise
/// in (x, y) (clockwise on screen, where y points down).
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// A triangle is degenerate below this fraction of the image's area.
const MIN_AREA: f64 = 1e-9;

/// The first landmark of triangle `tri` (control points from `k` on are
/// fixed border points, and a triangle has at least one landmark).
fn first_landmark(tri: [u32; 3], k: usize) -> usize {
    tri.iter()
        .map(|&v| v as usize)
        .find(|&v| v < k)
        .unwrap_or(0)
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

/// Delaunay triangles of the control points (spade), counter-clockwise, or
/// the error naming a landmark that repeats another point.
fn delaunay(pts: &[[f64; 2]], k: usize, w: usize, h: usize) -> Result<Vec<[u32; 3]>> {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    for (j, p) in pts[..k].iter().enumerate() {
        let what = match pts.iter().position(|q| q == p) {
            Some(q) if q < j => format!("landmark {q}"),
            _ if pts[k..].contains(p) => {
                "a corner or edge midpoint, which the warp holds fixed".to_string()
            }
            _ => continue,
        };
        return Err(CoreError::invalid(
            format!("bases[0].landmarks[{j}]"),
            format!("lies on {what}; landmarks must be distinct points"),
        ));
    }
    let vertices: Vec<Point2<f64>> = pts.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(vertices).map_err(|e| {
        CoreError::invalid(
            "bases[0].landmarks",
            format!("cannot be triangulated: {e:?}"),
        )
    })?;
    let least = MIN_AREA * (w * h) as f64;
    let mut tris = Vec::with_capacity(dt.num_inner_faces());
    for f in dt.inner_faces() {
        let v = f.vertices().map(|v| v.fix().index() as u32);
        let [a, b, c] = v.map(|i| pts[i as usize]);
        let o = orient(a, b, c);
        if o.abs() <= least {
            return Err(CoreError::invalid(
                format!("bases[0].landmarks[{}]", first_landmark(v, k)),
                "forms a degenerate triangle with its neighbours in the first image",
            ));
        }
        tris.push(if o > 0.0 { v } else { [v[0], v[2], v[1]] });
    }
    Ok(tris)
}

/// An image's size.
struct Image {
    w: usize,
    h: usize,
    c: usize,
}

/// One of the two images being dissolved: its pixels, its control points
/// and its dissolve weight.
struct Side<'a> {
    pixels: &'a [f64],
    controls: &'a [[f64; 2]],
    weight: f64,
}

impl Image {
    /// The bilinear sample at (x, y) of `C` channels: inside the image
    /// without clamping or wide conversions (the common case), else
    /// through [`Image::sample_into`].
    #[inline(always)]
    fn texel<const C: usize>(&self, pixels: &[f64], x: f64, y: f64) -> [f64; C] {
        let (u, v) = (x - 0.5, y - 0.5);
        if u >= 0.0 && v >= 0.0 && u < (self.w - 1) as f64 && v < (self.h - 1) as f64 {
            // Non-negative and below the size, so truncation is the floor
            // and i32 holds it (an image side is at most 2^31).
            let (i, j) = (u as i32, v as i32);
            let (fu, fv) = (u - i as f64, v - j as f64);
            taps::<C>(pixels, self.w, i as usize, j as usize, fu, fv)
        } else {
            let mut out = [0.0; C];
            self.sample_into(pixels, x, y, 1.0, &mut out);
            out
        }
    }

    /// Bilinear sample of `pixels` at (x, y) in pixel units (centres at
    /// half-integers), the border clamped, channel `ch`, for all channels at
    /// once into `acc`, scaled by `weight`.
    #[inline]
    fn sample_into(&self, pixels: &[f64], x: f64, y: f64, weight: f64, acc: &mut [f64]) {
        let (u, fu, u1) = axis(x, self.w);
        let (v, fv, v1) = axis(y, self.h);
        let c = self.c;
        let (r0, r1) = (v * self.w, v1 * self.w);
        let (p00, p01, p10, p11) = ((r0 + u) * c, (r0 + u1) * c, (r1 + u) * c, (r1 + u1) * c);
        for (ch, o) in acc.iter_mut().enumerate() {
            let top = pixels[p00 + ch] + fu * (pixels[p01 + ch] - pixels[p00 + ch]);
            let bottom = pixels[p10 + ch] + fu * (pixels[p11 + ch] - pixels[p10 + ch]);
            *o += weight * (top + fv * (bottom - top));
        }
    }
}

/// acc += weight * pixel, channel by channel (`pixel` may run on).
#[inline]
fn add_weighted(acc: &mut [f64], weight: f64, pixel: &[f64]) {
    for (o, v) in acc.iter_mut().zip(pixel) {
        *o += weight * v;
    }
}

/// The lower sample index, the fraction towards the next and the next index
/// along an axis of `n` pixels, for coordinate `x` in pixel units.
#[inline]
fn axis(x: f64, n: usize) -> (usize, f64, usize) {
    let u = (x - 0.5).clamp(0.0, (n - 1) as f64);
    let i = (u as usize).min(n - 1);
    (i, u - i as f64, (i + 1).min(n - 1))
}

/// The affine map of triangle `d` onto triangle `s`, as (x, y) -> (m00 x +
/// m01 y + m02, m10 x + m11 y + m12).
fn affine_map(d: [[f64; 2]; 3], s: [[f64; 2]; 3]) -> [f64; 6] {
    let (e1, e2) = (
        [d[1][0] - d[0][0], d[1][1] - d[0][1]],
        [d[2][0] - d[0][0], d[2][1] - d[0][1]],
    );
    let det = e1[0] * e2[1] - e1[1] * e2[0];
    // D^-1 for D = [e1 e2] (columns).
    let inv = [e2[1] / det, -e2[0] / det, -e1[1] / det, e1[0] / det];
    let (f1, f2) = (
        [s[1][0] - s[0][0], s[1][1] - s[0][1]],
        [s[2][0] - s[0][0], s[2][1] - s[0][1]],
    );
    // M = S D^-1.
    let m00 = f1[0] * inv[0] + f2[0] * inv[2];
    let m01 = f1[0] * inv[1] + f2[0] * inv[3];
    let m10 = f1[1] * inv[0] + f2[1] * inv[2];
    let m11 = f1[1] * inv[1] + f2[1] * inv[3];
    [
        m00,
        m01,
        s[0][0] - m00 * d[0][0] - m01 * d[0][1],
        m10,
        m11,
        s[0][1] - m10 * d[0][0] - m11 * d[0][1],
    ]
}

/// One destination triangle: its counter-clockwise vertices, the pixel rows
/// it spans, and per live side its map back into that side (`None`: the
/// identity).
struct Placed {
    edges: Edges,
    rows: (usize, usize),
    maps: [Option<[f64; 6]>; 2],
    /// Per live side: whether every source position lies inside the image
    /// far enough for all four bilinear taps (see [`interior_steps`]), so
    /// that its spans need no per-span bounds.
    inside: [bool; 2],
}

/// The piecewise-affine warp and dissolve into `out` (pixels only), row by
/// row: each row's spans of the triangles that cross it are filled left to
/// right, so that the output is written, and the sources read, in memory
/// order (a triangle-by-triangle walk jumped a row's stride at every span).
fn affine(
    image: &Image,
    triangles: &[[u32; 3]],
    pt: &[[f64; 2]],
    sides: &[Side; 2],
    out: &mut [f64],
) {
    let Image { h, c, .. } = *image;
    let live: Vec<&Side> = sides.iter().filter(|s| s.weight != 0.0).collect();
    let mut placed: Vec<Placed> = Vec::with_capacity(triangles.len());
    // The reference triangles are counter-clockwise: a warp that keeps them
    // so is a tiling of the frame (which never moves), and its spans on a
    // row overlap only in an end pixel on a shared edge.
    let mut folded = false;
    for &tri in triangles {
        let d = tri.map(|v| pt[v as usize]);
        let area = orient(d[0], d[1], d[2]);
        folded |= area.is_nan() || area <= 0.0;
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        // Counter-clockwise, so that inside is where every edge function is
        // non-negative.
        let flip = |x: [[f64; 2]; 3]| if area > 0.0 { x } else { [x[0], x[2], x[1]] };
        let d = flip(d);
        let mut maps = [None; 2];
        let mut inside = [false; 2];
        for ((m, ins), side) in maps.iter_mut().zip(&mut inside).zip(&live) {
            let s = flip(tri.map(|v| side.controls[v as usize]));
            *m = (s != d).then(|| affine_map(d, s));
            // The sources of a triangle's pixel centres lie in its source
            // triangle (give or take the edge slack, mapped): a margin of
            // a thousandth of a pixel covers that.
            let (wl, hl) = (image.w as f64 - 0.501, h as f64 - 0.501);
            *ins = s
                .iter()
                .all(|p| p[0] >= 0.501 && p[0] <= wl && p[1] >= 0.501 && p[1] <= hl);
        }
        let ymin = d.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let ymax = d.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
        let rows = (pixel_from(ymin, h), pixel_to(ymax, h));
        if rows.0 < rows.1 {
            placed.push(Placed {
                edges: Edges::of(d),
                rows,
                maps,
                inside,
            });
        }
    }
    placed.sort_by_key(|p| p.rows.0);
    match c {
        1 => rows_of::<1>(image, &placed, &live, folded, out),
        3 => rows_of::<3>(image, &placed, &live, folded, out),
        _ => rows_of::<4>(image, &placed, &live, folded, out),
    }
}

fn rows_of<const C: usize>(
    image: &Image,
    placed: &[Placed],
    live: &[&Side],
    folded: bool,
    out: &mut [f64],
) {
    let (w, h) = (image.w, image.h);
    let mut covered = vec![false; w];
    let mut active: Vec<usize> = Vec::new();
    let mut next = 0;
    for y in 0..h {
        while next < placed.len() && placed[next].rows.0 <= y {
            active.push(next);
            next += 1;
        }
        active.retain(|&t| placed[t].rows.1 > y);
        covered.fill(false);
        let yc = y as f64 + 0.5;
        let row = &mut out[y * w * C..(y + 1) * w * C];
        for &t in &active {
            let p = &placed[t];
            let Some((x0, x1)) = p.edges.span(yc, w) else {
                continue;
            };
            let (x0, x1) = if folded {
                (x0, x1)
            } else {
                // Only the ends can have been covered (see `folded`).
                let x0 = x0 + usize::from(covered[x0]);
                (x0, x1 - usize::from(x1 > x0 && covered[x1 - 1]))
            };
            if x0 < x1 {
                fill_span::<C>(image, p, live, y, yc, x0, x1, folded, &mut covered, row);
            }
        }
        // Pixels no triangle covers (a fold-over): the dissolve in place.
        for x in (0..w).filter(|&x| !covered[x]) {
            let at = (y * w + x) * C;
            let mut acc = [0.0; C];
            for side in live {
                add_weighted(&mut acc, side.weight, &side.pixels[at..at + C]);
            }
            row[x * C..(x + 1) * C].copy_from_slice(&acc);
        }
    }
}

/// Fills the pixels x0..x1 of row y that no earlier triangle covered.
#[allow(clippy::too_many_arguments)]
#[inline]
fn fill_span<const C: usize>(
    image: &Image,
    p: &Placed,
    live: &[&Side],
    y: usize,
    yc: f64,
    x0: usize,
    x1: usize,
    folded: bool,
    covered: &mut [bool],
    row: &mut [f64],
) {
    let w = image.w;
    let base = y * w * C;
    // The source positions at x0's centre, and their steps along the row.
    let start = |m: &[f64; 6]| {
        let xc = x0 as f64 + 0.5;
        [
            m[0] * xc + m[1] * yc + m[2],
            m[3] * xc + m[4] * yc + m[5],
            m[0],
            m[3],
        ]
    };
    match (live, p.maps) {
        // Every in-between: both images mapped. The positions step along the
        // row (the rounding this adds is below 1e-10 px over a row).
        ([a, b], [Some(ma), Some(mb)]) => {
            let [mut ax, mut ay, adx, ady] = start(&ma);
            let [mut bx, mut by, bdx, bdy] = start(&mb);
            let (wa, wb) = (a.weight, b.weight);
            // The steps whose four bilinear taps lie inside both images
            // take the fixed-point loop; the span's ends (near the border)
            // the clamped one.
            let (w, h) = (image.w, image.h);
            let (lo, hi) = if p.inside == [true, true] {
                (0, x1 - x0)
            } else {
                interior_steps(
                    &[(ax, adx, w), (ay, ady, h), (bx, bdx, w), (by, bdy, h)],
                    x1 - x0,
                )
            };
            let mut x = x0;
            let clamped =
                |covered: &mut [bool], row: &mut [f64], x: usize, [ax, ay, bx, by]: [f64; 4]| {
                    if !covered[x] {
                        covered[x] = true;
                        let pa = image.texel::<C>(a.pixels, ax, ay);
                        let pb = image.texel::<C>(b.pixels, bx, by);
                        let o = &mut row[x * C..(x + 1) * C];
                        for ch in 0..C {
                            o[ch] = wa * pa[ch] + wb * pb[ch];
                        }
                    }
                };
            while x < x0 + lo {
                clamped(covered, row, x, [ax, ay, bx, by]);
                ax += adx;
                ay += ady;
                bx += bdx;
                by += bdy;
                x += 1;
            }
            if hi > lo {
                let end = x0 + hi;
                let (mut fa, mut fb) = (Fixed::at(ax, ay), Fixed::at(bx, by));
                let (da, db) = (Fixed::step(adx, ady), Fixed::step(bdx, bdy));
                // Runs of pixels no earlier triangle covered, so that the
                // inner loop has no test: all of it, unless the warp folds
                // (rows_of trimmed an end pixel on a shared edge).
                while x < end {
                    let (free, run) = if folded {
                        let free = covered[x..end].iter().position(|&c| !c).unwrap_or(end - x);
                        let run = covered[x + free..end]
                            .iter()
                            .position(|&c| c)
                            .unwrap_or(end - x - free);
                        (free, run)
                    } else {
                        (0, end - x)
                    };
                    fa.skip(da, free);
                    fb.skip(db, free);
                    x += free;
                    covered[x..x + run].fill(true);
                    for o in row[x * C..(x + run) * C].chunks_exact_mut(C) {
                        let pa = fa.texel::<C>(a.pixels, w);
                        let pb = fb.texel::<C>(b.pixels, w);
                        for ch in 0..C {
                            o[ch] = wa * pa[ch] + wb * pb[ch];
                        }
                        fa.add(da);
                        fb.add(db);
                    }
                    x += run;
                }
                let k = (hi - lo) as f64;
                (ax, ay, bx, by) = (ax + k * adx, ay + k * ady, bx + k * bdx, by + k * bdy);
            }
            for x in x..x1 {
                clamped(covered, row, x, [ax, ay, bx, by]);
                ax += adx;
                ay += ady;
                bx += bdx;
                by += bdy;
            }
        }
        // One image, its own landmarks: the pixels themselves, bit for bit.
        ([side], [None, _]) => {
            for x in x0..x1 {
                if !covered[x] {
                    covered[x] = true;
                    row[x * C..(x + 1) * C]
                        .copy_from_slice(&side.pixels[base + x * C..base + (x + 1) * C]);
                }
            }
        }
        _ => {
            let pos: [Option<[f64; 4]>; 2] =
                [p.maps[0].as_ref().map(start), p.maps[1].as_ref().map(start)];
            for (k, x) in (x0..x1).enumerate() {
                if covered[x] {
                    continue;
                }
                covered[x] = true;
                let mut acc = [0.0; C];
                for (side, q) in live.iter().zip(pos) {
                    match q {
                        None => add_weighted(
                            &mut acc,
                            side.weight,
                            &side.pixels[base + x * C..base + (x + 1) * C],
                        ),
                        Some([sx, sy, dx, dy]) => {
                            let f = k as f64;
                            image.sample_into(
                                side.pixels,
                                sx + f * dx,
                                sy + f * dy,
                                side.weight,
                                &mut acc,
                            );
                        }
                    }
                }
                row[x * C..(x + 1) * C].copy_from_slice(&acc);
            }
        }
    }
}

/// Fractional bits of the fixed-point source positions.
const FRAC: u32 = 32;

/// A source position as fixed-point (u, v) = (x - 0.5, y - 0.5), so that
/// along a span the taps' indices are shifts and their fractions one
/// conversion each: no float-to-integer conversion, which Rust saturates
/// (a compare and two moves each), in the inner loop.
#[derive(Clone, Copy)]
struct Fixed {
    u: i64,
    v: i64,
}

impl Fixed {
    fn at(x: f64, y: f64) -> Fixed {
        Fixed::step(x - 0.5, y - 0.5)
    }

    fn step(dx: f64, dy: f64) -> Fixed {
        let one = (1u64 << FRAC) as f64;
        Fixed {
            u: floor(dx * one + 0.5) as i64,
            v: floor(dy * one + 0.5) as i64,
        }
    }

    #[inline(always)]
    fn add(&mut self, d: Fixed) {
        self.u += d.u;
        self.v += d.v;
    }

    /// `k` steps of `d` at once, the same as `k` calls of [`Fixed::add`].
    #[inline]
    fn skip(&mut self, d: Fixed, k: usize) {
        self.u += d.u * k as i64;
        self.v += d.v * k as i64;
    }

    /// The bilinear sample of `C` channels at an interior position (see
    /// [`interior_steps`]).
    #[inline(always)]
    fn texel<const C: usize>(self, pixels: &[f64], w: usize) -> [f64; C] {
        let mask = (1i64 << FRAC) - 1;
        let scale = 1.0 / (1u64 << FRAC) as f64;
        let (i, j) = ((self.u >> FRAC) as usize, (self.v >> FRAC) as usize);
        let (fu, fv) = (
            (self.u & mask) as f64 * scale,
            (self.v & mask) as f64 * scale,
        );
        taps::<C>(pixels, w, i, j, fu, fv)
    }
}

/// The bilinear sample of `C` channels from the four taps at columns i and
/// i + 1 of rows j and j + 1 (all inside), fractions (fu, fv).
#[inline(always)]
fn taps<const C: usize>(
    pixels: &[f64],
    w: usize,
    i: usize,
    j: usize,
    fu: f64,
    fv: f64,
) -> [f64; C] {
    let p = (j * w + i) * C;
    let q = p + w * C;
    let (top, bottom) = (&pixels[p..p + 2 * C], &pixels[q..q + 2 * C]);
    let mut out = [0.0; C];
    for ch in 0..C {
        let t = top[ch] + fu * (top[C + ch] - top[ch]);
        let b = bottom[ch] + fu * (bottom[C + ch] - bottom[ch]);
        out[ch] = t + fv * (b - t);
    }
    out
}

/// The steps k in lo..hi (of 0..n) at which every position s + k d of
/// `axes` (start, step, size) keeps its bilinear taps inside the image,
/// u = x - 0.5 in [0, size - 1), with a margin for the stepping's
/// rounding, fixed-point or not. Empty for images too large for
/// [`Fixed`].
fn interior_steps(axes: &[(f64, f64, usize)], n: usize) -> (usize, usize) {
    let (mut lo, mut hi) = (0.0f64, n as f64);
    for &(s, d, size) in axes {
        if size >= 1 << 24 {
            return (0, 0);
        }
        let margin = 1e-6 + n as f64 * 4.0 / (1u64 << FRAC) as f64;
        let (a, b) = (0.5 + margin, size as f64 - 0.5 - margin);
        if d == 0.0 {
            if !(s >= a && s <= b) {
                return (0, 0);
            }
            continue;
        }
        let (k0, k1) = ((a - s) / d, (b - s) / d);
        let (k0, k1) = if d > 0.0 { (k0, k1) } else { (k1, k0) };
        // k >= k0 and k <= k1.
        lo = lo.max(-floor(-k0));
        hi = hi.min(floor(k1) + 1.0);
    }
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        return (0, 0);
    }
    (lo as usize, (hi as usize).min(n))
}

/// The floor of `x` without a call: x86-64's baseline has no rounding
/// instruction, so `f64::floor` is a libm call, and the spans take several
/// per triangle and row. Exact: below 2^52 in magnitude the truncation is an
/// integer within one of `x`; above, `x` is an integer (or not finite) already.
#[inline]
fn floor(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// Slack for pixel centres on a shared edge, in pixels: rounding must not
/// leave a seam between two triangles (the coverage mask stops doubles).
const EDGE_SLACK: f64 = 1e-9;

/// The first pixel row or column whose centre is at or past `v`.
fn pixel_from(v: f64, n: usize) -> usize {
    let i = -floor(-(v - 0.5 - EDGE_SLACK));
    if i <= 0.0 {
        0
    } else {
        (i as usize).min(n)
    }
}

/// One past the last pixel row or column whose centre is at or before `v`.
fn pixel_to(v: f64, n: usize) -> usize {
    let i = floor(v - 0.5 + EDGE_SLACK) + 1.0;
    if i <= 0.0 {
        0
    } else {
        (i as usize).min(n)
    }
}

/// A counter-clockwise triangle's edges as bounds on a row: inside is
/// where (q - p) x (X - p) + slack >= 0 for every edge p -> q, which on row
/// centre y is X >= slope y + offset (a left edge), X <= slope y + offset (a
/// right edge) or, for a horizontal edge, slope y + offset >= 0. Computed once
/// per triangle, so that a span takes three products and no division.
struct Edges([(Bound, f64, f64); 3]);

#[derive(Clone, Copy, PartialEq)]
enum Bound {
    Left,
    Right,
    Flat,
}

impl Edges {
    fn of(d: [[f64; 2]; 3]) -> Edges {
        Edges(std::array::from_fn(|i| {
            let (p, q) = (d[i], d[(i + 1) % 3]);
            // a X + (q0 - p0) y + c >= 0.
            let a = -(q[1] - p[1]);
            let slack = EDGE_SLACK * (q[0] - p[0]).abs().max((q[1] - p[1]).abs());
            let c = -(q[0] - p[0]) * p[1] + (q[1] - p[1]) * p[0] + slack;
            let e = q[0] - p[0];
            if a > 0.0 {
                (Bound::Left, -e / a, -c / a)
            } else if a < 0.0 {
                (Bound::Right, -e / a, -c / a)
            } else {
                (Bound::Flat, e, c)
            }
        }))
    }

    /// The pixel columns whose centres on row centre `yc` lie inside, as a
    /// half-open range.
    #[inline]
    fn span(&self, yc: f64, w: usize) -> Option<(usize, usize)> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for &(side, slope, offset) in &self.0 {
            let x = slope * yc + offset;
            match side {
                Bound::Left => lo = lo.max(x),
                Bound::Right => hi = hi.min(x),
                Bound::Flat if x < 0.0 => return None,
                Bound::Flat => {}
            }
        }
        if lo > hi {
            return None;
        }
        let (x0, x1) = (pixel_from(lo, w), pixel_to(hi, w));
        (x0 < x1).then_some((x0, x1))
    }
}

/// The thin-plate spline kernel r^2 log r, from the squared distance.
#[inline]
fn kernel(r2: f64) -> f64 {
    if r2 == 0.0 {
        0.0
    } else {
        0.5 * r2 * r2.ln()
    }
}

/// The thin-plate spline that maps `from[i]` to `to[i]` (coordinates scaled
/// by `scale`): kernel weights then the affine part (1, x, y), per output
/// coordinate.
struct Spline {
    centres: Vec<[f64; 2]>,
    coef: [Vec<f64>; 2],
    scale: f64,
}

impl Spline {
    fn fit(from: &[[f64; 2]], to: &[[f64; 2]], scale: f64) -> Result<Spline> {
        let m = from.len();
        let centres: Vec<[f64; 2]> = from.iter().map(|p| [p[0] * scale, p[1] * scale]).collect();
        let n = m + 3;
        let mut l = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..m {
            for j in 0..i {
                let (dx, dy) = (centres[i][0] - centres[j][0], centres[i][1] - centres[j][1]);
                let k = kernel(dx * dx + dy * dy);
                l[(i, j)] = k;
                l[(j, i)] = k;
            }
            for (col, v) in [1.0, centres[i][0], centres[i][1]].into_iter().enumerate() {
                l[(i, m + col)] = v;
                l[(m + col, i)] = v;
            }
        }
        let mut rhs = nalgebra::DMatrix::<f64>::zeros(n, 2);
        for (i, p) in to.iter().enumerate() {
            rhs[(i, 0)] = p[0];
            rhs[(i, 1)] = p[1];
        }
        let sol = l.lu().solve(&rhs).ok_or_else(|| CoreError::Morph {
            morph: "warp_tps".into(),
            reason: "the thin-plate system is singular (repeated control points)".into(),
        })?;
        Ok(Spline {
            centres,
            coef: [0, 1].map(|col| sol.column(col).iter().copied().collect()),
            scale,
        })
    }

    fn at(&self, x: f64, y: f64) -> [f64; 2] {
        let (x, y) = (x * self.scale, y * self.scale);
        let m = self.centres.len();
        let [cx, cy] = &self.coef;
        let (mut u, mut v) = (
            cx[m] + cx[m + 1] * x + cx[m + 2] * y,
            cy[m] + cy[m + 1] * x + cy[m + 2] * y,
        );
        for (i, c) in self.centres.iter().enumerate() {
            let (dx, dy) = (x - c[0], y - c[1]);
            let k = kernel(dx * dx + dy * dy);
            u += cx[i] * k;
            v += cy[i] * k;
        }
        [u, v]
    }
}

/// A map from output pixel centres to source positions, evaluated exactly on
/// every `step`-th pixel centre and bilinearly between.
struct GridMap {
    step: usize,
    nx: usize,
    xs: Vec<[f64; 2]>,
}

impl GridMap {
    fn new(spline: &Spline, w: usize, h: usize, step: usize) -> GridMap {
        let g = step;
        let (nx, ny) = (w.div_ceil(g) + 1, h.div_ceil(g) + 1);
        let mut xs = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                xs.push(spline.at((i * g) as f64 + 0.5, (j * g) as f64 + 0.5));
            }
        }
        GridMap { step, nx, xs }
    }

    #[inline]
    fn at(&self, x: usize, y: usize) -> [f64; 2] {
        let g = self.step;
        let (i, j) = (x / g, y / g);
        let (fx, fy) = ((x % g) as f64 / g as f64, (y % g) as f64 / g as f64);
        let q = |i: usize, j: usize| self.xs[j * self.nx + i];
        let (a, b, c, d) = (q(i, j), q(i + 1, j), q(i, j + 1), q(i + 1, j + 1));
        let lerp = |p: f64, q: f64, f: f64| p + f * (q - p);
        [0, 1].map(|k| lerp(lerp(a[k], b[k], fx), lerp(c[k], d[k], fx), fy))
    }
}

/// The thin-plate warp and dissolve into `out` (pixels only).
fn thin_plate(image: &Image, pt: &[[f64; 2]], sides: &[Side; 2], out: &mut [f64]) -> Result<()> {
    let Image { w, h, c } = *image;
    let scale = 1.0 / w.max(h) as f64;
    let step = grid_step(pt);
    let mut maps = Vec::new();
    for side in sides.iter().filter(|s| s.weight != 0.0) {
        let map = if side.controls == pt {
            None
        } else {
            Some(GridMap::new(
                &Spline::fit(pt, side.controls, scale)?,
                w,
                h,
                step,
            ))
        };
        maps.push((map, side));
    }
    if let [(None, side)] = maps[..] {
        out.copy_from_slice(side.pixels);
        return Ok(());
    }
    let mut acc = vec![0.0; c];
    for y in 0..h {
        for x in 0..w {
            let idx = y * w + x;
            acc.fill(0.0);
            for (map, side) in &maps {
                match map {
                    None => add_weighted(&mut acc, side.weight, &side.pixels[idx * c..]),
                    Some(m) => {
                        let [sx, sy] = m.at(x, y);
                        image.sample_into(side.pixels, sx, sy, side.weight, &mut acc);
                    }
                }
            }
            out[idx * c..(idx + 1) * c].copy_from_slice(&acc);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::morph::prepare;
    use crate::object::Object;

    /// A grey `w` x `h` image of `f` at pixel centres, with landmarks.
    fn image(w: usize, h: usize, f: impl Fn(f64, f64) -> f64, marks: &[[f64; 2]]) -> Object {
        let mut px = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                px.push(f(x as f64 + 0.5, y as f64 + 0.5));
            }
        }
        Object::image_with_landmarks(w, h, 1, px, marks).unwrap()
    }

    fn ring(c: [f64; 2], r: f64, n: usize) -> Vec<[f64; 2]> {
        let mut v = vec![c];
        v.extend((0..n).map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        }));
        v
    }

    fn disc(c: [f64; 2], r: f64) -> impl Fn(f64, f64) -> f64 {
        move |x, y| {
            if (x - c[0]).hypot(y - c[1]) <= r {
                0.0
            } else {
                1.0
            }
        }
    }

    fn both() -> [Arc<dyn Morph>; 2] {
        [Arc::new(Warp::affine()), Arc::new(Warp::thin_plate())]
    }

    #[test]
    fn the_ends_are_the_bases_bit_for_bit() {
        let a = image(
            23,
            17,
            |x, y| (x * 0.3).sin() * (y * 0.2).cos(),
            &ring([11.0, 8.0], 5.0, 6),
        );
        let b = image(
            23,
            17,
            |x, y| 0.5 + 0.1 * x - 0.05 * y,
            &ring([12.5, 9.0], 6.0, 6),
        );
        for m in both() {
            let m = prepare(m, a.shape(), a.values()).unwrap();
            let at = |t| m.morph(a.shape(), a.values(), b.values(), t).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&at(0.0)), bits(a.values()), "{}", m.name());
            assert_eq!(bits(&at(1.0)), bits(b.values()), "{}", m.name());
            // In between, the landmarks are interpolated exactly as stated.
            let mid = at(0.25);
            let p = 23 * 17;
            for (j, (la, lb)) in a.landmarks().iter().zip(b.landmarks()).enumerate() {
                for k in 0..2 {
                    assert_eq!(mid[p + 2 * j + k], 0.75 * la[k] + 0.25 * lb[k]);
                }
            }
        }
    }

    #[test]
    fn an_affine_motion_of_the_landmarks_reproduces_the_affinely_warped_image() {
        // B is A's smooth image moved by T (turned 8 degrees and scaled 1.05
        // about the centre, then shifted), with A's landmarks moved by T.
        let f = |x: f64, y: f64| 0.5 + 0.4 * (x / 5.0).sin() * (y / 7.0).cos();
        let (cx, cy, th, sc, sh) = (32.0, 32.0, 8f64.to_radians(), 1.05, [1.5, -1.0]);
        let t = |p: [f64; 2]| {
            let (dx, dy) = (p[0] - cx, p[1] - cy);
            [
                cx + sc * (th.cos() * dx - th.sin() * dy) + sh[0],
                cy + sc * (th.sin() * dx + th.cos() * dy) + sh[1],
            ]
        };
        let t_inv = |p: [f64; 2]| {
            let (dx, dy) = ((p[0] - cx - sh[0]) / sc, (p[1] - cy - sh[1]) / sc);
            [
                cx + th.cos() * dx + th.sin() * dy,
                cy - th.sin() * dx + th.cos() * dy,
            ]
        };
        let marks = ring([cx, cy], 20.0, 10);
        let a = image(64, 64, f, &marks);
        let moved: Vec<[f64; 2]> = marks.iter().map(|&p| t(p)).collect();
        let b = image(
            64,
            64,
            |x, y| {
                let q = t_inv([x, y]);
                f(q[0], q[1])
            },
            &moved,
        );
        let m = Warp::prepared(WarpField::Affine, a.shape(), a.values()).unwrap();
        let warped = m.warp_to(a.shape(), a.values(), &moved).unwrap();
        // Inside the ring every triangle is one of landmarks only, whose
        // affine map is T itself: only bilinear sampling error remains.
        let (mut worst, mut unwarped) = (0.0f64, 0.0f64);
        for y in 0..64 {
            for x in 0..64 {
                let (xc, yc) = (x as f64 + 0.5, y as f64 + 0.5);
                if (xc - cx - sh[0]).hypot(yc - cy - sh[1]) < 17.0 {
                    let i = y * 64 + x;
                    worst = worst.max((warped[i] - b.values()[i]).abs());
                    unwarped = unwarped.max((a.values()[i] - b.values()[i]).abs());
                }
            }
        }
        assert!(worst < 4e-3, "warped differs by {worst}");
        assert!(
            unwarped > 0.1,
            "the test needs a visible motion, {unwarped}"
        );
    }

    #[test]
    fn a_moving_disc_is_one_disc_halfway_not_two_half_discs() {
        let (ca, ra, cb, rb) = ([20.0, 32.0], 8.0, [44.0, 30.0], 12.0);
        let a = image(64, 64, disc(ca, ra), &ring(ca, ra, 16));
        let b = image(64, 64, disc(cb, rb), &ring(cb, rb, 16));
        for m in both() {
            let m = prepare(m, a.shape(), a.values()).unwrap();
            let mid = m.morph(a.shape(), a.values(), b.values(), 0.5).unwrap();
            let (mut n, mut sx, mut sy) = (0.0, 0.0, 0.0);
            for y in 0..64 {
                for x in 0..64 {
                    if mid[y * 64 + x] < 0.5 {
                        n += 1.0;
                        sx += x as f64 + 0.5;
                        sy += y as f64 + 0.5;
                    }
                }
            }
            let want = std::f64::consts::PI * 10.0 * 10.0;
            assert!(
                (n - want).abs() < 0.05 * want,
                "{}: area {n} vs {want}",
                m.name()
            );
            let (x, y) = (sx / n, sy / n);
            assert!(
                (x - 32.0).abs() < 0.5 && (y - 31.0).abs() < 0.5,
                "{}: centroid ({x}, {y})",
                m.name()
            );
            // The linear morph of the same pair has no pixel darker than 0.5.
            let lin = crate::morph::Linear
                .morph(a.shape(), a.values(), b.values(), 0.5)
                .unwrap();
            assert!(lin[..64 * 64].iter().all(|&v| v >= 0.5));
        }
    }

    #[test]
    fn extrapolation_moves_the_landmarks_past_the_ends_with_the_nearer_texture() {
        let (ca, cb) = ([24.0, 32.0], [32.0, 32.0]);
        let a = image(64, 64, disc(ca, 6.0), &ring(ca, 6.0, 8));
        let b = image(64, 64, disc(cb, 6.0), &ring(cb, 6.0, 8));
        let m = prepare(Arc::new(Warp::affine()), a.shape(), a.values()).unwrap();
        let far = m.morph(a.shape(), a.values(), b.values(), 1.5).unwrap();
        let p = 64 * 64;
        assert!(
            (far[p] - 36.0).abs() < 1e-12,
            "the centre landmark at {}",
            far[p]
        );
        // The texture is B's warped: values stay in B's range.
        assert!(far[..p].iter().all(|&v| (0.0..=1.0).contains(&v)));
        assert!(far[32 * 64 + 36] < 0.5 && far[32 * 64 + 28] > 0.5);
    }

    #[test]
    fn the_thin_plate_grid_is_close_to_the_exact_spline() {
        // A disc's ring moved far and grown, with points 4.7 px apart (step
        // 1) and 17.7 px apart (step 2), on 64 and 160 px images.
        for (side, ra, rb, step) in [(64usize, 8.0, 12.0, 1), (160, 30.0, 45.0, 2)] {
            let c = side as f64 / 2.0;
            let (ca, cb) = ([c - 0.2 * c, c], [c + 0.25 * c, c - 2.0]);
            let mut from = ring(ca, ra, 16);
            let mut to = ring(cb, rb, 16);
            let border = controls(side, side, 0, &[]);
            from.extend(&border);
            to.extend(&border);
            assert_eq!(grid_step(&to), step);
            let spline = Spline::fit(&to, &from, 1.0 / side as f64).unwrap();
            let grid = GridMap::new(&spline, side, side, grid_step(&to));
            let mut worst = 0.0f64;
            for y in 0..side {
                for x in 0..side {
                    let e = spline.at(x as f64 + 0.5, y as f64 + 0.5);
                    let g = grid.at(x, y);
                    worst = worst.max((e[0] - g[0]).hypot(e[1] - g[1]));
                }
            }
            assert!(worst < 0.3, "{side} px: grid map off by {worst} px");
            // The fixed coarsest grid would be far off on the dense ring.
            if step == 1 {
                let coarse = GridMap::new(&spline, side, side, TPS_GRID);
                let off = (0..side * side)
                    .map(|i| {
                        let (e, g) = (
                            spline.at((i % side) as f64 + 0.5, (i / side) as f64 + 0.5),
                            coarse.at(i % side, i / side),
                        );
                        (e[0] - g[0]).hypot(e[1] - g[1])
                    })
                    .fold(0.0, f64::max);
                assert!(off > 1.0, "{off}");
            }
            // And the spline interpolates its control points.
            for (p, q) in to.iter().zip(&from) {
                let e = spline.at(p[0], p[1]);
                assert!((e[0] - q[0]).hypot(e[1] - q[1]) < 1e-9);
            }
        }
    }

    /// Every value a pixel of the piecewise-affine warp may take, computed
    /// the slow way: each destination triangle that holds the pixel centre
    /// (barycentric coordinates, a 1e-9 tolerance), mapped back by those
    /// coordinates and sampled by the textbook clamped bilinear rule; the
    /// dissolve in place where none does.
    fn candidates(
        shape: &Shape,
        tris: &[[u32; 3]],
        a: &[f64],
        b: &[f64],
        t: f64,
    ) -> Vec<Vec<Vec<f64>>> {
        let (w, h, c, _) = image_of(shape, "warp").unwrap();
        let p = w * h * c;
        let (ca, cb) = (controls(w, h, p, a), controls(w, h, p, b));
        let pt: Vec<[f64; 2]> = ca
            .iter()
            .zip(&cb)
            .map(|(x, y)| [(1.0 - t) * x[0] + t * y[0], (1.0 - t) * x[1] + t * y[1]])
            .collect();
        let s = t.clamp(0.0, 1.0);
        let bilinear = |px: &[f64], x: f64, y: f64, ch: usize| {
            let u = (x - 0.5).clamp(0.0, (w - 1) as f64);
            let v = (y - 0.5).clamp(0.0, (h - 1) as f64);
            let (i, j) = (u.floor() as usize, v.floor() as usize);
            let (i1, j1) = ((i + 1).min(w - 1), (j + 1).min(h - 1));
            let (fu, fv) = (u - i as f64, v - j as f64);
            let at = |i: usize, j: usize| px[(j * w + i) * c + ch];
            (1.0 - fv) * ((1.0 - fu) * at(i, j) + fu * at(i1, j))
                + fv * ((1.0 - fu) * at(i, j1) + fu * at(i1, j1))
        };
        let mut all = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                let q = [x as f64 + 0.5, y as f64 + 0.5];
                let mut found = Vec::new();
                for tri in tris {
                    let d = tri.map(|v| pt[v as usize]);
                    let area = orient(d[0], d[1], d[2]);
                    if area == 0.0 {
                        continue;
                    }
                    let l = [
                        orient(q, d[1], d[2]) / area,
                        orient(d[0], q, d[2]) / area,
                        orient(d[0], d[1], q) / area,
                    ];
                    if l.iter().any(|&l| l < -1e-9) {
                        continue;
                    }
                    let back = |cs: &[[f64; 2]]| {
                        let v = tri.map(|v| cs[v as usize]);
                        [
                            l[0] * v[0][0] + l[1] * v[1][0] + l[2] * v[2][0],
                            l[0] * v[0][1] + l[1] * v[1][1] + l[2] * v[2][1],
                        ]
                    };
                    let (xa, xb) = (back(&ca), back(&cb));
                    found.push(
                        (0..c)
                            .map(|ch| {
                                (1.0 - s) * bilinear(a, xa[0], xa[1], ch)
                                    + s * bilinear(b, xb[0], xb[1], ch)
                            })
                            .collect(),
                    );
                }
                if found.is_empty() {
                    let at = (y * w + x) * c;
                    found.push(
                        (0..c)
                            .map(|ch| (1.0 - s) * a[at + ch] + s * b[at + ch])
                            .collect(),
                    );
                }
                all.push(found);
            }
        }
        all
    }

    /// The fast paths (fixed-point taps inside, clamped taps near the
    /// border, the shared-edge trimming, and the run search of a fold-over)
    /// against [`candidates`], on an RGB image with landmarks near the border,
    /// in between (no fold) and extrapolated far enough to fold.
    #[test]
    fn the_affine_warp_matches_the_slow_per_pixel_warp() {
        let (w, h) = (97, 61);
        let texture = |phase: f64| {
            let mut px = Vec::with_capacity(w * h * 3);
            for y in 0..h {
                for x in 0..w {
                    let (u, v) = (x as f64 / 7.0 + phase, y as f64 / 5.0);
                    px.extend([u.sin(), v.cos(), (u + v).sin() * 0.5]);
                }
            }
            px
        };
        let ma = [
            [3.0, 4.0],
            [50.0, 2.5],
            [94.0, 10.0],
            [30.0, 30.0],
            [70.0, 40.0],
            [10.0, 58.0],
        ];
        let mb = [
            [5.0, 8.0],
            [47.0, 5.0],
            [92.0, 6.0],
            [36.0, 27.0],
            [64.0, 45.0],
            [6.0, 55.0],
        ];
        let a = Object::image_with_landmarks(w, h, 3, texture(0.0), &ma).unwrap();
        let b = Object::image_with_landmarks(w, h, 3, texture(1.7), &mb).unwrap();
        let warp = Warp::prepared(WarpField::Affine, a.shape(), a.values()).unwrap();
        let mut out = vec![0.0; a.values().len()];
        let mut folded_somewhere = false;
        for t in [0.3, 0.5, 0.9, 4.0, -3.0] {
            warp.morph_into(a.shape(), a.values(), b.values(), t, &mut out)
                .unwrap();
            let all = candidates(a.shape(), warp.triangles(), a.values(), b.values(), t);
            for (i, cands) in all.iter().enumerate() {
                folded_somewhere |= cands.len() > 2;
                let got = &out[i * 3..i * 3 + 3];
                let best = cands
                    .iter()
                    .map(|c| {
                        c.iter()
                            .zip(got)
                            .map(|(x, y)| (x - y).abs())
                            .fold(0.0, f64::max)
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    best < 1e-7,
                    "t = {t}, pixel {i}: {got:?} is none of {cands:?}"
                );
            }
        }
        assert!(folded_somewhere, "the extrapolations fold the warp");
    }

    #[test]
    fn the_call_free_floor_is_f64_floor() {
        let mut cases = vec![
            0.0,
            -0.0,
            1.0 - f64::EPSILON,
            -1.0 + f64::EPSILON / 2.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        // Integers of every size up to past 2^53, and a fraction off each.
        for p in 0..60 {
            let n = (1u64 << p) as f64;
            for off in [-0.75, -0.5, -1.0 / 3.0, 0.0, 0.25, 0.5, 0.999] {
                cases.extend([n + off, -(n + off), n * 0.7 + off, -(n * 0.7 + off)]);
            }
        }
        for x in cases {
            assert_eq!(floor(x), x.floor(), "floor({x})");
        }
        assert!(floor(f64::NAN).is_nan());
    }

    #[test]
    fn bad_landmarks_are_named() {
        let flat = |x: f64, _| x * 0.01;
        let a = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0], [16.0, 24.0]]);
        // Too many for the thin-plate spline's dense system.
        let many: Vec<[f64; 2]> = (0..=MAX_TPS_LANDMARKS)
            .map(|i| [1.0 + (i % 60) as f64 * 0.5, 1.0 + (i / 60) as f64 * 0.5])
            .collect();
        let dense = image(32, 32, flat, &many);
        let e = Warp::thin_plate()
            .prepare(dense.shape(), dense.values())
            .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, reason } if field == "bases[0].landmarks" && reason.contains("at most 512")),
            "{e}"
        );
        assert!(Warp::affine()
            .prepare(dense.shape(), dense.values())
            .is_ok());
        // Too few.
        let two = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0]]);
        let e = Warp::affine()
            .prepare(two.shape(), two.values())
            .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field == "bases[0].landmarks"),
            "{e}"
        );
        // None.
        let plain = Object::image(4, 4, 1, vec![0.0; 16]).unwrap();
        assert!(Warp::affine()
            .prepare(plain.shape(), plain.values())
            .is_err());
        // A repeat, and one on a corner.
        let rep = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0], [8.0, 8.0]]);
        let e = Warp::affine()
            .prepare(rep.shape(), rep.values())
            .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field == "bases[0].landmarks[2]"),
            "{e}"
        );
        let corner = image(32, 32, flat, &[[8.0, 8.0], [32.0, 32.0], [16.0, 24.0]]);
        let e = Warp::affine()
            .prepare(corner.shape(), corner.values())
            .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field == "bases[0].landmarks[1]"),
            "{e}"
        );
        // Outside the image.
        let e = Object::image_with_landmarks(4, 4, 1, vec![0.0; 16], &[[1.0, 1.0], [4.5, 1.0]])
            .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field == "landmarks[1]"),
            "{e}"
        );
        // Folded over in the second base: landmark 2 crosses to the other
        // side of the line through 0 and 1.
        let folded = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0], [16.0, 4.0]]);
        let e = crate::space::Space::new(
            vec![a.clone(), folded],
            Arc::new(Warp::affine()),
            Arc::new(crate::distance::L2),
        )
        .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field.starts_with("bases[1].landmarks[")),
            "{e}"
        );
        // A count mismatch is the shape's.
        let four = image(
            32,
            32,
            flat,
            &[[8.0, 8.0], [24.0, 8.0], [16.0, 24.0], [16.0, 16.0]],
        );
        let e = crate::space::Space::new(
            vec![a, four],
            Arc::new(Warp::affine()),
            Arc::new(crate::distance::L2),
        )
        .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field == "bases[1].landmarks"),
            "{e}"
        );
    }

    #[test]
    fn synthesis_puts_the_landmarks_at_the_weighted_mean() {
        let bases: Vec<Object> = [
            ([30.0, 24.0], 6.0),
            ([34.0, 26.0], 8.0),
            ([32.0, 22.0], 7.0),
        ]
        .iter()
        .map(|&(c, r)| image(64, 48, disc(c, r), &ring(c, r, 8)))
        .collect();
        let space = crate::space::Space::new(
            bases.clone(),
            Arc::new(Warp::affine()),
            Arc::new(crate::distance::L2),
        )
        .unwrap();
        let w = [0.2, 0.5, 0.3];
        let out = space.synthesize(&w).unwrap().values;
        let p = 64 * 48;
        for j in 0..9 {
            for k in 0..2 {
                let want: f64 = bases
                    .iter()
                    .zip(w)
                    .map(|(b, w)| w * b.values()[p + 2 * j + k])
                    .sum();
                assert!((out[p + 2 * j + k] - want).abs() < 1e-12);
            }
        }
    }
}
