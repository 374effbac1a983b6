//! The triangulation the piecewise-affine warp is made of: Delaunay over
//! the reference's control points, counter-clockwise, none degenerate.

use super::*;

/// Twice the signed area of triangle (a, b, c), positive when counter-clockwise
/// in (x, y) (clockwise on screen, where y points down).
pub(super) fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// A triangle is degenerate below this fraction of the image's area.
pub(super) const MIN_AREA: f64 = 1e-9;

/// The first landmark of triangle `tri` (control points from `k` on are
/// fixed border points, and a triangle has at least one landmark).
pub(super) fn first_landmark(tri: [u32; 3], k: usize) -> usize {
    tri.iter()
        .map(|&v| v as usize)
        .find(|&v| v < k)
        .unwrap_or(0)
}

/// Delaunay triangles of the control points (spade), counter-clockwise, or
/// the error naming a landmark that repeats another point.
pub(super) fn delaunay(pts: &[[f64; 2]], k: usize, w: usize, h: usize) -> Result<Vec<[u32; 3]>> {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    for (j, p) in pts[..k].iter().enumerate() {
        let what = match pts.iter().position(|q| q == p) {
            Some(q) if q < j => format!("landmark {q}"),
            _ if pts[k..].contains(p) => {
                "a corner or edge midpoint, which the warp holds fixed".to_string()
            }
            _ => continue,
        };
        return Err(CoreError::invalid(
            format!("bases[0].landmarks[{j}]"),
            format!("lies on {what}; landmarks must be distinct points"),
        ));
    }
    let vertices: Vec<Point2<f64>> = pts.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let dt = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(vertices).map_err(|e| {
        CoreError::invalid(
            "bases[0].landmarks",
            format!("cannot be triangulated: {e:?}"),
        )
    })?;
    let least = MIN_AREA * (w * h) as f64;
    let mut tris = Vec::with_capacity(dt.num_inner_faces());
    for f in dt.inner_faces() {
        let v = f.vertices().map(|v| v.fix().index() as u32);
        let [a, b, c] = v.map(|i| pts[i as usize]);
        let o = orient(a, b, c);
        if o.abs() <= least {
            return Err(CoreError::invalid(
                format!("bases[0].landmarks[{}]", first_landmark(v, k)),
                "forms a degenerate triangle with its neighbours in the first image",
            ));
        }
        tris.push(if o > 0.0 { v } else { [v[0], v[2], v[1]] });
    }
    Ok(tris)
}
