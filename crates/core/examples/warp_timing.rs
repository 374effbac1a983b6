//! Milliseconds per `warp` morph on the bench's case (512 x 512 RGB, 80
//! landmarks, t = 0.5) and per `linear` morph of the same pair, alternated
//! 60 times in one process, as medians: a steadier figure on a shared
//! machine than a criterion mean of one after the other. Build it at two
//! commits to compare them: `cargo run --release -p morphspace-core
//! --example warp_timing`.

use std::sync::Arc;
use std::time::Instant;

use morphspace_core::morph::{prepare, Linear, Morph, Warp};

#[path = "../benches/warp.rs"]
#[allow(dead_code)]
mod bench;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let a = bench::image([0.0, 0.0], 1.0, 0.0);
    let b = bench::image([14.0, -9.0], 1.08, 1.3);
    let mut out = vec![0.0; a.values().len()];
    let warp = prepare(Arc::new(Warp::affine()), a.shape(), a.values()).unwrap();
    let mut time = |m: &dyn Morph| {
        let t = Instant::now();
        for _ in 0..3 {
            m.morph_into(a.shape(), a.values(), b.values(), 0.5, &mut out)
                .unwrap();
        }
        t.elapsed().as_secs_f64() / 3.0 * 1e3
    };
    let (mut tw, mut tl) = (Vec::new(), Vec::new());
    for _ in 0..60 {
        tw.push(time(warp.as_ref()));
        tl.push(time(&Linear));
    }
    let (w, l) = (median(tw), median(tl));
    println!(
        "warp {w:.3} ms, linear {l:.3} ms (medians of 60), ratio {:.1}",
        w / l
    );
}
