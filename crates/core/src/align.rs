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

/// Aligns every base by PCA ([`pca_align`]) with one pose for all: each
/// base after the first then takes, of its proper axis-sign choices (the
/// diagonal sign matrices of determinant +1: two in 2-D, four in 3-D), the
/// one that brings it closest to the first base, vertex to vertex. The
/// third moment alone cannot choose for a shape symmetric about its minor
/// axis (it is zero there), and chose differently for rotated copies of
/// one outline. A base with another vertex count than the first keeps its
/// moment choice (nothing to compare vertex to vertex).
pub fn pca_align_all(objects: &mut [Object]) -> Result<Vec<Alignment>> {
    let mut transforms = Vec::with_capacity(objects.len());
    for o in objects.iter_mut() {
        let (aligned, t) = pca_align(o)?;
        *o = aligned;
        transforms.push(t);
    }
    let Some((first, rest)) = objects.split_first_mut() else {
        return Ok(transforms);
    };
    let dim = transforms[0].translation.len();
    let signs: Vec<Vec<f64>> = (0..1usize << dim)
        .map(|mask| {
            (0..dim)
                .map(|k| if mask >> k & 1 == 1 { -1.0 } else { 1.0 })
                .collect::<Vec<f64>>()
        })
        .filter(|s| s.iter().product::<f64>() > 0.0)
        .collect();
    let reference = first.values();
    for (o, t) in rest.iter_mut().zip(transforms.iter_mut().skip(1)) {
        if o.values().len() != reference.len() {
            continue;
        }
        let misfit = |s: &[f64]| -> f64 {
            o.values()
                .chunks(dim)
                .zip(reference.chunks(dim))
                .map(|(p, q)| (0..dim).map(|k| (s[k] * p[k] - q[k]).powi(2)).sum::<f64>())
                .sum()
        };
        // The identity first: a tie keeps the moment choice.
        let best = signs
            .iter()
            .min_by(|a, b| misfit(a).total_cmp(&misfit(b)))
            .expect("the identity is a choice");
        if best.iter().all(|&x| x > 0.0) {
            continue;
        }
        let turned: Vec<f64> = o
            .values()
            .chunks(dim)
            .flat_map(|p| (0..dim).map(|k| best[k] * p[k]).collect::<Vec<_>>())
            .collect();
        *o = Object::new(o.shape().clone(), turned)?;
        for (row, s) in t.rotation.iter_mut().zip(best) {
            row.iter_mut().for_each(|x| *x *= s);
        }
        for (x, s) in t.translation.iter_mut().zip(best) {
            *x *= s;
        }
    }
    Ok(transforms)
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

    #[test]
    fn rotated_copies_of_a_shape_symmetric_about_its_minor_axis_take_one_pose() {
        // A half-ellipse lying on its flat side: symmetric about its minor
        // axis, so its third moment along the major axis is zero and the
        // moment rule cannot tell its two poses apart.
        let mut pts: Vec<[f64; 2]> = (0..=20)
            .map(|k| {
                let t = std::f64::consts::PI * k as f64 / 20.0;
                [3.0 * t.cos(), 1.0 * t.sin()]
            })
            .collect();
        pts.extend((1..10).map(|k| [-3.0 + 0.6 * k as f64, 0.0]));
        let shape = Object::polygon(&pts).unwrap();
        let v = shape.values();
        let mean_x = v.iter().step_by(2).sum::<f64>() / pts.len() as f64;
        let skew_x: f64 = v.iter().step_by(2).map(|x| (x - mean_x).powi(3)).sum();
        assert!(
            skew_x.abs() < 1e-9,
            "symmetric about its minor axis: {skew_x}"
        );
        let mut objects: Vec<Object> = (0..8)
            .map(|k| {
                let th = 0.7 * k as f64 + 0.2;
                let p: Vec<[f64; 2]> = pts
                    .iter()
                    .map(|p| {
                        [
                            th.cos() * p[0] - th.sin() * p[1] + k as f64,
                            th.sin() * p[0] + th.cos() * p[1] - 2.0,
                        ]
                    })
                    .collect();
                Object::polygon(&p).unwrap()
            })
            .collect();
        let inputs = objects.clone();
        let transforms = pca_align_all(&mut objects).unwrap();
        for (k, (o, (input, t))) in objects
            .iter()
            .zip(inputs.iter().zip(&transforms))
            .enumerate()
        {
            let off = o
                .values()
                .iter()
                .zip(objects[0].values())
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(off < 1e-9, "base {k} is {off} from base 0's pose");
            // Its transform, a rotation, takes the input to it.
            let r = &t.rotation;
            assert!((r[0][0] * r[1][1] - r[0][1] * r[1][0] - 1.0).abs() < 1e-12);
            for (p, q) in input.values().chunks(2).zip(o.values().chunks(2)) {
                for i in 0..2 {
                    let x = r[i][0] * p[0] + r[i][1] * p[1] + t.translation[i];
                    assert!((x - q[i]).abs() < 1e-9);
                }
            }
        }
    }
}
