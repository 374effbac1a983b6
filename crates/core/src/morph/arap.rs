//! As-rigid-as-possible shape interpolation (Alexa, Cohen-Or, Levin 2000) for
//! 2-D meshes, and its 3-D form with deformation gradients (Sumner and Popovic
//! 2004) and a Poisson vertex solve (Xu et al. 2005).
//!
//! Per face, the affine map A from source to target is split by polar
//! decomposition A = R S and interpolated as A(t) = R(t) ((1 - t) I + t S),
//! R(t) = R(t theta) in 2-D (angles unwrapped across neighbouring faces) and
//! slerp(I, R, t) in 3-D. Vertices then minimise
//!     sum_f area_f |(V_f - A_f(t) D_f) G_f^(1/2)|_F^2,
//! D_f the source edge matrix [p1 - p0, p2 - p0] and G_f = (D_f^T D_f)^-1, which
//! is the Frobenius distance between A_f(t) and the map the new triangle makes,
//! restricted to the face's plane; in 2-D it is exactly ACL 2000's energy
//! (area-weighted, so that it does not depend on the mesh resolution). Its
//! matrix is the cotangent Laplacian of the source: it depends on the source
//! only, so it is factored once (sparse Cholesky with AMD ordering) and
//! cached per source; a morph at a new t costs right-hand sides and two
//! triangular solves. One vertex per connected component is pinned and the
//! component then translated so that its centroid moves linearly.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use nalgebra::{Matrix2, Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::Morph;
use crate::error::{CoreError, Result};
use crate::object::Shape;

/// How many sources' factors one morph instance keeps (one per base of its space).
const CACHE_CAPACITY: usize = 64;
/// Faces whose edges span less than this sine^2 of an angle are degenerate:
/// they carry no rotation and are left out of the energy.
const DEGENERATE_SIN2: f64 = 1e-20;

/// The `arap` morph for meshes (2-D and 3-D). For polygons see
/// [`ArapPolygon`], which [`Morph::prepare`] builds from the space's B0.
#[derive(Debug, Default)]
pub struct Arap {
    cache: Mutex<Vec<Arc<ArapFactor>>>,
}

/// Per-face source data.
#[derive(Debug, Clone)]
struct Face {
    v: [usize; 3],
    /// area weight
    w: f64,
    /// source edges, column-major dim x 2 (at most 3 x 2)
    d: [[f64; 3]; 2],
    /// (D^T D)^-1
    g: [[f64; 2]; 2],
    /// 2-D: D^-1; 3-D: the inverse of Sumner's frame [e1 e2 n]
    inv: Matrix3<f64>,
}

/// Everything about a source shape that does not depend on the target or t.
pub struct ArapFactor {
    dim: usize,
    source: Vec<f64>,
    faces_all: Arc<[[u32; 3]]>,
    faces: Vec<Face>,
    /// Faces in breadth-first order with their parent (2-D angle unwrapping).
    order: Vec<(usize, Option<usize>)>,
    unknown: Vec<Option<usize>>,
    components: Vec<Vec<usize>>,
    isolated: Vec<usize>,
    llt: Llt<usize, f64>,
    n_unknown: usize,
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

fn fail(reason: impl Into<String>) -> CoreError {
    CoreError::Morph {
        morph: "arap".into(),
        reason: reason.into(),
    }
}

/// Dimension, vertex count and faces of a mesh shape.
type MeshParts<'a> = (usize, usize, &'a Arc<[[u32; 3]]>);

fn mesh_parts(shape: &Shape) -> Result<MeshParts<'_>> {
    match shape {
        Shape::Mesh {
            dim,
            vertices,
            faces,
        } => Ok((*dim, *vertices, faces)),
        other => Err(CoreError::invalid(
            "morph",
            format!("`arap` morphs meshes and polygons, not {}", other.kind()),
        )),
    }
}

impl ArapFactor {
    /// Builds the factor of a source mesh: face frames, adjacency order,
    /// components, and the Cholesky factor of the reduced Laplacian.
    pub fn new(shape: &Shape, source: &[f64]) -> Result<ArapFactor> {
        let (dim, nv, faces_all) = mesh_parts(shape)?;
        let p = |i: usize| -> [f64; 3] {
            let mut x = [0.0; 3];
            x[..dim].copy_from_slice(&source[i * dim..i * dim + dim]);
            x
        };
        let mut faces = Vec::with_capacity(faces_all.len());
        for f in faces_all.iter() {
            let v = [f[0] as usize, f[1] as usize, f[2] as usize];
            let (p0, p1, p2) = (p(v[0]), p(v[1]), p(v[2]));
            let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
            let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
            let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            let (g11, g12, g22) = (dot(&e1, &e1), dot(&e1, &e2), dot(&e2, &e2));
            let det = g11 * g22 - g12 * g12;
            // (NaN-free: the coordinates are finite.)
            if det <= DEGENERATE_SIN2 * g11 * g22 {
                continue;
            }
            let inv = if dim == 2 {
                let m = Matrix2::new(e1[0], e2[0], e1[1], e2[1]);
                let i = m
                    .try_inverse()
                    .ok_or_else(|| fail("degenerate source triangle"))?;
                Matrix3::new(
                    i[(0, 0)],
                    i[(0, 1)],
                    0.0,
                    i[(1, 0)],
                    i[(1, 1)],
                    0.0,
                    0.0,
                    0.0,
                    1.0,
                )
            } else {
                let (a, b) = (Vector3::from(e1), Vector3::from(e2));
                let frame = Matrix3::from_columns(&[a, b, sumner_normal(&a, &b)]);
                frame
                    .try_inverse()
                    .ok_or_else(|| fail("degenerate source triangle"))?
            };
            faces.push(Face {
                v,
                w: 0.5 * det.sqrt(),
                d: [e1, e2],
                g: [[g22 / det, -g12 / det], [-g12 / det, g11 / det]],
                inv,
            });
        }
        // Components over the faces that count; their first vertex is pinned.
        let mut parent: Vec<usize> = (0..nv).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let mut used = vec![false; nv];
        for f in &faces {
            for &v in &f.v {
                used[v] = true;
            }
            let r0 = root(&mut parent, f.v[0]);
            for &v in &f.v[1..] {
                let r = root(&mut parent, v);
                parent[r] = r0;
            }
        }
        let mut comp_of_root: HashMap<usize, usize> = HashMap::new();
        let mut components: Vec<Vec<usize>> = Vec::new();
        let mut isolated = Vec::new();
        let mut unknown = vec![None; nv];
        let mut n_unknown = 0;
        for v in 0..nv {
            if !used[v] {
                isolated.push(v);
                continue;
            }
            let r = root(&mut parent, v);
            match comp_of_root.get(&r) {
                Some(&c) => {
                    components[c].push(v);
                    unknown[v] = Some(n_unknown);
                    n_unknown += 1;
                }
                None => {
                    // First vertex of a component: pinned at the origin.
                    comp_of_root.insert(r, components.len());
                    components.push(vec![v]);
                }
            }
        }
        // Reduced Laplacian, lower triangle, duplicates merged.
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(faces.len() * 6);
        for f in &faces {
            let k = stiffness(&f.g, f.w);
            for a in 0..3 {
                for b in 0..3 {
                    if let (Some(ua), Some(ub)) = (unknown[f.v[a]], unknown[f.v[b]]) {
                        if ua >= ub {
                            entries.push((ua, ub, k[a][b]));
                        }
                    }
                }
            }
        }
        entries.sort_unstable_by_key(|&(r, c, _)| (c, r));
        let mut triplets: Vec<Triplet<usize, usize, f64>> = Vec::with_capacity(entries.len() / 2);
        for (r, c, v) in entries {
            match triplets.last_mut() {
                Some(t) if t.row == r && t.col == c => t.val += v,
                _ => triplets.push(Triplet {
                    row: r,
                    col: c,
                    val: v,
                }),
            }
        }
        let llt = if n_unknown == 0 {
            None
        } else {
            let m =
                SparseColMat::<usize, f64>::try_new_from_triplets(n_unknown, n_unknown, &triplets)
                    .map_err(|e| fail(format!("could not assemble the Laplacian: {e:?}")))?;
            Some(m.sp_cholesky(Side::Lower).map_err(|e| {
                fail(format!(
                    "the Laplacian is not positive definite ({e:?}); is the mesh valid?"
                ))
            })?)
        };
        let llt = match llt {
            Some(l) => l,
            None => {
                // A mesh of single triangles only: a 1x1 identity keeps the type simple.
                let m = SparseColMat::<usize, f64>::try_new_from_triplets(
                    1,
                    1,
                    &[Triplet {
                        row: 0,
                        col: 0,
                        val: 1.0,
                    }],
                )
                .map_err(|e| fail(format!("{e:?}")))?;
                m.sp_cholesky(Side::Lower)
                    .map_err(|e| fail(format!("{e:?}")))?
            }
        };
        let order = bfs_order(&faces);
        Ok(ArapFactor {
            dim,
            source: source.to_vec(),
            faces_all: faces_all.clone(),
            faces,
            order,
            unknown,
            components,
            isolated,
            llt,
            n_unknown,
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

    /// m(source, target, t) into `out`.
    fn morph_into(&self, target: &[f64], t: f64, out: &mut [f64]) -> Result<()> {
        let dim = self.dim;
        let maps = if dim == 2 {
            self.interpolated_maps_2d(target, t)
        } else {
            self.interpolated_maps_3d(target, t)
        };
        let mut rhs = Mat::<f64>::zeros(self.n_unknown.max(1), dim);
        for (f, a) in self.faces.iter().zip(&maps) {
            // Target edges T = A(t) D, then C^T G T_c^T per coordinate c.
            for c in 0..dim {
                let t1: f64 = (0..dim).map(|k| a[(c, k)] * f.d[0][k]).sum();
                let t2: f64 = (0..dim).map(|k| a[(c, k)] * f.d[1][k]).sum();
                let h0 = f.w * (f.g[0][0] * t1 + f.g[0][1] * t2);
                let h1 = f.w * (f.g[1][0] * t1 + f.g[1][1] * t2);
                for (v, val) in f.v.iter().zip([-h0 - h1, h0, h1]) {
                    if let Some(u) = self.unknown[*v] {
                        rhs[(u, c)] += val;
                    }
                }
            }
        }
        self.solve_in_place(&mut rhs);
        out.fill(0.0);
        for (v, u) in self.unknown.iter().enumerate() {
            if let Some(u) = u {
                for c in 0..dim {
                    out[v * dim + c] = rhs[(*u, c)];
                }
            }
        }
        // Each component's centroid moves linearly; isolated vertices too.
        let src = &self.source;
        for comp in &self.components {
            let n = comp.len() as f64;
            for c in 0..dim {
                let mut shift = 0.0;
                for &v in comp {
                    let i = v * dim + c;
                    shift += src[i] + t * (target[i] - src[i]) - out[i];
                }
                let shift = shift / n;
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

    /// 2-D: A = R(theta) S per face, theta unwrapped along the face adjacency,
    /// then A(t) = R(t theta) ((1 - t) I + t S).
    fn interpolated_maps_2d(&self, target: &[f64], t: f64) -> Vec<Matrix3<f64>> {
        let n = self.faces.len();
        let mut theta = vec![0.0; n];
        let mut sym = vec![Matrix2::zeros(); n];
        for (i, f) in self.faces.iter().enumerate() {
            let q = |v: usize| [target[2 * v], target[2 * v + 1]];
            let (q0, q1, q2) = (q(f.v[0]), q(f.v[1]), q(f.v[2]));
            let e = Matrix2::new(q1[0] - q0[0], q2[0] - q0[0], q1[1] - q0[1], q2[1] - q0[1]);
            let dinv = f.inv.fixed_view::<2, 2>(0, 0).into_owned();
            let a = e * dinv;
            // The rotation maximising tr(R^T A): R^T A is then symmetric for
            // every A, including reflections (det A < 0), where S is
            // indefinite rather than R improper. atan2(0, 0) = 0 keeps it finite.
            let th = (a[(1, 0)] - a[(0, 1)]).atan2(a[(0, 0)] + a[(1, 1)]);
            let r = rot2(-th) * a;
            theta[i] = th;
            sym[i] = (r + r.transpose()) * 0.5;
        }
        // Unwrap: each face within pi of its parent's angle.
        for &(f, parent) in &self.order {
            if let Some(p) = parent {
                theta[f] += 2.0 * PI * ((theta[p] - theta[f]) / (2.0 * PI)).round();
            }
        }
        // A global rotation takes the short way: the area-weighted mean angle
        // is brought into [-pi, pi] by whole turns.
        let wsum: f64 = self.faces.iter().map(|f| f.w).sum();
        let mean = self
            .faces
            .iter()
            .zip(&theta)
            .map(|(f, th)| f.w * th)
            .sum::<f64>()
            / wsum.max(f64::MIN_POSITIVE);
        let turns = (mean / (2.0 * PI)).round();
        sym.iter()
            .zip(&theta)
            .map(|(s, th)| {
                let at =
                    rot2(t * (th - 2.0 * PI * turns)) * (Matrix2::identity() * (1.0 - t) + s * t);
                Matrix3::new(
                    at[(0, 0)],
                    at[(0, 1)],
                    0.0,
                    at[(1, 0)],
                    at[(1, 1)],
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                )
            })
            .collect()
    }

    /// 3-D: Q = [e1' e2' n'] [e1 e2 n]^-1 (Sumner's fourth vertex), Q = R S,
    /// A(t) = slerp(I, R, t) ((1 - t) I + t S).
    fn interpolated_maps_3d(&self, target: &[f64], t: f64) -> Vec<Matrix3<f64>> {
        self.faces
            .iter()
            .map(|f| {
                let q =
                    |v: usize| Vector3::new(target[3 * v], target[3 * v + 1], target[3 * v + 2]);
                let (a, b) = (q(f.v[1]) - q(f.v[0]), q(f.v[2]) - q(f.v[0]));
                let frame = Matrix3::from_columns(&[a, b, sumner_normal(&a, &b)]);
                let qm = frame * f.inv;
                let (r, s) = polar3(&qm);
                let mut rot =
                    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
                if rot.w < 0.0 {
                    // Same rotation; this sign makes the path from I the short one.
                    rot = UnitQuaternion::new_unchecked(-rot.into_inner());
                }
                let rt = rot.powf(t).to_rotation_matrix().into_inner();
                rt * (Matrix3::identity() * (1.0 - t) + s * t)
            })
            .collect()
    }
}

/// Sumner and Popovic's fourth vertex: the normal scaled by 1/sqrt(|cross|),
/// so that it has the length of an edge. Zero for a degenerate triangle.
fn sumner_normal(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let c = a.cross(b);
    let n = c.norm();
    if n > 0.0 {
        c / n.sqrt()
    } else {
        Vector3::zeros()
    }
}

/// Polar decomposition Q = R S with R a rotation (det +1) and S symmetric;
/// for a reflection S takes the negative eigenvalue.
fn polar3(q: &Matrix3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let svd = q.svd(true, true);
    let mut u = svd.u.expect("u");
    let vt = svd.v_t.expect("v_t");
    if (u * vt).determinant() < 0.0 {
        // Flip the direction of the smallest singular value.
        let k = (0..3)
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .unwrap_or(2);
        u.column_mut(k).neg_mut();
    }
    let r = u * vt;
    let s = r.transpose() * q;
    (r, (s + s.transpose()) * 0.5)
}

fn rot2(th: f64) -> Matrix2<f64> {
    let (s, c) = th.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// area * C^T G C with C = [[-1, 1, 0], [-1, 0, 1]]: one face's share of the
/// cotangent Laplacian.
fn stiffness(g: &[[f64; 2]; 2], w: f64) -> [[f64; 3]; 3] {
    let c = [[-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]];
    let mut k = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            let mut s = 0.0;
            for i in 0..2 {
                for j in 0..2 {
                    s += c[i][a] * g[i][j] * c[j][b];
                }
            }
            k[a][b] = w * s;
        }
    }
    k
}

/// Faces in breadth-first order over shared edges, each with the face it was
/// reached from (None for the first face of each connected piece).
fn bfs_order(faces: &[Face]) -> Vec<(usize, Option<usize>)> {
    let mut by_edge: HashMap<(usize, usize), Vec<usize>> =
        HashMap::with_capacity(faces.len() * 3 / 2);
    for (i, f) in faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (f.v[k], f.v[(k + 1) % 3]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(i);
        }
    }
    let mut seen = vec![false; faces.len()];
    let mut order = Vec::with_capacity(faces.len());
    let mut queue = std::collections::VecDeque::new();
    for start in 0..faces.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        queue.push_back((start, None));
        while let Some((f, parent)) = queue.pop_front() {
            order.push((f, parent));
            let v = faces[f].v;
            for k in 0..3 {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                for &g in &by_edge[&(a.min(b), a.max(b))] {
                    if !seen[g] {
                        seen[g] = true;
                        queue.push_back((g, Some(f)));
                    }
                }
            }
        }
    }
    order
}

impl Arap {
    /// A new morph with an empty factor cache.
    pub fn new() -> Self {
        Arap::default()
    }

    /// The cached factor of `source` (built on first use).
    pub fn factor(&self, shape: &Shape, source: &[f64]) -> Result<Arc<ArapFactor>> {
        let (_, _, faces) = mesh_parts(shape)?;
        {
            let mut cache = self.cache.lock().expect("arap cache lock");
            if let Some(i) = cache.iter().position(|f| {
                (Arc::ptr_eq(&f.faces_all, faces) || f.faces_all == *faces) && f.source == source
            }) {
                // Most recently used last.
                let f = cache.remove(i);
                cache.push(f.clone());
                return Ok(f);
            }
        }
        let f = Arc::new(ArapFactor::new(shape, source)?);
        let mut cache = self.cache.lock().expect("arap cache lock");
        if cache.len() >= CACHE_CAPACITY {
            cache.remove(0);
        }
        cache.push(f.clone());
        Ok(f)
    }
}

impl Morph for Arap {
    fn name(&self) -> &'static str {
        "arap"
    }

    fn supports(&self, shape: &Shape) -> Result<()> {
        match shape {
            Shape::Mesh { .. } => Ok(()),
            Shape::Polygon { .. } => Err(CoreError::invalid(
                "morph",
                "`arap` on polygons needs the space's triangulation (use Morph::prepare)",
            )),
            other => Err(CoreError::invalid(
                "morph",
                format!("`arap` morphs meshes and polygons, not {}", other.kind()),
            )),
        }
    }

    fn prepare(&self, shape: &Shape, b0: &[f64]) -> Result<Option<Arc<dyn Morph>>> {
        match shape {
            Shape::Polygon { .. } => Ok(Some(Arc::new(ArapPolygon::new(b0)?))),
            _ => Ok(None),
        }
    }

    fn morph_into(
        &self,
        shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        self.factor(shape, a)?.morph_into(b, t, out)
    }
}

/// `arap` for polygons: the interior of the space's B0 triangulated once
/// (constrained Delaunay, no added points) and used for every base.
#[derive(Debug)]
pub struct ArapPolygon {
    faces: Arc<[[u32; 3]]>,
    arap: Arap,
}

impl ArapPolygon {
    /// Triangulates the polygon `points` (x, y interleaved).
    pub fn new(points: &[f64]) -> Result<Self> {
        Ok(ArapPolygon {
            faces: triangulate(points)?.into(),
            arap: Arap::new(),
        })
    }

    /// The triangulation used.
    pub fn faces(&self) -> &Arc<[[u32; 3]]> {
        &self.faces
    }

    fn mesh(&self, n: usize) -> Shape {
        Shape::Mesh {
            dim: 2,
            vertices: n,
            faces: self.faces.clone(),
        }
    }
}

impl Morph for ArapPolygon {
    fn name(&self) -> &'static str {
        "arap"
    }

    fn supports(&self, shape: &Shape) -> Result<()> {
        match shape {
            Shape::Polygon { .. } => Ok(()),
            other => Err(CoreError::invalid(
                "morph",
                format!("this `arap` morphs polygons, not {}", other.kind()),
            )),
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
        if self
            .faces
            .iter()
            .flatten()
            .any(|&v| 2 * v as usize >= a.len())
        {
            return Err(fail(
                "the polygon has fewer points than the triangulated one",
            ));
        }
        self.arap.morph_into(&self.mesh(a.len() / 2), a, b, t, out)
    }
}

/// Constrained Delaunay triangulation of a simple polygon's interior, with
/// its own points only (spade); errors for repeated points or self-crossings.
pub fn triangulate(points: &[f64]) -> Result<Vec<[u32; 3]>> {
    use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
    let n = points.len() / 2;
    let bad = |r: &str| CoreError::invalid("bases[0].points", r.to_string());
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut handles = Vec::with_capacity(n);
    for p in points.chunks(2) {
        handles.push(
            cdt.insert(Point2::new(p[0], p[1]))
                .map_err(|_| bad("points cannot be triangulated"))?,
        );
    }
    if cdt.num_vertices() != n {
        return Err(bad(
            "the polygon repeats a point; `arap` needs distinct points",
        ));
    }
    for i in 0..n {
        let (a, b) = (handles[i], handles[(i + 1) % n]);
        if !cdt.can_add_constraint(a, b) {
            return Err(bad(
                "the polygon crosses itself; `arap` needs a simple polygon",
            ));
        }
        cdt.add_constraint(a, b);
    }
    let index: HashMap<usize, u32> = handles
        .iter()
        .enumerate()
        .map(|(i, h)| (h.index(), i as u32))
        .collect();
    let mut faces = Vec::new();
    for f in cdt.inner_faces() {
        let v = f.vertices().map(|v| index[&v.fix().index()]);
        let c = v.iter().fold((0.0, 0.0), |(x, y), &i| {
            (
                x + points[2 * i as usize] / 3.0,
                y + points[2 * i as usize + 1] / 3.0,
            )
        });
        if inside(points, c) {
            faces.push(v);
        }
    }
    if faces.is_empty() {
        return Err(bad("the polygon has no interior"));
    }
    Ok(faces)
}

/// Even-odd point-in-polygon test.
fn inside(points: &[f64], (x, y): (f64, f64)) -> bool {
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
