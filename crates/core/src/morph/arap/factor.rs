//! The factor of a source mesh: face frames, the adjacency walk, the
//! cotangent Laplacian's sparse Cholesky factor, and the morph at any t.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::{Mat, MatMut};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::components::{pin_components, Pinned};
use super::frames::{face_frames, sumner_normal, Frames};
use super::mesh_parts;
use super::polar::polar3;
use super::stiffness::laplacian_factor;
use super::walk::{bfs_order, NONE};
use crate::error::Result;
use crate::object::Shape;

/// Everything about a source shape that does not depend on the target or t.
/// Per-face data is kept as flat arrays (structure of arrays): a cached morph
/// streams them once, so their size is what it pays for in memory traffic.
pub struct ArapFactor {
    dim: usize,
    pub(super) source: Vec<f64>,
    pub(super) faces_all: Arc<[[u32; 3]]>,
    /// The non-degenerate faces.
    faces: Vec<[u32; 3]>,
    /// Area weights.
    w: Vec<f64>,
    /// w G D^T per face, 2 x dim row-major: the right-hand side of a face is
    /// C^T (P a_c) for each row a_c of A(t).
    p: Vec<f64>,
    /// Per face, dim x dim row-major: D^-1 in 2-D, the inverse of Sumner's
    /// frame [e1 e2 n] in 3-D.
    inv: Vec<f64>,
    /// Faces in breadth-first order with their parent (2-D angle unwrapping).
    order: Vec<(u32, u32)>,
    /// Vertex to unknown index, `NONE` for pinned and isolated vertices.
    unknown: Vec<u32>,
    components: Vec<Vec<usize>>,
    isolated: Vec<usize>,
    llt: Llt<usize, f64>,
    n_unknown: usize,
    /// The per-face decomposition for the last target: a line search or a
    /// synthesis chain morphs one pair at many t, and only t changes.
    last: Mutex<Option<Arc<Decomposition>>>,
}

/// How each face's stretch S goes from I at t = 0 to S at t = 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stretch {
    /// (1 - t) I + t S, as Alexa et al. 2000: `arap`.
    #[default]
    Linear,
    /// S^t = exp(t log S): the geodesic of the face's metric S^2 (its first
    /// fundamental form) in the log-Euclidean sense, so that each face's
    /// volume factor det S(t) = (det S)^t changes geometrically: the 3-D
    /// `intrinsic`. The linear blend's det((I + S) / 2) >= sqrt(det S) is
    /// what inflates a twisted shape.
    Geodesic,
}

/// Per-face polar decompositions A = R S of one (source, target) pair.
struct Decomposition {
    target: Vec<f64>,
    /// 3-D, for [`Stretch::Geodesic`]: per face the logarithms of S's
    /// eigenvalues and its eigenvectors (row-major), made on first use.
    log: std::sync::OnceLock<Vec<[f64; 12]>>,
    /// 2-D: [theta, unused...] (unwrapped, shifted); 3-D: [axis x, y, z, angle]
    /// of R, angle in [0, pi] (the short way from I).
    rot: Vec<[f64; 4]>,
    /// S: 2-D [s11, s12, s22]; 3-D [s11, s12, s13, s22, s23, s33].
    sym: Vec<[f64; 6]>,
}

impl std::fmt::Debug for ArapFactor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArapFactor")
            .field("dim", &self.dim)
            .field("faces", &self.faces.len())
            .field("unknowns", &self.n_unknown)
            .finish()
    }
}

impl ArapFactor {
    /// Builds the factor of a source mesh: face frames, adjacency order,
    /// components, and the Cholesky factor of the reduced Laplacian.
    pub fn new(shape: &Shape, source: &[f64]) -> Result<ArapFactor> {
        let (dim, nv, faces_all) = mesh_parts(shape)?;
        let Frames {
            faces,
            w: ws,
            p: ps,
            inv: invs,
            g: gs,
        } = face_frames(dim, source, faces_all)?;
        let Pinned {
            unknown,
            components,
            isolated,
            n_unknown,
        } = pin_components(nv, &faces);
        let llt = laplacian_factor(&faces, &gs, &ws, &unknown, n_unknown)?;
        let order = bfs_order(&faces);
        Ok(ArapFactor {
            dim,
            source: source.to_vec(),
            faces_all: faces_all.clone(),
            faces,
            w: ws,
            p: ps,
            inv: invs,
            order,
            unknown,
            components,
            isolated,
            llt,
            n_unknown,
            last: Mutex::new(None),
        })
    }

    /// Unknowns of the reduced system (vertices less one per component).
    pub fn unknowns(&self) -> usize {
        self.n_unknown
    }

    /// The two triangular solves with the cached factor, on `dim` right-hand
    /// sides stored column by column in `rhs` (for benchmarks).
    pub fn solve_in_place(&self, rhs: &mut Mat<f64>) {
        if self.n_unknown > 0 {
            self.llt.solve_in_place(rhs.as_mut());
        }
    }

    /// m(source, target, t) into `out`, the stretch interpolated by `stretch`.
    pub(super) fn morph_with(
        &self,
        target: &[f64],
        t: f64,
        stretch: Stretch,
        out: &mut [f64],
    ) -> Result<()> {
        let dim = self.dim;
        let n = self.n_unknown;
        let dec = self.decomposition(target);
        let mut rhs = if dim == 2 {
            self.rhs_2d(&dec, t)
        } else {
            self.rhs_3d(&dec, t, stretch)
        };
        if n > 0 {
            self.llt
                .solve_in_place(MatMut::from_column_major_slice_mut(&mut rhs, n, dim));
        }
        out.fill(0.0);
        for (v, &u) in self.unknown.iter().enumerate() {
            if u != NONE {
                for c in 0..dim {
                    out[v * dim + c] = rhs[c * n + u as usize];
                }
            }
        }
        // Each component's centroid moves linearly; isolated vertices too.
        let src = &self.source;
        for comp in &self.components {
            let len = comp.len() as f64;
            for c in 0..dim {
                let mut shift = 0.0;
                for &v in comp {
                    let i = v * dim + c;
                    shift += src[i] + t * (target[i] - src[i]) - out[i];
                }
                let shift = shift / len;
                for &v in comp {
                    out[v * dim + c] += shift;
                }
            }
        }
        for &v in &self.isolated {
            for c in 0..dim {
                let i = v * dim + c;
                out[i] = src[i] + t * (target[i] - src[i]);
            }
        }
        Ok(())
    }

    /// Adds face `f`'s share C^T (P a_c) for the rows a_c of A(t) to the
    /// right-hand side (column-major, one column per coordinate).
    #[inline]
    fn scatter<const D: usize>(&self, f: usize, at: &[[f64; D]; D], rhs: &mut [f64]) {
        let n = self.n_unknown;
        let p = &self.p[f * 2 * D..f * 2 * D + 2 * D];
        let v = self.faces[f];
        for (c, row) in at.iter().enumerate() {
            let mut h0 = 0.0;
            let mut h1 = 0.0;
            for k in 0..D {
                h0 += p[k] * row[k];
                h1 += p[D + k] * row[k];
            }
            for (vi, val) in v.iter().zip([-h0 - h1, h0, h1]) {
                let u = self.unknown[*vi as usize];
                if u != NONE {
                    rhs[c * n + u as usize] += val;
                }
            }
        }
    }

    /// The decomposition for `target`, from the cache when the target is the
    /// last one seen.
    fn decomposition(&self, target: &[f64]) -> Arc<Decomposition> {
        if let Some(d) = self.last.lock().expect("decomposition lock").as_ref() {
            if d.target == target {
                return d.clone();
            }
        }
        let d = Arc::new(if self.dim == 2 {
            self.decompose_2d(target)
        } else {
            self.decompose_3d(target)
        });
        *self.last.lock().expect("decomposition lock") = Some(d.clone());
        d
    }

    /// 2-D: A = R(theta) S per face, theta unwrapped along the face adjacency.
    fn decompose_2d(&self, target: &[f64]) -> Decomposition {
        let nf = self.faces.len();
        let mut theta = vec![0.0; nf];
        let mut sym = vec![[0.0f64; 3]; nf];
        let threads = threads_for(nf);
        // One chunk runs here: a thread would cost more than its faces.
        if threads == 1 {
            self.rotations_2d(target, 0, &mut theta, &mut sym);
        } else {
            let chunk = nf.div_ceil(threads).max(1);
            std::thread::scope(|scope| {
                for (k, (th, sy)) in theta
                    .chunks_mut(chunk)
                    .zip(sym.chunks_mut(chunk))
                    .enumerate()
                {
                    scope.spawn(move || self.rotations_2d(target, k * chunk, th, sy));
                }
            });
        }
        // Unwrap: each face within pi of its parent's angle.
        for &(f, parent) in &self.order {
            if parent != NONE {
                let (f, p) = (f as usize, parent as usize);
                theta[f] += 2.0 * PI * ((theta[p] - theta[f]) / (2.0 * PI)).round();
            }
        }
        // A global rotation takes the short way: the area-weighted mean angle
        // is brought into [-pi, pi] by whole turns.
        let wsum: f64 = self.w.iter().sum();
        let mean = self.w.iter().zip(&theta).map(|(w, th)| w * th).sum::<f64>()
            / wsum.max(f64::MIN_POSITIVE);
        let shift = 2.0 * PI * (mean / (2.0 * PI)).round();
        Decomposition {
            target: target.to_vec(),
            log: std::sync::OnceLock::new(),
            rot: theta.iter().map(|th| [th - shift, 0.0, 0.0, 0.0]).collect(),
            sym: sym
                .iter()
                .map(|s| [s[0], s[1], s[2], 0.0, 0.0, 0.0])
                .collect(),
        }
    }

    /// 2-D: A(t) = R(t theta) ((1 - t) I + t S).
    fn rhs_2d(&self, dec: &Decomposition, t: f64) -> Vec<f64> {
        self.parallel_rhs(2, |range, rhs| {
            for i in range {
                let (s, c) = (t * dec.rot[i][0]).sin_cos();
                let [s11, s12, s22, ..] = dec.sym[i];
                let (m11, m12, m22) = (1.0 - t + t * s11, t * s12, 1.0 - t + t * s22);
                let at = [
                    [c * m11 - s * m12, c * m12 - s * m22],
                    [s * m11 + c * m12, s * m12 + c * m22],
                ];
                self.scatter::<2>(i, &at, rhs);
            }
        })
    }

    /// Per face from `first` on: the polar angle of A and its symmetric part.
    fn rotations_2d(&self, target: &[f64], first: usize, theta: &mut [f64], sym: &mut [[f64; 3]]) {
        for (k, (th_out, sym_out)) in theta.iter_mut().zip(sym.iter_mut()).enumerate() {
            let i = first + k;
            let f = &self.faces[i];
            let q = |k: usize| (target[2 * f[k] as usize], target[2 * f[k] as usize + 1]);
            let ((x0, y0), (x1, y1), (x2, y2)) = (q(0), q(1), q(2));
            let (e11, e12, e21, e22) = (x1 - x0, x2 - x0, y1 - y0, y2 - y0);
            let d = &self.inv[4 * i..4 * i + 4];
            let a11 = e11 * d[0] + e12 * d[2];
            let a12 = e11 * d[1] + e12 * d[3];
            let a21 = e21 * d[0] + e22 * d[2];
            let a22 = e21 * d[1] + e22 * d[3];
            // The rotation maximising tr(R^T A): R^T A is then symmetric for
            // every A, including reflections (det A < 0), where S is
            // indefinite rather than R improper. atan2(0, 0) = 0 keeps it finite.
            let (ys, xs) = (a21 - a12, a11 + a22);
            let h = (ys * ys + xs * xs).sqrt();
            let (s, c) = if h > 0.0 {
                (ys / h, xs / h)
            } else {
                (0.0, 1.0)
            };
            *th_out = ys.atan2(xs);
            let s11 = c * a11 + s * a21;
            let s12 = 0.5 * ((c * a12 + s * a22) + (-s * a11 + c * a21));
            let s22 = -s * a12 + c * a22;
            *sym_out = [s11, s12, s22];
        }
    }

    /// Runs `f` over ranges of faces on up to `threads_for` threads, each
    /// into its own right-hand side, and sums them.
    fn parallel_rhs(
        &self,
        dim: usize,
        f: impl Fn(std::ops::Range<usize>, &mut [f64]) + Sync,
    ) -> Vec<f64> {
        let nf = self.faces.len();
        let len = self.n_unknown.max(1) * dim;
        let threads = threads_for(nf);
        if threads == 1 {
            let mut rhs = vec![0.0; len];
            f(0..nf, &mut rhs);
            return rhs;
        }
        let chunk = nf.div_ceil(threads);
        let parts: Vec<Vec<f64>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|k| {
                    let f = &f;
                    scope.spawn(move || {
                        let mut rhs = vec![0.0; len];
                        f(k * chunk..((k + 1) * chunk).min(nf), &mut rhs);
                        rhs
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("rhs thread"))
                .collect()
        });
        let mut parts = parts.into_iter();
        let mut rhs = parts.next().unwrap_or_else(|| vec![0.0; len]);
        for p in parts {
            for (a, b) in rhs.iter_mut().zip(&p) {
                *a += b;
            }
        }
        rhs
    }

    /// 3-D: Q = [e1' e2' n'] [e1 e2 n]^-1 (Sumner's fourth vertex), Q = R S,
    /// R kept as axis and angle (the short way from I).
    fn decompose_3d(&self, target: &[f64]) -> Decomposition {
        let nf = self.faces.len();
        let mut rot = vec![[0.0f64; 4]; nf];
        let mut sym = vec![[0.0f64; 6]; nf];
        let threads = threads_for(nf);
        let chunk = nf.div_ceil(threads).max(1);
        let work = |k: usize, ro: &mut [[f64; 4]], sy: &mut [[f64; 6]]| {
            for (j, (ro, sy)) in ro.iter_mut().zip(sy.iter_mut()).enumerate() {
                let i = k * chunk + j;
                let f = &self.faces[i];
                let q = |k: usize| {
                    let o = 3 * f[k] as usize;
                    Vector3::new(target[o], target[o + 1], target[o + 2])
                };
                let (a, b) = (q(1) - q(0), q(2) - q(0));
                let frame = Matrix3::from_columns(&[a, b, sumner_normal(&a, &b)]);
                let inv = Matrix3::from_row_slice(&self.inv[9 * i..9 * i + 9]);
                let (r, s) = polar3(&(frame * inv));
                let quat =
                    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
                // w >= 0: the same rotation, reached the short way from I.
                let (w, v) = if quat.w < 0.0 {
                    (-quat.w, -quat.imag())
                } else {
                    (quat.w, quat.imag())
                };
                let vn = v.norm();
                let angle = 2.0 * vn.atan2(w);
                let axis = if vn > 0.0 { v / vn } else { Vector3::x() };
                *ro = [axis.x, axis.y, axis.z, angle];
                *sy = [
                    s[(0, 0)],
                    s[(0, 1)],
                    s[(0, 2)],
                    s[(1, 1)],
                    s[(1, 2)],
                    s[(2, 2)],
                ];
            }
        };
        // One chunk runs here: a thread would cost more than its faces.
        if threads == 1 {
            work(0, &mut rot, &mut sym);
        } else {
            std::thread::scope(|scope| {
                for (k, (ro, sy)) in rot.chunks_mut(chunk).zip(sym.chunks_mut(chunk)).enumerate() {
                    let work = &work;
                    scope.spawn(move || work(k, ro, sy));
                }
            });
        }
        Decomposition {
            target: target.to_vec(),
            log: std::sync::OnceLock::new(),
            rot,
            sym,
        }
    }

    /// 3-D: A(t) = slerp(I, R, t) ((1 - t) I + t S), the slerp by Rodrigues'
    /// formula about R's axis.
    fn rhs_3d(&self, dec: &Decomposition, t: f64, stretch: Stretch) -> Vec<f64> {
        let logs = (stretch == Stretch::Geodesic).then(|| {
            dec.log.get_or_init(|| {
                dec.sym
                    .iter()
                    .map(|&[s11, s12, s13, s22, s23, s33]| {
                        let e = nalgebra::SymmetricEigen::new(Matrix3::new(
                            s11, s12, s13, s12, s22, s23, s13, s23, s33,
                        ));
                        let v = e.eigenvectors;
                        // S is positive semi-definite; a flat face's zero
                        // stretch stays (nearly) zero.
                        let l = e.eigenvalues.map(|x| x.max(1e-12).ln());
                        [
                            l[0],
                            l[1],
                            l[2],
                            v[(0, 0)],
                            v[(0, 1)],
                            v[(0, 2)],
                            v[(1, 0)],
                            v[(1, 1)],
                            v[(1, 2)],
                            v[(2, 0)],
                            v[(2, 1)],
                            v[(2, 2)],
                        ]
                    })
                    .collect()
            })
        });
        self.parallel_rhs(3, |range, rhs| {
            for i in range {
                let [x, y, z, angle] = dec.rot[i];
                let (sn, cs) = (t * angle).sin_cos();
                let c1 = 1.0 - cs;
                let r = [
                    [cs + x * x * c1, x * y * c1 - z * sn, x * z * c1 + y * sn],
                    [y * x * c1 + z * sn, cs + y * y * c1, y * z * c1 - x * sn],
                    [z * x * c1 - y * sn, z * y * c1 + x * sn, cs + z * z * c1],
                ];
                let m = match logs {
                    None => {
                        let [s11, s12, s13, s22, s23, s33] = dec.sym[i];
                        let u = 1.0 - t;
                        [
                            [u + t * s11, t * s12, t * s13],
                            [t * s12, u + t * s22, t * s23],
                            [t * s13, t * s23, u + t * s33],
                        ]
                    }
                    Some(logs) => {
                        // V diag(exp(t log lambda)) V^T.
                        let e = &logs[i];
                        let d = [(t * e[0]).exp(), (t * e[1]).exp(), (t * e[2]).exp()];
                        let v = |r: usize, c: usize| e[3 + 3 * r + c];
                        let mut m = [[0.0; 3]; 3];
                        for (r, row) in m.iter_mut().enumerate() {
                            for (c, x) in row.iter_mut().enumerate() {
                                *x = (0..3).map(|k| v(r, k) * d[k] * v(c, k)).sum();
                            }
                        }
                        m
                    }
                };
                let mut at = [[0.0; 3]; 3];
                for (row, rrow) in at.iter_mut().zip(&r) {
                    for (c, v) in row.iter_mut().enumerate() {
                        *v = rrow[0] * m[0][c] + rrow[1] * m[1][c] + rrow[2] * m[2][c];
                    }
                }
                self.scatter::<3>(i, &at, rhs);
            }
        })
    }
}

/// Threads for the per-face work of one morph: the face loops are
/// independent, so large meshes split them over the cores (small ones would
/// only pay for the threads).
///
/// The cores are asked once per process: `available_parallelism` reads the
/// cgroup files on Linux, which on every morph would cost more than a
/// small mesh's arithmetic and serialise morphing threads in the kernel.
fn threads_for(faces: usize) -> usize {
    const FACES_PER_THREAD: usize = 8192;
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    if faces < 2 * FACES_PER_THREAD {
        return 1;
    }
    let cores = *CORES.get_or_init(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    (faces / FACES_PER_THREAD).clamp(1, cores.min(4))
}
