//! Bilinear sampling of an image, and the two sides of a dissolve.

use super::*;

/// An image's size.
pub(super) struct Image {
    pub(super) w: usize,
    pub(super) h: usize,
    pub(super) c: usize,
}

/// One of the two images being dissolved: its pixels, its control points
/// and its dissolve weight.
pub(super) struct Side<'a> {
    pub(super) pixels: &'a [f64],
    pub(super) controls: &'a [[f64; 2]],
    pub(super) weight: f64,
}

impl Image {
    /// The bilinear sample at (x, y) of `C` channels: inside the image
    /// without clamping or wide conversions (the common case), else
    /// through [`Image::sample_into`].
    #[inline(always)]
    pub(super) fn texel<const C: usize>(&self, pixels: &[f64], x: f64, y: f64) -> [f64; C] {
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
    pub(super) fn sample_into(&self, pixels: &[f64], x: f64, y: f64, weight: f64, acc: &mut [f64]) {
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
pub(super) fn add_weighted(acc: &mut [f64], weight: f64, pixel: &[f64]) {
    for (o, v) in acc.iter_mut().zip(pixel) {
        *o += weight * v;
    }
}

/// The lower sample index, the fraction towards the next and the next index
/// along an axis of `n` pixels, for coordinate `x` in pixel units.
#[inline]
pub(super) fn axis(x: f64, n: usize) -> (usize, f64, usize) {
    let u = (x - 0.5).clamp(0.0, (n - 1) as f64);
    let i = (u as usize).min(n - 1);
    (i, u - i as f64, (i + 1).min(n - 1))
}
