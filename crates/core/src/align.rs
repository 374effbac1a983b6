//! Alignment of bases by principal components (seed 5.6): instead of
//! interpolating orientation, move each shape so that its centroid is at the
//! origin and its principal axes lie on the coordinate axes.

use nalgebra::DMatrix;

use crate::error::{CoreError, Result};
use crate::object::{Object, Shape};

/// The rigid transform applied to a base: aligned = rotation * p + translation.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// Row-major dim x dim rotation (det +1).
    pub rotation: Vec<Vec<f64>>,
    /// dim translation.
    pub translation: Vec<f64>,
}

/// Aligns a polygon or mesh by PCA. Axes are ordered by decreasing variance;
/// each axis points where the shape's third moment along it is positive (so
/// that a rotated copy aligns to the same pose), and the last axis is flipped
/// if needed to keep a rotation, never a reflection. Shapes with equal
/// variances along several axes have no unique principal axes; any of them
/// is then used.
pub fn pca_align(obj: &Object) -> Result<(Object, Alignment)> {
    let dim = match obj.shape() {
        Shape::Polygon { .. } => 2,
        Shape::Mesh { dim, .. } => *dim,
        other => {
            return Err(CoreError::invalid(
                "align",
                format!(
                    "`pca` alignment applies to polygons and meshes, not {}",
                    other.kind()
                ),
            ))
        }
    };
    let v = obj.values();
    let n = v.len() / dim;
    let c: Vec<f64> = (0..dim)
        .map(|k| v.iter().skip(k).step_by(dim).sum::<f64>() / n as f64)
        .collect();
    let mut cov = DMatrix::<f64>::zeros(dim, dim);
    for p in v.chunks(dim) {
        for i in 0..dim {
            for j in 0..dim {
                cov[(i, j)] += (p[i] - c[i]) * (p[j] - c[j]);
            }
        }
    }
    let eig = cov.symmetric_eigen();
    let mut order: Vec<usize> = (0..dim).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut rot: Vec<Vec<f64>> = order
        .iter()
        .map(|&k| eig.eigenvectors.column(k).iter().copied().collect())
        .collect();
    for axis in rot.iter_mut() {
        let skew: f64 = v
            .chunks(dim)
            .map(|p| {
                (0..dim)
                    .map(|i| axis[i] * (p[i] - c[i]))
                    .sum::<f64>()
                    .powi(3)
            })
            .sum();
        if skew < 0.0 {
            axis.iter_mut().for_each(|x| *x = -*x);
        }
    }
    let det = DMatrix::from_fn(dim, dim, |i, j| rot[i][j]).determinant();
    if det < 0.0 {
        rot[dim - 1].iter_mut().for_each(|x| *x = -*x);
    }
    let translation: Vec<f64> = (0..dim)
        .map(|i| -(0..dim).map(|j| rot[i][j] * c[j]).sum::<f64>())
        .collect();
    let aligned: Vec<f64> = v
        .chunks(dim)
        .flat_map(|p| {
            (0..dim)
                .map(|i| (0..dim).map(|j| rot[i][j] * p[j]).sum::<f64>() + translation[i])
                .collect::<Vec<_>>()
        })
        .collect();
    Ok((
        Object::new(obj.shape().clone(), aligned)?,
        Alignment {
            rotation: rot,
            translation,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rotated_copy_aligns_to_the_same_pose() {
        let pts = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let a = Object::polygon(&pts).unwrap();
        let th = 1.1f64;
        let b: Vec<[f64; 2]> = pts
            .iter()
            .map(|p| {
                [
                    th.cos() * p[0] - th.sin() * p[1] + 3.0,
                    th.sin() * p[0] + th.cos() * p[1] - 1.0,
                ]
            })
            .collect();
        let b = Object::polygon(&b).unwrap();
        let (ia, ta) = pca_align(&a).unwrap();
        let (ib, _) = pca_align(&b).unwrap();
        for (x, y) in ia.values().iter().zip(ib.values()) {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
        let r = &ta.rotation;
        assert!(
            (r[0][0] * r[1][1] - r[0][1] * r[1][0] - 1.0).abs() < 1e-12,
            "a rotation"
        );
        let c: f64 = ia.values().iter().step_by(2).sum();
        assert!(c.abs() < 1e-9, "centred");
        assert!(pca_align(&Object::vector(vec![1.0]).unwrap()).is_err());
    }
}
