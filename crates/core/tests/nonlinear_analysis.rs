//! Analysis in non-linear spaces (5.5.4): cyclic line search and annealing,
//! with and without refinement, against known answers.

use std::sync::Arc;

use morphspace_core::analysis::{Options, Stop};
use morphspace_core::distance::L2;
use morphspace_core::morph::{self, Linear};
use morphspace_core::{Control, Method, Morph, Object, Shape, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::*;

#[test]
fn cyclic_converges_to_least_squares_on_linear_spaces() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for trial in 0..6 {
        let n = 3 + trial % 3;
        let bases: Vec<Object> = (0..n)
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
        for refine in [true, false] {
            let o = Options {
                refine,
                tolerance: 1e-14,
                max_cycles: 100_000,
                ..Options::default()
            };
            let cy = s.analyze(&c, Method::Cyclic, &o, &Control::none()).unwrap();
            let err = cy
                .weights
                .iter()
                .zip(&ls.weights)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                err < 1e-6,
                "trial {trial} refine {refine}: {:?} vs {:?}",
                cy.weights,
                ls.weights
            );
            assert!((cy.distance - ls.distance).abs() < 1e-9);
            assert_eq!(cy.stopped, Stop::Converged);
            assert_eq!(cy.phases[0].name, "cyclic");
            assert_eq!(cy.phases.len(), if refine { 2 } else { 1 });
        }
    }
}

#[test]
fn refined_cyclic_search_recovers_synthesised_targets() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    println!("space | seed's scheme: distance, morph evals | refined: distance, morph evals");
    for (name, s) in nonlinear_spaces() {
        let w = simplex_weights(&mut rng, s.base_count());
        let c = s.synthesize(&w).unwrap().values;
        let size = s.distance().distance(&c, &vec![0.0; c.len()]);
        let a = s
            .analyze(&c, Method::Cyclic, &Options::default(), &Control::none())
            .unwrap();
        assert_eq!(a.method, Method::Cyclic);
        assert!(
            a.distance <= 1e-4 * size,
            "{name}: distance {} of size {size}, {:?}, {:?}, weights {:?} of {w:?}",
            a.distance,
            a.stopped,
            a.phases,
            a.weights
        );
        // The reported distance is what synthesis at the weights gives.
        let again = s
            .distance()
            .distance(&s.synthesize(&a.weights).unwrap().values, &c);
        assert!(
            (again - a.distance).abs() <= 1e-12 * size.max(1.0),
            "{name}"
        );
        assert_eq!(a.phases.len(), 2);
        let (seed, refine) = (&a.phases[0], &a.phases[1]);
        assert_eq!(
            a.morph_evaluations,
            seed.morph_evaluations + refine.morph_evaluations
        );
        assert!(a.method_distance >= 0.0 && seed.distance == a.method_distance);
        println!(
            "{name} | {:.2e}, {} | {:.2e}, {}",
            seed.distance / size,
            seed.morph_evaluations,
            a.distance / size,
            refine.morph_evaluations
        );
    }
}

/// Objects are sampled bumps exp(-((x - p) / 0.3)^2) on the circle [0, 10); the morph
/// moves the bump: m(A, B, t) is the bump at p(A) + t (p(B) - p(A)), p(X) the
/// position of X's maximum (refined by a parabola), as an image morph that
/// warps rather than blends. A target of two bumps, a small one near the
/// bases and a large one far away, gives the distance two local minima.
#[derive(Debug)]
struct MoveBump;

const SAMPLES: usize = 400;

fn bump(p: f64) -> Vec<f64> {
    let p = p.rem_euclid(10.0);
    (0..SAMPLES)
        .map(|i| {
            let x = 10.0 * i as f64 / SAMPLES as f64;
            [-10.0, 0.0, 10.0]
                .iter()
                .map(|k| (-((x - p + k) / 0.3).powi(2)).exp())
                .sum()
        })
        .collect()
}

fn position(v: &[f64]) -> f64 {
    let n = v.len();
    let i = (0..n).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
    let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
    let off = 0.5 * (a - c) / (a - 2.0 * b + c);
    10.0 * (i as f64 + off) / n as f64
}

impl Morph for MoveBump {
    fn name(&self) -> &'static str {
        "move_bump"
    }
    fn morph_into(
        &self,
        _: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> morphspace_core::Result<()> {
        match t {
            0.0 => out.copy_from_slice(a),
            1.0 => out.copy_from_slice(b),
            _ => {
                let (pa, pb) = (position(a), position(b));
                out.copy_from_slice(&bump(pa + t * (pb - pa)));
            }
        }
        Ok(())
    }
}

#[test]
fn annealing_escapes_a_local_minimum_that_stops_cyclic_search() {
    let bases = vec![
        Object::vector(bump(0.5)).unwrap(),
        Object::vector(bump(1.5)).unwrap(),
    ];
    let s = Space::new(bases, Arc::new(MoveBump), Arc::new(L2)).unwrap();
    let c: Vec<f64> = bump(1.0)
        .iter()
        .zip(bump(7.0))
        .map(|(a, b)| 0.6 * a + b)
        .collect();
    let plain = Options {
        refine: false,
        ..Options::default()
    };
    let cy = s
        .analyze(&c, Method::Cyclic, &plain, &Control::none())
        .unwrap();
    // Steps along the morph lines far beyond the bases (x in [-20, 20]).
    let o = Options {
        refine: false,
        seed: 7,
        range: (-20.0, 20.0),
        ..Options::default()
    };
    let an = s
        .analyze(&c, Method::Annealing, &o, &Control::none())
        .unwrap();
    let at = |w: &[f64]| position(&s.synthesize(w).unwrap().values).rem_euclid(10.0);
    assert!(
        (at(&cy.weights) - 1.0).abs() < 0.1,
        "cyclic stops at the near bump: {} {:?}",
        at(&cy.weights),
        cy
    );
    // The far minimum leaves 0.6 bump(1) unexplained, the near one 0.4 bump(1) + bump(7).
    let energy = bump(1.0).iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(
        (cy.method_distance - (0.16f64 + 1.0).sqrt() * energy).abs() < 0.05 * energy,
        "{}",
        cy.method_distance
    );
    assert!(
        an.method_distance < 0.62 * energy,
        "annealing {} finds the far bump ({})",
        an.method_distance,
        0.6 * energy
    );
    let again = s
        .analyze(&c, Method::Annealing, &o, &Control::none())
        .unwrap();
    assert_eq!(an, again, "the same seed gives the same result");
}

#[test]
fn budgets_stop_with_the_best_so_far_and_cancel_stops() {
    let (name, s) = nonlinear_spaces().remove(3);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let w = simplex_weights(&mut rng, s.base_count());
    let c = s.synthesize(&w).unwrap().values;
    let o = Options {
        max_evaluations: 60,
        ..Options::default()
    };
    let a = s.analyze(&c, Method::Cyclic, &o, &Control::none()).unwrap();
    assert_eq!(a.stopped, Stop::MaxEvaluations, "{name}");
    assert!(
        a.morph_evaluations <= 60 + s.base_count() as u64,
        "{}",
        a.morph_evaluations
    );
    assert!(a.distance.is_finite());
    let tiny = Options {
        max_evaluations: 1,
        ..Options::default()
    };
    let a = s
        .analyze(&c, Method::Cyclic, &tiny, &Control::none())
        .unwrap();
    assert_eq!(
        (a.stopped, a.weights.clone()),
        (Stop::MaxEvaluations, vec![1.0, 0.0, 0.0, 0.0]),
        "one evaluation: B0"
    );
    let control = Control::none();
    control.cancel();
    assert_eq!(
        s.analyze(&c, Method::Annealing, &Options::default(), &control)
            .unwrap_err(),
        morphspace_core::CoreError::Canceled
    );
    let bad = Options {
        cooling: 1.5,
        ..Options::default()
    };
    let e = s
        .analyze(&c, Method::Annealing, &bad, &Control::none())
        .unwrap_err();
    assert!(e.to_string().starts_with("options.cooling"), "{e}");
}

#[test]
fn refinement_under_l1_converges_by_reweighting() {
    let poly: Vec<f64> = vec![0.0, 0.0, 2.0, 0.0, 2.2, 0.8, 1.0, 1.4, 0.3, 1.0];
    let bases: Vec<Object> = (0..4)
        .map(|k| {
            let v = if k == 0 {
                poly.clone()
            } else {
                deform(&poly, 2, k - 1, 0.2 + 0.1 * k as f64)
            };
            Object::new(Shape::Polygon { points: 5 }, v).unwrap()
        })
        .collect();
    let s = Space::new(
        bases,
        Arc::new(morph::Intrinsic),
        Arc::new(morphspace_core::distance::L1),
    )
    .unwrap();
    let c = s.synthesize(&[0.3, 0.2, 0.4, 0.1]).unwrap().values;
    let size = s.distance().distance(&c, &vec![0.0; c.len()]);
    let a = s
        .analyze(&c, Method::Cyclic, &Options::default(), &Control::none())
        .unwrap();
    assert!(
        a.distance <= 1e-4 * size,
        "{} of {size}: {:?}",
        a.distance,
        a.phases
    );
    assert!(a.distance <= a.method_distance);
}

/// A smooth distance the engine knows nothing about: refinement falls back
/// to line searches (Powell's directions).
#[derive(Debug)]
struct Weighted;

impl morphspace_core::Distance for Weighted {
    fn name(&self) -> &'static str {
        "weighted"
    }
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .enumerate()
            .map(|(i, (x, y))| (1.0 + (i % 3) as f64) * (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

#[test]
fn refinement_under_an_unknown_distance_uses_line_searches() {
    let poly: Vec<f64> = vec![0.0, 0.0, 2.0, 0.0, 2.2, 0.8, 1.0, 1.4, 0.3, 1.0];
    let bases: Vec<Object> = (0..3)
        .map(|k| {
            let v = if k == 0 {
                poly.clone()
            } else {
                deform(&poly, 2, k - 1, 0.3)
            };
            Object::new(Shape::Polygon { points: 5 }, v).unwrap()
        })
        .collect();
    let s = Space::new(bases, Arc::new(morph::Intrinsic), Arc::new(Weighted)).unwrap();
    let c = s.synthesize(&[0.5, 0.3, 0.2]).unwrap().values;
    let size = s.distance().distance(&c, &vec![0.0; c.len()]);
    let a = s
        .analyze(&c, Method::Cyclic, &Options::default(), &Control::none())
        .unwrap();
    assert!(
        a.distance <= 1e-4 * size,
        "{} of {size}: {:?}",
        a.distance,
        a.phases
    );
}
