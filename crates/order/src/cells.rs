//! [`CellMesh`]: a mesh of convex polyhedral cells with face adjacency, the input of MPVO.
//!
//! Flat arrays, face-based: every face is stored once as a vertex loop with its two cells,
//! `[owner, neighbor]`, the loop oriented so that its right-hand normal points *out of* the
//! owner (towards the neighbour). Boundary faces have `neighbor == NO_CELL`. A cell's faces are
//! found through a CSR table built once. Tetrahedra ([`CellMesh::from_tet_mesh`]) and the
//! hexahedra of a structured or curvilinear grid ([`CellMesh::hex_grid`]) are two ways to fill
//! it; [`CellMeshBuilder`] takes any cells.
//!
//! A face's plane is that of its first non-degenerate fan triangle `(v0, vi, vi+1)`. For the
//! planar faces MPVO assumes, every non-degenerate fan triangle gives the same exact side.
//! Warped faces (curvilinear grids) may not; the order then follows the first triangle and
//! [`crate::MpvoOrder::warped_faces`] counts how often this happened.

use rayon::prelude::*;
use tetcloud_geom::{collinear, orient3d, DVec3, Orientation, TetMesh, NO_NEIGHBOR};

use crate::View;

/// Marker for "no cell" on the far side of a boundary face.
pub const NO_CELL: u32 = u32::MAX;

/// Why a cell mesh could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CellMeshError {
    /// A face has fewer than three vertices.
    #[error("face {face} has {len} vertices; a face needs at least 3")]
    ShortFace {
        /// The face.
        face: usize,
        /// Its vertex count.
        len: usize,
    },
    /// A face names a vertex that does not exist.
    #[error("face {face} names vertex {vertex}, but there are {num_vertices} vertices")]
    BadVertex {
        /// The face.
        face: usize,
        /// The vertex id.
        vertex: u32,
        /// Number of vertices.
        num_vertices: usize,
    },
    /// A face names a cell that does not exist, or the same cell on both sides.
    #[error("face {face} names cells {owner} and {neighbor}, but there are {num_cells} cells")]
    BadCell {
        /// The face.
        face: usize,
        /// Its owner.
        owner: u32,
        /// Its neighbour (or `NO_CELL`).
        neighbor: u32,
        /// Number of cells.
        num_cells: usize,
    },
    /// A point is NaN or infinite.
    #[error("vertex {vertex} is not finite")]
    NonFinitePoint {
        /// The vertex.
        vertex: u32,
    },
    /// A grid's point count does not match its dimensions.
    #[error("a {dims:?} grid needs {expected} points, but {got} were given")]
    GridSize {
        /// Vertices along x, y and z.
        dims: [usize; 3],
        /// Points needed.
        expected: usize,
        /// Points given.
        got: usize,
    },
    /// More than 2³¹ − 1 cells, or more faces or face vertices than 32-bit ids can name.
    #[error("the mesh is too large for 32-bit ids")]
    TooLarge,
}

/// Collects faces and builds a [`CellMesh`].
///
/// ```
/// use tetcloud_geom::DVec3;
/// use tetcloud_order::{CellMeshBuilder, NO_CELL};
/// // One tetrahedron as a cell with four outward faces.
/// let mut b = CellMeshBuilder::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z], 1);
/// for f in [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]] {
///     b.add_face(&f, 0, NO_CELL);
/// }
/// let mesh = b.build().unwrap();
/// assert_eq!(mesh.num_faces(), 4);
/// ```
#[derive(Clone, Debug, Default)]
pub struct CellMeshBuilder {
    points: Vec<DVec3>,
    num_cells: usize,
    face_offsets: Vec<u32>,
    face_vertices: Vec<u32>,
    face_cells: Vec<[u32; 2]>,
    too_large: bool,
}

impl CellMeshBuilder {
    /// A builder for `num_cells` cells over `points`.
    #[must_use]
    pub fn new(points: Vec<DVec3>, num_cells: usize) -> Self {
        CellMeshBuilder {
            points,
            num_cells,
            face_offsets: vec![0],
            ..Self::default()
        }
    }

    /// Adds a face: `vertices` is a loop whose right-hand normal points out of `owner` into
    /// `neighbor` (use [`NO_CELL`] for a boundary face). Checked by [`Self::build`].
    pub fn add_face(&mut self, vertices: &[u32], owner: u32, neighbor: u32) -> &mut Self {
        self.face_vertices.extend_from_slice(vertices);
        match u32::try_from(self.face_vertices.len()) {
            Ok(end) => self.face_offsets.push(end),
            Err(_) => {
                self.too_large = true;
                self.face_offsets.push(u32::MAX);
            }
        }
        self.face_cells.push([owner, neighbor]);
        self
    }

    /// Checks every id and point and builds the cell-to-face table.
    pub fn build(self) -> Result<CellMesh, CellMeshError> {
        if self.too_large || self.num_cells >= 1 << 31 || self.face_cells.len() >= u32::MAX as usize
        {
            return Err(CellMeshError::TooLarge);
        }
        if let Some(v) = self.points.iter().position(|p| !p.is_finite()) {
            return Err(CellMeshError::NonFinitePoint { vertex: v as u32 });
        }
        let (nv, nc) = (self.points.len(), self.num_cells);
        for (f, cells) in self.face_cells.iter().enumerate() {
            let vs = &self.face_vertices
                [self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize];
            if vs.len() < 3 {
                return Err(CellMeshError::ShortFace {
                    face: f,
                    len: vs.len(),
                });
            }
            if let Some(&v) = vs.iter().find(|&&v| v as usize >= nv) {
                return Err(CellMeshError::BadVertex {
                    face: f,
                    vertex: v,
                    num_vertices: nv,
                });
            }
            let [o, n] = *cells;
            if o as usize >= nc || (n != NO_CELL && (n as usize >= nc || n == o)) {
                return Err(CellMeshError::BadCell {
                    face: f,
                    owner: o,
                    neighbor: n,
                    num_cells: nc,
                });
            }
        }
        let mut counts = vec![0u32; nc + 1];
        for &[o, n] in &self.face_cells {
            counts[o as usize + 1] += 1;
            if n != NO_CELL {
                counts[n as usize + 1] += 1;
            }
        }
        for i in 0..nc {
            counts[i + 1] += counts[i];
        }
        let cell_offsets = counts;
        let mut fill = cell_offsets.clone();
        let mut cell_faces = vec![0u32; cell_offsets[nc] as usize];
        for (f, &[o, n]) in self.face_cells.iter().enumerate() {
            for c in [o, n] {
                if c != NO_CELL {
                    cell_faces[fill[c as usize] as usize] = f as u32;
                    fill[c as usize] += 1;
                }
            }
        }
        Ok(CellMesh {
            points: self.points,
            num_cells: nc,
            face_offsets: self.face_offsets,
            face_vertices: self.face_vertices,
            face_cells: self.face_cells,
            cell_offsets,
            cell_faces,
        })
    }
}

/// A mesh of convex cells with face adjacency (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct CellMesh {
    points: Vec<DVec3>,
    num_cells: usize,
    face_offsets: Vec<u32>,
    face_vertices: Vec<u32>,
    face_cells: Vec<[u32; 2]>,
    cell_offsets: Vec<u32>,
    cell_faces: Vec<u32>,
}

impl CellMesh {
    /// The tetrahedra of `mesh` as cells: each interior face once (owned by the lower tet
    /// index), each hull face as a boundary face.
    ///
    /// Panics never; errors if `mesh` has out-of-range ids or non-finite points.
    pub fn from_tet_mesh(mesh: &TetMesh) -> Result<CellMesh, CellMeshError> {
        let nt = mesh.tets.len();
        let mut b = CellMeshBuilder::new(mesh.points.clone(), nt);
        b.face_vertices.reserve(nt * 6 + 16);
        b.face_offsets.reserve(nt * 2 + 8);
        b.face_cells.reserve(nt * 2 + 8);
        for t in 0..nt.min(mesh.neighbors.len()) {
            for (i, &n) in mesh.neighbors[t].iter().enumerate() {
                if n == NO_NEIGHBOR || n as usize > t {
                    let nb = if n == NO_NEIGHBOR { NO_CELL } else { n };
                    b.add_face(&mesh.face_vertices(t, i), t as u32, nb);
                }
            }
        }
        b.build()
    }

    /// The hexahedra of a structured (possibly curvilinear) grid with `dims` vertices along
    /// x, y and z; `points[i + nx·(j + ny·k)]` is vertex `(i, j, k)`. Cell `(i, j, k)` has index
    /// `i + (nx−1)·(j + (ny−1)·k)`. Faces are oriented for a right-handed grid; a left-handed
    /// one (its first cell negatively oriented) is flipped as a whole.
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_order::CellMesh;
    /// let pts: Vec<DVec3> = (0..27)
    ///     .map(|n| DVec3::new((n % 3) as f64, ((n / 3) % 3) as f64, (n / 9) as f64))
    ///     .collect();
    /// let grid = CellMesh::hex_grid([3, 3, 3], pts).unwrap();
    /// assert_eq!(grid.num_cells(), 8);
    /// assert_eq!(grid.num_faces(), 36);
    /// ```
    pub fn hex_grid(dims: [usize; 3], points: Vec<DVec3>) -> Result<CellMesh, CellMeshError> {
        let [nx, ny, nz] = dims;
        let expected = nx.saturating_mul(ny).saturating_mul(nz);
        if points.len() != expected || expected >= u32::MAX as usize {
            return Err(CellMeshError::GridSize {
                dims,
                expected,
                got: points.len(),
            });
        }
        if nx < 2 || ny < 2 || nz < 2 {
            return CellMeshBuilder::new(points, 0).build();
        }
        let (cx, cy, cz) = (nx - 1, ny - 1, nz - 1);
        let v = |i: usize, j: usize, k: usize| (i + nx * (j + ny * k)) as u32;
        let cell = |i: usize, j: usize, k: usize| (i + cx * (j + cy * k)) as u32;
        let flip = orient3d(
            points[v(0, 0, 0) as usize],
            points[v(1, 0, 0) as usize],
            points[v(0, 1, 0) as usize],
            points[v(0, 0, 1) as usize],
        ) == Orientation::Negative;
        let mut b = CellMeshBuilder::new(points, cx * cy * cz);
        let add = |b: &mut CellMeshBuilder, mut q: [u32; 4], owner: u32, nb: u32| {
            if flip {
                q.reverse();
            }
            b.add_face(&q, owner, nb);
        };
        for k in 0..cz {
            for j in 0..cy {
                for i in 0..cx {
                    let c = cell(i, j, k);
                    // −x, −y, −z faces: shared with the previous cell or on the boundary,
                    // owned by this cell and oriented outward (towards −axis).
                    let xm = [
                        v(i, j, k),
                        v(i, j, k + 1),
                        v(i, j + 1, k + 1),
                        v(i, j + 1, k),
                    ];
                    let ym = [
                        v(i, j, k),
                        v(i + 1, j, k),
                        v(i + 1, j, k + 1),
                        v(i, j, k + 1),
                    ];
                    let zm = [
                        v(i, j, k),
                        v(i, j + 1, k),
                        v(i + 1, j + 1, k),
                        v(i + 1, j, k),
                    ];
                    let prev = |d: bool, p: u32| if d { p } else { NO_CELL };
                    add(&mut b, xm, c, prev(i > 0, c.wrapping_sub(1)));
                    add(&mut b, ym, c, prev(j > 0, c.wrapping_sub(cx as u32)));
                    add(&mut b, zm, c, prev(k > 0, c.wrapping_sub((cx * cy) as u32)));
                    if i + 1 == cx {
                        let xp = [
                            v(i + 1, j, k),
                            v(i + 1, j + 1, k),
                            v(i + 1, j + 1, k + 1),
                            v(i + 1, j, k + 1),
                        ];
                        add(&mut b, xp, c, NO_CELL);
                    }
                    if j + 1 == cy {
                        let yp = [
                            v(i, j + 1, k),
                            v(i, j + 1, k + 1),
                            v(i + 1, j + 1, k + 1),
                            v(i + 1, j + 1, k),
                        ];
                        add(&mut b, yp, c, NO_CELL);
                    }
                    if k + 1 == cz {
                        let zp = [
                            v(i, j, k + 1),
                            v(i + 1, j, k + 1),
                            v(i + 1, j + 1, k + 1),
                            v(i, j + 1, k + 1),
                        ];
                        add(&mut b, zp, c, NO_CELL);
                    }
                }
            }
        }
        // The shared −axis faces were added as owned by the higher cell with the normal
        // pointing into the lower one: that is exactly "outward from owner".
        b.build()
    }

    /// Vertex positions.
    #[must_use]
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    /// Number of cells.
    #[must_use]
    pub fn num_cells(&self) -> usize {
        self.num_cells
    }

    /// Number of faces (interior faces once, plus boundary faces).
    #[must_use]
    pub fn num_faces(&self) -> usize {
        self.face_cells.len()
    }

    /// The vertex loop of face `f`, oriented outward from its owner.
    #[must_use]
    #[inline]
    pub fn face_vertices(&self, f: usize) -> &[u32] {
        &self.face_vertices[self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize]
    }

    /// `[owner, neighbor]` of face `f`; `neighbor` is [`NO_CELL`] on the boundary.
    #[must_use]
    #[inline]
    pub fn face_cells(&self, f: usize) -> [u32; 2] {
        self.face_cells[f]
    }

    /// The faces of cell `c`.
    #[must_use]
    #[inline]
    pub fn cell_faces(&self, c: usize) -> &[u32] {
        &self.cell_faces[self.cell_offsets[c] as usize..self.cell_offsets[c + 1] as usize]
    }

    /// Mean of the vertex positions of cell `c`'s faces (each face's vertices counted once
    /// per face): a point inside a convex cell, used to locate reports.
    #[must_use]
    pub fn cell_centroid(&self, c: usize) -> DVec3 {
        let (mut sum, mut n) = (DVec3::ZERO, 0usize);
        for &f in self.cell_faces(c) {
            for &v in self.face_vertices(f as usize) {
                sum += self.points[v as usize];
                n += 1;
            }
        }
        if n == 0 {
            sum
        } else {
            sum / n as f64
        }
    }

    /// The first fan triangle of face `f` whose corners are not collinear.
    #[must_use]
    pub(crate) fn face_triangle(&self, f: usize) -> Option<[DVec3; 3]> {
        let vs = self.face_vertices(f);
        let p = |k: usize| self.points[vs[k] as usize];
        (1..vs.len() - 1)
            .map(|i| [p(0), p(i), p(i + 1)])
            .find(|t| !collinear(t[0], t[1], t[2]))
    }

    /// Exact side of the eye for face `f` (convention of [`View::side_of`] for the owner's
    /// outward loop), and whether the fan triangles of a warped face disagreed.
    pub(crate) fn face_side(&self, f: usize, view: &View) -> (Orientation, bool) {
        let vs = self.face_vertices(f);
        let p = |k: usize| self.points[vs[k] as usize];
        let mut side = Orientation::Zero;
        let mut warped = false;
        for i in 1..vs.len() - 1 {
            let s = view.side_of(p(0), p(i), p(i + 1));
            if s == Orientation::Zero {
                continue;
            }
            if side == Orientation::Zero {
                side = s;
            } else if s != side {
                warped = true;
            }
        }
        (side, warped)
    }

    /// Indices of the boundary faces.
    pub(crate) fn boundary_faces(&self) -> Vec<u32> {
        (0..self.num_faces() as u32)
            .into_par_iter()
            .filter(|&f| self.face_cells[f as usize][1] == NO_CELL)
            .collect()
    }
}
