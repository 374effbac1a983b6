//! Intrinsic polygon interpolation (Sederberg, Gao, Wang, Mu 1993): edge
//! lengths and turning angles are interpolated, the polygon is closed with the
//! smallest weighted change of edge lengths, and placed by interpolating the
//! first vertex and the first edge's direction.

use std::f64::consts::PI;

use super::{polygons_only, Morph, Prepared};
use crate::error::{CoreError, Result};
use crate::object::Shape;

/// The `intrinsic` morph, for polygons.
#[derive(Debug, Clone, Copy, Default)]
pub struct Intrinsic;

/// Edge lengths, the first edge's direction, and the turning angle at each
/// vertex (between the edge that ends there and the one that starts there).
struct Intrinsics {
    len: Vec<f64>,
    dir0: f64,
    turn: Vec<f64>,
}

fn intrinsics(p: &[f64]) -> Intrinsics {
    let n = p.len() / 2;
    let edge = |i: usize| {
        let j = (i + 1) % n;
        (p[2 * j] - p[2 * i], p[2 * j + 1] - p[2 * i + 1])
    };
    let len = (0..n).map(|i| edge(i).0.hypot(edge(i).1)).collect();
    let (x0, y0) = edge(0);
    let turn = (0..n)
        .map(|i| {
            let (ax, ay) = edge((i + n - 1) % n);
            let (bx, by) = edge(i);
            (ax * by - ay * bx).atan2(ax * bx + ay * by)
        })
        .collect();
    Intrinsics {
        len,
        dir0: y0.atan2(x0),
        turn,
    }
}

/// Wraps an angle difference into (-pi, pi].
fn wrap(a: f64) -> f64 {
    let w = a - 2.0 * PI * (a / (2.0 * PI)).round();
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

impl Morph for Intrinsic {
    /// Measured: about 1 us a call and 37 ns a value.
    fn evaluation_seconds(&self, values: usize) -> f64 {
        1e-6 + 3.7e-8 * values as f64
    }

    fn name(&self) -> &'static str {
        "intrinsic"
    }

    fn prepare(&self, shape: &Shape, _reference: &[f64]) -> Result<Prepared> {
        polygons_only("`intrinsic`", shape)
    }

    fn morph_into(
        &self,
        _shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        let n = a.len() / 2;
        let (ia, ib) = (intrinsics(a), intrinsics(b));
        let lerp = |x: f64, y: f64| x + t * (y - x);
        let mut len: Vec<f64> = ia
            .len
            .iter()
            .zip(&ib.len)
            .map(|(&x, &y)| lerp(x, y))
            .collect();
        // Edge directions: the first edge's direction the short way round,
        // then accumulated interpolated turning angles.
        let mut dir = Vec::with_capacity(n);
        let mut phi = ia.dir0 + t * wrap(ib.dir0 - ia.dir0);
        for i in 0..n {
            if i > 0 {
                phi += lerp(ia.turn[i], ib.turn[i]);
            }
            dir.push(phi.sin_cos());
        }
        // Closing: min sum ((L'_i - L_i) / S_i)^2 subject to sum L'_i u_i = 0,
        // with Sederberg's weights S_i = max(|LA_i - LB_i|, 1e-4 * max change).
        let change: Vec<f64> = ia
            .len
            .iter()
            .zip(&ib.len)
            .map(|(x, y)| (x - y).abs())
            .collect();
        let max_change = change.iter().fold(0.0f64, |m, &c| m.max(c));
        let s2: Vec<f64> = change
            .iter()
            .map(|&c| {
                if max_change > 0.0 {
                    c.max(1e-4 * max_change).powi(2)
                } else {
                    1.0
                }
            })
            .collect();
        let (mut ex, mut ey) = (0.0, 0.0);
        let (mut mxx, mut mxy, mut myy) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let (s, c) = dir[i];
            ex += len[i] * c;
            ey += len[i] * s;
            mxx += s2[i] * c * c;
            mxy += s2[i] * c * s;
            myy += s2[i] * s * s;
        }
        let det = mxx * myy - mxy * mxy;
        if det > 1e-300 {
            let lx = (myy * ex - mxy * ey) / det;
            let ly = (mxx * ey - mxy * ex) / det;
            for i in 0..n {
                let (s, c) = dir[i];
                len[i] -= s2[i] * (c * lx + s * ly);
            }
        }
        // Place: the first vertex moves linearly, then walk the edges.
        out[0] = lerp(a[0], b[0]);
        out[1] = lerp(a[1], b[1]);
        for i in 1..n {
            let (s, c) = dir[i - 1];
            out[2 * i] = out[2 * i - 2] + len[i - 1] * c;
            out[2 * i + 1] = out[2 * i - 1] + len[i - 1] * s;
        }
        if out.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::Morph {
                morph: "intrinsic".into(),
                reason: "the interpolated polygon is not finite".into(),
            });
        }
        Ok(())
    }
}
