//! The thin-plate spline warp: the spline through the control points,
//! evaluated exactly on a grid and interpolated between.

use super::*;

/// The thin-plate grid step for control points `pts`: a sixth of their
/// closest distance, in 1..=`TPS_GRID` pixels.
pub(super) fn grid_step(pts: &[[f64; 2]]) -> usize {
    let mut closest = f64::INFINITY;
    for (i, p) in pts.iter().enumerate() {
        for q in &pts[..i] {
            closest = closest.min((p[0] - q[0]).hypot(p[1] - q[1]));
        }
    }
    ((closest / 6.0).floor() as usize).clamp(1, TPS_GRID)
}

/// The thin-plate spline kernel r^2 log r, from the squared distance.
#[inline]
pub(super) fn kernel(r2: f64) -> f64 {
    if r2 == 0.0 {
        0.0
    } else {
        0.5 * r2 * r2.ln()
    }
}

/// The thin-plate spline that maps `from[i]` to `to[i]` (coordinates scaled
/// by `scale`): kernel weights then the affine part (1, x, y), per output
/// coordinate.
pub(super) struct Spline {
    pub(super) centres: Vec<[f64; 2]>,
    pub(super) coef: [Vec<f64>; 2],
    pub(super) scale: f64,
}

impl Spline {
    pub(super) fn fit(from: &[[f64; 2]], to: &[[f64; 2]], scale: f64) -> Result<Spline> {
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

    pub(super) fn at(&self, x: f64, y: f64) -> [f64; 2] {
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
pub(super) struct GridMap {
    pub(super) step: usize,
    pub(super) nx: usize,
    pub(super) xs: Vec<[f64; 2]>,
}

impl GridMap {
    pub(super) fn new(spline: &Spline, w: usize, h: usize, step: usize) -> GridMap {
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
    pub(super) fn at(&self, x: usize, y: usize) -> [f64; 2] {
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
pub(super) fn thin_plate(
    image: &Image,
    pt: &[[f64; 2]],
    sides: &[Side; 2],
    out: &mut [f64],
) -> Result<()> {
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
