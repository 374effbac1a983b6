//! Bases kept a second time as 16-bit levels, for the linear least-squares
//! pass. A PNG's samples decode to k / 65535 (8-bit ones too: k / 255 is
//! 257 k / 65535, the same real, so the same double), so a space of images
//! usually holds nothing else, and its pass can read 2 bytes a value
//! instead of 8. That pass is bound by memory: over 16 bases of 2^20 values
//! it reads the target and B0 as doubles and the other 15 as levels, 46 MB
//! instead of 136; and 34 MB where the target is levels too
//! ([`TargetLevels`], `project_level_target`), read as levels with B0's.
//!
//! A base is kept as levels only if every value is exactly the double its
//! level decodes to (so -0.0, a value one ulp off, or anything outside
//! [0, 1] keeps the space on the f64 pass), and the pass then works with
//! the levels' exact differences: <C - B0, Bi - B0> is
//! sum_j (C - B0)_j (k_ij - k_0j) / 65535, the integer difference exact and
//! the division done once per base. That is the quantity the f64 pass
//! computes from rounded values, so the two agree to rounding (tested).
//! The levels cost a quarter of the bases' memory, built once per space.
//!
//! They are stored block by block (the passes' `BLOCK` values): block j of
//! every base in turn, then block j + 1. A pass reads one block of every
//! base before the next block, so it reads the levels as one run of
//! memory, front to back, instead of hopping between 15 arrays every 16
//! KB, where the processor's prefetcher restarted at each hop.

use std::ops::Range;

use crate::kernels::{difference_block, project_blocks, Dots, Pass, BLOCK};

/// The largest level: values are k / `LEVEL_MAX`, k in 0..=65535.
pub const LEVEL_MAX: f64 = 65535.0;

/// Every base as levels, block by block (see the module comment).
#[derive(Debug)]
pub struct Levels {
    data: Vec<u16>,
    /// Bases.
    count: usize,
}

impl Levels {
    /// The levels of `bases` (of one length, as a space's are), or `None`
    /// if any value is not exactly one.
    pub fn of(bases: &[Vec<f64>]) -> Option<Levels> {
        let (count, len) = (bases.len(), bases.first().map_or(0, Vec::len));
        if bases.iter().any(|b| b.len() != len) {
            return None;
        }
        let mut levels = Levels {
            data: vec![0; count * len],
            count,
        };
        // Written in place, block by block: no second copy of the levels.
        let ok = crate::kernels::vectorized(
            #[inline(always)]
            || {
                bases.iter().enumerate().all(|(i, b)| {
                    (0..len).step_by(BLOCK).all(|start| {
                        let r = start..(start + BLOCK).min(len);
                        let at = levels.at(i, &r);
                        levels_into(&mut levels.data[at..at + r.len()], &b[r])
                    })
                })
            },
        );
        ok.then_some(levels)
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        2 * self.data.len()
    }

    /// Where base `i`'s levels over the block `r` start in `data`.
    #[inline(always)]
    fn at(&self, i: usize, r: &Range<usize>) -> usize {
        // Every block before `r`'s is full: BLOCK values of each base.
        debug_assert!(
            r.start % BLOCK == 0
                && (r.end == r.start + BLOCK || r.end * self.count == self.data.len())
        );
        r.start * self.count + i * r.len()
    }

    /// Base `i`'s levels over `r`, one block as the passes take them: from
    /// a multiple of `BLOCK` to `BLOCK` values later, or to the end.
    #[inline(always)]
    fn block(&self, i: usize, r: Range<usize>) -> &[u16] {
        let at = self.at(i, &r);
        &self.data[at..at + r.len()]
    }
}

/// A target's values as levels, where every one is (a PNG's are): the
/// least-squares pass then reads 2 bytes a value of the target instead of
/// 8, and none of B0's doubles, and forms C - B0 exactly as integers. Made
/// only by [`TargetLevels::of`], which checks every value, so the levels
/// are the values.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TargetLevels(Vec<u16>);

impl TargetLevels {
    /// The levels of `values`, or `None` if any value is not exactly one.
    pub fn of(values: &[f64]) -> Option<TargetLevels> {
        as_levels(values).map(TargetLevels)
    }

    /// Values held.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether no value is held.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        2 * self.0.len()
    }
}

/// `values` as levels, or `None` if a value is not one. Tested by chunks
/// without a branch per value, so that the test vectorises (four
/// divisions an instruction): a PNG target's 2^20 values are checked at
/// its submission, where a scalar loop with a division per value took
/// longer than the pass that reads them.
fn as_levels(values: &[f64]) -> Option<Vec<u16>> {
    let mut out = vec![0u16; values.len()];
    let ok = crate::kernels::vectorized(
        #[inline(always)]
        || levels_into(&mut out, values),
    );
    ok.then_some(out)
}

/// Writes the levels of `values` to `out` by chunks, and tells whether
/// every value is exactly its level's double.
#[inline(always)]
fn levels_into(out: &mut [u16], values: &[f64]) -> bool {
    const CHUNK: usize = 64;
    out.chunks_mut(CHUNK)
        .zip(values.chunks(CHUNK))
        .all(|(o, v)| level_chunk(o, v))
}

/// Writes the nearest level of each value to `out`, and tells whether
/// every value is exactly its level's double.
#[inline(always)]
fn level_chunk(out: &mut [u16], values: &[f64]) -> bool {
    let mut ok = true;
    for (o, &x) in out.iter_mut().zip(values) {
        // `as` saturates (NaN and negatives to 0, beyond 1 to 65535), and
        // then the level's double differs from x in its bits, so the one
        // comparison refuses everything outside [0, 1] as well as -0.0
        // and values between levels.
        let k = (x * LEVEL_MAX + 0.5) as u16;
        ok &= (f64::from(k) / LEVEL_MAX).to_bits() == x.to_bits();
        *o = k;
    }
    ok
}

/// b[i] = <C - B0, B(i+1) - B0> and |C - B0|^2 like
/// `least_squares::project_differences`, reading B1.. as levels: `b0` is
/// B0's doubles (the block of C - B0 is formed from them, as there).
pub(crate) fn project_differences(levels: &Levels, b0: &[f64], c: &[f64], max_abs: f64) -> Pass {
    let d = levels.count - 1;
    let mut pass = project_blocks(
        c.len(),
        d,
        (2 + d.div_ceil(4)) * c.len(),
        #[inline(always)]
        |cd, r| difference_block(cd, &c[r.clone()], &b0[r], max_abs),
        #[inline(always)]
        |i, cd, r| dot_level_difference(cd, levels.block(i + 1, r.clone()), levels.block(0, r)),
        Dots::one_each(d),
    );
    for x in &mut pass.b {
        *x /= LEVEL_MAX;
    }
    pass
}

/// `project_differences` for a target of levels: every quantity is an
/// integer until the last division. C - B0 is k_c - k_0, each product
/// (k_c - k_0)(k_i - k_0) is below 2^32, and a segment's sum of 2^17 of
/// them below 2^49, so every sum is exact in doubles (up to objects of 2^21
/// values, beyond which only the segments' sum rounds): b and |C - B0|^2
/// are the exact values' rounding, closer than the f64 pass's, and the
/// same whatever the order. Levels are within every bound, so `within`.
///
/// Because every sum is exact, a segment's <C - B0, Bi - B0> is taken as
/// <C - B0, Bi> - <C - B0, B0>, exactly the same integer: <C - B0, B0>
/// once per block, and each base's levels read on their own instead of
/// forming a difference with B0's for every base (a subtraction and a
/// second stream per value and base fewer), with the same bits out.
pub(crate) fn project_level_target(levels: &Levels, target: &TargetLevels) -> Pass {
    let kc = &target.0;
    let d = levels.count - 1;
    let mut pass = project_blocks(
        kc.len(),
        d,
        (2 + d).div_ceil(4) * kc.len(),
        #[inline(always)]
        |cd, r| {
            for ((x, &c), &z) in cd.iter_mut().zip(&kc[r.clone()]).zip(levels.block(0, r)) {
                *x = f64::from(i32::from(c) - i32::from(z));
            }
            true
        },
        #[inline(always)]
        |i, cd, r| dot_level(cd, levels.block(i, r)),
        Dots {
            dots: d + 1,
            finish: |b: &mut Vec<f64>| {
                let on_b0 = b.remove(0);
                for x in b.iter_mut() {
                    *x -= on_b0;
                }
            },
        },
    );
    for x in &mut pass.b {
        *x /= LEVEL_MAX * LEVEL_MAX;
    }
    pass.c2 /= LEVEL_MAX * LEVEL_MAX;
    pass
}

/// sum_j c[j] x[j] over levels, with eight accumulators.
#[inline(always)]
fn dot_level(c: &[f64], x: &[u16]) -> f64 {
    const LANES: usize = 8;
    let mut acc = [0.0f64; LANES];
    let (cs, xs) = (c.chunks_exact(LANES), x.chunks_exact(LANES));
    let (ct, xt) = (cs.remainder(), xs.remainder());
    for (c, x) in cs.zip(xs) {
        for l in 0..LANES {
            acc[l] += c[l] * f64::from(x[l]);
        }
    }
    let mut tail = 0.0;
    for (c, &x) in ct.iter().zip(xt) {
        tail += c * f64::from(x);
    }
    acc.iter().sum::<f64>() + tail
}

/// sum_j c[j] (x[j] - y[j]) over levels, the difference formed exactly as
/// an integer, with eight accumulators.
#[inline(always)]
fn dot_level_difference(c: &[f64], x: &[u16], y: &[u16]) -> f64 {
    const LANES: usize = 8;
    let mut acc = [0.0f64; LANES];
    let (cs, xs, ys) = (
        c.chunks_exact(LANES),
        x.chunks_exact(LANES),
        y.chunks_exact(LANES),
    );
    let (ct, xt, yt) = (cs.remainder(), xs.remainder(), ys.remainder());
    for ((c, x), y) in cs.zip(xs).zip(ys) {
        for l in 0..LANES {
            acc[l] += c[l] * f64::from(i32::from(x[l]) - i32::from(y[l]));
        }
    }
    let mut tail = 0.0;
    for ((c, &x), &y) in ct.iter().zip(xt).zip(yt) {
        tail += c * f64::from(i32::from(x) - i32::from(y));
    }
    acc.iter().sum::<f64>() + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vectorized_level_dot_equals_the_baseline_one_bit_for_bit() {
        let n = 8192 + 11;
        let c: Vec<f64> = (0..n).map(|i| (i as f64 * 0.61).sin() * 0.5).collect();
        let x: Vec<u16> = (0..n).map(|i| (i * 7919 % 65536) as u16).collect();
        let y: Vec<u16> = (0..n).map(|i| (i * 104729 % 65536) as u16).collect();
        let plain = dot_level_difference(&c, &x, &y);
        let fast = crate::kernels::vectorized(|| dot_level_difference(&c, &x, &y));
        assert_eq!(plain.to_bits(), fast.to_bits());
        let slow: f64 = (0..n)
            .map(|i| c[i] * (f64::from(x[i]) - f64::from(y[i])))
            .sum();
        assert!((plain - slow).abs() <= 1e-9 * slow.abs().max(1.0));
    }

    /// The rule `as_levels` vectorises, one value at a time.
    fn as_levels_one_by_one(values: &[f64]) -> Option<Vec<u16>> {
        let mut out = Vec::with_capacity(values.len());
        for &x in values {
            if !(0.0..=1.0).contains(&x) {
                return None;
            }
            let k = (x * LEVEL_MAX + 0.5) as u16;
            if (f64::from(k) / LEVEL_MAX).to_bits() != x.to_bits() {
                return None;
            }
            out.push(k);
        }
        Some(out)
    }

    #[test]
    fn chunked_levels_agree_with_the_one_by_one_rule() {
        let n = 64 * 5 + 13;
        let levels: Vec<f64> = (0..n)
            .map(|i| f64::from((i as u32 * 40503) % 65536) / LEVEL_MAX)
            .collect();
        assert_eq!(as_levels(&levels), as_levels_one_by_one(&levels));
        assert!(as_levels(&levels).is_some());
        let bad = [
            -0.0,
            -1e-300,
            -1.0,
            1.0 + f64::EPSILON,
            2.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.5,
            f64::from_bits((1000.0 / LEVEL_MAX).to_bits() + 1),
        ];
        // Each bad value at the start, inside and at the end of chunks.
        for &x in &bad {
            for at in [0, 1, 63, 64, 65, 127, n - 1] {
                let mut v = levels.clone();
                v[at] = x;
                assert_eq!(as_levels(&v), None, "{x:e} at {at}");
                assert_eq!(as_levels_one_by_one(&v), None);
            }
        }
        assert_eq!(as_levels(&[]), Some(vec![]));
    }

    #[test]
    fn only_exact_levels_are_levels() {
        let exact: Vec<f64> = (0..=65535u32).map(|k| f64::from(k) / LEVEL_MAX).collect();
        let k = as_levels(&exact).expect("every level");
        assert!(k.iter().enumerate().all(|(i, &k)| usize::from(k) == i));
        // Eight-bit samples are levels too.
        assert!(as_levels(
            &(0..=255u32)
                .map(|k| f64::from(k) / 255.0)
                .collect::<Vec<_>>()
        )
        .is_some());
        // (1 / 3 is one: 65535 = 3 x 21845.)
        for bad in [-0.0, 1.0 + f64::EPSILON, -1e-300, f64::NAN, 0.5, 1.0 / 7.0] {
            let v = [0.0, bad, 1.0];
            assert!(as_levels(&v).is_none(), "{bad:e}");
        }
        let one_ulp_off = f64::from_bits((1000.0 / LEVEL_MAX).to_bits() + 1);
        assert!(as_levels(&[one_ulp_off]).is_none());
    }
}
