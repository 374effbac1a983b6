//! The blocked, multi-accumulator loops every pass over object-sized data
//! uses, each written once: the block length, lane sums over one to three
//! streams, and the weighted sum of bases.

/// Elements per block: a block of output (or of differences) stays in L1
/// while every base streams through it once, so passes are bound by memory
/// bandwidth.
pub(crate) const BLOCK: usize = 8192;

/// Values per segment: passes over objects larger than this are cut into
/// segments at fixed offsets, each summed on its own and the segments' sums
/// added in order. The offsets depend on the length alone, so a result is
/// the same bit for bit whether its segments ran on one thread or several.
pub(crate) const SEGMENT: usize = 16 * BLOCK;

/// Values read by a pass (every stream counted) from which it is spread
/// over threads: 32 MB, at least 2 ms of memory traffic, against tens of
/// microseconds to start a thread. One core cannot draw a machine's memory
/// bandwidth on its own (numpy's BLAS uses every core for the same pass).
const PARALLEL_MIN: usize = 1 << 22;

/// Most threads one pass uses.
const THREADS_MAX: usize = 8;

/// Threads for a pass reading `work` values over `segments` segments.
fn threads_for(work: usize, segments: usize) -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    if work < PARALLEL_MIN || segments < 2 {
        return 1;
    }
    let cores = *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    cores.min(segments).min(THREADS_MAX)
}

/// `f` over each segment of `0..len`, in segment order, spread over threads
/// when the pass reads at least `PARALLEL_MIN` values (`work`).
pub(crate) fn map_segments<T: Send>(
    len: usize,
    work: usize,
    f: impl Fn(std::ops::Range<usize>) -> T + Sync,
) -> Vec<T> {
    let segments: Vec<_> = (0..len)
        .step_by(SEGMENT)
        .map(|s| s..(s + SEGMENT).min(len))
        .collect();
    let threads = threads_for(work, segments.len());
    if threads == 1 {
        return segments.into_iter().map(f).collect();
    }
    let per = segments.len().div_ceil(threads);
    let mut out: Vec<Option<T>> = std::iter::repeat_with(|| None)
        .take(segments.len())
        .collect();
    let run = |ranges: &[std::ops::Range<usize>], outs: &mut [Option<T>]| {
        for (r, o) in ranges.iter().zip(outs) {
            *o = Some(f(r.clone()));
        }
    };
    std::thread::scope(|scope| {
        let mut parts = segments.chunks(per).zip(out.chunks_mut(per));
        // This thread takes the first share rather than waiting idle.
        let mine = parts.next();
        for (ranges, outs) in parts {
            scope.spawn(|| run(ranges, outs));
        }
        if let Some((ranges, outs)) = mine {
            run(ranges, outs);
        }
    });
    out.into_iter()
        .map(|o| o.expect("every segment ran"))
        .collect()
}

/// b[i] = sum over blocks of `dot(i, C - B0, block)` for i in 0..d, and
/// |C - B0|^2: the least-squares pass, in one blocked sweep by segments
/// (threaded when it reads `work` values or more) whose sums are added in
/// order. The block of C - B0 stays in cache while `dot` reads each base's
/// block against it; `b0` is B0's doubles.
pub(crate) fn project_blocks(
    b0: &[f64],
    c: &[f64],
    d: usize,
    work: usize,
    dot: impl Fn(usize, &[f64], std::ops::Range<usize>) -> f64 + Sync,
) -> (Vec<f64>, f64) {
    let parts = map_segments(c.len(), work, |range| {
        let mut b = vec![0.0; d];
        let mut c2 = 0.0;
        let mut cd = [0.0f64; BLOCK];
        for start in range.clone().step_by(BLOCK) {
            let end = (start + BLOCK).min(range.end);
            let w = end - start;
            for ((x, &y), &z) in cd.iter_mut().zip(&c[start..end]).zip(&b0[start..end]) {
                *x = y - z;
            }
            c2 += square_norm(&cd[..w]);
            for (i, bi) in b.iter_mut().enumerate() {
                *bi += dot(i, &cd[..w], start..end);
            }
        }
        (b, c2)
    });
    let mut b = vec![0.0; d];
    let mut c2 = 0.0;
    for (pb, pc) in parts {
        for (x, y) in b.iter_mut().zip(pb) {
            *x += y;
        }
        c2 += pc;
    }
    (b, c2)
}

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

/// out = sum_i w[i] * bases[i], blocked so that `out` is written once, and
/// spread over threads by segment like [`map_segments`] (each output value
/// is formed by one thread in the same order, so threads change nothing).
pub(crate) fn weighted_sum_into(bases: &[Vec<f64>], w: &[f64], out: &mut [f64]) {
    let threads = threads_for(bases.len() * out.len(), out.len().div_ceil(SEGMENT));
    if threads == 1 {
        return weighted_sum_segment(bases, w, out, 0);
    }
    let per = out.len().div_ceil(SEGMENT).div_ceil(threads) * SEGMENT;
    std::thread::scope(|scope| {
        let mut parts = (0..).step_by(per).zip(out.chunks_mut(per));
        let mine = parts.next();
        for (start, part) in parts {
            scope.spawn(move || weighted_sum_segment(bases, w, part, start));
        }
        if let Some((start, part)) = mine {
            weighted_sum_segment(bases, w, part, start);
        }
    });
}

/// `weighted_sum_into` over the output values from `offset`.
fn weighted_sum_segment(bases: &[Vec<f64>], w: &[f64], out: &mut [f64], offset: usize) {
    for (start, block) in (offset..).step_by(BLOCK).zip(out.chunks_mut(BLOCK)) {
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
    fn segments_cover_the_range_in_order_on_any_number_of_threads() {
        for len in [0, 1, SEGMENT - 1, SEGMENT, 3 * SEGMENT + 17] {
            let one = map_segments(len, 0, |r| r);
            let many = map_segments(len, PARALLEL_MIN, |r| r);
            assert_eq!(one, many);
            let mut next = 0;
            for r in &one {
                assert_eq!(r.start, next);
                assert!(r.len() <= SEGMENT && !r.is_empty());
                next = r.end;
            }
            assert_eq!(next, len);
        }
    }

    #[test]
    fn the_threaded_weighted_sum_equals_the_plain_one_bit_for_bit() {
        // Long enough for several threads: 3 bases of 2^21 values.
        let n = PARALLEL_MIN / 2 + 3;
        let bases: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                (0..n)
                    .map(|i| ((i * (k + 3)) as f64 * 1e-3).sin())
                    .collect()
            })
            .collect();
        let w = [0.25, -0.75, 1.5];
        let mut threaded = vec![0.0; n];
        weighted_sum_into(&bases, &w, &mut threaded);
        let mut plain = vec![0.0; n];
        weighted_sum_segment(&bases, &w, &mut plain, 0);
        assert!(threaded
            .iter()
            .zip(&plain)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        let i = n - 1;
        assert_eq!(
            plain[i],
            0.25 * bases[0][i] - 0.75 * bases[1][i] + 1.5 * bases[2][i]
        );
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
