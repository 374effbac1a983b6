//! Animations as curves s(t) in a space (seed 5.6): keyframes in coordinate
//! space, interpolated linearly or by Catmull-Rom, sampled into frames.
//!
//! Interpolation is in coordinates (x1..x(n-1)); weights follow as
//! x0 = 1 - sum, so the curve stays in the space's affine hull and every
//! frame's weights sum to 1. Catmull-Rom here is the cubic Hermite spline
//! whose tangent at key i is the chord (p(i+1) - p(i-1)) / (t(i+1) - t(i-1)),
//! which handles unevenly spaced key times; the end tangents are one-sided
//! chords. It passes through every key exactly: at a key time a frame's
//! coordinates are that key's, bit for bit, so the frame equals synthesis at
//! the key's weights.

use crate::error::{CoreError, Result};

crate::named_enum! {
    /// How the curve runs between keyframes.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Interpolation {
        Linear = "linear",
        CatmullRom = "catmull_rom",
    }
}

/// Keyframes: strictly increasing times with coordinates of one length.
#[derive(Debug, Clone)]
pub struct Curve {
    times: Vec<f64>,
    points: Vec<Vec<f64>>,
    interpolation: Interpolation,
}

impl Curve {
    /// Checks and builds a curve from `(time, coordinates)` keys.
    pub fn new(keys: Vec<(f64, Vec<f64>)>, interpolation: Interpolation) -> Result<Curve> {
        if keys.is_empty() {
            return Err(CoreError::invalid(
                "keyframes",
                "give at least one keyframe",
            ));
        }
        let dim = keys[0].1.len();
        for (i, (t, p)) in keys.iter().enumerate() {
            if !t.is_finite() {
                return Err(CoreError::invalid(
                    format!("keyframes[{i}].time"),
                    "must be finite",
                ));
            }
            if i > 0 && *t <= keys[i - 1].0 {
                return Err(CoreError::invalid(
                    format!("keyframes[{i}].time"),
                    format!(
                        "times must increase strictly; {t} follows {}",
                        keys[i - 1].0
                    ),
                ));
            }
            if p.len() != dim {
                return Err(CoreError::invalid(
                    format!("keyframes[{i}]"),
                    format!(
                        "expected {dim} coordinates like keyframes[0], got {}",
                        p.len()
                    ),
                ));
            }
        }
        let (times, points) = keys.into_iter().unzip();
        Ok(Curve {
            times,
            points,
            interpolation,
        })
    }

    /// First and last key time.
    pub fn span(&self) -> (f64, f64) {
        (self.times[0], *self.times.last().expect("non-empty"))
    }

    /// The key times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Coordinates at time `t`, clamped to the span.
    pub fn at(&self, t: f64) -> Vec<f64> {
        let n = self.times.len();
        let (t0, t1) = self.span();
        if n == 1 || t <= t0 {
            return self.points[0].clone();
        }
        if t >= t1 {
            return self.points[n - 1].clone();
        }
        // The segment [k, k + 1] holding t; an exact key time returns the key.
        let k = match self.times.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => return self.points[i].clone(),
            Err(i) => i - 1,
        };
        let (ta, tb) = (self.times[k], self.times[k + 1]);
        let h = tb - ta;
        let s = (t - ta) / h;
        let (pa, pb) = (&self.points[k], &self.points[k + 1]);
        match self.interpolation {
            Interpolation::Linear => pa.iter().zip(pb).map(|(a, b)| a + s * (b - a)).collect(),
            Interpolation::CatmullRom => {
                let ma = self.tangent(k);
                let mb = self.tangent(k + 1);
                let (s2, s3) = (s * s, s * s * s);
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                (0..pa.len())
                    .map(|j| h00 * pa[j] + h10 * h * ma[j] + h01 * pb[j] + h11 * h * mb[j])
                    .collect()
            }
        }
    }

    /// The chord tangent at key `i` (one-sided at the ends).
    fn tangent(&self, i: usize) -> Vec<f64> {
        let n = self.times.len();
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let dt = self.times[b] - self.times[a];
        self.points[a]
            .iter()
            .zip(&self.points[b])
            .map(|(pa, pb)| (pb - pa) / dt)
            .collect()
    }

    /// `count` frame times evenly over the span, both ends included (one
    /// frame at the first key when `count` is 1 or the span is a point).
    pub fn frame_times(&self, count: usize) -> Vec<f64> {
        let (t0, t1) = self.span();
        if count <= 1 || t1 == t0 {
            return vec![t0];
        }
        (0..count)
            .map(|k| {
                if k == count - 1 {
                    t1
                } else {
                    t0 + (t1 - t0) * k as f64 / (count - 1) as f64
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys() -> Vec<(f64, Vec<f64>)> {
        vec![
            (0.0, vec![0.0, 0.0]),
            (0.5, vec![1.0, 0.0]),
            (2.0, vec![1.0, 1.0]),
            (3.0, vec![-0.5, 2.0]),
        ]
    }

    #[test]
    fn both_interpolations_pass_through_every_key_exactly() {
        for i in [Interpolation::Linear, Interpolation::CatmullRom] {
            let c = Curve::new(keys(), i).unwrap();
            for (t, p) in keys() {
                assert_eq!(c.at(t), p);
            }
        }
    }

    #[test]
    fn linear_is_the_chord_and_catmull_rom_reproduces_a_straight_line() {
        let c = Curve::new(keys(), Interpolation::Linear).unwrap();
        let p = c.at(1.25);
        assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 0.5).abs() < 1e-15);
        // Keys on a line at uneven times, moving at one speed: the Hermite
        // spline with chord tangents is that line, at that speed.
        let line: Vec<(f64, Vec<f64>)> = [0.0, 0.3, 1.7, 2.0]
            .iter()
            .map(|&t| (t, vec![2.0 * t - 1.0, -t]))
            .collect();
        let c = Curve::new(line, Interpolation::CatmullRom).unwrap();
        for t in [0.1, 0.9, 1.2, 1.99] {
            let p = c.at(t);
            assert!((p[0] - (2.0 * t - 1.0)).abs() < 1e-12, "{t}: {p:?}");
            assert!((p[1] + t).abs() < 1e-12);
        }
    }

    #[test]
    fn catmull_rom_is_c1_at_inner_keys() {
        let c = Curve::new(keys(), Interpolation::CatmullRom).unwrap();
        let e = 1e-6;
        for t in [0.5, 2.0] {
            let left: Vec<f64> = c
                .at(t)
                .iter()
                .zip(c.at(t - e))
                .map(|(a, b)| (a - b) / e)
                .collect();
            let right: Vec<f64> = c
                .at(t + e)
                .iter()
                .zip(c.at(t))
                .map(|(a, b)| (a - b) / e)
                .collect();
            for j in 0..2 {
                assert!((left[j] - right[j]).abs() < 1e-4, "{t}: {left:?} {right:?}");
            }
        }
    }

    #[test]
    fn bad_keys_name_the_field() {
        let e = Curve::new(
            vec![(1.0, vec![0.0]), (1.0, vec![1.0])],
            Interpolation::Linear,
        )
        .unwrap_err();
        assert!(e.to_string().contains("keyframes[1].time"), "{e}");
        let e = Curve::new(
            vec![(0.0, vec![0.0]), (1.0, vec![1.0, 2.0])],
            Interpolation::Linear,
        )
        .unwrap_err();
        assert!(e.to_string().contains("keyframes[1]"), "{e}");
    }

    #[test]
    fn frame_times_cover_the_span_and_hit_its_ends() {
        let c = Curve::new(keys(), Interpolation::Linear).unwrap();
        let f = c.frame_times(7);
        assert_eq!((f[0], f[6], f.len()), (0.0, 3.0, 7));
        assert!((f[1] - 0.5).abs() < 1e-15);
    }
}
