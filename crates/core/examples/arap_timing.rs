//! Milliseconds per `arap` morph at a new t (cached factor) and per pair of
//! triangular solves, for the benchmark meshes, in the table format of
//! bench/arap_scipy.py; `--dump DIR` also writes m(A, B, 0.37) of the small
//! meshes so that the two implementations can be checked against each other.
//! Run through bench/arap_compare.sh.

use std::time::Instant;

use morphspace_core::morph::Arap;
use morphspace_core::Morph;

#[path = "../benches/arap.rs"]
#[allow(dead_code)]
mod bench;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dump = args
        .iter()
        .position(|a| a == "--dump")
        .map(|i| args[i + 1].clone());
    println!("dim faces cached_ms solves_ms new_target_ms");
    for dim in [2, 3] {
        for n in [23, 72, 225] {
            let (a, b) = bench::meshes(n, dim);
            let m = Arap::new();
            let first = m.morph(a.shape(), a.values(), &b, 0.37).unwrap();
            if let (Some(dir), 23) = (&dump, n) {
                let text: Vec<String> = first.iter().map(|x| format!("{x:e}")).collect();
                std::fs::write(format!("{dir}/arap_{dim}d.txt"), text.join("\n")).unwrap();
            }
            let reps = if n < 200 { 20 } else { 5 };
            let t0 = Instant::now();
            for k in 0..reps {
                m.morph(a.shape(), a.values(), &b, 0.3 + 0.01 * k as f64)
                    .unwrap();
            }
            let cached = t0.elapsed().as_secs_f64() / reps as f64 * 1e3;
            let f = m.factor(a.shape(), a.values()).unwrap();
            let rhs =
                faer::Mat::<f64>::from_fn(f.unknowns(), dim, |i, j| ((i * 7 + j) % 13) as f64);
            let t0 = Instant::now();
            for _ in 0..reps {
                let mut r = rhs.clone();
                f.solve_in_place(&mut r);
            }
            let solves = t0.elapsed().as_secs_f64() / reps as f64 * 1e3;
            // A new target each call: the factor is cached, the per-face
            // decompositions are not.
            let targets: Vec<Vec<f64>> = (0..reps)
                .map(|k| {
                    b.iter()
                        .map(|x| x * (1.0 + 1e-3 * (k + 1) as f64))
                        .collect()
                })
                .collect();
            let t0 = Instant::now();
            for (k, bk) in targets.iter().enumerate() {
                m.morph(a.shape(), a.values(), bk, 0.3 + 0.01 * k as f64)
                    .unwrap();
            }
            let fresh = t0.elapsed().as_secs_f64() / reps as f64 * 1e3;
            println!(
                "{dim} {} {cached:.3} {solves:.3} {fresh:.3}",
                2 * (n - 1) * (n - 1)
            );
        }
    }
}
