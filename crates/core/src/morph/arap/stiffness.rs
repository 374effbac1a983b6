//! One face's share of the cotangent Laplacian.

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
}
