//! Throughput of synthesis and linear analysis beside a plain streaming sum
//! over the same number of bytes, measured in the same run (issue 2 targets:
//! at least half the streaming sum's bandwidth).

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use morphspace_core::analysis::Options;
use morphspace_core::distance::L2;
use morphspace_core::morph::Linear;
use morphspace_core::{Control, Method, Object, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn space(n: usize, d: usize) -> Space {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let bases = (0..n)
        .map(|_| Object::vector((0..d).map(|_| rng.gen_range(-1.0..1.0)).collect()).unwrap())
        .collect();
    Space::new(bases, Arc::new(Linear), Arc::new(L2)).unwrap()
}

/// The memory-bandwidth baseline: a plain sum over one array holding as many
/// f64 as all bases together.
fn stream_sum(xs: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    for c in xs.chunks_exact(8) {
        for l in 0..8 {
            acc[l] += c[l];
        }
    }
    acc.iter().sum()
}

fn least_squares(s: &Space, target: &[f64]) -> morphspace_core::Analysis {
    s.analyze(
        target,
        Method::LeastSquares,
        &Options::default(),
        &Control::none(),
    )
    .unwrap()
}

fn linear(c: &mut Criterion) {
    let (n, d) = (16, 1 << 20);
    let s = space(n, d);
    let flat: Vec<f64> = s.bases().concat();
    let weights: Vec<f64> = (0..n)
        .map(|i| {
            if i == 0 {
                1.0 - (n - 1) as f64 * 0.05
            } else {
                0.05
            }
        })
        .collect();
    let target = s.synthesize(&weights).unwrap().values;
    // Off the space: the residual comes in closed form, one pass in all.
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let off: Vec<f64> = target
        .iter()
        .map(|x| x + rng.gen_range(-0.5..0.5))
        .collect();
    s.linear_factor(); // registration-time work, outside the measurement
    let mut g = c.benchmark_group("n16_d2^20");
    g.throughput(Throughput::Bytes((n * d * 8) as u64));
    g.sample_size(20)
        .measurement_time(Duration::from_secs(6))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("stream_sum_baseline", |b| {
        b.iter(|| stream_sum(black_box(&flat)))
    });
    g.bench_function("synthesis_linear", |b| {
        b.iter(|| s.synthesize(black_box(&weights)).unwrap())
    });
    g.bench_function("synthesis_chain", |b| {
        b.iter(|| s.synthesize_chain(black_box(&weights)).unwrap())
    });
    // In the space: the residual is measured by a second pass (exactness).
    g.bench_function("least_squares_in_space", |b| {
        b.iter(|| least_squares(&s, black_box(&target)))
    });
    g.bench_function("least_squares_off_space", |b| {
        b.iter(|| least_squares(&s, black_box(&off)))
    });
    // The same bases rounded to 16-bit levels (what PNGs decode to): the
    // pass reads B1.. as levels, 2 bytes a value.
    let png = Space::new(
        s.bases()
            .iter()
            .map(|b| {
                let level = |x: f64| (((x + 1.0) / 2.0 * 65535.0).round()) / 65535.0;
                Object::vector(b.iter().map(|&x| level(x)).collect()).unwrap()
            })
            .collect(),
        Arc::new(Linear),
        Arc::new(L2),
    )
    .unwrap();
    png.linear_factor();
    assert!(png.linear_levels().is_some());
    g.bench_function("least_squares_off_space_png_levels", |b| {
        b.iter(|| least_squares(&png, black_box(&off)))
    });
    // And a target of levels too (a PNG's, as the service reads it): the
    // pass reads every stream as levels.
    let level = |x: f64| (((x + 1.0) / 2.0 * 65535.0).round()) / 65535.0;
    let png_off: Vec<f64> = off.iter().map(|&x| level(x.clamp(-1.0, 1.0))).collect();
    let png_target = morphspace_core::levels::TargetLevels::of(&png_off).expect("levels");
    g.bench_function("least_squares_png_levels_target", |b| {
        b.iter(|| {
            png.analyze_with_levels(
                black_box(&png_off),
                Some(&png_target),
                Method::LeastSquares,
                &Options::default(),
                &Control::none(),
            )
            .unwrap()
        })
    });
    g.finish();
}

fn projection(c: &mut Criterion) {
    let (n, d) = (8, 1 << 16);
    let s = space(n, d);
    let flat: Vec<f64> = s.bases().concat();
    let target = s
        .synthesize(&[0.3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1])
        .unwrap()
        .values;
    let evals = s.projection_matrix(&Control::none()).unwrap().evaluations; // cached, outside
    let per_query = s
        .analyze(
            &target,
            Method::Projection,
            &Options::default(),
            &Control::none(),
        )
        .unwrap()
        .morph_evaluations;
    eprintln!(
        "projection n=8 d=2^16: M built with {evals} morph evaluations, {per_query} per analysis"
    );
    let mut g = c.benchmark_group("n8_d2^16");
    g.throughput(Throughput::Bytes((n * d * 8) as u64));
    g.sample_size(20)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("stream_sum_baseline", |b| {
        b.iter(|| stream_sum(black_box(&flat)))
    });
    g.bench_function("projection", |b| {
        b.iter(|| {
            s.analyze(
                black_box(&target),
                Method::Projection,
                &Options::default(),
                &Control::none(),
            )
            .unwrap()
        })
    });
    g.bench_function("least_squares", |b| {
        b.iter(|| least_squares(&s, black_box(&target)))
    });
    g.finish();
}

criterion_group!(benches, linear, projection);
criterion_main!(benches);
