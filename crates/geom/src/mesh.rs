//! [`TetMesh`]: the tetrahedral mesh shared by all tetcloud crates.
//!
//! Flat index arrays (as in geogram): 16 bytes of vertex ids and 16 bytes of neighbour ids per
//! tetrahedron. Face `i` of a tetrahedron is the triangle opposite its vertex `i`;
//! `neighbors[t][i]` is the tetrahedron across that face, or [`NO_NEIGHBOR`] on the hull.
//! Every tetrahedron is positively oriented (see [`crate::orient3d`]).

use glam::DVec3;

/// Marker in [`TetMesh::neighbors`] for a face on the boundary of the mesh.
pub const NO_NEIGHBOR: u32 = u32::MAX;

/// A tetrahedral mesh with face adjacency.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TetMesh {
    /// Vertex positions.
    pub points: Vec<DVec3>,
    /// Vertex ids of each tetrahedron, positively oriented.
    pub tets: Vec<[u32; 4]>,
    /// `neighbors[t][i]`: the tetrahedron across the face opposite `tets[t][i]`, or
    /// [`NO_NEIGHBOR`].
    pub neighbors: Vec<[u32; 4]>,
}

/// The vertex slots of face `i` of a tetrahedron, ordered so that the face's right-hand
/// normal points *out of* the tetrahedron when the tetrahedron is positive.
pub const FACE_VERTICES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

impl TetMesh {
    /// A mesh from points and tetrahedra (as read from a file), with the face adjacency
    /// rebuilt by matching faces. A face shared by more than two tetrahedra (a broken mesh)
    /// keeps the first pairing; validators report the rest.
    ///
    /// ```
    /// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
    /// let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
    /// let m = TetMesh::from_tets(p, vec![[0, 1, 2, 3], [1, 2, 3, 4]]);
    /// assert_eq!(m.neighbors[0], [1, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR]);
    /// ```
    #[must_use]
    pub fn from_tets(points: Vec<DVec3>, tets: Vec<[u32; 4]>) -> Self {
        let mut open: std::collections::HashMap<[u32; 3], (u32, usize)> =
            std::collections::HashMap::with_capacity(tets.len() * 2);
        let mut neighbors = vec![[NO_NEIGHBOR; 4]; tets.len()];
        for (t, v) in tets.iter().enumerate() {
            for (i, face) in FACE_VERTICES.iter().enumerate() {
                let mut f = face.map(|k| v[k]);
                f.sort_unstable();
                match open.remove(&f) {
                    Some((u, j)) => {
                        neighbors[t][i] = u;
                        neighbors[u as usize][j] = t as u32;
                    }
                    None => {
                        open.insert(f, (t as u32, i));
                    }
                }
            }
        }
        TetMesh {
            points,
            tets,
            neighbors,
        }
    }

    /// Number of vertices.
    #[must_use]
    pub fn num_vertices(&self) -> usize {
        self.points.len()
    }

    /// Number of tetrahedra.
    #[must_use]
    pub fn num_tets(&self) -> usize {
        self.tets.len()
    }

    /// The four corner positions of tetrahedron `t`.
    #[must_use]
    #[inline]
    pub fn tet_points(&self, t: usize) -> [DVec3; 4] {
        self.tets[t].map(|v| self.points[v as usize])
    }

    /// Signed volume of tetrahedron `t` (positive for a valid mesh), in floating point.
    #[must_use]
    pub fn tet_volume(&self, t: usize) -> f64 {
        crate::simplex::signed_volume(self.tet_points(t))
    }

    /// The three vertex ids of face `face` of tetrahedron `t`, outward oriented.
    #[must_use]
    #[inline]
    pub fn face_vertices(&self, t: usize, face: usize) -> [u32; 3] {
        FACE_VERTICES[face].map(|k| self.tets[t][k])
    }

    /// The face of `neighbor` that is shared with `t`, if they are adjacent.
    #[must_use]
    #[inline]
    pub fn back_face(&self, neighbor: usize, t: usize) -> Option<usize> {
        self.neighbors[neighbor]
            .iter()
            .position(|&n| n as usize == t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{orient3d, Orientation};

    #[test]
    fn face_vertices_point_outward() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        for (i, f) in FACE_VERTICES.iter().enumerate() {
            // The opposite vertex is behind each outward face.
            assert_eq!(
                orient3d(p[f[0]], p[f[1]], p[f[2]], p[i]),
                Orientation::Negative
            );
        }
    }
}
