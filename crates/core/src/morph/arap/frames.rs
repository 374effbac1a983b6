//! Per-face frames of a source mesh: each non-degenerate face's area
//! weight, edge frame and its inverse (Sumner and Popovic's fourth vertex
//! in 3-D).

use nalgebra::{Matrix2, Matrix3, Vector3};

use super::fail;
use crate::error::Result;

/// Faces whose edges span less than this sine^2 of an angle are degenerate:
/// they carry no rotation and are left out of the energy.
pub(super) const DEGENERATE_SIN2: f64 = 1e-20;

/// Sumner and Popovic's fourth vertex: the normal scaled by 1/sqrt(|cross|),
/// so that it has the length of an edge. Zero for a degenerate triangle.
pub(super) fn sumner_normal(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let c = a.cross(b);
    let n = c.norm();
    if n > 0.0 {
        c / n.sqrt()
    } else {
        Vector3::zeros()
    }
}

/// Per-face data of the non-degenerate faces of a source mesh.
pub(super) struct Frames {
    pub(super) faces: Vec<[u32; 3]>,
    /// Area weights.
    pub(super) w: Vec<f64>,
    /// w G D^T per face, 2 x dim row-major.
    pub(super) p: Vec<f64>,
    /// D^-1 (2-D) or the inverse of Sumner's frame (3-D), dim x dim row-major.
    pub(super) inv: Vec<f64>,
    /// G = (D^T D)^-1 per face.
    pub(super) g: Vec<[[f64; 2]; 2]>,
}

/// The frames of every face whose edges span more than [`DEGENERATE_SIN2`];
/// degenerate faces carry no rotation and are left out.
pub(super) fn face_frames(dim: usize, source: &[f64], faces_all: &[[u32; 3]]) -> Result<Frames> {
    let p = |i: usize| -> [f64; 3] {
        let mut x = [0.0; 3];
        x[..dim].copy_from_slice(&source[i * dim..i * dim + dim]);
        x
    };
    let mut faces = Vec::with_capacity(faces_all.len());
    let mut ws = Vec::with_capacity(faces_all.len());
    let mut ps = Vec::with_capacity(faces_all.len() * 2 * dim);
    let mut invs = Vec::with_capacity(faces_all.len() * dim * dim);
    let mut gs = Vec::with_capacity(faces_all.len());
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
        if dim == 2 {
            let m = Matrix2::new(e1[0], e2[0], e1[1], e2[1]);
            let i = m
                .try_inverse()
                .ok_or_else(|| fail("degenerate source triangle"))?;
            invs.extend_from_slice(&[i[(0, 0)], i[(0, 1)], i[(1, 0)], i[(1, 1)]]);
        } else {
            let (a, b) = (Vector3::from(e1), Vector3::from(e2));
            let frame = Matrix3::from_columns(&[a, b, sumner_normal(&a, &b)]);
            let i = frame
                .try_inverse()
                .ok_or_else(|| fail("degenerate source triangle"))?;
            for r in 0..3 {
                for c in 0..3 {
                    invs.push(i[(r, c)]);
                }
            }
        }
        let w = 0.5 * det.sqrt();
        let g = [[g22 / det, -g12 / det], [-g12 / det, g11 / det]];
        // P = w G D^T, D = [e1 e2] (dim x 2).
        for row in &g {
            for k in 0..dim {
                ps.push(w * (row[0] * e1[k] + row[1] * e2[k]));
            }
        }
        faces.push([v[0] as u32, v[1] as u32, v[2] as u32]);
        ws.push(w);
        gs.push(g);
    }
    Ok(Frames {
        faces,
        w: ws,
        p: ps,
        inv: invs,
        g: gs,
    })
}
