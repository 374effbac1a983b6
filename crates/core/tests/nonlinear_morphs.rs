//! `arap` and `intrinsic` against invariants: identities, rigidity under
//! rotations (2-D and 3-D), bent bars, reflections, and the property check.

use std::sync::Arc;

use morphspace_core::distance::L2;
use morphspace_core::morph::{self, Arap, Intrinsic, Linear};
use morphspace_core::{Morph, Object, Shape, Space};
use nalgebra::{Rotation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A grid of nx x ny points over [0, sx] x [0, sy], two triangles a cell.
fn grid(nx: usize, ny: usize, sx: f64, sy: f64) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let mut p = vec![];
    for j in 0..ny {
        for i in 0..nx {
            p.push([
                sx * i as f64 / (nx - 1) as f64,
                sy * j as f64 / (ny - 1) as f64,
            ]);
        }
    }
    let mut f = vec![];
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let v = (j * nx + i) as u32;
            let (r, u, ru) = (v + 1, v + nx as u32, v + nx as u32 + 1);
            f.push([v, r, ru]);
            f.push([v, ru, u]);
        }
    }
    (p, f)
}

fn mesh2(points: &[[f64; 2]], faces: &Arc<[[u32; 3]]>) -> Object {
    Object::mesh(2, points.iter().flatten().copied().collect(), faces.clone()).unwrap()
}

fn mesh3(points: &[[f64; 3]], faces: &Arc<[[u32; 3]]>) -> Object {
    Object::mesh(3, points.iter().flatten().copied().collect(), faces.clone()).unwrap()
}

/// Every edge of every face, as (i, j) with i < j, deduplicated.
fn edges(faces: &[[u32; 3]]) -> Vec<(usize, usize)> {
    let mut e: Vec<(usize, usize)> = faces
        .iter()
        .flat_map(|f| {
            (0..3).map(move |k| {
                (
                    f[k].min(f[(k + 1) % 3]) as usize,
                    f[k].max(f[(k + 1) % 3]) as usize,
                )
            })
        })
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

fn edge_len(v: &[f64], dim: usize, (i, j): (usize, usize)) -> f64 {
    (0..dim)
        .map(|c| (v[i * dim + c] - v[j * dim + c]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Largest relative change of edge lengths from `a` to `b`.
fn edge_change(a: &[f64], b: &[f64], dim: usize, e: &[(usize, usize)]) -> f64 {
    e.iter()
        .map(|&ij| (edge_len(b, dim, ij) / edge_len(a, dim, ij) - 1.0).abs())
        .fold(0.0, f64::max)
}

fn signed_area(v: &[f64], f: &[u32; 3]) -> f64 {
    let p = |k: usize| (v[2 * f[k] as usize], v[2 * f[k] as usize + 1]);
    let ((x0, y0), (x1, y1), (x2, y2)) = (p(0), p(1), p(2));
    0.5 * ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))
}

fn centroid(v: &[f64], dim: usize) -> Vec<f64> {
    let n = (v.len() / dim) as f64;
    (0..dim)
        .map(|c| v.iter().skip(c).step_by(dim).sum::<f64>() / n)
        .collect()
}

/// Max distance between `v` and `rot` applied to `a` about the centroids.
fn rigid_residual(a: &[f64], v: &[f64], dim: usize, rot: &dyn Fn(&[f64]) -> Vec<f64>) -> f64 {
    let (ca, cv) = (centroid(a, dim), centroid(v, dim));
    let mut worst = 0.0f64;
    for (pa, pv) in a.chunks(dim).zip(v.chunks(dim)) {
        let rel: Vec<f64> = pa.iter().zip(&ca).map(|(x, c)| x - c).collect();
        let r = rot(&rel);
        for c in 0..dim {
            worst = worst.max((r[c] + cv[c] - pv[c]).abs());
        }
    }
    worst
}

const ANGLES: [f64; 4] = [30.0, 90.0, 150.0, 179.0];
const TIMES: [f64; 4] = [0.25, 0.5, 0.75, 1.5];

#[test]
fn arap_2d_is_rigid_under_rotation_where_linear_shrinks() {
    let (p, f) = grid(6, 4, 3.0, 1.5);
    let faces: Arc<[[u32; 3]]> = f.into();
    let a = mesh2(&p, &faces);
    let e = edges(&faces);
    let arap = Arap::new();
    for deg in ANGLES {
        let th = deg.to_radians();
        let rot = |th: f64| {
            move |q: &[f64]| {
                vec![
                    th.cos() * q[0] - th.sin() * q[1],
                    th.sin() * q[0] + th.cos() * q[1],
                ]
            }
        };
        let b: Vec<f64> = p
            .iter()
            .flat_map(|q| {
                let r = rot(th)(&[q[0] - 1.0, q[1] + 2.0]);
                vec![r[0] + 4.0, r[1] - 1.0]
            })
            .collect();
        for t in TIMES {
            let v = arap.morph(a.shape(), a.values(), &b, t).unwrap();
            assert!(edge_change(a.values(), &v, 2, &e) < 1e-9, "{deg} deg t={t}");
            let res = rigid_residual(a.values(), &v, 2, &rot(t * th));
            assert!(
                res < 1e-9,
                "{deg} deg t={t}: not rotated by t*angle ({res})"
            );
            let lin = Linear.morph(a.shape(), a.values(), &b, t).unwrap();
            if t == 0.5 && deg >= 90.0 {
                assert!(
                    edge_change(a.values(), &lin, 2, &e) > 0.2,
                    "linear should shrink at {deg}"
                );
            }
        }
    }
}

#[test]
fn arap_3d_is_rigid_under_rotation_about_several_axes() {
    // A bumpy open surface: a grid lifted by a height field.
    let (p2, f) = grid(5, 4, 2.0, 1.5);
    let p: Vec<[f64; 3]> = p2
        .iter()
        .map(|q| [q[0], q[1], 0.3 * (q[0] * 2.0).sin() * q[1]])
        .collect();
    let faces: Arc<[[u32; 3]]> = f.into();
    let a = mesh3(&p, &faces);
    let e = edges(&faces);
    let arap = Arap::new();
    for axis in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, -2.0, 0.5),
    ] {
        let axis = Unit::new_normalize(axis);
        for deg in ANGLES {
            let th = deg.to_radians();
            let rot = |th: f64| {
                move |q: &[f64]| {
                    (Rotation3::from_axis_angle(&axis, th) * Vector3::new(q[0], q[1], q[2]))
                        .as_slice()
                        .to_vec()
                }
            };
            let b: Vec<f64> = p
                .iter()
                .flat_map(|q| {
                    let r = rot(th)(q);
                    vec![r[0] + 1.0, r[1], r[2] - 3.0]
                })
                .collect();
            for t in TIMES {
                let v = arap.morph(a.shape(), a.values(), &b, t).unwrap();
                assert!(
                    edge_change(a.values(), &v, 3, &e) < 1e-9,
                    "axis {axis:?} {deg} t={t}"
                );
                let res = rigid_residual(a.values(), &v, 3, &rot(t * th));
                assert!(res < 1e-9, "axis {axis:?} {deg} t={t}: {res}");
            }
            let lin = Linear.morph(a.shape(), a.values(), &b, 0.5).unwrap();
            if deg >= 90.0 {
                assert!(edge_change(a.values(), &lin, 3, &e) > 0.2);
            }
        }
    }
}

#[test]
fn polygons_are_rigid_under_arap_and_intrinsic() {
    // An L-shaped polygon.
    let pts = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 0.5],
        [0.5, 0.5],
        [0.5, 1.5],
        [0.0, 1.5],
    ];
    let a = Object::polygon(&pts).unwrap();
    let n = pts.len();
    let e: Vec<(usize, usize)> = (0..n).map(|i| (i, (i + 1) % n)).collect();
    let arap = morph::prepare(morph::by_name("arap").unwrap(), a.shape(), a.values()).unwrap();
    for deg in ANGLES {
        let th = deg.to_radians();
        let b: Vec<f64> = pts
            .iter()
            .flat_map(|q| {
                vec![
                    th.cos() * q[0] - th.sin() * q[1] + 1.0,
                    th.sin() * q[0] + th.cos() * q[1],
                ]
            })
            .collect();
        for m in [arap.as_ref(), &Intrinsic as &dyn Morph] {
            for t in TIMES {
                let v = m.morph(a.shape(), a.values(), &b, t).unwrap();
                assert!(
                    edge_change(a.values(), &v, 2, &e) < 1e-9,
                    "{} {deg} t={t}",
                    m.name()
                );
                let rot = |q: &[f64]| {
                    vec![
                        (t * th).cos() * q[0] - (t * th).sin() * q[1],
                        (t * th).sin() * q[0] + (t * th).cos() * q[1],
                    ]
                };
                assert!(
                    rigid_residual(a.values(), &v, 2, &rot) < 1e-9,
                    "{} {deg} t={t}",
                    m.name()
                );
            }
        }
    }
}

/// A bar of length 10 and width 0.8 along x, and the same bar bent by `deg`
/// degrees into an arc (its centre line keeps its length).
fn bent_bar(deg: f64) -> (Object, Vec<f64>, Arc<[[u32; 3]]>) {
    let (p, f) = grid(41, 3, 10.0, 0.8);
    let faces: Arc<[[u32; 3]]> = f.into();
    let total = deg.to_radians();
    let r0 = 10.0 / total;
    let bent: Vec<f64> = p
        .iter()
        .flat_map(|q| {
            let phi = q[0] / 10.0 * total;
            let r = r0 - (q[1] - 0.4);
            vec![r * phi.sin(), r0 - r * phi.cos()]
        })
        .collect();
    (mesh2(&p, &faces), bent, faces)
}

#[test]
fn a_bar_bent_by_120_degrees_keeps_its_areas() {
    let (a, b, faces) = bent_bar(120.0);
    let arap = Arap::new();
    let areas0: Vec<f64> = faces.iter().map(|f| signed_area(a.values(), f)).collect();
    let target_change = faces
        .iter()
        .zip(&areas0)
        .map(|(f, a0)| (signed_area(&b, f) / a0 - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(
        target_change > 0.05 && target_change < 0.1,
        "the bent target changes areas by {target_change}"
    );
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        let v = arap.morph(a.shape(), a.values(), &b, t).unwrap();
        for (f, a0) in faces.iter().zip(&areas0) {
            let ratio = signed_area(&v, f) / a0;
            assert!((ratio - 1.0).abs() < 0.1, "t={t}: area ratio {ratio}");
        }
    }
    let lin = Linear.morph(a.shape(), a.values(), &b, 0.5).unwrap();
    let lin_min = faces
        .iter()
        .zip(&areas0)
        .map(|(f, a0)| signed_area(&lin, f) / a0)
        .fold(f64::MAX, f64::min);
    assert!(lin_min < 0.6, "linear keeps {lin_min} of the area");
}

#[test]
fn a_bar_bent_by_300_degrees_neither_flips_nor_tears() {
    let (a, b, faces) = bent_bar(300.0);
    let arap = Arap::new();
    let e = edges(&faces);
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        let v = arap.morph(a.shape(), a.values(), &b, t).unwrap();
        for f in faces.iter() {
            assert!(signed_area(&v, f) > 0.0, "t={t}: a triangle flipped");
        }
        // No tearing: edges stay within the range the two ends span.
        assert!(edge_change(a.values(), &v, 2, &e) < 0.5, "t={t}");
    }
    let lin = Linear.morph(a.shape(), a.values(), &b, 0.5).unwrap();
    assert!(
        faces.iter().any(|f| signed_area(&lin, f) <= 0.0)
            || edge_change(a.values(), &lin, 2, &e) > 0.5
    );
}

fn random_deformation(rng: &mut ChaCha8Rng, v: &[f64], amount: f64) -> Vec<f64> {
    v.iter()
        .map(|x| x + amount * rng.gen_range(-1.0..1.0))
        .collect()
}

#[test]
fn identities_and_unit_weights_hold_for_the_nonlinear_morphs() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (p, f) = grid(5, 5, 2.0, 2.0);
    let faces: Arc<[[u32; 3]]> = f.into();
    let m2 = mesh2(&p, &faces);
    let p3: Vec<[f64; 3]> = p.iter().map(|q| [q[0], q[1], q[0] * q[1] * 0.2]).collect();
    let m3 = mesh3(&p3, &faces);
    let poly =
        Object::polygon(&[[0.0, 0.0], [2.0, 0.0], [2.5, 1.0], [1.0, 2.0], [-0.5, 1.0]]).unwrap();
    for (obj, name) in [
        (&m2, "arap"),
        (&m3, "arap"),
        (&poly, "arap"),
        (&poly, "intrinsic"),
    ] {
        let shape = obj.shape().clone();
        let bases: Vec<Object> = (0..4)
            .map(|i| {
                if i == 0 {
                    obj.clone()
                } else {
                    Object::new(
                        shape.clone(),
                        random_deformation(&mut rng, obj.values(), 0.15),
                    )
                    .unwrap()
                }
            })
            .collect();
        let s = Space::new(bases, morph::by_name(name).unwrap(), Arc::new(L2)).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                let (a, b) = (s.base(i), s.base(j));
                let at0 = s.morph().morph(&shape, a, b, 0.0).unwrap();
                let at1 = s.morph().morph(&shape, a, b, 1.0).unwrap();
                let d0 = at0
                    .iter()
                    .zip(a)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                let d1 = at1
                    .iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                assert!(
                    d0 < 1e-9 && d1 < 1e-9,
                    "{name} {:?}: {d0} {d1}",
                    shape.kind()
                );
            }
            let mut w = vec![0.0; 4];
            w[i] = 1.0;
            assert_eq!(s.synthesize(&w).unwrap().values, s.base(i));
        }
        let inside = s.synthesize(&[0.1, 0.2, 0.3, 0.4]).unwrap();
        assert_eq!(inside.morph_calls, 3);
        let report = s.check_properties(6, 3).unwrap();
        assert!(
            !report.neat,
            "{name} {:?} should not be neat: {report:?}",
            shape.kind()
        );
        assert!(report.identity < 1e-9);
    }
}

#[test]
fn reflections_and_degenerate_targets_stay_finite() {
    let (p, f) = grid(4, 3, 1.0, 1.0);
    let faces: Arc<[[u32; 3]]> = f.into();
    let a = mesh2(&p, &faces);
    let mirrored: Vec<f64> = p.iter().flat_map(|q| vec![-q[0], q[1]]).collect();
    let flat: Vec<f64> = p.iter().flat_map(|q| vec![q[0], 0.0]).collect();
    let arap = Arap::new();
    for b in [&mirrored, &flat] {
        for t in [-0.5, 0.3, 0.5, 1.0, 2.0] {
            let v = arap.morph(a.shape(), a.values(), b, t).unwrap();
            assert!(v.iter().all(|x| x.is_finite()), "t={t}");
        }
        let v1 = arap.morph(a.shape(), a.values(), b, 1.0).unwrap();
        assert!(v1.iter().zip(b.iter()).all(|(x, y)| (x - y).abs() < 1e-9));
    }
    let p3: Vec<[f64; 3]> = p.iter().map(|q| [q[0], q[1], 0.0]).collect();
    let a3 = mesh3(&p3, &faces);
    let mirrored3: Vec<f64> = p
        .iter()
        .flat_map(|q| {
            vec![q[0], q[1], 0.0]
                .into_iter()
                .map(|x| -x)
                .collect::<Vec<_>>()
        })
        .collect();
    let v = arap
        .morph(a3.shape(), a3.values(), &mirrored3, 0.5)
        .unwrap();
    assert!(v.iter().all(|x| x.is_finite()));
}

#[test]
fn the_factor_is_cached_per_source() {
    let (p, f) = grid(8, 8, 1.0, 1.0);
    let faces: Arc<[[u32; 3]]> = f.into();
    let a = mesh2(&p, &faces);
    let arap = Arap::new();
    let f1 = arap.factor(a.shape(), a.values()).unwrap();
    let f2 = arap.factor(a.shape(), a.values()).unwrap();
    assert!(Arc::ptr_eq(&f1, &f2));
    assert_eq!(f1.unknowns(), 63);
    let other: Vec<f64> = a.values().iter().map(|x| x * 1.1).collect();
    let f3 = arap.factor(a.shape(), &other).unwrap();
    assert!(!Arc::ptr_eq(&f1, &f3));
    let shape: &Shape = a.shape();
    assert!(matches!(shape, Shape::Mesh { .. }));
}

/// Even-odd point-in-polygon, the independent check of the triangulation's
/// inside/outside marking.
fn inside_even_odd(points: &[f64], (x, y): (f64, f64)) -> bool {
    let n = points.len() / 2;
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi, xj, yj) = (
            points[2 * i],
            points[2 * i + 1],
            points[2 * j],
            points[2 * j + 1],
        );
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[test]
fn polygon_triangulation_covers_exactly_the_interior() {
    use morphspace_core::morph::triangulate;
    // A star with deep notches (non-convex, with faces of the hull outside
    // the polygon) and a large wavy disc.
    let star: Vec<f64> = (0..40)
        .flat_map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 40.0;
            let r = if k % 2 == 0 { 1.0 } else { 0.3 };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let wavy: Vec<f64> = (0..5000)
        .flat_map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 5000.0;
            let r = 1.0 + 0.2 * (7.0 * a).sin();
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    for points in [star, wavy] {
        let faces = triangulate(&points).unwrap();
        let p = |i: u32| (points[2 * i as usize], points[2 * i as usize + 1]);
        let mut area = 0.0;
        for f in &faces {
            let (a, b, c) = (p(f[0]), p(f[1]), p(f[2]));
            let centroid = ((a.0 + b.0 + c.0) / 3.0, (a.1 + b.1 + c.1) / 3.0);
            assert!(
                inside_even_odd(&points, centroid),
                "a face outside the polygon"
            );
            area += ((b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)).abs() / 2.0;
        }
        // The faces tile the interior: their area is the shoelace area.
        let n = points.len() / 2;
        let shoelace = (0..n)
            .map(|i| {
                let (a, b) = (p(i as u32), p(((i + 1) % n) as u32));
                a.0 * b.1 - b.0 * a.1
            })
            .sum::<f64>()
            .abs()
            / 2.0;
        assert!(
            (area - shoelace).abs() < 1e-12 * shoelace.max(1.0) * n as f64,
            "{area} vs {shoelace}"
        );
        // A triangulation of a simple polygon without added points has n - 2 faces.
        assert_eq!(faces.len(), n - 2);
    }
}
