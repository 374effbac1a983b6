//! Triangulation of a simple polygon's interior, for the polygon `arap`.

use crate::error::{CoreError, Result};

/// Constrained Delaunay triangulation of a simple polygon's interior, with
/// its own points only (spade); errors for repeated points or self-crossings.
pub fn triangulate(points: &[f64]) -> Result<Vec<[u32; 3]>> {
    use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
    let n = points.len() / 2;
    let bad = |r: &str| CoreError::invalid("bases[0].points", r.to_string());
    // Bulk loading is O(n log n); inserting the points and then the sides
    // one by one walked the triangulation and took quadratic time on the
    // (usual) polygon whose points come in order around it.
    let vertices: Vec<Point2<f64>> = points.chunks(2).map(|p| Point2::new(p[0], p[1])).collect();
    let sides: Vec<[usize; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
    let mut crossing = false;
    let cdt =
        ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(vertices, sides, |_| {
            crossing = true
        })
        .map_err(|_| bad("points cannot be triangulated"))?;
    if cdt.num_vertices() != n {
        return Err(bad(
            "the polygon repeats a point; `arap` needs distinct points",
        ));
    }
    // A side through another point is split in two by the triangulation: as
    // much a self-crossing as two sides that cross.
    if crossing || cdt.num_constraints() != n {
        return Err(bad(
            "the polygon crosses itself; `arap` needs a simple polygon",
        ));
    }
    // Bulk loading keeps the vertices in input order.
    let index = |h: spade::handles::FixedVertexHandle| h.index() as u32;
    // Inside or outside by parity, as the even-odd rule would say, but found
    // by one walk over the faces instead of a point-in-polygon test per face
    // (which made 100k points take 32 s): crossing a constraint edge, that is
    // a side of the polygon, flips the parity; the faces on the hull start
    // from the outer face's parity, 0.
    let mut parity: Vec<Option<bool>> = vec![None; cdt.num_all_faces()];
    let mut queue = std::collections::VecDeque::new();
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if e.rev().face().is_outer() {
                let p = e.is_constraint_edge();
                let slot = &mut parity[f.fix().index()];
                if slot.is_none() {
                    *slot = Some(p);
                    queue.push_back(f);
                }
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        let p = parity[f.fix().index()].expect("set when queued");
        for e in f.adjacent_edges() {
            if let Some(g) = e.rev().face().as_inner() {
                let slot = &mut parity[g.fix().index()];
                if slot.is_none() {
                    *slot = Some(p ^ e.is_constraint_edge());
                    queue.push_back(g);
                }
            }
        }
    }
    let mut faces = Vec::new();
    for f in cdt.inner_faces() {
        if parity[f.fix().index()] == Some(true) {
            faces.push(f.vertices().map(|v| index(v.fix())));
        }
    }
    if faces.is_empty() {
        return Err(bad("the polygon has no interior"));
    }
    Ok(faces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(p: &[[f64; 2]]) -> f64 {
        let n = p.len();
        (0..n)
            .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
            .sum::<f64>()
            / 2.0
    }

    /// Even-odd rule.
    fn inside(poly: &[[f64; 2]], q: [f64; 2]) -> bool {
        let n = poly.len();
        let mut c = false;
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if (a[1] > q[1]) != (b[1] > q[1])
                && q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0]
            {
                c = !c;
            }
        }
        c
    }

    #[test]
    fn a_non_convex_polygon_is_covered_inside_and_not_outside() {
        // A U shape: its notch is outside, though inside the convex hull.
        let poly = [
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ];
        let flat: Vec<f64> = poly.iter().flatten().copied().collect();
        let faces = triangulate(&flat).unwrap();
        assert_eq!(faces.len(), poly.len() - 2, "no added points");
        let mut covered = 0.0;
        for f in &faces {
            let t = f.map(|v| poly[v as usize]);
            let a = area(&t).abs();
            assert!(a > 0.0);
            covered += a;
            let c = [
                (t[0][0] + t[1][0] + t[2][0]) / 3.0,
                (t[0][1] + t[1][1] + t[2][1]) / 3.0,
            ];
            assert!(inside(&poly, c), "triangle {f:?} lies outside");
        }
        assert!(
            (covered - area(&poly).abs()).abs() < 1e-12,
            "covers the interior exactly"
        );
        // Clockwise input is the same interior.
        let mut cw: Vec<[f64; 2]> = poly.to_vec();
        cw.reverse();
        let flat: Vec<f64> = cw.iter().flatten().copied().collect();
        assert_eq!(triangulate(&flat).unwrap().len(), poly.len() - 2);
    }

    #[test]
    fn repeated_points_and_self_crossings_are_refused() {
        let repeated = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        assert!(triangulate(&repeated).is_err());
        let bowtie = [0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0];
        assert!(triangulate(&bowtie).is_err());
    }
}
