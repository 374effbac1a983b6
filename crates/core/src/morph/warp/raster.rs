//! Rasterising the warped triangles: each output pixel's triangle, the
//! affine map back into each side, and the span of pixels a triangle
//! covers on a row, stepped in fixed point.

use super::*;

/// The affine map of triangle `d` onto triangle `s`, as (x, y) -> (m00 x +
/// m01 y + m02, m10 x + m11 y + m12).
pub(super) fn affine_map(d: [[f64; 2]; 3], s: [[f64; 2]; 3]) -> [f64; 6] {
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
pub(super) struct Placed {
    pub(super) edges: Edges,
    pub(super) rows: (usize, usize),
    pub(super) maps: [Option<[f64; 6]>; 2],
    /// Per live side: whether every source position lies inside the image
    /// far enough for all four bilinear taps (see [`interior_steps`]), so
    /// that its spans need no per-span bounds.
    pub(super) inside: [bool; 2],
}

/// The piecewise-affine warp and dissolve into `out` (pixels only), row by
/// row: each row's spans of the triangles that cross it are filled left to
/// right, so that the output is written, and the sources read, in memory
/// order (a triangle-by-triangle walk jumped a row's stride at every span).
pub(super) fn affine(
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

pub(super) fn rows_of<const C: usize>(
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
pub(super) fn fill_span<const C: usize>(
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
pub(super) const FRAC: u32 = 32;

/// A source position as fixed-point (u, v) = (x - 0.5, y - 0.5), so that
/// along a span the taps' indices are shifts and their fractions one
/// conversion each: no float-to-integer conversion, which Rust saturates
/// (a compare and two moves each), in the inner loop.
#[derive(Clone, Copy)]
pub(super) struct Fixed {
    pub(super) u: i64,
    pub(super) v: i64,
}

impl Fixed {
    pub(super) fn at(x: f64, y: f64) -> Fixed {
        Fixed::step(x - 0.5, y - 0.5)
    }

    pub(super) fn step(dx: f64, dy: f64) -> Fixed {
        let one = (1u64 << FRAC) as f64;
        Fixed {
            u: floor(dx * one + 0.5) as i64,
            v: floor(dy * one + 0.5) as i64,
        }
    }

    #[inline(always)]
    pub(super) fn add(&mut self, d: Fixed) {
        self.u += d.u;
        self.v += d.v;
    }

    /// `k` steps of `d` at once, the same as `k` calls of [`Fixed::add`].
    #[inline]
    pub(super) fn skip(&mut self, d: Fixed, k: usize) {
        self.u += d.u * k as i64;
        self.v += d.v * k as i64;
    }

    /// The bilinear sample of `C` channels at an interior position (see
    /// [`interior_steps`]).
    #[inline(always)]
    pub(super) fn texel<const C: usize>(self, pixels: &[f64], w: usize) -> [f64; C] {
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
pub(super) fn taps<const C: usize>(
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
pub(super) fn interior_steps(axes: &[(f64, f64, usize)], n: usize) -> (usize, usize) {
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
pub(super) fn floor(x: f64) -> f64 {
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
pub(super) const EDGE_SLACK: f64 = 1e-9;

/// The first pixel row or column whose centre is at or past `v`.
pub(super) fn pixel_from(v: f64, n: usize) -> usize {
    let i = -floor(-(v - 0.5 - EDGE_SLACK));
    if i <= 0.0 {
        0
    } else {
        (i as usize).min(n)
    }
}

/// One past the last pixel row or column whose centre is at or before `v`.
pub(super) fn pixel_to(v: f64, n: usize) -> usize {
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
pub(super) struct Edges(pub(super) [(Bound, f64, f64); 3]);

#[derive(Clone, Copy, PartialEq)]
pub(super) enum Bound {
    Left,
    Right,
    Flat,
}

impl Edges {
    pub(super) fn of(d: [[f64; 2]; 3]) -> Edges {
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
    pub(super) fn span(&self, yc: f64, w: usize) -> Option<(usize, usize)> {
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
