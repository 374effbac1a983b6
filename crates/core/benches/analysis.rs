//! Non-linear analysis beside the generic optimisers a user would reach for
//! (issue 15), side by side in one run on the same targets:
//! - `gauss_newton` (linear start, Levenberg-Marquardt, restarts);
//! - the seed's `cyclic` search (5.33) with refinement;
//! - argmin's Nelder-Mead over the coordinates;
//! - argmin's L-BFGS over the coordinates, gradients by forward differences
//!   (what scipy's `minimize(method="L-BFGS-B")` does without a gradient).
//!
//! The generic optimisers synthesise the whole object (eq. 5.31) at every
//! evaluation and stop once they reach the distance `gauss_newton` reached,
//! or the success level (1e-10 of the target's size) if that is lower than
//! they can go, or their iteration cap.
//!
//! Spaces: `arap` 2-D meshes of 110 and 10 082 faces, `arap` 3-D meshes of
//! 5 000 faces and `intrinsic` polygons, each with n = 3, 4, 6 and 8 bases.
//! Targets are syntheses at random weights, half inside the simplex and half
//! extrapolated (every weight in [-0.5, 1.5], at least one outside [0, 1]),
//! so every target lies in the space and a success is a final distance of
//! at most 1e-10 of its size.
//!
//! `cargo bench -p morphspace-core --bench analysis`. Environment:
//! - `BENCH_TARGETS` targets per space (default 20);
//! - `BENCH_BASELINE_TARGETS` of those that the generic optimisers also
//!   solve on the meshes of thousands of faces (default all; each of their
//!   runs there takes seconds to minutes);
//! - `BENCH_ONLY` runs only the spaces whose name contains it.

use std::cell::Cell;
use std::sync::Arc;
use std::time::Instant;

use argmin::core::{CostFunction, Error, Executor, Gradient};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::neldermead::NelderMead;
use argmin::solver::quasinewton::LBFGS;
use morphspace_core::analysis::Options;
use morphspace_core::distance::L2;
use morphspace_core::morph;
use morphspace_core::{Control, Method, Object, Shape, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A relative distance at most this is a success.
const SUCCESS: f64 = 1e-10;

/// d(synthesis(x), C) over the coordinates x, its evaluations counted.
struct Synthesis<'a> {
    space: &'a Space,
    target: &'a [f64],
    morphs: Cell<u64>,
}

impl Synthesis<'_> {
    fn distance(&self, x: &[f64]) -> Result<f64, Error> {
        let w = self.space.weights_from_coordinates(x)?;
        let s = self.space.synthesize_chain(&w)?;
        self.morphs.set(self.morphs.get() + s.morph_calls);
        Ok(self.space.distance().distance(&s.values, self.target))
    }
}

/// Nelder-Mead's cost: the distance.
struct Distance<'a, 'b>(&'a Synthesis<'b>);

impl CostFunction for Distance<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        self.0.distance(x)
    }
}

/// L-BFGS's cost: the squared distance, which is smooth at a zero residual.
struct Squared<'a, 'b>(&'a Synthesis<'b>);

impl CostFunction for Squared<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.0.distance(x)?.powi(2))
    }
}

impl Gradient for Squared<'_, '_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    /// Forward differences with scipy's step, sqrt(eps) relative.
    fn gradient(&self, x: &Vec<f64>) -> Result<Vec<f64>, Error> {
        let f0 = self.cost(x)?;
        (0..x.len())
            .map(|j| {
                let h = f64::EPSILON.sqrt() * x[j].abs().max(1.0);
                let mut xp = x.clone();
                xp[j] += h;
                Ok((self.cost(&xp)? - f0) / h)
            })
            .collect()
    }
}

/// What one method did on one target.
#[derive(Clone, Copy)]
struct Run {
    morphs: u64,
    ms: f64,
    /// Final distance over the target's size.
    relative: f64,
}

/// Nelder-Mead from B0's corner until the distance reaches `goal`.
fn nelder_mead(space: &Space, target: &[f64], goal: f64, size: f64) -> Run {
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
    let res = Executor::new(Distance(&problem), solver)
        .configure(|s| s.max_iters(20_000).target_cost(goal))
        .run()
        .unwrap();
    Run {
        morphs: problem.morphs.get(),
        ms: start.elapsed().as_secs_f64() * 1e3,
        relative: res.state().get_best_cost() / size,
    }
}

/// L-BFGS (memory 7, More-Thuente line search) from B0's corner until the
/// squared distance reaches `goal`^2.
fn lbfgs(space: &Space, target: &[f64], goal: f64, size: f64) -> Run {
    let problem = Synthesis {
        space,
        target,
        morphs: Cell::new(0),
    };
    let start = Instant::now();
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), 7)
        .with_tolerance_grad(0.0)
        .unwrap()
        .with_tolerance_cost(0.0)
        .unwrap();
    let res = Executor::new(Squared(&problem), solver)
        .configure(|s| {
            s.param(vec![0.0; space.dimension()])
                .max_iters(2_000)
                .target_cost(goal * goal)
        })
        .run();
    // A line search that cannot improve ends the run with an error; the best
    // point so far is what a user would keep, so its distance is measured.
    let relative = match &res {
        Ok(r) => r.state().get_best_cost().sqrt() / size,
        Err(_) => f64::NAN,
    };
    Run {
        morphs: problem.morphs.get(),
        ms: start.elapsed().as_secs_f64() * 1e3,
        relative,
    }
}

/// One of the service's methods with its default options.
fn service(space: &Space, target: &[f64], method: Method, size: f64) -> Run {
    let start = Instant::now();
    let a = space
        .analyze(target, method, &Options::default(), &Control::none())
        .unwrap();
    Run {
        morphs: a.morph_evaluations,
        ms: start.elapsed().as_secs_f64() * 1e3,
        relative: a.distance / size,
    }
}

/// A grid of nx x ny vertices over [0, 3] x [0, 1], with a height field in
/// 3-D, and its triangles.
fn grid(nx: usize, ny: usize, dim: usize) -> (Vec<f64>, Arc<[[u32; 3]]>) {
    let mut p = vec![];
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (3.0 * i as f64 / (nx - 1) as f64, j as f64 / (ny - 1) as f64);
            p.extend_from_slice(&[x, y]);
            if dim == 3 {
                p.push(0.2 * (2.0 * x).sin() * (3.0 * y).cos());
            }
        }
    }
    let mut faces = vec![];
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let v = (j * nx + i) as u32;
            faces.push([v, v + 1, v + nx as u32 + 1]);
            faces.push([v, v + nx as u32 + 1, v + nx as u32]);
        }
    }
    (p, faces.into())
}

/// The k-th base's deformation of the points `p` (k = 0 leaves them): a
/// shear, a taper and a bend by angles that differ per base, and in 3-D a
/// twist about the x axis and a lift.
fn deform(p: &[f64], dim: usize, k: usize) -> Vec<f64> {
    if k == 0 {
        return p.to_vec();
    }
    let k = k as f64;
    let (shear, taper) = (0.4 * (1.3 * k).sin(), 0.3 * (0.7 * k).cos());
    let (bend, twist) = (0.25 * (2.1 * k + 0.5).sin(), 0.3 * (1.7 * k).cos());
    p.chunks(dim)
        .flat_map(|q| {
            let (x, y) = (q[0], q[1]);
            let (x, y) = (x + shear * y, y * (1.0 + taper * x / 3.0));
            let a = bend * x;
            let (x, y) = (x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos());
            if dim == 2 {
                vec![x, y]
            } else {
                let (b, z) = (twist * q[0] / 3.0, q[2] + 0.1 * shear * q[0]);
                vec![x, y * b.cos() - z * b.sin(), y * b.sin() + z * b.cos()]
            }
        })
        .collect()
}

/// (name, space, whether the generic optimisers run on a subset only).
fn spaces() -> Vec<(String, Space, bool)> {
    let meshes = [
        ("arap 2-D, 110 faces", 12, 6, 2, false),
        ("arap 2-D, 10 082 faces", 72, 72, 2, true),
        ("arap 3-D, 5 000 faces", 51, 51, 3, true),
    ];
    let mut out = vec![];
    for n in [3, 4, 6, 8] {
        for (name, nx, ny, dim, big) in meshes {
            let (p, faces) = grid(nx, ny, dim);
            let bases = (0..n)
                .map(|k| Object::mesh(dim, deform(&p, dim, k), faces.clone()).unwrap())
                .collect();
            let space = Space::new(bases, morph::by_name("arap").unwrap(), Arc::new(L2)).unwrap();
            out.push((format!("{name}, n={n}"), space, big));
        }
        // A 24-gon: a wavy ellipse.
        let poly: Vec<f64> = (0..24)
            .flat_map(|i| {
                let a = i as f64 / 24.0 * std::f64::consts::TAU;
                let r = 1.0 + 0.15 * (3.0 * a).cos();
                [1.5 + 1.4 * r * a.cos(), 0.5 + 0.5 * r * a.sin()]
            })
            .collect();
        let bases = (0..n)
            .map(|k| Object::new(Shape::Polygon { points: 24 }, deform(&poly, 2, k)).unwrap())
            .collect();
        let space = Space::new(bases, Arc::new(morph::Intrinsic), Arc::new(L2)).unwrap();
        out.push((format!("intrinsic 24-gon, n={n}"), space, false));
    }
    out
}

/// Weights for target `i`: even i inside the simplex, odd i extrapolated.
fn weights(rng: &mut ChaCha8Rng, n: usize, inside: bool) -> Vec<f64> {
    if inside {
        let raw: Vec<f64> = (0..n).map(|_| rng.gen_range(0.05..1.0)).collect();
        let sum: f64 = raw.iter().sum();
        return raw.iter().map(|x| x / sum).collect();
    }
    loop {
        let raw: Vec<f64> = (0..n).map(|_| rng.gen_range(-0.5..1.5)).collect();
        let shift = (raw.iter().sum::<f64>() - 1.0) / n as f64;
        let w: Vec<f64> = raw.iter().map(|x| x - shift).collect();
        let within = w.iter().all(|x| (-0.5..=1.5).contains(x));
        if within && w.iter().any(|x| !(0.0..=1.0).contains(x)) {
            return w;
        }
    }
}

fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// `name: median morphs, median ms, median relative distance, successes
/// inside / outside the simplex`, over the runs (paired with inside-ness).
fn summary(runs: &[(bool, Run)]) -> String {
    if runs.is_empty() {
        return "-".into();
    }
    let ok = |inside: bool| {
        let of: Vec<_> = runs.iter().filter(|(i, _)| *i == inside).collect();
        let good = of.iter().filter(|(_, r)| r.relative <= SUCCESS).count();
        format!("{good}/{}", of.len())
    };
    format!(
        "{:.0}, {:.1}, {:.1e}, {}, {}",
        median(runs.iter().map(|(_, r)| r.morphs as f64).collect()),
        median(runs.iter().map(|(_, r)| r.ms).collect()),
        median(runs.iter().map(|(_, r)| r.relative).collect()),
        ok(true),
        ok(false)
    )
}

fn main() {
    let targets = env("BENCH_TARGETS", 20);
    let only = std::env::var("BENCH_ONLY").unwrap_or_default();
    println!("targets per space: {targets} (half inside the simplex); each cell: median morphs, median ms, median distance/size, successes inside, successes outside (distance/size <= {SUCCESS:e})");
    println!("| space | gauss_newton | cyclic + refine | Nelder-Mead | L-BFGS (forward differences) | GN / NM morphs, ms | GN / L-BFGS morphs, ms |");
    println!("|---|---|---|---|---|---|---|");
    let mut failures = vec![];
    for (name, space, big) in spaces() {
        if !name.contains(&only) {
            continue;
        }
        let baseline_targets = if big {
            env("BENCH_BASELINE_TARGETS", targets)
        } else {
            targets
        };
        let mut rng = ChaCha8Rng::seed_from_u64(15);
        let (mut gn, mut cy, mut nm, mut lb) = (vec![], vec![], vec![], vec![]);
        // Paired runs, for the ratios: (gn, nm, lbfgs) on the same target.
        let mut pairs = vec![];
        for i in 0..targets {
            let inside = i % 2 == 0;
            let w = weights(&mut rng, space.base_count(), inside);
            let c = space.synthesize(&w).unwrap().values;
            let size = space.distance().distance(&c, &vec![0.0; c.len()]);
            let g = service(&space, &c, Method::GaussNewton, size);
            if g.relative > SUCCESS {
                let a = space
                    .analyze(
                        &c,
                        Method::GaussNewton,
                        &Options::default(),
                        &Control::none(),
                    )
                    .unwrap();
                let phases: Vec<_> = a
                    .phases
                    .iter()
                    .map(|p| {
                        format!(
                            "{} {:.1e} ({} morphs)",
                            p.name,
                            p.distance / size,
                            p.morph_evaluations
                        )
                    })
                    .collect();
                failures.push(format!("{name}, weights {w:.3?}: {}", phases.join(", ")));
            }
            gn.push((inside, g));
            cy.push((inside, service(&space, &c, Method::Cyclic, size)));
            if i < baseline_targets {
                let goal = g.relative.max(SUCCESS) * size;
                let n = nelder_mead(&space, &c, goal, size);
                let l = lbfgs(&space, &c, goal, size);
                nm.push((inside, n));
                lb.push((inside, l));
                pairs.push((g, n, l));
            }
        }
        let ratio = |f: fn(&(Run, Run, Run)) -> (f64, f64)| {
            let (a, b): (Vec<f64>, Vec<f64>) = pairs.iter().map(f).unzip();
            format!("{:.3}, {:.3}", median(a), median(b))
        };
        println!(
            "| {name}{} | {} | {} | {} | {} | {} | {} |",
            if baseline_targets < targets {
                format!(" (baselines on {baseline_targets})")
            } else {
                String::new()
            },
            summary(&gn),
            summary(&cy),
            summary(&nm),
            summary(&lb),
            ratio(|(g, n, _)| (g.morphs as f64 / n.morphs as f64, g.ms / n.ms)),
            ratio(|(g, _, l)| (g.morphs as f64 / l.morphs as f64, g.ms / l.ms)),
        );
    }
    println!();
    println!(
        "gauss_newton above {SUCCESS:e} of the size: {}",
        failures.len()
    );
    for f in failures {
        println!("- {f}");
    }
}
