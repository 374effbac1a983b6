//! Connected pieces of a mesh and the vertex that pins each: the reduced
//! Laplacian is singular by one translation per piece, so one vertex of
//! each is held and the rest are unknowns.

use std::collections::HashMap;

use super::walk::NONE;

/// Which vertices are unknowns of the reduced system.
pub(super) struct Pinned {
    /// Vertex to unknown index; `NONE` for pinned and isolated vertices.
    pub unknown: Vec<u32>,
    /// The vertices of each connected piece, its pinned vertex first.
    pub components: Vec<Vec<usize>>,
    /// Vertices on no face.
    pub isolated: Vec<usize>,
    pub n_unknown: usize,
}

/// Components of the `nv` vertices over `faces` (union-find); each
/// component's first vertex is pinned.
pub(super) fn pin_components(nv: usize, faces: &[[u32; 3]]) -> Pinned {
    // Components over the faces that count; their first vertex is pinned.
    let mut parent: Vec<usize> = (0..nv).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut used = vec![false; nv];
    for f in faces {
        for &v in f {
            used[v as usize] = true;
        }
        let r0 = root(&mut parent, f[0] as usize);
        for &v in &f[1..] {
            let r = root(&mut parent, v as usize);
            parent[r] = r0;
        }
    }
    let mut comp_of_root: HashMap<usize, usize> = HashMap::new();
    let mut components: Vec<Vec<usize>> = Vec::new();
    let mut isolated = Vec::new();
    let mut unknown = vec![NONE; nv];
    let mut n_unknown = 0;
    for v in 0..nv {
        if !used[v] {
            isolated.push(v);
            continue;
        }
        let r = root(&mut parent, v);
        match comp_of_root.get(&r) {
            Some(&c) => {
                components[c].push(v);
                unknown[v] = n_unknown as u32;
                n_unknown += 1;
            }
            None => {
                // First vertex of a component: pinned at the origin.
                comp_of_root.insert(r, components.len());
                components.push(vec![v]);
            }
        }
    }
    Pinned {
        unknown,
        components,
        isolated,
        n_unknown,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_pinned_vertex_per_piece_and_isolated_vertices_apart() {
        // A square of two triangles (0..4), a separate triangle (5, 6, 7),
        // and vertex 4 on no face.
        let faces = [[0, 1, 2], [0, 2, 3], [5, 6, 7]];
        let p = pin_components(8, &faces);
        assert_eq!(p.components.len(), 2);
        assert_eq!(p.isolated, vec![4]);
        assert_eq!(p.n_unknown, 7 - 2, "used vertices less one per piece");
        for c in &p.components {
            assert_eq!(p.unknown[c[0]], NONE, "the first vertex is pinned");
            for &v in &c[1..] {
                assert_ne!(p.unknown[v], NONE);
            }
        }
        let mut ids: Vec<u32> = p.unknown.iter().copied().filter(|&u| u != NONE).collect();
        ids.sort_unstable();
        assert_eq!(ids, (0..p.n_unknown as u32).collect::<Vec<_>>());
        assert!(p
            .components
            .iter()
            .any(|c| c.contains(&0) && c.contains(&3)));
    }
}
