//! The breadth-first walk over a mesh's faces that 2-D angle unwrapping
//! follows.

use std::collections::HashMap;

/// No unknown / no parent.
pub(super) const NONE: u32 = u32::MAX;

/// Faces in breadth-first order over shared edges, each with the face it was
/// reached from (None for the first face of each connected piece).
pub(super) fn bfs_order(faces: &[[u32; 3]]) -> Vec<(u32, u32)> {
    let mut by_edge: HashMap<(u32, u32), Vec<u32>> = HashMap::with_capacity(faces.len() * 3 / 2);
    for (i, f) in faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            by_edge
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push(i as u32);
        }
    }
    let mut seen = vec![false; faces.len()];
    let mut order = Vec::with_capacity(faces.len());
    let mut queue = std::collections::VecDeque::new();
    for start in 0..faces.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        queue.push_back((start as u32, NONE));
        while let Some((f, parent)) = queue.pop_front() {
            order.push((f, parent));
            let v = faces[f as usize];
            for k in 0..3 {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                for &g in &by_edge[&(a.min(b), a.max(b))] {
                    if !seen[g as usize] {
                        seen[g as usize] = true;
                        queue.push_back((g, f));
                    }
                }
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shares_an_edge(a: [u32; 3], b: [u32; 3]) -> bool {
        a.iter().filter(|v| b.contains(v)).count() == 2
    }

    #[test]
    fn every_face_once_each_from_an_earlier_neighbour() {
        // A strip of 6 faces, then a separate triangle.
        let faces = vec![
            [0, 1, 2],
            [1, 3, 2],
            [2, 3, 4],
            [3, 5, 4],
            [4, 5, 6],
            [5, 7, 6],
            [10, 11, 12],
        ];
        let order = bfs_order(&faces);
        assert_eq!(order.len(), faces.len());
        let mut seen = vec![false; faces.len()];
        let mut roots = 0;
        for (k, &(f, parent)) in order.iter().enumerate() {
            assert!(!seen[f as usize], "face {f} twice");
            seen[f as usize] = true;
            if parent == NONE {
                roots += 1;
            } else {
                let earlier = order[..k].iter().any(|&(g, _)| g == parent);
                assert!(earlier, "parent {parent} of {f} comes first");
                assert!(shares_an_edge(faces[f as usize], faces[parent as usize]));
            }
        }
        assert_eq!(roots, 2, "one walk per connected piece");
    }
}
