//! One `arap` morph at a new t for 2-D and 3-D meshes of about 1k, 10k and
//! 100k faces: the first call (factor and solve), a cached call, and the two
//! triangular solves with the cached factor alone, in the same run.
//!
//! Also the polygon triangulation at 1k, 10k and 100k points.
//!
//! `cargo bench -p morphspace-core --bench arap`; `bench/arap_compare.sh`
//! runs it beside the numpy/scipy implementation in `bench/arap_scipy.py`.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use faer::Mat;
use morphspace_core::morph::Arap;
use morphspace_core::{Morph, Object};

/// The benchmark mesh: an n x n grid over [0, 4] x [0, 1], lifted by a height
/// field in 3-D; the target is the same grid bent around a circle and turned.
/// bench/arap_scipy.py builds the very same meshes.
pub fn meshes(n: usize, dim: usize) -> (Object, Vec<f64>) {
    let mut src = Vec::new();
    let mut dst = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (4.0 * i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64);
            let z = 0.2 * (3.0 * x).sin() * (2.0 * y).cos();
            let phi = x / 4.0 * 2.0; // bend by 2 rad along x
            let r = 2.0 - (y - 0.5);
            let (bx, by) = (r * phi.sin(), 2.0 - r * phi.cos());
            let (s, c) = 0.7f64.sin_cos();
            src.extend_from_slice(&[x, y]);
            dst.extend_from_slice(&[c * bx - s * by, s * bx + c * by]);
            if dim == 3 {
                src.push(z);
                dst.push(0.5 * z + 0.1 * x);
            }
        }
    }
    let mut faces = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = (j * n + i) as u32;
            faces.push([v, v + 1, v + n as u32 + 1]);
            faces.push([v, v + n as u32 + 1, v + n as u32]);
        }
    }
    let faces: Arc<[[u32; 3]]> = faces.into();
    (Object::mesh(dim, src, faces).unwrap(), dst)
}

#[allow(dead_code)]
fn arap(c: &mut Criterion) {
    for dim in [2, 3] {
        for n in [23, 72, 225] {
            let (a, b) = meshes(n, dim);
            let faces = 2 * (n - 1) * (n - 1);
            let mut g = c.benchmark_group(format!("arap_{dim}d_{faces}f"));
            g.sample_size(10)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(3));
            g.bench_function("first_call", |bench| {
                bench.iter_batched(
                    Arap::new,
                    |m| m.morph(a.shape(), a.values(), &b, 0.37).unwrap(),
                    BatchSize::PerIteration,
                )
            });
            let m = Arap::new();
            m.morph(a.shape(), a.values(), &b, 0.5).unwrap();
            let mut t = 0.0;
            g.bench_function("cached_call", |bench| {
                bench.iter(|| {
                    t += 0.001;
                    m.morph(a.shape(), a.values(), &b, black_box(t)).unwrap()
                })
            });
            // A new target at each call: factor cached, decompositions not.
            let mut k = 0u64;
            g.bench_function("cached_factor_new_target", |bench| {
                bench.iter(|| {
                    k += 1;
                    let bk: Vec<f64> = b.iter().map(|x| x * (1.0 + 1e-6 * k as f64)).collect();
                    m.morph(a.shape(), a.values(), &bk, 0.37).unwrap()
                })
            });
            let factor = m.factor(a.shape(), a.values()).unwrap();
            let rhs = Mat::<f64>::from_fn(factor.unknowns(), dim, |i, j| ((i * 7 + j) % 13) as f64);
            g.bench_function("triangular_solves", |bench| {
                bench.iter_batched_ref(
                    || rhs.clone(),
                    |r| factor.solve_in_place(r),
                    BatchSize::LargeInput,
                )
            });
            g.finish();
        }
    }
}

/// The 3-D `intrinsic` (arap with the geodesic stretch) beside `arap` on the
/// 10 082-face mesh, in the same run: a cached call (a new t) and a new
/// target (the factor cached; the decompositions, and for `intrinsic` the
/// stretch's eigen-decompositions, made again).
fn intrinsic(c: &mut Criterion) {
    let (a, b) = meshes(72, 3);
    let mut g = c.benchmark_group("intrinsic_vs_arap_3d_10082f");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for name in ["arap", "intrinsic"] {
        let m = cached_call(&mut g, name, &a, &b);
        let mut k = 0u64;
        g.bench_function(format!("{name}_new_target"), |bench| {
            bench.iter(|| {
                k += 1;
                let bk: Vec<f64> = b.iter().map(|x| x * (1.0 + 1e-6 * k as f64)).collect();
                m.morph(a.shape(), a.values(), &bk, 0.37).unwrap()
            })
        });
    }
    g.finish();
}

/// A closed torus of 2 n m faces (radii 2 and 0.7) and a copy twisted about
/// z by (pi/2) z, both oriented outward: the case where `intrinsic` also
/// keeps the volume (its Newton projection on top of the glued metric).
pub fn tori(n: usize, m: usize) -> (Object, Vec<f64>) {
    let mut src = Vec::with_capacity(3 * n * m);
    for i in 0..n {
        for j in 0..m {
            let (u, v) = (TAU * i as f64 / n as f64, TAU * j as f64 / m as f64);
            let r = 2.0 + 0.7 * v.cos();
            src.extend_from_slice(&[r * u.cos(), r * u.sin(), 0.7 * v.sin()]);
        }
    }
    let dst: Vec<f64> = src
        .chunks(3)
        .flat_map(|p| {
            let (s, c) = (FRAC_PI_2 * p[2]).sin_cos();
            [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]
        })
        .collect();
    let at = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut faces = Vec::with_capacity(2 * n * m);
    for i in 0..n {
        for j in 0..m {
            faces.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            faces.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    let faces: Arc<[[u32; 3]]> = faces.into();
    (Object::mesh(3, src, faces).unwrap(), dst)
}

/// `intrinsic` against `arap` at a new t on the closed 10 080-face torus,
/// where `intrinsic` keeps the volume too.
fn intrinsic_closed(c: &mut Criterion) {
    let (a, b) = tori(72, 70);
    let mut g = c.benchmark_group("intrinsic_vs_arap_closed_torus_10080f");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for name in ["arap", "intrinsic"] {
        cached_call(&mut g, name, &a, &b);
    }
    g.finish();
}

/// Benchmarks `name` (prepared on `a`, its pair's work cached) at a new t
/// per call, and returns the prepared morph.
fn cached_call(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    a: &Object,
    b: &[f64],
) -> Arc<dyn Morph> {
    let m = morphspace_core::morph::prepare(
        morphspace_core::morph::by_name(name).unwrap(),
        a.shape(),
        a.values(),
    )
    .unwrap();
    m.morph(a.shape(), a.values(), b, 0.5).unwrap();
    let mut t = 0.0;
    g.bench_function(format!("{name}_cached_call"), |bench| {
        bench.iter(|| {
            t += 0.001;
            m.morph(a.shape(), a.values(), b, black_box(0.3 + t))
                .unwrap()
        })
    });
    m
}

/// The polygon triangulation `arap` polygons are registered with, at 1k,
/// 10k and 100k points of a wavy disc: O(n log n) since the inside is marked
/// by one walk over the faces (a point-in-polygon test per face made 100k
/// points take 32 s).
fn triangulation(c: &mut Criterion) {
    let mut g = c.benchmark_group("triangulate");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for n in [1_000usize, 10_000, 100_000] {
        let points: Vec<f64> = (0..n)
            .flat_map(|k| {
                let a = k as f64 * std::f64::consts::TAU / n as f64;
                let r = 1.0 + 0.2 * (7.0 * a).sin();
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        g.bench_function(format!("polygon {n} points"), |b| {
            b.iter(|| black_box(morphspace_core::morph::triangulate(&points).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, arap, intrinsic, intrinsic_closed, triangulation);
criterion_main!(benches);
