//! Collapsing exact ties: the crossings that land exactly on a mesh vertex `b` (its value is
//! the isovalue) all sit at `b`'s position. The tie rule keeps the surface a 2-manifold
//! combinatorially, but the triangles between those coincident crossings have zero area, and
//! a local maximum whose value is exactly the isovalue leaves a closed surface of zero size.
//!
//! Each such cluster is merged into one vertex at `b` and the triangles that become degenerate
//! are dropped. Merging is undone, cluster by cluster, where it would break the manifold
//! (an edge in more than two triangles or traversed twice in one direction, two triangles on
//! the same vertices, a vertex whose triangles form more than one fan): that happens where the
//! exact level set itself is not a manifold, e.g. at a saddle whose value is the isovalue. There
//! the tie rule's coincident crossings (and any zero-area triangles between them) are kept, so
//! the output is a manifold wherever the un-collapsed surface is. Undoing only ever shrinks the set of merged clusters, so the loop
//! ends; it is sequential and ordered, so the result is deterministic.

use crate::extract::LevelSurface;
use crate::topology::Analysis;

/// Merges tie clusters where that keeps the manifold (see the module doc).
pub(crate) fn collapse(s: &mut LevelSurface) {
    // Clusters: (mesh vertex, surface vertex) pairs, grouped by mesh vertex; the first
    // (smallest) surface vertex represents its cluster.
    let mut pairs: Vec<(u32, u32)> = s
        .pinned
        .iter()
        .enumerate()
        .filter_map(|(v, b)| b.map(|b| (b, v as u32)))
        .collect();
    if pairs.is_empty() {
        return;
    }
    pairs.sort_unstable();
    let n = s.positions.len();
    let mut cluster_of: Vec<u32> = vec![u32::MAX; n];
    let mut reps: Vec<u32> = Vec::new();
    for group in pairs.chunk_by(|x, y| x.0 == y.0) {
        let k = reps.len() as u32;
        reps.push(group[0].1);
        for &(_, v) in group {
            cluster_of[v as usize] = k;
        }
    }
    let mut merged = vec![true; reps.len()];
    let mut last_resort = false;

    let (triangles, tets) = loop {
        let remap = |v: u32| {
            let k = cluster_of[v as usize];
            if k != u32::MAX && merged[k as usize] {
                reps[k as usize]
            } else {
                v
            }
        };
        let mut triangles = Vec::with_capacity(s.triangles.len());
        let mut tets = Vec::with_capacity(s.triangles.len());
        for (tri, &t) in s.triangles.iter().zip(&s.tets) {
            let m = tri.map(remap);
            if m[0] != m[1] && m[1] != m[2] && m[0] != m[2] {
                triangles.push(m);
                tets.push(t);
            }
        }
        let found = Analysis::new(&triangles);
        if found.is_manifold() || last_resort {
            break (triangles, tets);
        }
        // Undo every merged cluster that an offending vertex represents.
        let offenders = found
            .overused
            .iter()
            .chain(&found.misoriented)
            .flatten()
            .chain(found.duplicates.iter().flatten())
            .chain(&found.pinched);
        let mut undone = false;
        for &v in offenders {
            let k = cluster_of[v as usize];
            if k != u32::MAX && merged[k as usize] && reps[k as usize] == v {
                merged[k as usize] = false;
                undone = true;
            }
        }
        if !undone {
            // Nothing to blame on a merge: give the un-collapsed surface.
            merged.iter_mut().for_each(|m| *m = false);
            last_resort = true;
        }
    };

    // Merged representatives now stand at their mesh vertex; compact unused vertices.
    for (k, &rep) in reps.iter().enumerate() {
        if merged[k] {
            let b = s.pinned[rep as usize].unwrap_or(s.edges[rep as usize][0]);
            s.edges[rep as usize] = [b, b];
        }
    }
    let mut used = vec![false; n];
    for &v in triangles.iter().flatten() {
        used[v as usize] = true;
    }
    let mut new_id = vec![u32::MAX; n];
    for (next, (id, _)) in new_id.iter_mut().zip(&used).filter(|(_, &u)| u).enumerate() {
        *id = next as u32;
    }
    retain_used(&mut s.positions, &used);
    retain_used(&mut s.gradients, &used);
    retain_used(&mut s.edges, &used);
    retain_used(&mut s.pinned, &used);
    s.triangles = triangles
        .into_iter()
        .map(|t| t.map(|v| new_id[v as usize]))
        .collect();
    s.tets = tets;
}

/// Keeps the entries whose `used` flag is set, in order.
fn retain_used<T>(data: &mut Vec<T>, used: &[bool]) {
    let mut flags = used.iter();
    data.retain(|_| flags.next().copied().unwrap_or(false));
}
