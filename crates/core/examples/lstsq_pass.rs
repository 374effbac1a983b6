//! The core's least-squares pass on bases and a target read from files,
//! one analysis per line read on stdin, its time in ms written per line: so
//! that `bench/image_lstsq.py` times the core, numpy and the service in
//! alternating rounds of one run, on the same data. A target of exact
//! 16-bit levels is read as levels, as the service reads one from a PNG.
//!
//!     lstsq_pass BASES TARGET N    (raw little-endian f64; BASES is N x d)

use std::io::{BufRead, Write};
use std::sync::Arc;
use std::time::Instant;

use morphspace_core::analysis::Options;
use morphspace_core::distance::L2;
use morphspace_core::morph::Linear;
use morphspace_core::{Control, Method, Object, Space};

fn read_f64s(path: &str) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, bases, target, n] = &args[..] else {
        panic!("usage: lstsq_pass BASES TARGET N");
    };
    let n: usize = n.parse().expect("N");
    let flat = read_f64s(bases);
    let target = read_f64s(target);
    let d = target.len();
    assert_eq!(flat.len(), n * d, "BASES holds N x d values");
    let bases = flat
        .chunks_exact(d)
        .map(|b| Object::vector(b.to_vec()).expect("finite values"))
        .collect();
    drop(flat);
    let space = Space::new(bases, Arc::new(Linear), Arc::new(L2)).expect("a space");
    // Computed once per space, as the service does.
    space.linear_factor();
    // Made once per target, as the service does at submission.
    let levels = morphspace_core::levels::TargetLevels::of(&target);
    let mut out = std::io::stdout().lock();
    for line in std::io::stdin().lock().lines() {
        if line.is_err() {
            break;
        }
        let t = Instant::now();
        let a = space
            .analyze_with_levels(
                &target,
                levels.as_ref(),
                Method::LeastSquares,
                &Options::default(),
                &Control::none(),
            )
            .expect("an analysis");
        let ms = t.elapsed().as_secs_f64() * 1e3;
        writeln!(out, "{ms} {}", a.coordinates[0]).expect("stdout");
        out.flush().expect("stdout");
    }
}
