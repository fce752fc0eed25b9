//! The cells the renderer draws: any mesh of convex polyhedra with planar faces.
//!
//! The meshes themselves are geom's: [`TetMesh`] and the convex-cell mesh [`CellMesh`]
//! (tetrahedra, or the boxes of a rectilinear lattice), the same type the order crate sorts.
//! [`ConvexCells`] is how the renderer reads them: vertex positions, the vertex ids of each
//! cell, the cell's faces as lists of local vertex slots (counter-clockwise seen from outside)
//! and the scalar field inside the cell ([`CellField`]). Tetrahedra carry the unique linear
//! interpolant (paper §4); axis-aligned boxes (the paper's 4096-cube test, NRRD and VTK
//! lattices) carry the trilinear interpolant, evaluated exactly at a ray's entry and exit
//! points and taken as linear in between, as the paper does for general polyhedra.
//!
//! [`face_plane`] turns a face into the outward plane the rasterizer uses. It is computed
//! from the face's vertices in a *canonical* order (starting at the smallest vertex id), so the
//! two cells sharing a face get bit-for-bit opposite planes: that is what makes shared faces
//! seamless (see [`crate::raster`]).

use tetcloud_geom::cells::CellShapes;
use tetcloud_geom::{simplex::plane_through, CellMesh, DVec3, TetMesh};

use tetcloud_geom::simplex::{polygon_normal, tet_gradient};

/// The scalar field inside one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CellField {
    /// `f(x) = value + gradient·(x − origin)`.
    Linear {
        /// A point where `f = value` (a vertex of the cell).
        origin: DVec3,
        /// `f(origin)`.
        value: f64,
        /// `∇f`.
        gradient: DVec3,
    },
    /// Trilinear on the box `[lo, hi]`, corner values in VTK hexahedron order (corner 0 at
    /// `lo`, corner 6 at `hi`; see `tetcloud_geom::cells::LatticeCells`).
    Trilinear {
        /// Minimum corner.
        lo: DVec3,
        /// Maximum corner.
        hi: DVec3,
        /// Corner values.
        values: [f64; 8],
    },
}

impl CellField {
    /// `f` at `x`.
    #[must_use]
    #[inline]
    pub fn eval(&self, x: DVec3) -> f64 {
        match *self {
            CellField::Linear {
                origin,
                value,
                gradient,
            } => value + gradient.dot(x - origin),
            CellField::Trilinear { lo, hi, values: v } => {
                let r = ((x - lo) / (hi - lo)).clamp(DVec3::ZERO, DVec3::ONE);
                let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
                let z0 = lerp(lerp(v[0], v[1], r.x), lerp(v[3], v[2], r.x), r.y);
                let z1 = lerp(lerp(v[4], v[5], r.x), lerp(v[7], v[6], r.x), r.y);
                lerp(z0, z1, r.z)
            }
        }
    }
}

/// A mesh of convex cells with planar faces, as the renderer consumes it.
pub trait ConvexCells: Sync {
    /// Number of cells.
    fn num_cells(&self) -> usize;
    /// Vertex positions.
    fn points(&self) -> &[DVec3];
    /// Vertex ids of `cell`.
    fn cell_vertices(&self, cell: usize) -> &[u32];
    /// Faces of `cell` as local vertex slots into [`ConvexCells::cell_vertices`], each
    /// counter-clockwise seen from outside (right-hand normal pointing out).
    fn cell_faces(&self, cell: usize) -> &'static [&'static [usize]];
    /// The field inside `cell`, given per-vertex values.
    fn cell_field(&self, cell: usize, values: &[f64]) -> CellField;
    /// `cell` as five tetrahedra (central one first, each positively oriented) when it holds
    /// a contour surface (paper §5): for boxes the odd/even rule, which splits every shared
    /// face along the same diagonal in both boxes. `None` for cells that are not split.
    fn split_tets(&self, _cell: usize) -> Option<[[u32; 4]; 5]> {
        None
    }
    /// Whether the mesh can be drawn at all; the reason if not (checked once per frame).
    fn drawable(&self) -> Result<(), &'static str> {
        Ok(())
    }
}

/// Tetrahedron faces as slices (geom's `FACE_VERTICES`, outward for positive tets).
pub(crate) use tetcloud_geom::cells::TET_FACES;

impl ConvexCells for TetMesh {
    fn num_cells(&self) -> usize {
        self.tets.len()
    }
    fn points(&self) -> &[DVec3] {
        &self.points
    }
    fn cell_vertices(&self, cell: usize) -> &[u32] {
        &self.tets[cell]
    }
    fn cell_faces(&self, _cell: usize) -> &'static [&'static [usize]] {
        TET_FACES
    }
    fn cell_field(&self, cell: usize, values: &[f64]) -> CellField {
        let ids = self.tets[cell];
        let p = ids.map(|v| self.points[v as usize]);
        let f = ids.map(|v| values[v as usize]);
        CellField::Linear {
            origin: p[0],
            value: f[0],
            gradient: tet_gradient(p, f).unwrap_or(DVec3::ZERO),
        }
    }
}

impl ConvexCells for CellMesh {
    fn num_cells(&self) -> usize {
        CellMesh::num_cells(self)
    }
    fn points(&self) -> &[DVec3] {
        CellMesh::points(self)
    }
    fn cell_vertices(&self, cell: usize) -> &[u32] {
        CellMesh::cell_vertices(self, cell)
    }
    fn cell_faces(&self, cell: usize) -> &'static [&'static [usize]] {
        self.cell_local_faces(cell)
    }
    fn split_tets(&self, cell: usize) -> Option<[[u32; 4]; 5]> {
        Some(self.lattice_cells()?.five_tets(cell))
    }
    fn cell_field(&self, cell: usize, values: &[f64]) -> CellField {
        let v = CellMesh::cell_vertices(self, cell);
        let p = |s: usize| CellMesh::points(self)[v[s] as usize];
        match v.len() {
            4 => {
                let ids = [v[0], v[1], v[2], v[3]];
                let f = ids.map(|i| values[i as usize]);
                CellField::Linear {
                    origin: p(0),
                    value: f[0],
                    gradient: tet_gradient([p(0), p(1), p(2), p(3)], f).unwrap_or(DVec3::ZERO),
                }
            }
            8 => CellField::Trilinear {
                lo: p(0),
                hi: p(6),
                values: std::array::from_fn(|s| values[v[s] as usize]),
            },
            // A mesh known by its faces only: rejected by `drawable` before any drawing.
            _ => CellField::Linear {
                origin: DVec3::ZERO,
                value: 0.0,
                gradient: DVec3::ZERO,
            },
        }
    }
    fn drawable(&self) -> Result<(), &'static str> {
        match self.shapes() {
            CellShapes::FacesOnly => Err(
                "the mesh's cells are known by their faces only (split a curvilinear grid into \
                 tetrahedra to draw it)",
            ),
            CellShapes::Tetrahedra(_) | CellShapes::Lattice(_) => Ok(()),
        }
    }
}

/// The outward plane of a face: inside is `normal·x ≤ offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FacePlane {
    /// Outward normal (not normalized).
    pub normal: DVec3,
    /// Plane offset.
    pub offset: f64,
    /// Whether the canonical orientation is the outward one.
    pub canonical_outward: bool,
}

/// The most vertices of a face [`face_plane`] takes (more are ignored).
pub const MAX_FACE_VERTICES: usize = 16;

/// The outward plane of the face with global vertex ids `ids` (outward order), computed in
/// the canonical order so that a shared face gives bitwise-opposite planes in its two cells.
#[must_use]
pub fn face_plane(points: &[DVec3], ids: &[u32]) -> FacePlane {
    let k = ids.len();
    let start = (0..k).min_by_key(|&i| ids[i]).unwrap_or(0);
    let next = ids[(start + 1) % k];
    let prev = ids[(start + k - 1) % k];
    // Walk towards the smaller neighbour; the walk is the outward order iff next < prev.
    let forward = next < prev;
    let at = |s: usize| {
        let idx = if forward {
            (start + s) % k
        } else {
            (start + k - s) % k
        };
        points[ids[idx] as usize]
    };
    let (n, off) = if k == 3 {
        plane_through(at(0), at(1), at(2))
    } else {
        // On the stack: this runs for every face of every cell in every tile it touches.
        let mut poly = [DVec3::ZERO; MAX_FACE_VERTICES];
        let k = k.min(MAX_FACE_VERTICES);
        for (s, p) in poly[..k].iter_mut().enumerate() {
            *p = at(s);
        }
        let n = polygon_normal(&poly[..k]);
        (n, n.dot(poly[0]))
    };
    if forward {
        FacePlane {
            normal: n,
            offset: off,
            canonical_outward: true,
        }
    } else {
        FacePlane {
            normal: -n,
            offset: -off,
            canonical_outward: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_face_planes_are_bitwise_opposite() {
        let pts = vec![
            DVec3::new(0.1, 0.2, 0.3),
            DVec3::new(1.3, 0.1, 0.2),
            DVec3::new(0.2, 1.7, 0.1),
            DVec3::new(0.4, 0.3, 1.9),
            DVec3::new(0.9, 0.8, -1.1),
        ];
        // The face (1, 2, 3) seen from both sides, in several rotations.
        let a = face_plane(&pts, &[1, 2, 3]);
        for ids in [[3u32, 2, 1], [2, 1, 3], [1, 3, 2]] {
            let b = face_plane(&pts, &ids);
            assert_eq!(a.normal, -b.normal);
            assert_eq!(a.offset, -b.offset);
            assert_ne!(a.canonical_outward, b.canonical_outward);
        }
        let quad = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        let q1 = face_plane(&quad, &[0, 1, 2, 3]);
        let q2 = face_plane(&quad, &[2, 1, 0, 3]);
        assert_eq!(q1.normal, -q2.normal);
        assert!(q1.normal.z > 0.0);
    }

    #[test]
    fn box_faces_point_outward_and_field_is_trilinear() {
        // Axis y decreasing: corner 0 is still the box's minimum corner.
        let l = CellMesh::lattice([vec![0.0, 2.0], vec![1.0, 0.0], vec![0.0, 3.0]]).unwrap();
        let verts = ConvexCells::cell_vertices(&l, 0);
        let centre = DVec3::new(1.0, 0.5, 1.5);
        for f in ConvexCells::cell_faces(&l, 0) {
            let ids: Vec<u32> = f.iter().map(|&s| verts[s]).collect();
            let p = face_plane(ConvexCells::points(&l), &ids);
            assert!(p.normal.dot(centre) < p.offset);
        }
        let values: Vec<f64> = ConvexCells::points(&l)
            .iter()
            .map(|p| p.x + 2.0 * p.y - p.z + 0.5 * p.x * p.y)
            .collect();
        let fld = l.cell_field(0, &values);
        let x = DVec3::new(0.3, 0.7, 2.0);
        assert!((fld.eval(x) - (x.x + 2.0 * x.y - x.z + 0.5 * x.x * x.y)).abs() < 1e-14);
        assert!(l.drawable().is_ok());
    }

    #[test]
    fn meshes_known_by_faces_only_are_not_drawable() {
        let pts: Vec<DVec3> = (0..8)
            .map(|n| DVec3::new((n % 2) as f64, ((n / 2) % 2) as f64, (n / 4) as f64))
            .collect();
        let grid = CellMesh::hex_grid([2, 2, 2], pts).unwrap();
        assert!(grid.drawable().is_err());
    }
}
