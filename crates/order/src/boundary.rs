//! Is the mesh's boundary convex? MPVO's correctness rests on it.
//!
//! MPVO (paper §7) only orders *adjacent* cells. That suffices when "if one cell hides another,
//! there is a sequence of pairwise adjacent cells connecting them", which holds for a convex
//! mesh without holes. With a concave boundary, a cavity or several components, a ray can leave
//! the mesh and re-enter it, and cells that are not connected through faces hide one another;
//! no face test sees that, so MPVO's order can be wrong without any cycle showing.
//!
//! The check is exact and local: a closed, connected boundary surface that is convex at every
//! edge bounds a convex body (Tietze–Nakajima). So the report counts, over the boundary faces:
//!
//! * *reflex edges*: an edge shared by two boundary faces where a vertex of one lies strictly
//!   outside the other's (outward) plane, by exact `orient3d`;
//! * *non-manifold edges*: edges used by other than exactly two boundary faces (an open or
//!   pinched boundary);
//! * *components*: connected pieces of the boundary surface (more than one means a cavity or
//!   several bodies).

use rayon::prelude::*;
use tetcloud_geom::{orient3d, Orientation};

use crate::CellMesh;

/// Reflex edges kept by [`BoundaryReport::reflex_edges`]; the count is always exact.
pub const MAX_REPORTED_EDGES: usize = 16;

/// What [`boundary_report`] found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BoundaryReport {
    /// Number of boundary faces.
    pub boundary_faces: usize,
    /// Number of reflex (concave) boundary edges.
    pub num_reflex_edges: usize,
    /// The first few reflex edges, as vertex pairs.
    pub reflex_edges: Vec<[u32; 2]>,
    /// Boundary edges not shared by exactly two boundary faces.
    pub non_manifold_edges: usize,
    /// Connected components of the boundary surface.
    pub components: usize,
}

impl BoundaryReport {
    /// Whether the boundary is a single closed surface, convex at every edge (so MPVO's
    /// adjacency-only order is a true visibility order).
    #[must_use]
    pub fn is_convex(&self) -> bool {
        self.num_reflex_edges == 0 && self.non_manifold_edges == 0 && self.components <= 1
    }
}

impl std::fmt::Display for BoundaryReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} boundary faces, {} reflex edges",
            self.boundary_faces, self.num_reflex_edges
        )?;
        if let Some(e) = self.reflex_edges.first() {
            write!(f, " (first between vertices {} and {})", e[0], e[1])?;
        }
        write!(
            f,
            ", {} non-manifold edges, {} boundary components",
            self.non_manifold_edges, self.components
        )
    }
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

/// Checks the boundary of `mesh` exactly (see the module docs).
///
/// ```
/// use tetcloud_geom::DVec3;
/// use tetcloud_order::{boundary_report, CellMesh};
/// let pts: Vec<DVec3> = (0..27)
///     .map(|n| DVec3::new((n % 3) as f64, ((n / 3) % 3) as f64, (n / 9) as f64))
///     .collect();
/// let grid = CellMesh::hex_grid([3, 3, 3], pts).unwrap();
/// assert!(boundary_report(&grid).is_convex());
/// ```
#[must_use]
pub fn boundary_report(mesh: &CellMesh) -> BoundaryReport {
    let faces = mesh.boundary_faces();
    // (low vertex, high vertex, boundary-face slot) for every boundary edge.
    let mut edges: Vec<(u32, u32, u32)> = faces
        .par_iter()
        .enumerate()
        .flat_map_iter(|(slot, &f)| {
            let vs = mesh.face_vertices(f as usize);
            (0..vs.len()).map(move |k| {
                let (a, b) = (vs[k], vs[(k + 1) % vs.len()]);
                (a.min(b), a.max(b), slot as u32)
            })
        })
        .collect();
    edges.par_sort_unstable();
    let mut parent: Vec<u32> = (0..faces.len() as u32).collect();
    let mut report = BoundaryReport {
        boundary_faces: faces.len(),
        ..BoundaryReport::default()
    };
    let mut start = 0;
    while start < edges.len() {
        let mut end = start + 1;
        while end < edges.len() && edges[end].0 == edges[start].0 && edges[end].1 == edges[start].1
        {
            end += 1;
        }
        if end - start != 2 {
            report.non_manifold_edges += 1;
        } else {
            let (s1, s2) = (edges[start].2, edges[start + 1].2);
            let (r1, r2) = (find(&mut parent, s1), find(&mut parent, s2));
            if r1 != r2 {
                parent[r1 as usize] = r2;
            }
            let (f1, f2) = (faces[s1 as usize] as usize, faces[s2 as usize] as usize);
            if is_reflex(mesh, f1, f2) || is_reflex(mesh, f2, f1) {
                report.num_reflex_edges += 1;
                if report.reflex_edges.len() < MAX_REPORTED_EDGES {
                    report.reflex_edges.push([edges[start].0, edges[start].1]);
                }
            }
        }
        start = end;
    }
    report.components = (0..faces.len() as u32)
        .filter(|&s| find(&mut parent, s) == s)
        .count();
    report
}

/// Whether a vertex of face `g` lies strictly outside the outward plane of face `f`.
fn is_reflex(mesh: &CellMesh, f: usize, g: usize) -> bool {
    let Some([a, b, c]) = mesh.face_triangle(f) else {
        return false;
    };
    mesh.face_vertices(g)
        .iter()
        .any(|&v| orient3d(a, b, c, mesh.points()[v as usize]) == Orientation::Positive)
}
