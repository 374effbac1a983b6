//! gauss_newton analysis in non-linear spaces: against synthesised targets
//! in and outside the simplex, on a linear space (where it is least
//! squares), from restarts, and its arap factors.

use std::sync::Arc;

use morphspace_core::analysis::Options;
use morphspace_core::distance::L2;
use morphspace_core::morph::{self, Linear};
use morphspace_core::{Control, Method, Object, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::*;

/// Gauss-Newton from the linear start recovers synthesised targets, in the
/// simplex and extrapolated in [-0.5, 1.5], to rounding level, with fewer
/// morph evaluations than the refined cyclic search on the same target
/// (under a quarter in all);
/// its phases are `linear_start` and `refine`, and they add up.
#[test]
fn gauss_newton_recovers_targets_in_and_outside_the_simplex_with_fewer_morphs_than_cyclic() {
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    println!("space | weights | gauss_newton: distance, morphs | cyclic+refine: distance, morphs");
    let (mut gn_total, mut cy_total) = (0, 0);
    for (name, s) in nonlinear_spaces() {
        for extrapolated in [false, true] {
            let n = s.base_count();
            let w = if extrapolated {
                let mut w: Vec<f64> = (1..n)
                    .map(|_| rng.gen_range(-0.5..1.5) / n as f64)
                    .collect();
                w.insert(0, 1.0 - w.iter().sum::<f64>());
                w
            } else {
                simplex_weights(&mut rng, n)
            };
            let c = s.synthesize(&w).unwrap().values;
            let size = s.distance().distance(&c, &vec![0.0; c.len()]);
            let gn = s
                .analyze(
                    &c,
                    Method::GaussNewton,
                    &Options::default(),
                    &Control::none(),
                )
                .unwrap();
            assert_eq!(gn.method, Method::GaussNewton);
            assert!(
                gn.distance <= 1e-10 * size,
                "{name} {w:?}: {} of {size}, {:?}",
                gn.distance,
                gn.phases
            );
            let err = gn
                .weights
                .iter()
                .zip(&w)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-6, "{name}: {:?} vs {w:?}", gn.weights);
            let names: Vec<_> = gn.phases.iter().map(|p| p.name).collect();
            assert_eq!(names, ["linear_start", "refine"]);
            assert_eq!(
                gn.morph_evaluations,
                gn.phases.iter().map(|p| p.morph_evaluations).sum::<u64>()
            );
            let again = s
                .distance()
                .distance(&s.synthesize(&gn.weights).unwrap().values, &c);
            assert!((again - gn.distance).abs() <= 1e-12 * size.max(1.0));
            let cy = s
                .analyze(&c, Method::Cyclic, &Options::default(), &Control::none())
                .unwrap();
            gn_total += gn.morph_evaluations;
            cy_total += cy.morph_evaluations;
            println!(
                "{name} | {} | {:.2e}, {} | {:.2e}, {}",
                if extrapolated {
                    "extrapolated"
                } else {
                    "simplex"
                },
                gn.distance / size,
                gn.morph_evaluations,
                cy.distance / size,
                cy.morph_evaluations
            );
        }
    }
    assert!(
        4 * gn_total < cy_total,
        "gauss_newton {gn_total} morphs against cyclic's {cy_total}"
    );
}

/// On a linear space the linear start is the answer: Gauss-Newton agrees
/// with least squares, and a budget of one evaluation stops it with the
/// best so far.
#[test]
fn gauss_newton_on_a_linear_space_is_least_squares_and_keeps_its_budget() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let bases: Vec<Object> = (0..4)
        .map(|_| Object::vector((0..12).map(|_| rng.gen_range(-1.0..1.0)).collect()).unwrap())
        .collect();
    let s = Space::new(bases, Arc::new(Linear), Arc::new(L2)).unwrap();
    let c: Vec<f64> = (0..12).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let ls = s
        .analyze(
            &c,
            Method::LeastSquares,
            &Options::default(),
            &Control::none(),
        )
        .unwrap();
    let gn = s
        .analyze(
            &c,
            Method::GaussNewton,
            &Options::default(),
            &Control::none(),
        )
        .unwrap();
    for (a, b) in gn.weights.iter().zip(&ls.weights) {
        assert!((a - b).abs() < 1e-9, "{:?} vs {:?}", gn.weights, ls.weights);
    }
    assert!((gn.distance - ls.distance).abs() <= 1e-12 * (1.0 + ls.distance));
    let tight = Options {
        max_evaluations: 1,
        ..Options::default()
    };
    let short = s
        .analyze(&c, Method::GaussNewton, &tight, &Control::none())
        .unwrap();
    assert!(short.stopped.on_budget(), "{:?}", short.stopped);
}

/// A target off the space ends above the restart level, so Gauss-Newton
/// restarts (two by default: the two closest vertices; a third is from the
/// end of a cyclic search), reports each as a phase `restart`, and keeps
/// the best end: never worse than its first refinement, and the synthesis
/// at the weights it returns is at that distance. `restarts: 0` turns them
/// off.
#[test]
fn gauss_newton_restarts_from_vertices_for_a_target_off_the_space_and_keeps_the_best() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for (name, s) in nonlinear_spaces() {
        let w = simplex_weights(&mut rng, s.base_count());
        let mut c = s.synthesize(&w).unwrap().values;
        for v in c.iter_mut() {
            *v += 0.05 * rng.gen_range(-1.0..1.0);
        }
        let gn = s
            .analyze(
                &c,
                Method::GaussNewton,
                &Options::default(),
                &Control::none(),
            )
            .unwrap();
        let names: Vec<_> = gn.phases.iter().map(|p| p.name).collect();
        assert_eq!(
            names,
            ["linear_start", "refine", "restart", "restart"],
            "{name}"
        );
        let first = gn.phases[1].distance;
        assert!(
            gn.distance <= first,
            "{name}: {} after {first}",
            gn.distance
        );
        // The cyclic phase's distance is that of its own object along morph
        // lines, not of a synthesis: only refinements end on weights.
        let best = gn.phases[1..]
            .iter()
            .filter(|p| p.name != "cyclic")
            .map(|p| p.distance)
            .fold(f64::INFINITY, f64::min);
        assert!(
            gn.distance <= best * (1.0 + 1e-6),
            "{name}: {:?}",
            gn.phases
        );
        let again = s
            .distance()
            .distance(&s.synthesize(&gn.weights).unwrap().values, &c);
        assert_eq!(again, gn.distance, "{name}");
        assert_eq!(
            gn.morph_evaluations,
            gn.phases.iter().map(|p| p.morph_evaluations).sum::<u64>(),
            "{name}"
        );
        let three = Options {
            restarts: 3,
            ..Options::default()
        };
        let more = s
            .analyze(&c, Method::GaussNewton, &three, &Control::none())
            .unwrap();
        let names: Vec<_> = more.phases.iter().map(|p| p.name).collect();
        let expect = [
            "linear_start",
            "refine",
            "restart",
            "restart",
            "cyclic",
            "restart",
        ];
        assert_eq!(names, expect, "{name}");
        assert!(more.distance <= gn.distance, "{name}");
        let none = Options {
            restarts: 0,
            ..Options::default()
        };
        let once = s
            .analyze(&c, Method::GaussNewton, &none, &Control::none())
            .unwrap();
        let names: Vec<_> = once.phases.iter().map(|p| p.name).collect();
        assert_eq!(names, ["linear_start", "refine"], "{name}");
        assert_eq!(once.distance, gn.phases[1].distance, "{name}");
    }
}

/// Every morph of a synthesis chain has a base as its source (5.31 builds
/// m(B_k, C_(k+1), t)), so the arap factor, one per source, stays cached
/// through the whole inner loop of Gauss-Newton: analyses with hundreds of
/// morphs build at most one factor per base between them.
#[test]
fn gauss_newton_builds_at_most_one_arap_factor_per_base() {
    let (p, faces) = grid(6, 4);
    let arap = Arc::new(morph::Arap::new());
    let bases: Vec<Object> = (0..5)
        .map(|k| {
            let v = if k == 0 {
                p.clone()
            } else {
                deform(&p, 2, (k - 1) % 3, 0.2 + 0.1 * k as f64)
            };
            Object::mesh(2, v, faces.clone()).unwrap()
        })
        .collect();
    let s = Space::new(bases, arap.clone(), Arc::new(L2)).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let mut morphs = 0;
    for _ in 0..3 {
        let w = simplex_weights(&mut rng, 5);
        let c = s.synthesize(&w).unwrap().values;
        let gn = s
            .analyze(
                &c,
                Method::GaussNewton,
                &Options::default(),
                &Control::none(),
            )
            .unwrap();
        assert!(gn.distance <= 1e-10 * c.iter().map(|v| v * v).sum::<f64>().sqrt());
        morphs += gn.morph_evaluations;
        assert!(
            arap.factors_built() <= 5,
            "{} factors",
            arap.factors_built()
        );
    }
    assert!(morphs > 50, "{morphs} morphs: the loop ran");
}
