//! Gap constraints: what a non-convex mesh needs beyond its faces to be ordered for one
//! camera (XMPVO-style; Silva, Mitchell & Williams 1998).
//!
//! MPVO orders cells across shared faces only. In a convex mesh that is enough, because a
//! ray stays inside the mesh from where it enters to where it leaves. In a non-convex one
//! (holes, concave boundary, several pieces) a ray can leave the mesh through a boundary face
//! and enter it again farther on; nothing in the faces says that the cell it left comes
//! before the cell it entered, and MPVO alone can draw them the wrong way round.
//!
//! [`gap_constraints`] casts the camera's own pixel rays (those the renderer integrates:
//! pass the supersampled camera when rendering with `samples > 1`) against the mesh's
//! boundary faces, and for every ray records "each cell the ray left before this entry
//! precedes the cell it enters here". With these constraints and the face constraints,
//! every drawn ray meets its cells in order (`tetcloud_order::Mpvo::order_with_constraints`).
//!
//! Hits are found with a tolerance of a few ulps on the barycentric coordinates, so a ray
//! through an edge or a vertex where boundary faces meet sees all of them: a near-miss only
//! adds the constraint of a neighbouring ray through that edge, which any correct order obeys
//! anyway, while a missed hit could leave a pair unordered. At equal ray parameters exits
//! sort before entries (pieces touching across a gap of zero length).

use rayon::prelude::*;
use tetcloud_geom::{CellMesh, DVec3};

use crate::camera::Camera;
use crate::raster::{screen_bounds, PixelRect};

/// Relative tolerance on barycentric coordinates (see the module docs).
const TOLERANCE: f64 = 1e-12;

/// What [`gap_constraints`] found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GapConstraints {
    /// `[front, back]` cell pairs: `front` must precede `back` front to back. Sorted, without
    /// duplicates.
    pub pairs: Vec<[u32; 2]>,
    /// Boundary faces cast against.
    pub boundary_faces: usize,
    /// Ray–face hits found.
    pub hits: u64,
}

/// A boundary triangle: its corners, the cell behind it, and its screen bounds.
struct Triangle {
    p: [DVec3; 3],
    cell: u32,
    rect: PixelRect,
}

/// One ray's crossing of the boundary: its parameter, the cell, and whether the ray enters it.
#[derive(Clone, Copy, Debug)]
struct Hit {
    column: u32,
    t: f64,
    cell: u32,
    entering: bool,
}

/// The gap constraints of `mesh` for the pixel rays of `camera` (see the module docs). Empty
/// for a mesh without boundary faces or whose rays never re-enter it.
///
/// ```
/// use tetcloud_geom::{CellMesh, DVec3, TetMesh};
/// use tetcloud_render::{gap_constraints, Camera, Projection};
/// // Two tetrahedra apart along x: rays along +x leave the first and enter the second.
/// let p = vec![
///     DVec3::ZERO, DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 0.3, 0.3),
///     DVec3::new(3.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 0.0), DVec3::new(3.0, 0.0, 1.0), DVec3::new(2.0, 0.3, 0.3),
/// ];
/// let mesh = TetMesh::from_tets(p, vec![[0, 1, 2, 3], [4, 6, 5, 7]]);
/// let cells = CellMesh::from_tet_mesh(&mesh).unwrap();
/// let cam = Camera::new(DVec3::new(-5.0, 0.3, 0.3), DVec3::new(0.0, 0.3, 0.3), DVec3::Z,
///     Projection::Perspective { fov_y_degrees: 20.0 }, 32, 32).unwrap();
/// assert_eq!(gap_constraints(&cells, &cam).pairs, vec![[0, 1]]);
/// ```
#[must_use]
pub fn gap_constraints(mesh: &CellMesh, camera: &Camera) -> GapConstraints {
    let points = mesh.points();
    let boundary = mesh.boundary_faces();
    let mut triangles = Vec::new();
    for &f in &boundary {
        let vs = mesh.face_vertices(f as usize);
        let cell = mesh.face_cells(f as usize)[0];
        for k in 1..vs.len().saturating_sub(1) {
            let p = [vs[0], vs[k], vs[k + 1]].map(|v| points[v as usize]);
            let cam = p.map(|q| camera.world_to_camera(q));
            if let Some(rect) = screen_bounds(camera, &cam) {
                triangles.push(Triangle { p, cell, rect });
            }
        }
    }
    let height = camera.height() as usize;
    let mut rows: Vec<Vec<u32>> = vec![Vec::new(); height];
    for (k, tri) in triangles.iter().enumerate() {
        for row in &mut rows[tri.rect.y0 as usize..tri.rect.y1 as usize] {
            row.push(k as u32);
        }
    }
    let per_row: Vec<(Vec<[u32; 2]>, u64)> = rows
        .par_iter()
        .enumerate()
        .map(|(j, tris)| row_constraints(camera, &triangles, tris, j as u32))
        .collect();
    let hits = per_row.iter().map(|(_, h)| h).sum();
    let mut pairs: Vec<[u32; 2]> = per_row.into_iter().flat_map(|(p, _)| p).collect();
    pairs.par_sort_unstable();
    pairs.dedup();
    GapConstraints {
        pairs,
        boundary_faces: boundary.len(),
        hits,
    }
}

/// The constraints of the rays of row `j`, and the number of hits.
fn row_constraints(
    camera: &Camera,
    triangles: &[Triangle],
    tris: &[u32],
    j: u32,
) -> (Vec<[u32; 2]>, u64) {
    let mut hits: Vec<Hit> = Vec::new();
    for &k in tris {
        let tri = &triangles[k as usize];
        for i in tri.rect.x0..tri.rect.x1 {
            let ray = camera.ray(i, j);
            if let Some((t, entering)) = intersect(ray.origin, ray.direction, &tri.p) {
                hits.push(Hit {
                    column: i,
                    t,
                    cell: tri.cell,
                    entering,
                });
            }
        }
    }
    hits.sort_unstable_by(|a, b| {
        (a.column, a.t, a.entering)
            .partial_cmp(&(b.column, b.t, b.entering))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut pairs = Vec::new();
    let mut exits: Vec<u32> = Vec::new();
    for (q, h) in hits.iter().enumerate() {
        if q > 0 && hits[q - 1].column != h.column {
            exits.clear();
        }
        if h.entering {
            pairs.extend(exits.iter().filter(|&&e| e != h.cell).map(|&e| [e, h.cell]));
            exits.clear();
        } else {
            exits.push(h.cell);
        }
    }
    (pairs, hits.len() as u64)
}

/// The ray parameter `t ≥ 0` where `origin + t·dir` meets triangle `p` (with the module's
/// tolerance), and whether the ray enters the cell behind it (the triangle's right-hand
/// normal points out of the cell, so entering means `dir · normal < 0`).
fn intersect(origin: DVec3, dir: DVec3, p: &[DVec3; 3]) -> Option<(f64, bool)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let h = dir.cross(e2);
    let det = e1.dot(h);
    if det == 0.0 || !det.is_finite() {
        return None; // seen edge-on: the neighbouring faces carry the crossing
    }
    let s = origin - p[0];
    let u = s.dot(h) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let tol = -TOLERANCE;
    if u < tol || v < tol || u + v > 1.0 + TOLERANCE {
        return None;
    }
    let t = e2.dot(q) / det;
    if t < 0.0 {
        return None;
    }
    let normal = e1.cross(e2);
    Some((t, dir.dot(normal) < 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intersect_reports_entry_and_exit() {
        let p = [DVec3::ZERO, DVec3::Y, DVec3::Z]; // normal +x
        let (t, entering) = intersect(DVec3::new(-2.0, 0.2, 0.2), DVec3::X, &p).unwrap();
        assert!((t - 2.0).abs() < 1e-15 && !entering);
        let (_, entering) = intersect(DVec3::new(2.0, 0.2, 0.2), -DVec3::X, &p).unwrap();
        assert!(entering);
        assert!(
            intersect(DVec3::new(2.0, 0.2, 0.2), DVec3::X, &p).is_none(),
            "behind"
        );
        assert!(
            intersect(DVec3::new(-2.0, 0.8, 0.8), DVec3::X, &p).is_none(),
            "outside"
        );
        // On an edge: found (the tolerance).
        assert!(intersect(DVec3::new(-2.0, 0.5, 0.5), DVec3::X, &p).is_some());
    }
}
