//! The blocked, multi-accumulator loops every pass over object-sized data
//! uses, each written once: the block length, lane sums over one to three
//! streams, and the weighted sum of bases.

/// Elements per block: a block of output (or of differences) stays in L1
/// while every base streams through it once, so passes are bound by memory
/// bandwidth.
pub(crate) const BLOCK: usize = 8192;

/// Independent accumulators: enough that the loop vectorises and is bound
/// by memory, not by the latency of one chain of adds.
const LANES: usize = 8;

/// sum_i f(s_0[i], ..., s_(K-1)[i]) over K streams of equal length, with
/// [`LANES`] accumulators. Chunks are taken as arrays, so the inner loop has
/// no bounds checks and vectorises once inlined.
#[inline(always)]
pub(crate) fn sum_lanes<const K: usize>(streams: [&[f64]; K], f: impl Fn([f64; K]) -> f64) -> f64 {
    let n = streams[0].len();
    debug_assert!(streams.iter().all(|s| s.len() == n));
    let full = n - n % LANES;
    let mut acc = [0.0f64; LANES];
    let mut k = 0;
    while k < full {
        let chunk: [&[f64; LANES]; K] =
            std::array::from_fn(|j| streams[j][k..k + LANES].try_into().expect("a full chunk"));
        for (l, a) in acc.iter_mut().enumerate() {
            *a += f(std::array::from_fn(|j| chunk[j][l]));
        }
        k += LANES;
    }
    let mut tail = 0.0;
    // One index walks all K streams at once: no iterator zips K of them.
    #[allow(clippy::needless_range_loop)]
    for i in full..n {
        tail += f(std::array::from_fn(|j| streams[j][i]));
    }
    acc.iter().sum::<f64>() + tail
}

/// sum_i f(a[i], b[i]).
#[inline]
pub(crate) fn sum_pairs(a: &[f64], b: &[f64], f: impl Fn(f64, f64) -> f64) -> f64 {
    sum_lanes([a, b], |[x, y]| f(x, y))
}

/// <a, a>.
#[inline]
pub(crate) fn square_norm(a: &[f64]) -> f64 {
    sum_lanes([a], |[x]| x * x)
}

/// sum_i c[i] (x[i] - y[i]): an inner product with a difference, formed
/// per element (not as <c, x> - <c, y>, which cancels when x and y are
/// close).
#[inline]
pub(crate) fn dot_difference(c: &[f64], x: &[f64], y: &[f64]) -> f64 {
    sum_lanes([c, x, y], |[c, x, y]| c * (x - y))
}

/// out = sum_i w[i] * bases[i], blocked so that `out` is written once.
pub(crate) fn weighted_sum_into(bases: &[Vec<f64>], w: &[f64], out: &mut [f64]) {
    for (start, block) in (0..).step_by(BLOCK).zip(out.chunks_mut(BLOCK)) {
        let end = start + block.len();
        let b0 = &bases[0][start..end];
        for (o, &x) in block.iter_mut().zip(b0) {
            *o = w[0] * x;
        }
        for (base, &wi) in bases.iter().zip(w).skip(1) {
            if wi == 0.0 {
                continue;
            }
            for (o, &x) in block.iter_mut().zip(&base[start..end]) {
                *o += wi * x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_sums_equal_plain_sums_for_every_tail_length() {
        for n in [0, 1, 7, 8, 9, 16, 17, 100] {
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos()).collect();
            let c: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 / 10.0).collect();
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
            let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!(close(sum_pairs(&a, &b, |x, y| x * y), dot));
            assert!(close(square_norm(&a), a.iter().map(|x| x * x).sum()));
            let dd: f64 = (0..n).map(|i| c[i] * (a[i] - b[i])).sum();
            assert!(close(dot_difference(&c, &a, &b), dd));
        }
    }

    #[test]
    fn the_weighted_sum_spans_block_boundaries() {
        let n = BLOCK + 5;
        let bases: Vec<Vec<f64>> = (0..3)
            .map(|k| (0..n).map(|i| (i * (k + 1)) as f64).collect())
            .collect();
        let w = [0.5, -1.0, 1.5];
        let mut out = vec![0.0; n];
        weighted_sum_into(&bases, &w, &mut out);
        for i in [0, 1, BLOCK - 1, BLOCK, n - 1] {
            let expect = 0.5 * i as f64 - 2.0 * i as f64 + 4.5 * i as f64;
            assert_eq!(out[i], expect);
        }
    }
}
