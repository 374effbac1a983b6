//! The registration cost model against measured time: for arap meshes and
//! polygons, intrinsic polygons and linear l1 spaces of several sizes, the
//! estimated seconds of building M (`Space::precompute_estimate`) beside the
//! seconds it took, and their ratio, in the same run.
//!
//! `cargo bench -p morphspace-core --bench cost_model`

use std::time::Instant;

use morphspace_core::{Control, Object, Space};

fn wavy(points: usize, k: usize) -> Object {
    let p: Vec<[f64; 2]> = (0..points)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / points as f64;
            let r = 1.0 + 0.1 * k as f64 * (3.0 * a).sin();
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    Object::polygon(&p).unwrap()
}

fn main() {
    println!(
        "{:<34} {:>10} {:>10} {:>10} {:>7}",
        "space", "evals", "est s", "took s", "ratio"
    );
    for (n, points) in [
        (4usize, 16usize),
        (16, 16),
        (4, 1000),
        (8, 1000),
        (4, 10_000),
    ] {
        for (morph, distance) in [
            ("arap", "l2"),
            ("intrinsic", "l2"),
            ("linear", "l1"),
            ("arap", "l1"),
        ] {
            let bases = (0..n).map(|k| wavy(points, k)).collect();
            let space = Space::new(
                bases,
                morphspace_core::morph::by_name(morph).unwrap(),
                morphspace_core::distance::by_name(distance).unwrap(),
            )
            .unwrap();
            let e = space.precompute_estimate();
            let t = Instant::now();
            space.quality(&Control::none()).unwrap();
            let took = t.elapsed().as_secs_f64();
            let evals = space.cached_projection_matrix().unwrap().evaluations;
            println!(
                "{:<34} {:>10} {:>10.4} {:>10.4} {:>7.2}",
                format!("{morph} {distance} n={n} points={points}"),
                evals,
                e.seconds,
                took,
                e.seconds / took
            );
        }
    }
}
