//! Brute-force validators, public so that tests and users can check any mesh.
//!
//! [`check_topology`] checks the combinatorics and orientation; [`check_delaunay`] checks the
//! empty-sphere property and that the mesh covers exactly the convex hull. Both are exact
//! where a decision is made (`orient3d`, `insphere`); the volume identity is a float check
//! with a tolerance relative to the summed absolute volumes.

use std::collections::HashMap;

use tetcloud_geom::NO_NEIGHBOR;
use tetcloud_geom::{insphere, orient3d, simplex::signed_volume, Orientation, SphereSide, TetMesh};

/// A violated property, with the cells involved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValidationError {
    /// A tetrahedron references a vertex that does not exist, or the same vertex twice.
    #[error("tetrahedron {tet} has invalid vertices {vertices:?}")]
    BadVertices {
        /// The tetrahedron.
        tet: usize,
        /// Its vertex ids.
        vertices: [u32; 4],
    },
    /// A vertex belongs to no tetrahedron.
    #[error("vertex {vertex} belongs to no tetrahedron")]
    UnusedVertex {
        /// The vertex.
        vertex: usize,
    },
    /// Adjacency is not symmetric or the shared face does not match.
    #[error("tetrahedron {tet} face {face} names neighbour {neighbor}, which does not share that face back")]
    Asymmetric {
        /// The tetrahedron.
        tet: usize,
        /// Its face.
        face: usize,
        /// The named neighbour.
        neighbor: u32,
    },
    /// A tetrahedron is flat or negatively oriented (exact).
    #[error("tetrahedron {tet} is {orientation:?}ly oriented")]
    NotPositive {
        /// The tetrahedron.
        tet: usize,
        /// Its exact orientation.
        orientation: Orientation,
    },
    /// Euler's relation fails for the mesh or its boundary.
    #[error("Euler characteristic is {found} for the {what}, expected {expected}")]
    Euler {
        /// "mesh" or "boundary".
        what: &'static str,
        /// Computed characteristic.
        found: i64,
        /// Expected value.
        expected: i64,
    },
    /// A vertex of a neighbour lies strictly inside a tetrahedron's circumsphere.
    #[error("vertex {vertex} lies strictly inside the circumsphere of tetrahedron {tet}")]
    NotDelaunay {
        /// The tetrahedron.
        tet: usize,
        /// The offending vertex.
        vertex: u32,
    },
    /// The boundary is not convex at an edge.
    #[error("the boundary is not convex: vertex {vertex} is outside the plane of hull face {face} of tetrahedron {tet}")]
    NotConvex {
        /// The tetrahedron.
        tet: usize,
        /// Its hull face.
        face: usize,
        /// The vertex beyond it.
        vertex: u32,
    },
    /// The tetrahedra's volumes do not add up to the volume the boundary encloses.
    #[error("the tetrahedra's volumes sum to {tets}, but the boundary encloses {hull}")]
    Volume {
        /// Sum of tetrahedron volumes.
        tets: f64,
        /// Volume enclosed by the boundary faces.
        hull: f64,
    },
}

fn sorted_face(mesh: &TetMesh, t: usize, i: usize) -> [u32; 3] {
    let mut f = mesh.face_vertices(t, i);
    f.sort_unstable();
    f
}

/// Checks vertex ids, symmetric adjacency with matching faces, exact positive orientation,
/// that every vertex is used, and Euler's relation for the mesh (a 3-ball: V − E + F − T = 1)
/// and its boundary (a 2-sphere: V − E + F = 2).
///
/// # Errors
/// The first violation found.
pub fn check_topology(mesh: &TetMesh) -> Result<(), ValidationError> {
    let nv = mesh.num_vertices();
    let mut used = vec![false; nv];
    for (t, v) in mesh.tets.iter().enumerate() {
        let distinct = (0..4).all(|i| (i + 1..4).all(|j| v[i] != v[j]));
        if !distinct || v.iter().any(|&w| w as usize >= nv) {
            return Err(ValidationError::BadVertices {
                tet: t,
                vertices: *v,
            });
        }
        for &w in v {
            used[w as usize] = true;
        }
        let p = mesh.tet_points(t);
        let o = orient3d(p[0], p[1], p[2], p[3]);
        if o != Orientation::Positive {
            return Err(ValidationError::NotPositive {
                tet: t,
                orientation: o,
            });
        }
        for i in 0..4 {
            let n = mesh.neighbors[t][i];
            if n == NO_NEIGHBOR {
                continue;
            }
            let ok = (n as usize) < mesh.num_tets()
                && mesh
                    .back_face(n as usize, t)
                    .is_some_and(|j| sorted_face(mesh, n as usize, j) == sorted_face(mesh, t, i));
            if !ok {
                return Err(ValidationError::Asymmetric {
                    tet: t,
                    face: i,
                    neighbor: n,
                });
            }
        }
    }
    if let Some(vertex) = used.iter().position(|&u| !u) {
        return Err(ValidationError::UnusedVertex { vertex });
    }
    let mut edges = std::collections::HashSet::with_capacity(mesh.num_tets() * 2);
    let mut boundary_faces = 0i64;
    let mut boundary_edges = std::collections::HashSet::new();
    let mut boundary_vertices = std::collections::HashSet::new();
    for (t, v) in mesh.tets.iter().enumerate() {
        for i in 0..4 {
            for j in i + 1..4 {
                edges.insert((v[i].min(v[j]), v[i].max(v[j])));
            }
            if mesh.neighbors[t][i] == NO_NEIGHBOR {
                boundary_faces += 1;
                let f = sorted_face(mesh, t, i);
                boundary_edges.extend([(f[0], f[1]), (f[0], f[2]), (f[1], f[2])]);
                boundary_vertices.extend(f);
            }
        }
    }
    let nt = mesh.num_tets() as i64;
    let faces = (4 * nt + boundary_faces) / 2;
    let chi = nv as i64 - edges.len() as i64 + faces - nt;
    if chi != 1 {
        return Err(ValidationError::Euler {
            what: "mesh",
            found: chi,
            expected: 1,
        });
    }
    let chi_b = boundary_vertices.len() as i64 - boundary_edges.len() as i64 + boundary_faces;
    if chi_b != 2 {
        return Err(ValidationError::Euler {
            what: "boundary",
            found: chi_b,
            expected: 2,
        });
    }
    Ok(())
}

/// Checks the Delaunay property and that the mesh fills exactly its convex hull:
///
/// * every interior face is locally Delaunay: the neighbour's far vertex is not strictly
///   inside the circumsphere (exact `insphere`); for a triangulation of a convex domain this
///   implies that no vertex is strictly inside any circumsphere (Delaunay's lemma);
/// * the boundary is locally convex at every edge (exact `orient3d`), so, being a closed
///   surface, it bounds a convex body;
/// * the tetrahedra's volumes sum to the volume the boundary encloses (no overlap).
///
/// Run [`check_topology`] first: this function assumes valid adjacency.
///
/// # Errors
/// The first violation found.
pub fn check_delaunay(mesh: &TetMesh) -> Result<(), ValidationError> {
    let mut hull_edges: HashMap<(u32, u32), Vec<(usize, usize)>> = HashMap::new();
    for t in 0..mesh.num_tets() {
        let p = mesh.tet_points(t);
        for i in 0..4 {
            let n = mesh.neighbors[t][i];
            if n == NO_NEIGHBOR {
                let f = mesh.face_vertices(t, i);
                for k in 0..3 {
                    let (a, b) = (f[k], f[(k + 1) % 3]);
                    hull_edges
                        .entry((a.min(b), a.max(b)))
                        .or_default()
                        .push((t, i));
                }
                continue;
            }
            let j = mesh.back_face(n as usize, t).unwrap_or(0);
            let far = mesh.tets[n as usize][j];
            let q = mesh.points[far as usize];
            if insphere(p[0], p[1], p[2], p[3], q) == SphereSide::Inside {
                return Err(ValidationError::NotDelaunay {
                    tet: t,
                    vertex: far,
                });
            }
        }
    }
    for faces in hull_edges.values() {
        for &(t, i) in faces {
            for &(u, k) in faces {
                let f = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
                let g = mesh.face_vertices(u, k);
                for &w in &g {
                    if orient3d(f[0], f[1], f[2], mesh.points[w as usize]) == Orientation::Positive
                    {
                        return Err(ValidationError::NotConvex {
                            tet: t,
                            face: i,
                            vertex: w,
                        });
                    }
                }
            }
        }
    }
    // The volume identity in floating point. Each tetrahedron's volume comes from its own
    // edge vectors, each boundary face's cone from the centroid as `f0 · (e1 × e2)` with the
    // edges taken from the points, so every term is a triple product of vectors rounded
    // once. Its rounding error is a small multiple of ε times the product of the three
    // vectors' lengths, and the tolerance is 1e-9 times the sum of those products: a missing
    // or doubled cell of ordinary shape shows, while nearly flat cells far from the origin
    // (coordinates at 1e8), whose float volumes are noise, do not raise false alarms (the
    // exact orientation and sphere tests above still cover them).
    let origin =
        mesh.points.iter().copied().sum::<tetcloud_geom::DVec3>() / mesh.points.len().max(1) as f64;
    let mut tets = 0.0;
    let mut scale = 0.0;
    for t in 0..mesh.num_tets() {
        let p = mesh.tet_points(t);
        tets += signed_volume(p);
        scale += (p[1] - p[0]).length() * (p[2] - p[0]).length() * (p[3] - p[0]).length() / 6.0;
    }
    let mut hull = 0.0;
    for t in 0..mesh.num_tets() {
        for i in 0..4 {
            if mesh.neighbors[t][i] == NO_NEIGHBOR {
                let f = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
                let (f0, e1, e2) = (f[0] - origin, f[1] - f[0], f[2] - f[0]);
                // Outward face with the origin behind it: the cone has positive volume.
                hull += f0.dot(e1.cross(e2)) / 6.0;
                scale += f0.length() * e1.length() * e2.length() / 6.0;
            }
        }
    }
    if (tets - hull).abs() > 1e-9 * scale {
        return Err(ValidationError::Volume { tets, hull });
    }
    Ok(())
}
