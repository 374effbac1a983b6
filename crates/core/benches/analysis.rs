//! The seed's cyclic search (5.33), with and without refinement, beside the
//! generic optimiser a user would reach for: argmin's Nelder-Mead over the
//! coordinates, synthesising the whole object (eq. 5.31) at each evaluation.
//! Counts morph evaluations (object constructions) and time to reach the same
//! distance, on arap and intrinsic spaces with targets at random weights.
//!
//! `cargo bench -p morphspace-core --bench analysis`

use std::cell::Cell;
use std::sync::Arc;
use std::time::Instant;

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use morphspace_core::analysis::Options;
use morphspace_core::distance::L2;
use morphspace_core::morph;
use morphspace_core::{Control, Method, Object, Shape, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Synthesis<'a> {
    space: &'a Space,
    target: &'a [f64],
    morphs: Cell<u64>,
}

impl CostFunction for Synthesis<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        let w = self.space.weights_from_coordinates(x)?;
        let s = self.space.synthesize_chain(&w)?;
        self.morphs.set(self.morphs.get() + s.morph_calls);
        Ok(self.space.distance().distance(&s.values, self.target))
    }
}

/// Nelder-Mead from B0's corner until the distance reaches `goal`: (morph
/// evaluations, seconds, distance reached).
fn nelder_mead(space: &Space, target: &[f64], goal: f64) -> (u64, f64, f64) {
    let dim = space.dimension();
    let mut simplex = vec![vec![0.0; dim]];
    for k in 0..dim {
        let mut v = vec![0.0; dim];
        v[k] = 0.5;
        simplex.push(v);
    }
    let problem = Synthesis {
        space,
        target,
        morphs: Cell::new(0),
    };
    let start = Instant::now();
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-15).unwrap();
    let res = Executor::new(&problem, solver)
        .configure(|s| s.max_iters(20_000).target_cost(goal))
        .run()
        .unwrap();
    let best = res.state().get_best_cost();
    (problem.morphs.get(), start.elapsed().as_secs_f64(), best)
}

impl CostFunction for &Synthesis<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        (*self).cost(x)
    }
}

fn spaces() -> Vec<(String, Space)> {
    let (n, m) = (12, 6);
    let mut p = vec![];
    for j in 0..m {
        for i in 0..n {
            p.extend_from_slice(&[3.0 * i as f64 / (n - 1) as f64, j as f64 / (m - 1) as f64]);
        }
    }
    let mut faces = vec![];
    for j in 0..m - 1 {
        for i in 0..n - 1 {
            let v = (j * n + i) as u32;
            faces.push([v, v + 1, v + n as u32 + 1]);
            faces.push([v, v + n as u32 + 1, v + n as u32]);
        }
    }
    let faces: Arc<[[u32; 3]]> = faces.into();
    let deform = |v: &[f64], k: usize| -> Vec<f64> {
        v.chunks(2)
            .flat_map(|q| {
                let (x, y) = (q[0], q[1]);
                match k {
                    0 => {
                        let a = 0.3 * x;
                        vec![x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos()]
                    }
                    1 => vec![x + 0.4 * y, y],
                    _ => vec![x, y * (1.0 + 0.3 * x)],
                }
            })
            .collect()
    };
    let mesh: Vec<Object> = (0..4)
        .map(|k| {
            Object::mesh(
                2,
                if k == 0 { p.clone() } else { deform(&p, k - 1) },
                faces.clone(),
            )
            .unwrap()
        })
        .collect();
    let poly = vec![0.0, 0.0, 2.0, 0.0, 2.2, 0.8, 1.0, 1.4, 0.3, 1.0];
    let polys: Vec<Object> = (0..4)
        .map(|k| {
            Object::new(
                Shape::Polygon { points: 5 },
                if k == 0 {
                    poly.clone()
                } else {
                    deform(&poly, k - 1)
                },
            )
            .unwrap()
        })
        .collect();
    vec![
        (
            "arap 2-D mesh, 110 faces, n=4".into(),
            Space::new(mesh, morph::by_name("arap").unwrap(), Arc::new(L2)).unwrap(),
        ),
        (
            "intrinsic polygon, n=4".into(),
            Space::new(polys, Arc::new(morph::Intrinsic), Arc::new(L2)).unwrap(),
        ),
    ]
}

fn main() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut gauss_newton = vec![];
    println!(
        "{:<32} {:>34} {:>34} {:>34} {:>34}",
        "space",
        "cyclic alone: dist/size morphs ms",
        "Nelder-Mead to that: morphs ms",
        "cyclic+refine: dist/size morphs ms",
        "Nelder-Mead to 1e-8: dist/size morphs"
    );
    for (name, s) in spaces() {
        for _ in 0..3 {
            let raw: Vec<f64> = (0..s.base_count())
                .map(|_| rng.gen_range(0.1..1.0))
                .collect();
            let sum: f64 = raw.iter().sum();
            let w: Vec<f64> = raw.iter().map(|x| x / sum).collect();
            let c = s.synthesize(&w).unwrap().values;
            let size = s.distance().distance(&c, &vec![0.0; c.len()]);
            let t = Instant::now();
            let seed = s
                .analyze(
                    &c,
                    Method::Cyclic,
                    &Options {
                        refine: false,
                        ..Options::default()
                    },
                    &Control::none(),
                )
                .unwrap();
            let seed_ms = t.elapsed().as_secs_f64() * 1e3;
            let (nm_morphs, nm_s, nm_d) = nelder_mead(&s, &c, seed.method_distance);
            let t = Instant::now();
            let full = s
                .analyze(&c, Method::Cyclic, &Options::default(), &Control::none())
                .unwrap();
            let full_ms = t.elapsed().as_secs_f64() * 1e3;
            let (nm8_morphs, nm8_s, nm8_d) = nelder_mead(&s, &c, 1e-8 * size);
            let t = Instant::now();
            let gn = s
                .analyze(
                    &c,
                    Method::GaussNewton,
                    &Options::default(),
                    &Control::none(),
                )
                .unwrap();
            let gn_ms = t.elapsed().as_secs_f64() * 1e3;
            gauss_newton.push((
                name.clone(),
                gn.distance / size,
                gn.morph_evaluations,
                gn_ms,
                nm8_morphs,
                nm8_s * 1e3,
                nm8_d / size,
            ));
            println!(
                "{:<32} {:>12.2e} {:>10} {:>10.1} {:>12} {:>10.1}{} {:>12.2e} {:>10} {:>10.1} {:>12.2e} {:>10}{}",
                name,
                seed.method_distance / size,
                seed.morph_evaluations,
                seed_ms,
                nm_morphs,
                nm_s * 1e3,
                if nm_d > seed.method_distance { "*" } else { " " },
                full.distance / size,
                full.morph_evaluations,
                full_ms,
                nm8_d / size,
                nm8_morphs,
                if nm8_d > 1e-8 * size { "*" } else { " " }
            );
        }
    }
    println!("* Nelder-Mead stopped (20 000 iterations or a collapsed simplex) before reaching the cyclic distance.");
    println!();
    println!(
        "{:<32} {:>34} {:>34} {:>18}",
        "space",
        "gauss_newton: dist/size morphs ms",
        "Nelder-Mead to 1e-8: dist/size morphs ms",
        "GN/NM morphs, ms"
    );
    for (name, d, m, ms, nm_m, nm_ms, nm_d) in gauss_newton {
        println!(
            "{name:<32} {d:>12.2e} {m:>10} {ms:>10.2} {nm_d:>12.2e} {nm_m:>10} {nm_ms:>10.2} {:>8.3} {:>8.3}",
            m as f64 / nm_m as f64,
            ms / nm_ms
        );
    }
}
