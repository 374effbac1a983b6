//! Polar decomposition of 3 x 3 maps, Q = R S: a scaled Newton iteration
//! where it converges fast, the SVD where it does not.

use nalgebra::Matrix3;

/// Polar decomposition Q = R S with R a rotation (det +1) and S symmetric.
/// Scaled Newton iteration (Higham) for det Q > 0, which converges in a few
/// steps; SVD for reflections and near-singular Q, where S takes the negative
/// (or zero) eigenvalue.
pub(super) fn polar3(q: &Matrix3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let norm = q.norm();
    if q.determinant() > 1e-9 * norm * norm * norm {
        // X^-T = cof(X) / det(X), so each step costs a cofactor matrix.
        let mut x = [[0.0f64; 3]; 3];
        for (r, row) in x.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = q[(r, c)];
            }
        }
        let mut close = false;
        for _ in 0..30 {
            let cof = [
                [
                    x[1][1] * x[2][2] - x[1][2] * x[2][1],
                    x[1][2] * x[2][0] - x[1][0] * x[2][2],
                    x[1][0] * x[2][1] - x[1][1] * x[2][0],
                ],
                [
                    x[0][2] * x[2][1] - x[0][1] * x[2][2],
                    x[0][0] * x[2][2] - x[0][2] * x[2][0],
                    x[0][1] * x[2][0] - x[0][0] * x[2][1],
                ],
                [
                    x[0][1] * x[1][2] - x[0][2] * x[1][1],
                    x[0][2] * x[1][0] - x[0][0] * x[1][2],
                    x[0][0] * x[1][1] - x[0][1] * x[1][0],
                ],
            ];
            let det = x[0][0] * cof[0][0] + x[0][1] * cof[0][1] + x[0][2] * cof[0][2];
            if det.abs() < f64::MIN_POSITIVE {
                break;
            }
            let fro = |m: &[[f64; 3]; 3]| m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
            // Scaling speeds up the first steps; near convergence it is 1.
            let gamma = if close {
                1.0
            } else {
                (fro(&cof) / det.abs() / fro(&x)).sqrt()
            };
            let (a, b) = (0.5 * gamma, 0.5 / (gamma * det));
            let mut step = 0.0;
            for r in 0..3 {
                for c in 0..3 {
                    let next = a * x[r][c] + b * cof[r][c];
                    step += (next - x[r][c]) * (next - x[r][c]);
                    x[r][c] = next;
                }
            }
            if close {
                // One unscaled step after a step below 1e-8: quadratic
                // convergence takes it to rounding level.
                let r = Matrix3::new(
                    x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2], x[2][0], x[2][1], x[2][2],
                );
                let s = r.transpose() * q;
                return (r, (s + s.transpose()) * 0.5);
            }
            close = step <= 1e-16;
        }
    }
    polar3_svd(q)
}

pub(super) fn polar3_svd(q: &Matrix3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn check(q: &Matrix3<f64>, (r, s): (Matrix3<f64>, Matrix3<f64>)) {
        assert!(
            (r.transpose() * r - Matrix3::identity()).norm() < 1e-12,
            "R is orthogonal"
        );
        assert!((r.determinant() - 1.0).abs() < 1e-12, "R is a rotation");
        assert!((s - s.transpose()).norm() < 1e-12, "S is symmetric");
        assert!((r * s - q).norm() < 1e-10 * q.norm().max(1.0), "R S = Q");
    }

    /// A deterministic spread of matrices: rotations times stretches and
    /// shears, with determinants from 1e-3 to 1e3.
    fn samples() -> Vec<Matrix3<f64>> {
        (0..200)
            .map(|k| {
                let x = |i: usize| ((k * 7 + i * 13) as f64 * 0.618).sin();
                let rot =
                    nalgebra::Rotation3::from_euler_angles(3.0 * x(0), 3.0 * x(1), 3.0 * x(2));
                let stretch = Matrix3::new(
                    10f64.powf(x(3)),
                    x(4),
                    x(5),
                    0.0,
                    10f64.powf(x(6)),
                    x(7),
                    0.0,
                    0.0,
                    10f64.powf(x(8)),
                );
                rot.matrix() * stretch
            })
            .collect()
    }

    #[test]
    fn newton_and_svd_agree_and_both_decompose() {
        for q in samples() {
            let newton = polar3(&q);
            let svd = polar3_svd(&q);
            check(&q, newton);
            check(&q, svd);
            // Positive determinant: the polar factors are unique.
            assert!((newton.0 - svd.0).norm() < 1e-9, "{q}");
            assert!((newton.1 - svd.1).norm() < 1e-9 * q.norm(), "{q}");
        }
    }

    #[test]
    fn a_reflection_keeps_a_rotation_and_puts_the_sign_in_s() {
        let q = Matrix3::new(-1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0);
        let (r, s) = polar3(&q);
        check(&q, (r, s));
        assert!(s.determinant() < 0.0);
        // Singular: no Newton step exists; the SVD path still decomposes.
        let flat = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        check(&flat, polar3(&flat));
    }
}
