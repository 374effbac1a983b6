//! The registration cost model against what registration really does: the
//! morph evaluations that building M takes, counted, across morphs, sizes
//! and base counts. (Its seconds are set against measured time by the
//! `cost_model` benchmark, not here: tests do not time things.)

use morphspace_core::{Control, Object, Space};

/// An `n x n` grid mesh, bent by `bend` radians along x.
fn grid(n: usize, bend: f64) -> Object {
    let mut v = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64);
            let a = bend * x;
            v.extend_from_slice(&[x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos()]);
        }
    }
    Object::mesh(2, v, morphspace_core_test_faces(n).into()).unwrap()
}

fn morphspace_core_test_faces(n: usize) -> Vec<[u32; 3]> {
    let mut f = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let (k, n) = ((j * n + i) as u32, n as u32);
            f.push([k, k + 1, k + n + 1]);
            f.push([k, k + n + 1, k + n]);
        }
    }
    f
}

/// A wavy closed polygon of `points` points, deformed by `k`.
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

#[test]
fn estimated_evaluations_are_never_far_below_the_counted_ones() {
    let mut cases: Vec<(String, Space)> = Vec::new();
    for (n, side) in [(3usize, 4usize), (8, 4), (16, 4), (6, 12)] {
        for distance in ["l1", "l2"] {
            let bases = (0..n)
                .map(|k| grid(side, 0.1 * k as f64 + (0.05 * (k * k) as f64) % 0.7))
                .collect();
            let space = Space::new(
                bases,
                morphspace_core::morph::by_name("arap").unwrap(),
                morphspace_core::distance::by_name(distance).unwrap(),
            )
            .unwrap();
            cases.push((format!("arap mesh n={n} side={side} {distance}"), space));
        }
    }
    for (n, points) in [(3usize, 16usize), (8, 16), (6, 200)] {
        for morph in ["arap", "intrinsic", "linear"] {
            let distance = if morph == "linear" { "l1" } else { "l2" };
            let bases = (0..n).map(|k| wavy(points, k)).collect();
            let space = Space::new(
                bases,
                morphspace_core::morph::by_name(morph).unwrap(),
                morphspace_core::distance::by_name(distance).unwrap(),
            )
            .unwrap();
            cases.push((
                format!("{morph} polygon n={n} points={points} {distance}"),
                space,
            ));
        }
    }
    for (name, space) in cases {
        let estimate = space.precompute_estimate();
        space.quality(&Control::none()).unwrap();
        let counted = space.cached_projection_matrix().unwrap().evaluations as f64;
        let ratio = estimate.evaluations / counted;
        eprintln!(
            "{name}: estimated {:.0}, counted {counted}, ratio {ratio:.2}",
            estimate.evaluations
        );
        // Under-estimating is the failure that matters (a registration
        // accepted that runs for minutes): never below half. Over-estimates
        // stay within 2x for the non-linear morphs; a linear morph under l1
        // ends its searches early (piecewise-linear distance), so up to 5x.
        let over = if name.starts_with("linear") { 5.0 } else { 2.0 };
        assert!((0.5..=over).contains(&ratio), "{name}: ratio {ratio}");
    }
}

#[test]
fn a_thousand_small_arap_meshes_are_estimated_at_minutes_not_seconds() {
    // The case: n = 1024 meshes of 16 vertices were estimated at 2 s
    // and took minutes. M needs 1023 x 1022 line searches.
    let bases = (0..1024).map(|k| grid(4, 1e-3 * k as f64)).collect();
    let space = Space::new(
        bases,
        morphspace_core::morph::by_name("arap").unwrap(),
        morphspace_core::distance::by_name("l2").unwrap(),
    )
    .unwrap();
    let e = space.precompute_estimate();
    assert!(e.evaluations > 1.6e7, "{e:?}");
    assert!(e.seconds > 100.0, "{e:?}");
}
