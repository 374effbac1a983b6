//! The spaces and targets the analysis tests share.

use std::sync::Arc;

use morphspace_core::distance::L2;
use morphspace_core::morph;
use morphspace_core::{Object, Shape, Space};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

pub fn simplex_weights(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    let raw: Vec<f64> = (0..n).map(|_| rng.gen_range(0.1..1.0)).collect();
    let s: f64 = raw.iter().sum();
    raw.iter().map(|x| x / s).collect()
}

pub fn grid(nx: usize, ny: usize) -> (Vec<f64>, Arc<[[u32; 3]]>) {
    let mut p = vec![];
    for j in 0..ny {
        for i in 0..nx {
            p.extend_from_slice(&[i as f64 / (nx - 1) as f64 * 2.0, j as f64 / (ny - 1) as f64]);
        }
    }
    let mut f = vec![];
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let v = (j * nx + i) as u32;
            f.push([v, v + 1, v + nx as u32 + 1]);
            f.push([v, v + nx as u32 + 1, v + nx as u32]);
        }
    }
    (p, f.into())
}

/// Moderate deformations of a base shape: a bend, a shear and a twist.
pub fn deform(p: &[f64], dim: usize, kind: usize, amount: f64) -> Vec<f64> {
    p.chunks(dim)
        .flat_map(|q| {
            let (x, y) = (q[0], q[1]);
            let (nx, ny) = match kind {
                0 => {
                    let a = amount * x;
                    (x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos())
                }
                1 => (x + amount * y, y),
                2 => (x, y * (1.0 + amount * x)),
                _ => (x * (1.0 + amount), y - amount * x * x),
            };
            let mut out = vec![nx, ny];
            if dim == 3 {
                out.push(q[2] + amount * 0.5 * x * y);
            }
            out
        })
        .collect()
}

/// Spaces of arap 2-D and 3-D meshes and of intrinsic polygons, 3 to 6 bases,
/// targets synthesised at random weights in the simplex.
pub fn nonlinear_spaces() -> Vec<(String, Space)> {
    let mut out = vec![];
    let (p2, faces) = grid(6, 4);
    let p3: Vec<f64> = p2
        .chunks(2)
        .flat_map(|q| [q[0], q[1], 0.2 * q[0] * q[1]])
        .collect();
    let poly: Vec<f64> = vec![0.0, 0.0, 2.0, 0.0, 2.2, 0.8, 1.0, 1.4, 0.3, 1.0];
    for n in [3, 4, 6] {
        // B0 and n - 1 deformations of it, each a little stronger.
        let family = |base: &[f64], dim: usize| -> Vec<Vec<f64>> {
            (0..n)
                .map(|k| {
                    if k == 0 {
                        base.to_vec()
                    } else {
                        deform(base, dim, k - 1, 0.15 + 0.1 * k as f64)
                    }
                })
                .collect()
        };
        let m2: Vec<Object> = family(&p2, 2)
            .into_iter()
            .map(|v| Object::mesh(2, v, faces.clone()).unwrap())
            .collect();
        out.push((
            format!("arap 2-D n={n}"),
            Space::new(m2, morph::by_name("arap").unwrap(), Arc::new(L2)).unwrap(),
        ));
        let m3: Vec<Object> = family(&p3, 3)
            .into_iter()
            .map(|v| Object::mesh(3, v, faces.clone()).unwrap())
            .collect();
        out.push((
            format!("arap 3-D n={n}"),
            Space::new(m3, morph::by_name("arap").unwrap(), Arc::new(L2)).unwrap(),
        ));
        let pg: Vec<Object> = family(&poly, 2)
            .into_iter()
            .map(|v| Object::new(Shape::Polygon { points: 5 }, v).unwrap())
            .collect();
        out.push((
            format!("intrinsic n={n}"),
            Space::new(pg, Arc::new(morph::Intrinsic), Arc::new(L2)).unwrap(),
        ));
    }
    out
}
