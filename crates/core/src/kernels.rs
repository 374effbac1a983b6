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
    // Each thread takes the next segment not yet taken, rather than a fixed
    // share: on a shared machine one core is often busy (the service's own
    // runtime, a client), and a fixed half would leave the pass waiting for
    // the slower thread. Results are kept by segment, so the order of the
    // sums (and the result, bit for bit) does not depend on who ran what.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let run = || {
        let mut mine = vec![];
        loop {
            let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let Some(r) = segments.get(k) else {
                return mine;
            };
            mine.push((k, f(r.clone())));
        }
    };
    let mut out: Vec<Option<T>> = std::iter::repeat_with(|| None)
        .take(segments.len())
        .collect();
    let mut place = |ran: Vec<(usize, T)>| {
        for (k, t) in ran {
            out[k] = Some(t);
        }
    };
    std::thread::scope(|scope| {
        let others: Vec<_> = (1..threads).map(|_| scope.spawn(run)).collect();
        // This thread takes segments too rather than waiting idle.
        place(run());
        for h in others {
            place(h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)));
        }
    });
    out.into_iter()
        .map(|o| o.expect("every segment ran"))
        .collect()
}

/// Runs `f` compiled for the widest vector instructions this processor has
/// (AVX2 on most x86-64 machines, detected once at run time), so that a
/// build for baseline x86-64 still converts and multiplies four doubles an
/// instruction in its passes. The instructions are IEEE operations lane by
/// lane and no multiply-add is fused (Rust never contracts), so results
/// are the same bit for bit either way. What `f` calls must be
/// `#[inline(always)]` to be compiled so: code called out of line runs as
/// built.
#[inline(always)]
pub(crate) fn vectorized<R>(f: impl FnOnce() -> R) -> R {
    /// `f` as pulp's operation: pulp compiles `with_simd` once per
    /// instruction set, and `inline(always)` pulls `f` into each copy.
    struct Op<F>(F);
    impl<R, F: FnOnce() -> R> pulp::WithSimd for Op<F> {
        type Output = R;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> R {
            (self.0)()
        }
    }
    pulp::Arch::new().dispatch(Op(f))
}

/// Whether every value is a number of magnitude at most `max`, without a
/// branch per value (so that it vectorises).
#[inline(always)]
fn all_within(values: &[f64], max: f64) -> bool {
    values.iter().fold(true, |ok, v| ok & (v.abs() <= max))
}

/// The index of the first value that is not a number of magnitude at most
/// `max` (NaN and the infinities are not), tested by chunks without a
/// branch so that the test vectorises: a target's check costs a fraction of
/// the pass that follows it, not a scalar loop over it.
pub(crate) fn first_beyond(values: &[f64], max: f64) -> Option<usize> {
    const CHUNK: usize = 64;
    let beyond = |v: &f64| v.is_nan() || v.abs() > max;
    vectorized(
        #[inline(always)]
        || {
            let chunks = values.chunks_exact(CHUNK);
            let tail = chunks.remainder();
            for (k, chunk) in chunks.enumerate() {
                if !all_within(chunk, max) {
                    return chunk.iter().position(beyond).map(|i| k * CHUNK + i);
                }
            }
            let start = values.len() - tail.len();
            tail.iter().position(beyond).map(|i| start + i)
        },
    )
}

/// What the least-squares pass finds: b[i] = <C - B0, B(i+1) - B0>,
/// |C - B0|^2, and whether every value of C is a number of magnitude at
/// most the bound the pass was given (NaN and the infinities are not).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Pass {
    pub b: Vec<f64>,
    pub c2: f64,
    pub within: bool,
}

/// Fills a block of C - B0 from the doubles of C and B0, and tells whether
/// C's values there are numbers of magnitude at most `max_abs`: so that a
/// target is read once, not once for its check and once for its pass.
#[inline(always)]
pub(crate) fn difference_block(cd: &mut [f64], c: &[f64], b0: &[f64], max_abs: f64) -> bool {
    for ((x, &y), &z) in cd.iter_mut().zip(c).zip(b0) {
        *x = y - z;
    }
    // Apart from the loop above, which it would keep from vectorising; the
    // block is in L1 by now.
    all_within(c, max_abs)
}

/// How a pass's dot products per block make its `b`: `dots` sums per
/// block, and `finish`, which turns a segment's sums into that segment's
/// part of `b` (`d` values) before the segments are added in order.
pub(crate) struct Dots<F> {
    pub dots: usize,
    pub finish: F,
}

impl Dots<fn(&mut Vec<f64>)> {
    /// One dot per entry of `b`, taken as they are.
    pub fn one_each(d: usize) -> Self {
        Dots {
            dots: d,
            finish: |_| {},
        }
    }
}

/// b[i] = sum over blocks of `dot(i, C - B0, block)` for i in 0..d, and
/// |C - B0|^2, over objects of `len` values: the least-squares pass, in one
/// blocked sweep by segments (threaded when it reads `work` values or more)
/// whose sums are added in order. `fill(cd, range)` writes the block of
/// C - B0 for `range` and says whether its values were within bounds; the
/// block stays in cache while `dot` reads each base's block against it.
/// `dots` says how many dots a block takes and how a segment's sums make
/// its part of `b` (`Dots::one_each`: one per entry, as they are).
pub(crate) fn project_blocks(
    len: usize,
    d: usize,
    work: usize,
    fill: impl Fn(&mut [f64], std::ops::Range<usize>) -> bool + Sync,
    dot: impl Fn(usize, &[f64], std::ops::Range<usize>) -> f64 + Sync,
    dots: Dots<impl Fn(&mut Vec<f64>) + Sync>,
) -> Pass {
    let parts = map_segments(len, work, |range| {
        let mut b = vec![0.0; dots.dots];
        let mut c2 = 0.0;
        let mut within = true;
        let mut cd = [0.0f64; BLOCK];
        for start in range.clone().step_by(BLOCK) {
            let end = (start + BLOCK).min(range.end);
            let w = end - start;
            vectorized(
                #[inline(always)]
                || {
                    within &= fill(&mut cd[..w], start..end);
                    c2 += square_norm(&cd[..w]);
                    for (i, bi) in b.iter_mut().enumerate() {
                        *bi += dot(i, &cd[..w], start..end);
                    }
                },
            );
        }
        (dots.finish)(&mut b);
        debug_assert_eq!(b.len(), d);
        (b, c2, within)
    });
    let mut pass = Pass {
        b: vec![0.0; d],
        c2: 0.0,
        within: true,
    };
    for (pb, pc, pw) in parts {
        for (x, y) in pass.b.iter_mut().zip(pb) {
            *x += y;
        }
        pass.c2 += pc;
        pass.within &= pw;
    }
    pass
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
#[inline(always)]
pub(crate) fn square_norm(a: &[f64]) -> f64 {
    sum_lanes([a], |[x]| x * x)
}

/// sum_i c[i] (x[i] - y[i]): an inner product with a difference, formed
/// per element (not as <c, x> - <c, y>, which cancels when x and y are
/// close).
#[inline(always)]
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
    fn the_vectorized_kernels_equal_the_baseline_ones_bit_for_bit() {
        // Where the machine has AVX2 the dispatched copy runs it; the plain
        // call is built for baseline x86-64. Any fused or reordered
        // operation would show in the last bits.
        let n = 3 * BLOCK + 13;
        let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() * 1e3).collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 1.91).cos() / 7.0).collect();
        let c: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let same = |x: f64, y: f64| assert_eq!(x.to_bits(), y.to_bits(), "{x:e} {y:e}");
        same(
            vectorized(|| dot_difference(&c, &a, &b)),
            dot_difference(&c, &a, &b),
        );
        same(vectorized(|| square_norm(&a)), square_norm(&a));
    }

    #[test]
    fn the_first_value_beyond_is_found_wherever_it_is() {
        let max = 1e150;
        for len in [0, 1, 63, 64, 65, 200] {
            let ok: Vec<f64> = (0..len).map(|i| max * (i as f64).sin()).collect();
            assert_eq!(first_beyond(&ok, max), None);
            for at in [0, 1, 62, 63, 64, 65, 127, 128, 199] {
                if at >= len {
                    continue;
                }
                for bad in [
                    f64::NAN,
                    f64::INFINITY,
                    -f64::INFINITY,
                    1.0001 * max,
                    -2.0 * max,
                ] {
                    let mut v = ok.clone();
                    v[at] = bad;
                    // A second bad value later must not be the one found.
                    if at + 1 < len {
                        v[len - 1] = f64::NAN;
                    }
                    let want = v.iter().position(|x| !x.is_finite() || x.abs() > max);
                    assert_eq!(first_beyond(&v, max), want, "len {len} at {at} {bad}");
                    assert_eq!(want, Some(at));
                }
            }
        }
        assert_eq!(first_beyond(&[max, -max, 0.0, -0.0], max), None);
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
