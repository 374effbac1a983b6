//! The cotangent Laplacian: one face's share, and the factor of the whole.

use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::Side;

use super::fail;
use super::walk::NONE;
use crate::error::Result;

/// area * C^T G C with C = [[-1, 1, 0], [-1, 0, 1]]: one face's share of the
/// cotangent Laplacian.
pub(super) fn stiffness(g: &[[f64; 2]; 2], w: f64) -> [[f64; 3]; 3] {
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

/// The Cholesky factor of the reduced cotangent Laplacian: the faces'
/// stiffness over the unknowns (lower triangle, duplicates merged), with
/// AMD ordering. A mesh with no unknowns (single triangles) gets a 1 x 1
/// identity, which keeps the factor's type simple.
pub(super) fn laplacian_factor(
    faces: &[[u32; 3]],
    gs: &[[[f64; 2]; 2]],
    ws: &[f64],
    unknown: &[u32],
    n_unknown: usize,
) -> Result<Llt<usize, f64>> {
    // Reduced Laplacian, lower triangle, duplicates merged.
    let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(faces.len() * 6);
    for ((f, g), &w) in faces.iter().zip(gs).zip(ws) {
        let k = stiffness(g, w);
        for a in 0..3 {
            for b in 0..3 {
                let (ua, ub) = (unknown[f[a] as usize], unknown[f[b] as usize]);
                if ua != NONE && ub != NONE && ua >= ub {
                    entries.push((ua as usize, ub as usize, k[a][b]));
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
        let m = SparseColMat::<usize, f64>::try_new_from_triplets(n_unknown, n_unknown, &triplets)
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
    Ok(llt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_right_triangle_has_the_cotangent_weights() {
        // Unit right triangle at vertex 0: D = I, G = I. Cotangent weights:
        // edge (1, 2) faces the right angle (cot 90 deg = 0); edges (0, 1)
        // and (0, 2) face 45 deg angles (cot = 1), halved as the cotangent
        // Laplacian halves them, times the weight w.
        let w = 0.5;
        let k = stiffness(&[[1.0, 0.0], [0.0, 1.0]], w);
        let expect = [[2.0, -1.0, -1.0], [-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]];
        for a in 0..3 {
            for b in 0..3 {
                assert!((k[a][b] - w * expect[a][b]).abs() < 1e-15, "{k:?}");
            }
        }
    }

    #[test]
    fn it_is_symmetric_and_blind_to_translation() {
        let g = [[2.0, -0.3], [-0.3, 0.7]];
        let k = stiffness(&g, 1.7);
        for (a, row) in k.iter().enumerate() {
            assert!(row.iter().sum::<f64>().abs() < 1e-12, "rows sum to 0");
            for (b, &v) in row.iter().enumerate() {
                assert_eq!(v, k[b][a]);
            }
            assert!(row[a] > 0.0);
        }
    }

    #[test]
    fn the_factor_solves_the_reduced_laplacian_as_a_dense_solve_does() {
        use faer::linalg::solvers::Solve;
        // A fan of four triangles around vertex 0, vertex 1 pinned.
        let faces = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]];
        let gs = [
            [[1.0, 0.2], [0.2, 0.8]],
            [[1.5, -0.1], [-0.1, 1.0]],
            [[0.9, 0.0], [0.0, 1.1]],
            [[1.2, 0.3], [0.3, 0.7]],
        ];
        let ws = [0.5, 0.4, 0.6, 0.3];
        let unknown = [0, NONE, 1, 2, 3];
        let llt = laplacian_factor(&faces, &gs, &ws, &unknown, 4).unwrap();
        let mut dense = nalgebra::DMatrix::<f64>::zeros(4, 4);
        for ((f, g), &w) in faces.iter().zip(&gs).zip(&ws) {
            let k = stiffness(g, w);
            for a in 0..3 {
                for b in 0..3 {
                    let (ua, ub) = (unknown[f[a] as usize], unknown[f[b] as usize]);
                    if ua != NONE && ub != NONE {
                        dense[(ua as usize, ub as usize)] += k[a][b];
                    }
                }
            }
        }
        let rhs = [1.0, -2.0, 0.5, 3.0];
        let expect = dense
            .lu()
            .solve(&nalgebra::DVector::from_row_slice(&rhs))
            .unwrap();
        let mut x = faer::Mat::<f64>::from_fn(4, 1, |r, _| rhs[r]);
        llt.solve_in_place(x.as_mut());
        for r in 0..4 {
            assert!(
                (x[(r, 0)] - expect[r]).abs() < 1e-12,
                "{} vs {}",
                x[(r, 0)],
                expect[r]
            );
        }
    }
}
