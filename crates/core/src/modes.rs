//! Principal modes of a space (seed 5.6, and the "spectral properties of
//! the mesh family" the chapter closes on): the PCA of the bases about their
//! mean, as menpo's and scalismo's shape models give it.
//!
//! The bases are taken as vectors of their values. For a linear space that
//! is exact: the space is the affine hull of the bases, and the modes are an
//! orthonormal basis of it ordered by the bases' spread. For a non-linear
//! morph the space is curved, and the modes are those of its bases as
//! points: a linear approximation of the space near the bases' mean, which
//! a synthesis along a mode leaves at once for a curved space.

use nalgebra::DMatrix;

/// The PCA of a space's bases.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The mean of the bases' values.
    pub mean: Vec<f64>,
    /// The bases' variance along each mode, largest first: s_k^2 / (n - 1)
    /// for the singular values s_k of the centred bases (numpy's and
    /// scikit-learn's convention for a sample of n).
    pub variances: Vec<f64>,
    /// The unit direction of each mode, a vector of the object's size. Its
    /// sign makes the entry of largest magnitude positive, so that the modes
    /// are the same from run to run.
    pub directions: Vec<Vec<f64>>,
    /// The barycentric weights one standard deviation along each mode adds
    /// to the mean's (1/n each): sum_i w_ki B_i = sd_k direction_k, and the
    /// w_k sum to 0 (the right singular vectors over sqrt(n - 1)).
    pub weights: Vec<Vec<f64>>,
}

impl Modes {
    /// The barycentric weights of mean + sum_k c_k sd_k direction_k, as
    /// scalismo's and menpo's models take coefficients in standard
    /// deviations: for a linear space that object is the synthesis at these
    /// weights; for a non-linear one the synthesis at them is the space's
    /// point the coefficients name. `None` if more coefficients are given
    /// than there are modes (fewer leave the rest at 0).
    pub fn weights_at(&self, coefficients: &[f64]) -> Option<Vec<f64>> {
        if coefficients.len() > self.weights.len() {
            return None;
        }
        let n = self.weights.first().map_or(0, Vec::len);
        let mut w = vec![1.0 / n as f64; n];
        for (c, wk) in coefficients.iter().zip(&self.weights) {
            for (x, y) in w.iter_mut().zip(wk) {
                *x += c * y;
            }
        }
        Some(w)
    }

    /// Each mode's share of the total variance.
    pub fn fractions(&self) -> Vec<f64> {
        let total: f64 = self.variances.iter().sum();
        self.variances
            .iter()
            .map(|v| if total > 0.0 { v / total } else { 0.0 })
            .collect()
    }
}

/// The modes of `bases` (at least one, all of one size).
pub(crate) fn principal_modes(bases: &[Vec<f64>]) -> Modes {
    let n = bases.len();
    let d = bases[0].len();
    let mut mean = vec![0.0; d];
    for b in bases {
        for (m, x) in mean.iter_mut().zip(b) {
            *m += x;
        }
    }
    for m in &mut mean {
        *m /= n as f64;
    }
    let centred = DMatrix::from_fn(d, n, |r, c| bases[c][r] - mean[r]);
    let svd = centred.svd(true, true);
    let u = svd.u.expect("asked for U");
    let v_t = svd.v_t.expect("asked for V");
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let largest = order.first().map_or(0.0, |&i| svd.singular_values[i]);
    let floor = largest * (n.max(d) as f64) * f64::EPSILON;
    let mut variances = Vec::new();
    let mut directions = Vec::new();
    let mut weights = Vec::new();
    for i in order {
        let s = svd.singular_values[i];
        if n < 2 || s <= floor {
            continue;
        }
        let mut dir: Vec<f64> = u.column(i).iter().copied().collect();
        let peak = dir
            .iter()
            .copied()
            .fold(0.0f64, |p, x| if x.abs() > p.abs() { x } else { p });
        let sign = if peak < 0.0 { -1.0 } else { 1.0 };
        dir.iter_mut().for_each(|x| *x *= sign);
        let scale = sign / ((n - 1) as f64).sqrt();
        weights.push(v_t.row(i).iter().map(|v| v * scale).collect());
        variances.push(s * s / (n - 1) as f64);
        directions.push(dir);
    }
    Modes {
        mean,
        variances,
        directions,
        weights,
    }
}

#[cfg(test)]
mod tests {
    use super::principal_modes;

    #[test]
    fn modes_of_points_on_a_line_and_in_a_plane_are_their_closed_forms() {
        // Three points on the x axis: one mode, along x, variance of {-1, 0, 1}.
        let m = principal_modes(&[vec![1.0, 2.0], vec![2.0, 2.0], vec![3.0, 2.0]]);
        assert_eq!(m.mean, vec![2.0, 2.0]);
        assert_eq!(m.variances.len(), 1);
        assert!((m.variances[0] - 1.0).abs() < 1e-15);
        assert!((m.directions[0][0] - 1.0).abs() < 1e-15 && m.directions[0][1].abs() < 1e-15);
        // A rectangle's corners, 4 by 2: modes along x (variance 16/3) then y (4/3).
        let m = principal_modes(&[
            vec![0.0, 0.0, 5.0],
            vec![4.0, 0.0, 5.0],
            vec![4.0, 2.0, 5.0],
            vec![0.0, 2.0, 5.0],
        ]);
        assert_eq!(m.variances.len(), 2);
        assert!((m.variances[0] - 16.0 / 3.0).abs() < 1e-13);
        assert!((m.variances[1] - 4.0 / 3.0).abs() < 1e-13);
        assert!((m.directions[0][0] - 1.0).abs() < 1e-14);
        assert!((m.directions[1][1] - 1.0).abs() < 1e-14);
        assert_eq!(m.fractions().iter().sum::<f64>(), 1.0);
        // Weights: one sd along the first mode from the mean is the point
        // whose weights are the mean's plus that mode's, and they sum to 1.
        let bases = [
            [0.0, 0.0, 5.0],
            [4.0, 0.0, 5.0],
            [4.0, 2.0, 5.0],
            [0.0, 2.0, 5.0],
        ];
        let w = m.weights_at(&[1.0, -0.5]).unwrap();
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let at: Vec<f64> = (0..3)
            .map(|j| bases.iter().zip(&w).map(|(b, w)| w * b[j]).sum())
            .collect();
        let sd: Vec<f64> = m.variances.iter().map(|v| v.sqrt()).collect();
        let want: Vec<f64> = (0..3)
            .map(|j| m.mean[j] + sd[0] * m.directions[0][j] - 0.5 * sd[1] * m.directions[1][j])
            .collect();
        assert!(
            at.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-13),
            "{at:?} {want:?}"
        );
        assert!(m.weights_at(&[0.0; 3]).is_none());
    }
}
