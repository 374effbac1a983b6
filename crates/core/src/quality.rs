//! The matrix M of eq. 5.32, its SVD, and the basis quality of 5.5.3; plus the
//! Gram factor that the linear least-squares path caches. Pure linear algebra:
//! the space builds and caches these (`space::precompute`).

use nalgebra::{DMatrix, DVector};

use crate::kernels::{sum_pairs, BLOCK};

/// Basis quality from the singular values of M (end of 5.5.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Quality {
    /// Singular values of M, descending.
    pub singular_values: Vec<f64>,
    /// Smallest over largest singular value: 1 for an orthogonal basis, 0 for
    /// a dependent one (the seed's ratio, taken as min/max so it lies in [0, 1]).
    pub condition_ratio: f64,
    /// Singular values above the rank tolerance.
    pub rank: usize,
    /// rank = n - 1.
    pub independent: bool,
}

/// M (eq. 5.32) with its pseudo-inverse. M[i][j] is the projection parameter
/// of base B(j+1) onto the axis (B0, B(i+1)), so that M x = a for an object
/// with coordinates x whose axis projections are a.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectionMatrix {
    m: DMatrix<f64>,
    pinv: DMatrix<f64>,
    quality: Quality,
    /// Axes whose two ends coincide (B_i = B0 under the distance): projection
    /// onto them is undefined, so their row of M is zero.
    degenerate: Vec<bool>,
    /// Morph and distance evaluations spent building M.
    pub evaluations: u64,
}

/// Relative rank tolerance for an M computed in closed form.
const EXACT_RANK_TOL: f64 = 1e-12;
/// Relative rank tolerance for an M found by line searches: their parameters
/// are accurate to about the line tolerance (1.5e-8), so singular values below
/// 1e-6 of the largest are indistinguishable from zero.
const SEARCHED_RANK_TOL: f64 = 1e-6;

impl ProjectionMatrix {
    /// Builds M from its entries (row-major, (n-1)^2 of them); `exact` says
    /// whether they come from a closed form or from line searches, which sets
    /// the tolerance under which a singular value counts as zero.
    pub fn from_entries(dim: usize, entries: &[f64], exact: bool, evaluations: u64) -> Self {
        let m = DMatrix::from_row_slice(dim, dim, entries);
        let degenerate = (0..dim)
            .map(|i| m.row(i).iter().all(|&x| x == 0.0))
            .collect();
        let tol = if exact {
            EXACT_RANK_TOL
        } else {
            SEARCHED_RANK_TOL
        };
        let svd = m.clone().svd(true, true);
        let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
        s.sort_by(|a, b| b.total_cmp(a));
        let smax = s.first().copied().unwrap_or(0.0);
        let cut = tol * smax;
        // Zero singular values are replaced by infinity (5.5.3): their inverse is 0.
        let inv = svd
            .singular_values
            .map(|x| if x > cut && x > 0.0 { 1.0 / x } else { 0.0 });
        let u = svd.u.expect("svd computed with u");
        let vt = svd.v_t.expect("svd computed with v_t");
        let pinv = vt.transpose() * DMatrix::from_diagonal(&inv) * u.transpose();
        let rank = s.iter().filter(|&&x| x > cut && x > 0.0).count();
        let smin = s.last().copied().unwrap_or(0.0);
        let quality = Quality {
            condition_ratio: if smax > 0.0 && rank == dim {
                smin / smax
            } else {
                0.0
            },
            singular_values: s,
            rank,
            independent: rank == dim,
        };
        ProjectionMatrix {
            m,
            pinv,
            quality,
            degenerate,
            evaluations,
        }
    }

    /// M's entries, row-major (for storing alongside the space).
    pub fn entries(&self) -> Vec<f64> {
        self.m.transpose().iter().copied().collect()
    }

    /// M itself.
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// The basis quality.
    pub fn quality(&self) -> &Quality {
        &self.quality
    }

    /// x = M+ a: the best approximation to M x = a (5.5.3).
    pub fn solve(&self, a: &[f64]) -> Vec<f64> {
        (&self.pinv * DVector::from_column_slice(a))
            .iter()
            .copied()
            .collect()
    }

    /// Whether axis i (0-based over B1..B(n-1)) is degenerate.
    pub fn is_degenerate(&self, i: usize) -> bool {
        self.degenerate[i]
    }
}

/// Line-search evaluations expected per entry of M under l2, and under
/// other distances (measured means: 12-18 and 24-36).
pub const LINE_EVALUATIONS_L2: f64 = 16.0;
pub const LINE_EVALUATIONS: f64 = 34.0;

/// The expected cost of a space's registration-time precomputation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrecomputeEstimate {
    /// Morph evaluations (0 for a linear l2 space).
    pub evaluations: f64,
    /// Seconds on one core.
    pub seconds: f64,
}

/// The Gram matrix G[i][j] = <Bi - B0, Bj - B0> of a linear space and its
/// pseudo-inverse, computed once at registration so that least squares costs
/// one pass over the bases per query.
///
/// Forming G squares the basis' condition number; directions whose eigenvalue
/// is below 1e-13 of the largest (singular values of the differences below
/// about 3e-7 of the largest) are treated as dependent. Quality reports them.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearFactor {
    gram: DMatrix<f64>,
    pinv: DMatrix<f64>,
    rank: usize,
}

const GRAM_EIGEN_TOL: f64 = 1e-13;

impl LinearFactor {
    /// From G's entries (row-major).
    pub fn from_gram(dim: usize, entries: &[f64]) -> Self {
        let gram = DMatrix::from_row_slice(dim, dim, entries);
        let eig = gram.clone().symmetric_eigen();
        let lmax = eig.eigenvalues.iter().fold(0.0f64, |a, &b| a.max(b));
        let cut = GRAM_EIGEN_TOL * lmax;
        let inv = eig
            .eigenvalues
            .map(|l| if l > cut && l > 0.0 { 1.0 / l } else { 0.0 });
        let rank = inv.iter().filter(|&&x| x > 0.0).count();
        let v = &eig.eigenvectors;
        let pinv = v * DMatrix::from_diagonal(&inv) * v.transpose();
        LinearFactor { gram, pinv, rank }
    }

    /// G's entries, row-major.
    pub fn entries(&self) -> Vec<f64> {
        self.gram.transpose().iter().copied().collect()
    }

    /// G itself.
    pub fn gram(&self) -> &DMatrix<f64> {
        &self.gram
    }

    /// The numerical rank of G.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// x = G+ b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        (&self.pinv * DVector::from_column_slice(b))
            .iter()
            .copied()
            .collect()
    }

    /// The closed-form M of a linear morph with l2: M[i][j] = G[i][j] / G[i][i].
    pub fn projection_entries(&self) -> Vec<f64> {
        let d = self.gram.nrows();
        let mut e = vec![0.0; d * d];
        for i in 0..d {
            let gii = self.gram[(i, i)];
            if gii > 0.0 {
                for j in 0..d {
                    e[i * d + j] = self.gram[(i, j)] / gii;
                }
            }
        }
        e
    }
}

/// G[i][j] = <Bi - B0, Bj - B0>, from the differences themselves (not from
/// raw inner products, which cancel when the bases are close together).
pub(crate) fn gram_entries(bases: &[Vec<f64>]) -> Vec<f64> {
    let d = bases.len() - 1;
    let len = bases[0].len();
    let mut g = vec![0.0; d * d];
    let mut diffs = vec![0.0; d * BLOCK];
    for start in (0..len).step_by(BLOCK) {
        let end = (start + BLOCK).min(len);
        let w = end - start;
        let b0 = &bases[0][start..end];
        for i in 0..d {
            let row = &mut diffs[i * BLOCK..i * BLOCK + w];
            for ((r, &x), &y) in row.iter_mut().zip(&bases[i + 1][start..end]).zip(b0) {
                *r = x - y;
            }
        }
        for i in 0..d {
            let di = &diffs[i * BLOCK..i * BLOCK + w];
            for j in i..d {
                let dj = &diffs[j * BLOCK..j * BLOCK + w];
                g[i * d + j] += sum_pairs(di, dj, |x, y| x * y);
            }
        }
    }
    for i in 0..d {
        for j in 0..i {
            g[i * d + j] = g[j * d + i];
        }
    }
    g
}
