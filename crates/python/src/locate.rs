//! Point location in a tetrahedral mesh: which tetrahedron contains a query point.
//!
//! A stochastic visibility walk (Devillers, Pion & Teillaud, *Walking in a triangulation*,
//! 2002): from a start tetrahedron, cross any face whose plane has the query strictly on its
//! outer side (exact `orient3d` from `tetcloud-geom`), trying the faces from a pseudo-random
//! first one so that the walk cannot cycle in a Delaunay mesh. It stops in a tetrahedron that
//! contains the query (closed: points on faces, edges and vertices count), or at a hull face
//! the query lies beyond. For a convex mesh (every Delaunay tetrahedralization) that means the
//! query is outside; for other meshes, and walks that take too long, every tetrahedron is
//! tested (brute force), so the answer is always right.
//!
//! Queries are answered in parallel chunks; within a chunk each walk starts where the previous
//! one ended, which is fast for coherent queries (a grid, a line) and no worse than a fresh
//! start otherwise.

use rayon::prelude::*;
use tetcloud_geom::{orient3d, DVec3, Orientation, TetMesh, NO_NEIGHBOR};

/// Queries per parallel chunk.
const CHUNK: usize = 4096;

/// The tetrahedron containing each query, `None` outside the mesh (or for a non-finite query).
/// `convex`: the mesh's boundary is its convex hull (a Delaunay mesh).
#[must_use]
pub fn locate_all(mesh: &TetMesh, queries: &[DVec3], convex: bool) -> Vec<Option<u32>> {
    if mesh.tets.is_empty() {
        return vec![None; queries.len()];
    }
    queries
        .par_chunks(CHUNK)
        .flat_map_iter(|chunk| {
            let mut hint = 0u32;
            chunk
                .iter()
                .map(|&q| {
                    let found = locate(mesh, q, hint, convex);
                    if let Some(t) = found {
                        hint = t;
                    }
                    found
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Whether tetrahedron `t` contains `q` (closed), by its four exact face tests.
fn contains(mesh: &TetMesh, t: usize, q: DVec3) -> bool {
    (0..4).all(|i| {
        let [a, b, c] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
        orient3d(a, b, c, q) != Orientation::Positive
    })
}

/// Tests every tetrahedron.
fn brute_force(mesh: &TetMesh, q: DVec3) -> Option<u32> {
    (0..mesh.tets.len())
        .find(|&t| contains(mesh, t, q))
        .map(|t| t as u32)
}

/// The tetrahedron containing `q`, walking from `start`.
#[must_use]
pub fn locate(mesh: &TetMesh, q: DVec3, start: u32, convex: bool) -> Option<u32> {
    if !q.is_finite() {
        return None;
    }
    let nt = mesh.tets.len();
    let mut t = (start as usize).min(nt.checked_sub(1)?);
    // A walk in a Delaunay mesh visits each tetrahedron at most once in expectation; far
    // more steps than tetrahedra means a non-Delaunay mesh that cycles.
    let limit = nt + 64;
    let mut rng =
        (q.x.to_bits() ^ q.y.to_bits().rotate_left(21) ^ q.z.to_bits().rotate_left(42)) | 1;
    for _ in 0..limit {
        // xorshift64: a different first face at every step.
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let first = (rng >> 62) as usize;
        let mut next = None;
        for k in 0..4 {
            let i = (first + k) & 3;
            let [a, b, c] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
            if orient3d(a, b, c, q) == Orientation::Positive {
                next = Some(mesh.neighbors[t][i]);
                break;
            }
        }
        match next {
            None => return Some(t as u32),
            Some(NO_NEIGHBOR) if convex => return None,
            Some(NO_NEIGHBOR) => return brute_force(mesh, q),
            Some(n) if (n as usize) < nt => t = n as usize,
            Some(_) => return brute_force(mesh, q),
        }
    }
    brute_force(mesh, q)
}
