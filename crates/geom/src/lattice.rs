//! Structured lattices as tetrahedral meshes, the data layout of most of Max, Hanrahan &
//! Crawfis (1990): every cube of an `nx × ny × nz` grid split into 6 tetrahedra around its
//! main diagonal (Kuhn/Freudenthal) or into 5 (a central tetrahedron and four corners, with
//! alternating parity so that neighbouring cubes agree on their shared faces' diagonals).
//!
//! Vertices are numbered x fastest: `i + (nx + 1)·(j + (ny + 1)·k)`. Both splits are Delaunay
//! (a cube's corners are cospherical), conforming, and every tetrahedron is positive.

use glam::DVec3;

use crate::{orient3d, Orientation, TetMesh};

/// The `(nx + 1)(ny + 1)(nz + 1)` grid points `origin + (i, j, k)·spacing`, x fastest.
#[must_use]
pub fn lattice_points(cells: [usize; 3], spacing: DVec3, origin: DVec3) -> Vec<DVec3> {
    let mut pts = Vec::with_capacity((cells[0] + 1) * (cells[1] + 1) * (cells[2] + 1));
    for k in 0..=cells[2] {
        for j in 0..=cells[1] {
            for i in 0..=cells[0] {
                pts.push(origin + DVec3::new(i as f64, j as f64, k as f64) * spacing);
            }
        }
    }
    pts
}

fn vertex_id(cells: [usize; 3], c: [usize; 3]) -> u32 {
    (c[0] + (cells[0] + 1) * (c[1] + (cells[1] + 1) * c[2])) as u32
}

/// Swaps two vertices of `tet` if it is negatively oriented.
fn positive(points: &[DVec3], mut tet: [u32; 4]) -> [u32; 4] {
    let p = |k: usize| points[tet[k] as usize];
    if orient3d(p(0), p(1), p(2), p(3)) == Orientation::Negative {
        tet.swap(2, 3);
    }
    tet
}

/// `cells` cubes per axis, each split into the 6 Kuhn tetrahedra around its main diagonal.
///
/// ```
/// use tetcloud_geom::{lattice::kuhn_lattice, DVec3};
/// let m = kuhn_lattice([2, 1, 1], DVec3::ONE, DVec3::ZERO);
/// assert_eq!((m.num_vertices(), m.num_tets()), (12, 12));
/// assert!((0..m.num_tets()).all(|t| m.tet_volume(t) > 0.0));
/// ```
#[must_use]
pub fn kuhn_lattice(cells: [usize; 3], spacing: DVec3, origin: DVec3) -> TetMesh {
    const PERMUTATIONS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let pts = lattice_points(cells, spacing, origin);
    let mut tets = Vec::with_capacity(6 * cells[0] * cells[1] * cells[2]);
    for k in 0..cells[2] {
        for j in 0..cells[1] {
            for i in 0..cells[0] {
                for p in PERMUTATIONS {
                    let mut c = [i, j, k];
                    let mut tet = [vertex_id(cells, c); 4];
                    for (s, &axis) in p.iter().enumerate() {
                        c[axis] += 1;
                        tet[s + 1] = vertex_id(cells, c);
                    }
                    tets.push(positive(&pts, tet));
                }
            }
        }
    }
    TetMesh::from_tets(pts, tets)
}

/// `cells` cubes per axis, each split into 5 tetrahedra: the central one on the corners of
/// even global parity, and one at each odd corner.
///
/// ```
/// use tetcloud_geom::{lattice::five_tet_lattice, DVec3};
/// let m = five_tet_lattice([2, 2, 2], DVec3::ONE, DVec3::ZERO);
/// assert_eq!(m.num_tets(), 40);
/// let volume: f64 = (0..m.num_tets()).map(|t| m.tet_volume(t)).sum();
/// assert!((volume - 8.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn five_tet_lattice(cells: [usize; 3], spacing: DVec3, origin: DVec3) -> TetMesh {
    let pts = lattice_points(cells, spacing, origin);
    let v = |c: [usize; 3]| vertex_id(cells, c);
    let mut tets = Vec::with_capacity(5 * cells[0] * cells[1] * cells[2]);
    for k in 0..cells[2] {
        for j in 0..cells[1] {
            for i in 0..cells[0] {
                let corners: Vec<[usize; 3]> = (0..8)
                    .map(|b| [i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1)])
                    .collect();
                let even: Vec<[usize; 3]> = corners
                    .iter()
                    .copied()
                    .filter(|c| (c[0] + c[1] + c[2]) % 2 == 0)
                    .collect();
                tets.push(positive(
                    &pts,
                    [v(even[0]), v(even[1]), v(even[2]), v(even[3])],
                ));
                for o in corners.iter().filter(|c| (c[0] + c[1] + c[2]) % 2 == 1) {
                    let mut tet = [v(*o); 4];
                    let mut s = 1;
                    for e in &even {
                        let d: usize = (0..3).map(|a| e[a].abs_diff(o[a])).sum();
                        if d == 1 && s < 4 {
                            tet[s] = v(*e);
                            s += 1;
                        }
                    }
                    tets.push(positive(&pts, tet));
                }
            }
        }
    }
    TetMesh::from_tets(pts, tets)
}
