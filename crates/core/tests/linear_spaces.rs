//! Linear spaces against closed forms and independent computations.

use std::sync::Arc;

use morphspace_core::analysis::Options;
use morphspace_core::distance::{L1, L2};
use morphspace_core::morph::Linear;
use morphspace_core::{Control, CoreError, Method, Object, Space};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_vectors(rng: &mut ChaCha8Rng, n: usize, d: usize) -> Vec<Object> {
    (0..n)
        .map(|_| Object::vector((0..d).map(|_| rng.gen_range(-1.0..1.0)).collect()).unwrap())
        .collect()
}

fn space(bases: Vec<Object>) -> Space {
    Space::new(bases, Arc::new(Linear), Arc::new(L2)).unwrap()
}

/// `method` with default options and no control, unwrapped.
fn analyze(s: &Space, c: &[f64], method: Method) -> morphspace_core::Analysis {
    s.analyze(c, method, &Options::default(), &Control::none())
        .unwrap()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

/// Independent least squares: SVD of the raw differences [B1 - B0, ...],
/// x = A+ (C - B0); returns coordinates and the residual norm.
fn independent_lstsq(s: &Space, c: &[f64]) -> (Vec<f64>, f64) {
    let d = s.shape().len();
    let k = s.dimension();
    let b0 = s.base(0);
    let a = DMatrix::from_fn(d, k, |r, j| s.base(j + 1)[r] - b0[r]);
    let rhs = DVector::from_iterator(d, c.iter().zip(b0).map(|(x, y)| x - y));
    let svd = a.clone().svd(true, true);
    let x = svd.solve(&rhs, 1e-10).unwrap();
    let resid = (&a * &x - &rhs).norm();
    (x.iter().copied().collect(), resid)
}

fn random_weights(rng: &mut ChaCha8Rng, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    let mut w: Vec<f64> = (0..n - 1).map(|_| rng.gen_range(lo..hi)).collect();
    w.insert(0, 1.0 - w.iter().sum::<f64>());
    w
}

#[test]
fn identities_for_every_kind() {
    let faces: Arc<[[u32; 3]]> = vec![[0, 1, 2], [0, 2, 3]].into();
    let pairs = vec![
        (
            Object::vector(vec![1.0, 2.0, 3.0]).unwrap(),
            Object::vector(vec![-4.0, 0.5, 9.0]).unwrap(),
        ),
        (
            Object::image(2, 1, 3, vec![0.0, 0.1, 0.2, 0.3, 0.4, 0.5]).unwrap(),
            Object::image(2, 1, 3, vec![1.0, 0.9, 0.8, 0.7, 0.6, 0.5]).unwrap(),
        ),
        (
            Object::polygon(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap(),
            Object::polygon(&[[0.3, 0.1], [2.0, 0.0], [0.0, 3.0]]).unwrap(),
        ),
        (
            Object::mesh(3, (0..12).map(|i| i as f64).collect(), faces.clone()).unwrap(),
            Object::mesh(3, (0..12).map(|i| (i * i) as f64 * 0.1).collect(), faces).unwrap(),
        ),
    ];
    for (a, b) in pairs {
        let s = space(vec![a.clone(), b.clone()]);
        let m = s.morph();
        assert_eq!(
            m.morph(s.shape(), a.values(), b.values(), 0.0).unwrap(),
            a.values()
        );
        assert_eq!(
            m.morph(s.shape(), a.values(), b.values(), 1.0).unwrap(),
            b.values()
        );
        // Extrapolation t = -1 and 2 against the closed form.
        for t in [-1.0, 2.0, 0.25] {
            let got = m.morph(s.shape(), a.values(), b.values(), t).unwrap();
            let want: Vec<f64> = a
                .values()
                .iter()
                .zip(b.values())
                .map(|(x, y)| (1.0 - t) * x + t * y)
                .collect();
            assert!(max_abs_diff(&got, &want) < 1e-13, "{:?} t={t}", a.kind());
        }
    }
}

#[test]
fn chain_equals_weighted_sum_for_any_weights() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for trial in 0..200 {
        let n = rng.gen_range(2..9);
        let s = space(random_vectors(&mut rng, n, 37));
        let w = match trial % 4 {
            0 => random_weights(&mut rng, n, 0.0, 1.0 / n as f64),
            1 => random_weights(&mut rng, n, -3.0, 3.0),
            2 => {
                // Unit vector: returns that base exactly.
                let mut w = vec![0.0; n];
                w[trial % n] = 1.0;
                w
            }
            _ => {
                // Partial sums that vanish in base order: (.., a, -a, ..).
                let mut w = vec![0.0; n];
                w[0] = 1.0;
                w[n - 1] = 0.75;
                if n > 2 {
                    w[n - 2] = -0.75;
                } else {
                    w[0] = 0.25;
                }
                w
            }
        };
        let fast = s.synthesize_linear(&w).unwrap();
        let chain = s.synthesize_chain(&w).unwrap();
        assert!(chain.morph_calls <= (n - 1) as u64);
        assert!(chain.values.iter().all(|x| x.is_finite()));
        let mag: f64 = w.iter().map(|x| x.abs()).sum::<f64>()
            * s.bases().iter().map(|b| max_abs(b)).fold(0.0, f64::max);
        let rel = max_abs_diff(&fast.values, &chain.values) / mag;
        assert!(rel < 1e-12, "trial {trial} w {w:?} rel {rel}");
        if trial % 4 == 2 {
            assert_eq!(
                chain.values,
                s.base(trial % n),
                "unit weight returns the base"
            );
        }
    }
}

#[test]
fn weights_and_coordinates_convert_both_ways() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let s = space(random_vectors(&mut rng, 4, 5));
    let w = s.weights_from_coordinates(&[0.5, -2.0, 1.25]).unwrap();
    assert_eq!(w, vec![1.25, 0.5, -2.0, 1.25]);
    assert_eq!(
        s.coordinates_from_weights(&w).unwrap(),
        vec![0.5, -2.0, 1.25]
    );
    let e = s.check_weights(&[0.5, 0.5, 0.5, 0.5]).unwrap_err();
    assert!(
        matches!(e, CoreError::Invalid { ref field, .. } if field == "weights"),
        "{e}"
    );
    let e = s.weights_from_coordinates(&[1.0]).unwrap_err();
    assert!(e.to_string().contains("expected 3 coordinates"), "{e}");
    let e = s.check_weights(&[f64::NAN, 0.0, 0.0, 1.0]).unwrap_err();
    assert!(e.to_string().starts_with("weights[0]"), "{e}");
}

#[test]
fn vector_space_axioms_through_the_morph() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let s = space(random_vectors(&mut rng, 3, 11));
    let zero = s.base(0).to_vec();
    let a = s.base(1).to_vec();
    let b = s.base(2).to_vec();
    let c = s.synthesize(&[0.2, -0.4, 1.2]).unwrap().values;
    let close = |x: &[f64], y: &[f64]| max_abs_diff(x, y) < 1e-12;
    // Commutativity and associativity of eq. 5.16.
    assert!(close(&s.add(&a, &b).unwrap(), &s.add(&b, &a).unwrap()));
    let l = s.add(&s.add(&a, &b).unwrap(), &c).unwrap();
    let r = s.add(&a, &s.add(&b, &c).unwrap()).unwrap();
    assert!(close(&l, &r));
    // B0 is zero; -1 A is the inverse.
    assert!(close(&s.add(&a, &zero).unwrap(), &a));
    assert!(close(
        &s.add(&a, &s.scale(-1.0, &a).unwrap()).unwrap(),
        &zero
    ));
    // Scalar laws of eq. 5.15.
    let (l1, l2) = (1.7, -0.6);
    assert!(close(&s.scale(1.0, &a).unwrap(), &a));
    assert!(close(
        &s.scale(l1, &s.scale(l2, &a).unwrap()).unwrap(),
        &s.scale(l1 * l2, &a).unwrap()
    ));
    assert!(close(
        &s.scale(l1 + l2, &a).unwrap(),
        &s.add(&s.scale(l1, &a).unwrap(), &s.scale(l2, &a).unwrap())
            .unwrap()
    ));
    assert!(close(
        &s.scale(l1, &s.add(&a, &b).unwrap()).unwrap(),
        &s.add(&s.scale(l1, &a).unwrap(), &s.scale(l1, &b).unwrap())
            .unwrap()
    ));
    // The closed form relative to B0: a + b - B0.
    let want: Vec<f64> = a
        .iter()
        .zip(&b)
        .zip(&zero)
        .map(|((x, y), z)| x + y - z)
        .collect();
    assert!(close(&s.add(&a, &b).unwrap(), &want));
}

/// Big enough that the passes are cut into segments and spread over
/// threads (more than 2^22 values read): the result still matches an
/// independent SVD, in the space (the residual by a second pass) and off
/// it (in closed form), and synthesis by threads matches a plain sum.
#[test]
fn least_squares_on_a_space_passed_by_threads_matches_an_independent_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let (n, d) = (4, (1 << 20) + 4099);
    let s = space(random_vectors(&mut rng, n, d));
    let w = random_weights(&mut rng, n, -0.5, 1.5);
    let exact = s.synthesize(&w).unwrap().values;
    let plain: Vec<f64> = (0..d)
        .map(|r| (0..n).map(|i| w[i] * s.base(i)[r]).sum())
        .collect();
    assert!(max_abs_diff(&exact, &plain) < 1e-12);
    for noise in [0.0, 0.2] {
        let c: Vec<f64> = exact
            .iter()
            .map(|x| x + noise * rng.gen_range(-1.0..1.0))
            .collect();
        let (x_ref, r_ref) = independent_lstsq(&s, &c);
        let ls = analyze(&s, &c, Method::LeastSquares);
        assert!(
            max_abs_diff(&ls.coordinates, &x_ref) < 1e-9,
            "{:?} vs {x_ref:?}",
            ls.coordinates
        );
        assert!(
            (ls.distance - r_ref).abs() <= 1e-9 * (1.0 + r_ref),
            "{} vs {r_ref}",
            ls.distance
        );
        if noise == 0.0 {
            assert!(max_abs_diff(&ls.weights, &w) < 1e-9);
        }
    }
}

#[test]
fn least_squares_and_projection_match_an_independent_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for trial in 0..30 {
        let n = rng.gen_range(2..8);
        let d = rng.gen_range(n + 2..60);
        let s = space(random_vectors(&mut rng, n, d));
        // Target: in the space (inside and outside the simplex) plus noise.
        let w = random_weights(&mut rng, n, -2.0, 2.0);
        let mut c = s.synthesize(&w).unwrap().values;
        let noise = if trial % 2 == 0 { 0.0 } else { 0.3 };
        for x in c.iter_mut() {
            *x += noise * rng.gen_range(-1.0..1.0);
        }
        let (x_ref, r_ref) = independent_lstsq(&s, &c);
        let ls = analyze(&s, &c, Method::LeastSquares);
        let pr = analyze(&s, &c, Method::Projection);
        let scale = 1.0 + max_abs(&x_ref);
        assert!(
            max_abs_diff(&ls.coordinates, &x_ref) / scale < 1e-9,
            "trial {trial}: {:?} vs {x_ref:?}",
            ls.coordinates
        );
        assert!(
            max_abs_diff(&pr.coordinates, &ls.coordinates) / scale < 1e-6,
            "trial {trial}: {:?} vs {:?}",
            pr.coordinates,
            ls.coordinates
        );
        assert!(
            (ls.distance - r_ref).abs() <= 1e-9 * (1.0 + r_ref),
            "{} vs {r_ref}",
            ls.distance
        );
        assert!((pr.distance - r_ref).abs() <= 1e-6 * (1.0 + r_ref));
        if noise == 0.0 {
            assert!(
                max_abs_diff(&ls.weights, &w) < 1e-9,
                "exact target recovered: {:?} vs {w:?}",
                ls.weights
            );
        }
        assert!((ls.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(ls.morph_evaluations, 0);
        assert!(pr.morph_evaluations > 0);
        assert_eq!(
            s.resolve_method(Method::Auto).unwrap(),
            Method::LeastSquares
        );
    }
}

#[test]
fn quality_of_orthogonal_dependent_and_repeated_bases() {
    // B0 = 0 and orthogonal differences of different lengths: M = I.
    let e = |v: Vec<f64>| Object::vector(v).unwrap();
    let ortho = space(vec![
        e(vec![0.0, 0.0, 0.0]),
        e(vec![2.0, 0.0, 0.0]),
        e(vec![0.0, 5.0, 0.0]),
    ]);
    let q = ortho.quality(&Control::none()).unwrap();
    assert!((q.condition_ratio - 1.0).abs() < 1e-12, "{q:?}");
    assert!(q.independent && q.rank == 2);

    // A 45-degree pair: M = [[1, 1/2], [1, 1]] (closed form <Bj,Bi>/|Bi|^2).
    let skew = space(vec![
        e(vec![0.0, 0.0]),
        e(vec![1.0, 0.0]),
        e(vec![1.0, 1.0]),
    ]);
    let q = skew.quality(&Control::none()).unwrap();
    let m = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.5, 1.0]);
    let sv = m.svd(false, false).singular_values;
    let (smax, smin): (f64, f64) = (sv.max(), sv.min());
    assert!(
        (q.singular_values[0] - smax).abs() < 1e-12 && (q.singular_values[1] - smin).abs() < 1e-12
    );
    assert!((q.condition_ratio - smin / smax).abs() < 1e-12);
    // Black-box M of an l1 space of the same bases is found by line search.
    let l1 = Space::new(
        vec![e(vec![0.0, 0.0]), e(vec![1.0, 0.0]), e(vec![1.0, 1.0])],
        Arc::new(Linear),
        Arc::new(L1),
    )
    .unwrap();
    assert!(l1.quality(&Control::none()).unwrap().independent);

    // Dependent: B3 = B1 + B2 - B0; repeated: B2 = B0.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut b = random_vectors(&mut rng, 3, 9);
    let dep: Vec<f64> = (0..9)
        .map(|k| b[1].values()[k] + b[2].values()[k] - b[0].values()[k])
        .collect();
    b.push(Object::vector(dep).unwrap());
    let dependent = space(b.clone());
    let mut rep = b[..2].to_vec();
    rep.push(b[0].clone());
    let repeated = space(rep);
    for s in [&dependent, &repeated] {
        for q in [
            s.quality(&Control::none()).unwrap(),
            s.projection_matrix(&Control::none())
                .unwrap()
                .quality()
                .clone(),
        ] {
            assert!(!q.independent, "{q:?}");
            assert_eq!(q.rank, s.dimension() - 1);
            assert_eq!(q.condition_ratio, 0.0);
        }
        // Analysis still gives the best approximation: the distance of the
        // independent least-squares solve, and finite weights summing to 1.
        let c: Vec<f64> = (0..9).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let (_, r_ref) = independent_lstsq(s, &c);
        for method in [Method::LeastSquares, Method::Projection] {
            let a = analyze(s, &c, method);
            assert!(
                (a.distance - r_ref).abs() < 1e-6 * (1.0 + r_ref),
                "{method}: {} vs {r_ref}",
                a.distance
            );
            assert!((a.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn linear_morph_is_neat_by_the_property_check() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let s = space(random_vectors(&mut rng, 4, 25));
    let r = s.check_properties(12, 7).unwrap();
    assert!(r.neat, "{r:?}");
    assert!(r.identity < 1e-15 && r.linearity < 1e-12 && r.distributivity < 1e-12);
    assert!(r.compositionability < 1e-6, "{r:?}");
}

/// A morph that is not neat: it moves along a bent path (t^2 on the first
/// half of the values), so the property check must say so.
#[derive(Debug)]
struct Bent;

impl morphspace_core::Morph for Bent {
    fn name(&self) -> &'static str {
        "bent"
    }
    fn morph_into(
        &self,
        _: &morphspace_core::Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> morphspace_core::Result<()> {
        let h = a.len() / 2;
        for i in 0..a.len() {
            let s = if i < h { t * t } else { t };
            out[i] = a[i] + s * (b[i] - a[i]);
        }
        Ok(())
    }
}

#[test]
fn a_bent_morph_is_reported_not_neat_and_refused_by_linear_methods() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let s = Space::new(
        random_vectors(&mut rng, 3, 10),
        Arc::new(Bent),
        Arc::new(L2),
    )
    .unwrap();
    let r = s.check_properties(8, 1).unwrap();
    assert!(!r.neat, "{r:?}");
    assert!(r.identity < 1e-15, "the identities still hold");
    assert!(r.linearity > 1e-3);
    let c = s.base(1).to_vec();
    assert_eq!(s.resolve_method(Method::Auto).unwrap(), Method::GaussNewton);
    for m in [Method::LeastSquares, Method::Projection] {
        assert!(matches!(
            s.analyze(&c, m, &Options::default(), &Control::none()),
            Err(CoreError::NotApplicable { .. })
        ));
    }
    // Synthesis still works through the black box and honours unit weights.
    assert_eq!(s.synthesize(&[0.0, 1.0, 0.0]).unwrap().values, s.base(1));
}

#[test]
fn projection_is_cancelable_and_reports_progress() {
    use std::sync::atomic::{AtomicU64, Ordering};
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let s = Space::new(
        random_vectors(&mut rng, 5, 40),
        Arc::new(Linear),
        Arc::new(L1),
    )
    .unwrap();
    let seen = Arc::new(AtomicU64::new(0));
    let seen2 = seen.clone();
    let control = Control::none().reporting(move |p| {
        seen2.store(p.morph_evaluations, Ordering::Relaxed);
    });
    let c = s.base(2).to_vec();
    let a = s
        .analyze(&c, Method::Projection, &Options::default(), &control)
        .unwrap();
    assert!(seen.load(Ordering::Relaxed) > 0);
    assert!(a.distance < 1e-6, "{}", a.distance);
    let fresh = Space::new(
        random_vectors(&mut rng, 5, 40),
        Arc::new(Linear),
        Arc::new(L1),
    )
    .unwrap();
    let control = Control::none();
    control.cancel();
    assert_eq!(
        fresh
            .analyze(&c, Method::Projection, &Options::default(), &control)
            .unwrap_err(),
        CoreError::Canceled
    );
}

#[test]
fn validation_names_the_base_and_field() {
    let faces: Arc<[[u32; 3]]> = vec![[0, 1, 2]].into();
    let other: Arc<[[u32; 3]]> = vec![[0, 2, 1]].into();
    let m = |f: &Arc<[[u32; 3]]>| {
        Object::mesh(2, vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0], f.clone()).unwrap()
    };
    let e = Space::new(
        vec![m(&faces), m(&faces), m(&other)],
        Arc::new(Linear),
        Arc::new(L2),
    )
    .unwrap_err();
    assert!(
        matches!(e, CoreError::Invalid { ref field, .. } if field == "bases[2].faces"),
        "{e}"
    );
    let e = Space::new(
        vec![
            Object::vector(vec![1.0, 2.0]).unwrap(),
            Object::polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]).unwrap(),
        ],
        Arc::new(Linear),
        Arc::new(L2),
    )
    .unwrap_err();
    assert!(
        matches!(e, CoreError::Invalid { ref field, .. } if field == "bases[1].kind"),
        "{e}"
    );
    let e = Space::new(
        vec![Object::vector(vec![1.0]).unwrap()],
        Arc::new(Linear),
        Arc::new(L2),
    )
    .unwrap_err();
    assert!(e.to_string().contains("at least 2 bases"));
    let s = space(vec![
        Object::vector(vec![1.0, 2.0]).unwrap(),
        Object::vector(vec![0.0, 2.0]).unwrap(),
    ]);
    let e = s
        .analyze(&[1.0], Method::Auto, &Options::default(), &Control::none())
        .unwrap_err();
    assert!(
        matches!(e, CoreError::Invalid { ref field, .. } if field == "object.values"),
        "{e}"
    );
}

#[test]
fn precomputation_is_cached_and_restorable() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let bases = random_vectors(&mut rng, 4, 30);
    let s = space(bases.clone());
    let pm = s.projection_matrix(&Control::none()).unwrap();
    let evals = pm.evaluations;
    assert!(evals > 0);
    // Second call returns the cached matrix: same address, no new work.
    let again = s.projection_matrix(&Control::none()).unwrap();
    assert!(std::ptr::eq(pm, again));
    let g = s.linear_factor().entries();
    let restored = space(bases);
    restored.restore_gram(&g);
    restored.restore_projection_matrix(&pm.entries(), evals);
    let c = s.synthesize(&[0.1, 0.2, 0.3, 0.4]).unwrap().values;
    let a = analyze(&s, &c, Method::Projection);
    let b = analyze(&restored, &c, Method::Projection);
    assert_eq!(a.coordinates, b.coordinates);
    assert_eq!(restored.linear_factor().entries(), g);
}
