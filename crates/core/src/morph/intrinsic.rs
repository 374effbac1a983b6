//! Intrinsic polygon interpolation (Sederberg, Gao, Wang, Mu 1993): edge
//! lengths and turning angles are interpolated, the polygon is closed with the
//! smallest weighted change of edge lengths, and placed by interpolating the
//! first vertex and the first edge's direction.

use std::f64::consts::PI;

use super::{polygons_only, Morph, Prepared};
use crate::error::{CoreError, Result};
use crate::object::Shape;

/// The `intrinsic` morph, for polygons.
#[derive(Debug, Clone, Copy, Default)]
pub struct Intrinsic;

/// Edge lengths, the first edge's direction, and the turning angle at each
/// vertex (between the edge that ends there and the one that starts there).
struct Intrinsics {
    len: Vec<f64>,
    dir0: f64,
    turn: Vec<f64>,
}

fn intrinsics(p: &[f64]) -> Intrinsics {
    let n = p.len() / 2;
    let edge = |i: usize| {
        let j = (i + 1) % n;
        (p[2 * j] - p[2 * i], p[2 * j + 1] - p[2 * i + 1])
    };
    let len = (0..n).map(|i| edge(i).0.hypot(edge(i).1)).collect();
    let (x0, y0) = edge(0);
    let turn = (0..n)
        .map(|i| {
            let (ax, ay) = edge((i + n - 1) % n);
            let (bx, by) = edge(i);
            (ax * by - ay * bx).atan2(ax * bx + ay * by)
        })
        .collect();
    Intrinsics {
        len,
        dir0: y0.atan2(x0),
        turn,
    }
}

/// Wraps an angle difference into (-pi, pi].
fn wrap(a: f64) -> f64 {
    let w = a - 2.0 * PI * (a / (2.0 * PI)).round();
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

impl Morph for Intrinsic {
    /// Measured: about 1 us a call and 37 ns a value.
    fn evaluation_seconds(&self, values: usize) -> f64 {
        1e-6 + 3.7e-8 * values as f64
    }

    fn name(&self) -> &'static str {
        "intrinsic"
    }

    /// Polygons as they are; 3-D meshes through [`IntrinsicMesh`].
    fn prepare(&self, shape: &Shape, _reference: &[f64]) -> Result<Prepared> {
        match shape {
            Shape::Mesh { dim: 3, faces, .. } => Ok(Prepared::Specialised(std::sync::Arc::new(
                IntrinsicMesh::for_faces(faces),
            ))),
            Shape::Mesh { .. } => Err(CoreError::invalid(
                "morph",
                "`intrinsic` morphs polygons and 3-D meshes; for 2-D meshes use `arap`",
            )),
            _ => polygons_only("`intrinsic`", shape),
        }
    }

    fn morph_into(
        &self,
        _shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        let n = a.len() / 2;
        let (ia, ib) = (intrinsics(a), intrinsics(b));
        let lerp = |x: f64, y: f64| x + t * (y - x);
        let mut len: Vec<f64> = ia
            .len
            .iter()
            .zip(&ib.len)
            .map(|(&x, &y)| lerp(x, y))
            .collect();
        // Edge directions: the first edge's direction the short way round,
        // then accumulated interpolated turning angles.
        let mut dir = Vec::with_capacity(n);
        let mut phi = ia.dir0 + t * wrap(ib.dir0 - ia.dir0);
        for i in 0..n {
            if i > 0 {
                phi += lerp(ia.turn[i], ib.turn[i]);
            }
            dir.push(phi.sin_cos());
        }
        // Closing: min sum ((L'_i - L_i) / S_i)^2 subject to sum L'_i u_i = 0,
        // with Sederberg's weights S_i = max(|LA_i - LB_i|, 1e-4 * max change).
        let change: Vec<f64> = ia
            .len
            .iter()
            .zip(&ib.len)
            .map(|(x, y)| (x - y).abs())
            .collect();
        let max_change = change.iter().fold(0.0f64, |m, &c| m.max(c));
        let s2: Vec<f64> = change
            .iter()
            .map(|&c| {
                if max_change > 0.0 {
                    c.max(1e-4 * max_change).powi(2)
                } else {
                    1.0
                }
            })
            .collect();
        let (mut ex, mut ey) = (0.0, 0.0);
        let (mut mxx, mut mxy, mut myy) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let (s, c) = dir[i];
            ex += len[i] * c;
            ey += len[i] * s;
            mxx += s2[i] * c * c;
            mxy += s2[i] * c * s;
            myy += s2[i] * s * s;
        }
        let det = mxx * myy - mxy * mxy;
        if det > 1e-300 {
            let lx = (myy * ex - mxy * ey) / det;
            let ly = (mxx * ey - mxy * ex) / det;
            for i in 0..n {
                let (s, c) = dir[i];
                len[i] -= s2[i] * (c * lx + s * ly);
            }
        }
        // Place: the first vertex moves linearly, then walk the edges.
        out[0] = lerp(a[0], b[0]);
        out[1] = lerp(a[1], b[1]);
        for i in 1..n {
            let (s, c) = dir[i - 1];
            out[2 * i] = out[2 * i - 2] + len[i - 1] * c;
            out[2 * i + 1] = out[2 * i - 1] + len[i - 1] * s;
        }
        if out.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::Morph {
                morph: "intrinsic".into(),
                reason: "the interpolated polygon is not finite".into(),
            });
        }
        Ok(())
    }
}

/// `intrinsic` for 3-D triangle meshes: each face's metric (its first
/// fundamental form G = S^2, S the stretch of the face's polar decomposition
/// A = R S against the source) follows the log-Euclidean geodesic
/// G(t) = G^t, its rotation the short way as in `arap`, and the vertices are
/// glued by `arap`'s Poisson solve with the cached factor.
///
/// Why not the edge lengths and dihedral angles the issue names: built and
/// measured (a discrete-shells energy, relative edge strain plus weighted
/// dihedral differences, minimised by Levenberg-Marquardt over the vertices
/// from arap's in-between, the symbolic factor of J^T J cached), it inflated
/// the twisted sphere by 15.8% at t = 0.5 (arap: 10.6%). Under a twist the
/// edge lengths grow with the square of the shear, so their linear
/// interpolation asks for longer edges than the half twist has: the
/// reference had a higher energy than arap's in-between for every weighting
/// tried (bending 0.01 to 1e5 times stretching). The geodesic metric keeps
/// each face's volume factor det S(t) = (det S)^t, and it is one
/// eigen-decomposition per face and pair (cached) on top of `arap`.
///
/// The faces' volume factors are exact, but the Poisson gluing, a least-
/// squares compromise between the faces, still loses about 1% of a twisted
/// sphere's volume halfway. So a closed, consistently oriented surface is
/// then moved onto the interpolated volume V(t) = |V_A|^(1 - t) |V_B|^t
/// (geometric, as each face's det S(t)) by the smallest displacement that
/// reaches it: x += lambda grad V(x), Newton on lambda, a few steps to
/// rounding. That is a uniform pressure, not a rescaling, so a twisted bar
/// keeps its length and thickens instead. Open surfaces, or pairs whose
/// volumes differ in sign, are left as glued.
#[derive(Debug)]
pub struct IntrinsicMesh {
    arap: super::Arap,
    /// Whether the faces close an oriented surface (each edge in exactly
    /// two faces, once each way), found once per space.
    closed: bool,
}

impl Default for IntrinsicMesh {
    fn default() -> Self {
        IntrinsicMesh {
            arap: super::Arap::with_stretch(super::Stretch::Geodesic),
            closed: false,
        }
    }
}

impl IntrinsicMesh {
    /// The morph for meshes of these faces; the volume is kept where they
    /// close a surface.
    pub fn for_faces(faces: &[[u32; 3]]) -> IntrinsicMesh {
        IntrinsicMesh {
            closed: closes_oriented_surface(faces),
            ..IntrinsicMesh::default()
        }
    }
}

fn closes_oriented_surface(faces: &[[u32; 3]]) -> bool {
    let mut edges: std::collections::HashMap<(u32, u32), (u32, i32)> =
        std::collections::HashMap::with_capacity(3 * faces.len() / 2);
    for f in faces {
        for c in 0..3 {
            let (a, b) = (f[c], f[(c + 1) % 3]);
            let e = edges.entry((a.min(b), a.max(b))).or_default();
            e.0 += 1;
            e.1 += if a < b { 1 } else { -1 };
        }
    }
    !faces.is_empty() && edges.values().all(|&(n, way)| n == 2 && way == 0)
}

/// The signed volume a closed surface encloses, and its gradient by the
/// vertices into `grad` (zeroed first) when given.
fn volume(x: &[f64], faces: &[[u32; 3]], mut grad: Option<&mut [f64]>) -> f64 {
    if let Some(g) = grad.as_deref_mut() {
        g.fill(0.0);
    }
    let at = |v: u32| {
        let i = 3 * v as usize;
        [x[i], x[i + 1], x[i + 2]]
    };
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let mut six = 0.0;
    for f in faces {
        let [a, b, c] = f.map(at);
        let bc = cross(b, c);
        six += a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
        if let Some(g) = grad.as_deref_mut() {
            for (v, d) in [(f[0], bc), (f[1], cross(c, a)), (f[2], cross(a, b))] {
                let i = 3 * v as usize;
                for k in 0..3 {
                    g[i + k] += d[k] / 6.0;
                }
            }
        }
    }
    six / 6.0
}

/// Moves `x` onto the volume interpolated between `a`'s and `b`'s (see
/// [`IntrinsicMesh`]).
fn keep_volume(faces: &[[u32; 3]], a: &[f64], b: &[f64], t: f64, x: &mut [f64]) {
    let (va, vb) = (volume(a, faces, None), volume(b, faces, None));
    if va.is_nan() || vb.is_nan() || va * vb <= 0.0 {
        return;
    }
    let target = va.signum() * ((1.0 - t) * va.abs().ln() + t * vb.abs().ln()).exp();
    let mut grad = vec![0.0; x.len()];
    // Newton on the one multiplier: the volume is a cubic in lambda, and
    // the glued volume is within a few percent, so three steps reach
    // rounding; the bound is against a surface that does not converge.
    for _ in 0..8 {
        let v = volume(x, faces, Some(&mut grad));
        let gap = target - v;
        let gg: f64 = grad.iter().map(|g| g * g).sum();
        if gap.abs() <= 1e-14 * target.abs() || gg.is_nan() || gg <= 0.0 {
            return;
        }
        let lambda = gap / gg;
        for (x, g) in x.iter_mut().zip(&grad) {
            *x += lambda * g;
        }
    }
}

impl Morph for IntrinsicMesh {
    fn name(&self) -> &'static str {
        "intrinsic"
    }

    /// `arap`'s, plus the per-face powers of the stretch (see the README).
    fn evaluation_seconds(&self, values: usize) -> f64 {
        1.5e-5 + 1.0e-7 * values as f64
    }

    fn morph_into(
        &self,
        shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        // The ends exactly: A and B themselves.
        if t == 0.0 {
            out.copy_from_slice(a);
            return Ok(());
        }
        if t == 1.0 {
            out.copy_from_slice(b);
            return Ok(());
        }
        self.arap.morph_into(shape, a, b, t, out)?;
        if let (true, Shape::Mesh { faces, .. }) = (self.closed, shape) {
            keep_volume(faces, a, b, t, out);
        }
        Ok(())
    }
}

#[cfg(test)]
mod mesh_tests {
    use super::*;
    use crate::morph::Arap;
    use std::sync::Arc;

    type V3 = [f64; 3];
    fn at(x: &[f64], v: usize) -> V3 {
        [x[3 * v], x[3 * v + 1], x[3 * v + 2]]
    }
    fn sub(a: V3, b: V3) -> V3 {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn dot(a: V3, b: V3) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    fn cross(a: V3, b: V3) -> V3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    fn norm(a: V3) -> f64 {
        dot(a, a).sqrt()
    }

    /// The icosphere of `levels` subdivisions, radius 1, outward faces.
    fn icosphere(levels: usize) -> (Vec<f64>, Vec<[u32; 3]>) {
        let p = (1.0 + 5f64.sqrt()) / 2.0;
        let mut v: Vec<V3> = vec![
            [-1.0, p, 0.0],
            [1.0, p, 0.0],
            [-1.0, -p, 0.0],
            [1.0, -p, 0.0],
            [0.0, -1.0, p],
            [0.0, 1.0, p],
            [0.0, -1.0, -p],
            [0.0, 1.0, -p],
            [p, 0.0, -1.0],
            [p, 0.0, 1.0],
            [-p, 0.0, -1.0],
            [-p, 0.0, 1.0],
        ];
        let mut f: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..levels {
            let mut mid = std::collections::HashMap::new();
            let mut next = Vec::with_capacity(4 * f.len());
            for t in &f {
                let mut m = [0u32; 3];
                for c in 0..3 {
                    let (a, b) = (t[c].min(t[(c + 1) % 3]), t[c].max(t[(c + 1) % 3]));
                    m[c] = *mid.entry((a, b)).or_insert_with(|| {
                        let (x, y) = (v[a as usize], v[b as usize]);
                        v.push([0, 1, 2].map(|k| 0.5 * (x[k] + y[k])));
                        (v.len() - 1) as u32
                    });
                }
                next.extend([
                    [t[0], m[0], m[2]],
                    [t[1], m[1], m[0]],
                    [t[2], m[2], m[1]],
                    m,
                ]);
            }
            f = next;
        }
        let flat = v.iter().flat_map(|p| p.map(|x| x / norm(*p))).collect();
        (flat, f)
    }

    /// Each slice z turned by k z about the z axis.
    fn twisted(x: &[f64], k: f64) -> Vec<f64> {
        x.chunks(3)
            .flat_map(|p| {
                let a = k * p[2];
                [
                    p[0] * a.cos() - p[1] * a.sin(),
                    p[0] * a.sin() + p[1] * a.cos(),
                    p[2],
                ]
            })
            .collect()
    }

    fn volume(x: &[f64], faces: &[[u32; 3]]) -> f64 {
        faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|u| at(x, u as usize));
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    fn mean_radius(x: &[f64]) -> f64 {
        let n = x.len() / 3;
        let c = [0, 1, 2].map(|k| x.chunks(3).map(|p| p[k]).sum::<f64>() / n as f64);
        x.chunks(3)
            .map(|p| norm(sub([p[0], p[1], p[2]], c)))
            .sum::<f64>()
            / n as f64
    }

    /// The mean relative difference of the edge lengths from `reference`'s.
    fn length_distortion(x: &[f64], reference: &[f64], faces: &[[u32; 3]]) -> f64 {
        let edges: Vec<(usize, usize)> = faces
            .iter()
            .flat_map(|f| (0..3).map(move |c| (f[c] as usize, f[(c + 1) % 3] as usize)))
            .filter(|(i, j)| i < j)
            .collect();
        edges
            .iter()
            .map(|&(i, j)| {
                let r = norm(sub(at(reference, i), at(reference, j)));
                ((norm(sub(at(x, i), at(x, j))) - r) / r).abs()
            })
            .sum::<f64>()
            / edges.len() as f64
    }

    fn mesh(x: &[f64], faces: Vec<[u32; 3]>) -> Shape {
        Shape::Mesh {
            dim: 3,
            vertices: x.len() / 3,
            faces: Arc::from(faces),
        }
    }

    #[test]
    fn a_twisted_sphere_keeps_its_volume_and_radius_halfway() {
        // The case: an icosphere of 4 subdivisions (2562 vertices)
        // and a copy twisted by (pi/2) z; the reference is the half twist.
        let (a, faces) = icosphere(4);
        assert_eq!(a.len() / 3, 2562);
        let k = PI / 2.0;
        let (b, reference) = (twisted(&a, k), twisted(&a, k / 2.0));
        let shape = mesh(&a, faces.clone());
        let m = crate::morph::prepare(Arc::new(Intrinsic), &shape, &a).unwrap();
        let mid = m.morph(&shape, &a, &b, 0.5).unwrap();
        let arap = Arap::new().morph(&shape, &a, &b, 0.5).unwrap();
        let v_ref = volume(&reference, &faces);
        let (v, va) = (
            volume(&mid, &faces) / v_ref - 1.0,
            volume(&arap, &faces) / v_ref - 1.0,
        );
        let (r, ra) = (mean_radius(&mid), mean_radius(&arap));
        let (d, da) = (
            length_distortion(&mid, &reference, &faces),
            length_distortion(&arap, &reference, &faces),
        );
        // The geodesic metric glued, before the volume is kept: most of the
        // way already, so keeping it is a small correction.
        let glued = IntrinsicMesh::default().morph(&shape, &a, &b, 0.5).unwrap();
        let vg = volume(&glued, &faces) / v_ref - 1.0;
        eprintln!("volume {v:+.4} (glued {vg:+.4}, arap {va:+.4}); radius {r:.4} (arap {ra:.4}); edge-length distortion {d:.4} (arap {da:.4})");
        assert!(v.abs() < 0.01, "volume off by {v}");
        assert!(vg.abs() < 0.011, "glued volume off by {vg}");
        assert!((0.99..=1.01).contains(&r), "radius {r}");
        assert!(d <= da, "edge-length distortion {d} against arap's {da}");
        // The test can fail: arap inflates by more than 10%.
        assert!(va > 0.1 && ra > 1.03, "arap {va} {ra}");
    }

    #[test]
    fn the_volume_is_interpolated_geometrically_on_closed_surfaces_only() {
        let (a, faces) = icosphere(3);
        // Twisted and grown by 10%: the volumes differ by 1.1^3.
        let b: Vec<f64> = twisted(&a, 1.2).iter().map(|x| 1.1 * x).collect();
        let shape = mesh(&a, faces.clone());
        let m = crate::morph::prepare(Arc::new(Intrinsic), &shape, &a).unwrap();
        let (va, vb) = (volume(&a, &faces), volume(&b, &faces));
        for t in [0.3, 0.5, 1.4, -0.5] {
            let x = m.morph(&shape, &a, &b, t).unwrap();
            let want = va.powf(1.0 - t) * vb.powf(t);
            let got = volume(&x, &faces);
            assert!(
                (got / want - 1.0).abs() < 1e-12,
                "t = {t}: {got} against {want}"
            );
        }
        // A sphere with a hole, and one with a face turned over, are left
        // as glued, bit for bit.
        let glued = IntrinsicMesh::default();
        let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut flipped = faces.clone();
        flipped[7].swap(0, 1);
        for f in [faces[1..].to_vec(), flipped] {
            assert!(!closes_oriented_surface(&f));
            let shape = mesh(&a, f);
            let m = crate::morph::prepare(Arc::new(Intrinsic), &shape, &a).unwrap();
            assert_eq!(
                bits(m.morph(&shape, &a, &b, 0.5).unwrap()),
                bits(glued.morph(&shape, &a, &b, 0.5).unwrap())
            );
        }
        assert!(closes_oriented_surface(&faces));
    }

    #[test]
    fn the_ends_are_the_bases_and_rigid_motions_stay_rigid() {
        let (a, faces) = icosphere(2);
        let shape = mesh(&a, faces);
        let m = crate::morph::prepare(Arc::new(Intrinsic), &shape, &a).unwrap();
        assert_eq!(m.name(), "intrinsic");
        // A turned 1.1 rad about a skew axis, and moved.
        let (ax, ang) = ([0.36, 0.48, 0.8], 1.1f64);
        let rot = |p: V3| {
            let (c, s) = (ang.cos(), ang.sin());
            let (d, x) = (dot(ax, p), cross(ax, p));
            [0, 1, 2].map(|k| p[k] * c + x[k] * s + ax[k] * d * (1.0 - c) + [0.3, -1.0, 2.0][k])
        };
        let b: Vec<f64> = a.chunks(3).flat_map(|p| rot([p[0], p[1], p[2]])).collect();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&m.morph(&shape, &a, &b, 0.0).unwrap()), bits(&a));
        assert_eq!(bits(&m.morph(&shape, &a, &b, 1.0).unwrap()), bits(&b));
        let n = a.len() / 3;
        for t in [0.3, 0.5, 1.7, -0.4] {
            let x = m.morph(&shape, &a, &b, t).unwrap();
            let mut worst = 0.0f64;
            for i in (0..n).step_by(7) {
                for j in (0..n).step_by(11) {
                    let (d, d0) = (
                        norm(sub(at(&x, i), at(&x, j))),
                        norm(sub(at(&a, i), at(&a, j))),
                    );
                    worst = worst.max((d - d0).abs());
                }
            }
            assert!(worst < 1e-9, "t = {t}: distances change by {worst}");
        }
        // 2-D meshes are refused, naming the morph.
        let flat = Shape::Mesh {
            dim: 2,
            vertices: 3,
            faces: Arc::from(vec![[0, 1, 2]]),
        };
        let e = Intrinsic
            .prepare(&flat, &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0])
            .unwrap_err();
        assert!(
            matches!(&e, CoreError::Invalid { field, .. } if field == "morph"),
            "{e}"
        );
    }
}
