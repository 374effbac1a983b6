//! The landmarked image morphs on the case: 512 x 512 RGB with 80
//! landmarks, one m(A, B, 0.5) per iteration, beside the linear morph of
//! the same pair (one pass over the pixels, the floor a gather cannot beat)
//! in the same run. The goal is under 5 ms a `warp` morph on one core.
//!
//! `cargo bench -p morphspace-core --bench warp`; the example `warp_timing`
//! alternates the two, for a steadier figure on a shared machine.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use morphspace_core::morph::{prepare, Linear, Morph, Warp};
use morphspace_core::Object;

const SIDE: usize = 512;
const LANDMARKS: usize = 80;

/// A textured RGB image whose 80 landmarks lie on two rings (a face's
/// outline and features, roughly), moved by `shift` and scaled by `scale`.
pub fn image(shift: [f64; 2], scale: f64, phase: f64) -> Object {
    let mut px = Vec::with_capacity(SIDE * SIDE * 3);
    for y in 0..SIDE {
        for x in 0..SIDE {
            let (u, v) = (x as f64 / 37.0 + phase, y as f64 / 23.0);
            px.extend([
                0.5 + 0.4 * u.sin(),
                0.5 + 0.4 * v.cos(),
                0.5 + 0.3 * (u + v).sin(),
            ]);
        }
    }
    let c = [256.0 + shift[0], 256.0 + shift[1]];
    let marks: Vec<[f64; 2]> = (0..LANDMARKS)
        .map(|k| {
            let (ring, i, n) = if k < 48 {
                (180.0, k, 48)
            } else {
                (90.0, k - 48, 32)
            };
            let a = TAU * i as f64 / n as f64 + 0.01 * k as f64;
            [
                c[0] + scale * ring * a.cos(),
                c[1] + scale * 1.1 * ring * a.sin(),
            ]
        })
        .collect();
    Object::image_with_landmarks(SIDE, SIDE, 3, px, &marks).expect("a valid image")
}

fn warp(c: &mut Criterion) {
    let a = image([0.0, 0.0], 1.0, 0.0);
    let b = image([14.0, -9.0], 1.08, 1.3);
    let mut out = vec![0.0; a.values().len()];
    let mut g = c.benchmark_group("512x512_rgb_80_landmarks");
    g.throughput(Throughput::Elements((SIDE * SIDE) as u64));
    g.sample_size(30);
    g.bench_function("linear_baseline", |bch| {
        bch.iter(|| {
            Linear
                .morph_into(a.shape(), a.values(), b.values(), black_box(0.5), &mut out)
                .unwrap()
        })
    });
    for m in [
        Arc::new(Warp::affine()) as Arc<dyn Morph>,
        Arc::new(Warp::thin_plate()),
    ] {
        let m = prepare(m, a.shape(), a.values()).expect("prepares");
        g.bench_function(m.name(), |bch| {
            bch.iter(|| {
                m.morph_into(a.shape(), a.values(), b.values(), black_box(0.5), &mut out)
                    .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, warp);
criterion_main!(benches);
