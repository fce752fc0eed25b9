//! [`CellMesh`]: the one mesh of convex cells that the ordering (MPVO, lattice sweeps) and the
//! renderer both take.
//!
//! # Two views of one mesh
//!
//! * **Cells** ([`CellShapes`]): what each cell *is*, for drawing and splitting — tetrahedra
//!   with their four vertex ids ([`CellMesh::from_tet_mesh`]) or the axis-aligned boxes of a
//!   rectilinear lattice ([`CellMesh::lattice`]) with their eight corner ids. A mesh built
//!   from faces alone ([`CellMeshBuilder`], [`CellMesh::hex_grid`]) has
//!   [`CellShapes::FacesOnly`]: it can be ordered, not drawn.
//! * **Faces**: every face stored once as a vertex loop with its two cells,
//!   `[owner, neighbor]`, the loop oriented so that its right-hand normal points *out of* the
//!   owner (towards the neighbour); boundary faces have `neighbor == NO_CELL`. A cell's faces
//!   are found through a CSR table. This is what MPVO walks. For a lattice it is derived from
//!   the structure on first use ([`CellMesh::num_faces`] and friends), so a lattice that is
//!   only swept and drawn never pays for it.
//!
//! # Lattices: why the corner ids are stored
//!
//! A box of a lattice has its eight corner ids computable from its index, and the adjacency is
//! implicit; only the corner ids are stored (32 bytes per cell), because the renderer reads a
//! cell's vertices as a slice and this keeps the one drawing interface for tetrahedra and
//! boxes. Building them is a sequential pass (about a millisecond per 300k cells), the same
//! order of cost as the points (24 bytes each) and the renderer's own per-frame camera-space
//! copy of the points (24 bytes each). The faces, which would cost about 100 bytes per cell,
//! are *not* built unless something asks for them.
//!
//! Corner order is VTK's hexahedron order in the box's own frame: corner 0 is the box's
//! minimum corner and corner 6 its maximum, whatever the direction of the axes, so every box is
//! positively oriented and [`HEX_FACES`] point outward even for decreasing (flipped) axes.
//!
//! A face's plane is that of its first non-degenerate fan triangle `(v0, vi, vi+1)`: for the
//! planar faces of tetrahedra and boxes every such triangle gives the same exact side.
//! [`CellMesh::hex_grid`] faces may be warped; MPVO counts where their triangles disagree.

use std::sync::OnceLock;

use glam::DVec3;

use crate::mesh::FACE_VERTICES;
use crate::{collinear, orient3d, Orientation, TetMesh, NO_NEIGHBOR};

/// Marker for "no cell" on the far side of a boundary face.
pub const NO_CELL: u32 = u32::MAX;

/// The faces of a tetrahedron as local vertex slots, outward for a positive tetrahedron
/// (geom's [`FACE_VERTICES`]: face `i` is opposite vertex `i`).
pub const TET_FACES: &[&[usize]] = &[
    &FACE_VERTICES[0],
    &FACE_VERTICES[1],
    &FACE_VERTICES[2],
    &FACE_VERTICES[3],
];

/// The faces of a VTK hexahedron (`0..4` the bottom quad counter-clockwise seen from above,
/// `4..8` the top quad, point `i + 4` above point `i`) as local slots, outward: bottom, top,
/// front (`y` low), right (`x` high), back (`y` high), left (`x` low) for a box in its own
/// frame.
pub const HEX_FACES: &[&[usize]] = &[
    &[0, 3, 2, 1],
    &[4, 5, 6, 7],
    &[0, 1, 5, 4],
    &[1, 2, 6, 5],
    &[2, 3, 7, 6],
    &[3, 0, 4, 7],
];

/// For each face of [`HEX_FACES`]: the axis it is normal to and whether it is on the axis's
/// high side (in the box's own frame).
const HEX_FACE_SIDES: [(usize, bool); 6] = [
    (2, false),
    (2, true),
    (1, false),
    (0, true),
    (1, true),
    (0, false),
];

/// The odd/even split of a box into five tetrahedra (paper §5), as VTK hexahedron slots, each
/// positively oriented for a positively oriented box: `[even0][t]`, the central tetrahedron
/// first. With `even0` the parity of corner 0's lattice index `i + j + k`, the central
/// tetrahedron sits on the corners of even global parity, so two boxes sharing a face split
/// it along the same diagonal (the one joining its even corners).
pub const FIVE_TETS: [[[usize; 4]; 5]; 2] = [
    // Corner 0 odd: the even corners are 1, 3, 4, 6.
    [
        [1, 3, 4, 6],
        [0, 1, 3, 4],
        [2, 1, 6, 3],
        [5, 1, 4, 6],
        [7, 3, 6, 4],
    ],
    // Corner 0 even: the even corners are 0, 2, 5, 7.
    [
        [0, 2, 7, 5],
        [1, 0, 5, 2],
        [3, 0, 2, 7],
        [4, 0, 7, 5],
        [6, 2, 5, 7],
    ],
];

/// The five tetrahedra of a box with corner ids `corners` (VTK order, positively oriented)
/// whose corner 0 has even (`true`) or odd lattice parity ([`FIVE_TETS`]).
///
/// ```
/// use tetcloud_geom::cells::five_tets;
/// let t = five_tets([0, 1, 2, 3, 4, 5, 6, 7], true);
/// assert_eq!(t[0], [0, 2, 7, 5]);
/// ```
#[must_use]
pub fn five_tets(corners: [u32; 8], even0: bool) -> [[u32; 4]; 5] {
    FIVE_TETS[usize::from(even0)].map(|t| t.map(|s| corners[s]))
}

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
    /// A lattice axis with fewer than two coordinates.
    #[error("lattice axis {axis} has {len} coordinates; a lattice needs at least 2 per axis")]
    ShortAxis {
        /// The axis (0 = x).
        axis: usize,
        /// Its number of coordinates.
        len: usize,
    },
    /// A lattice axis whose coordinates are not finite and strictly increasing or strictly
    /// decreasing.
    #[error(
        "lattice axis {axis}: coordinate {index} ({value}) breaks the strictly monotone, finite \
         sequence"
    )]
    BadAxis {
        /// The axis (0 = x).
        axis: usize,
        /// The first offending coordinate.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// More than 2³¹ − 1 cells, or more faces or face vertices than 32-bit ids can name.
    #[error("the mesh is too large for 32-bit ids")]
    TooLarge,
}

/// The face-based adjacency of a [`CellMesh`] (see the module docs).
#[derive(Clone, Debug, Default, PartialEq)]
struct FaceTable {
    face_offsets: Vec<u32>,
    face_vertices: Vec<u32>,
    face_cells: Vec<[u32; 2]>,
    cell_offsets: Vec<u32>,
    cell_faces: Vec<u32>,
}

/// Collects faces and builds a [`CellMesh`] whose cells are known by their faces only
/// ([`CellShapes::FacesOnly`]).
///
/// ```
/// use tetcloud_geom::{cells::{CellMeshBuilder, NO_CELL}, DVec3};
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
    ///
    /// # Errors
    ///
    /// A [`CellMeshError`] naming the first bad face, vertex or point.
    pub fn build(self) -> Result<CellMesh, CellMeshError> {
        self.build_with(CellShapes::FacesOnly)
    }

    fn build_with(self, shapes: CellShapes) -> Result<CellMesh, CellMeshError> {
        if self.too_large || self.num_cells >= 1 << 31 || self.face_cells.len() >= u32::MAX as usize
        {
            return Err(CellMeshError::TooLarge);
        }
        check_points(&self.points)?;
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
        let table = face_table(nc, self.face_offsets, self.face_vertices, self.face_cells);
        let faces = OnceLock::new();
        let _ = faces.set(table);
        Ok(CellMesh {
            points: self.points,
            num_cells: nc,
            shapes,
            faces,
        })
    }
}

/// The CSR cell-to-face table for faces already checked.
fn face_table(
    nc: usize,
    face_offsets: Vec<u32>,
    face_vertices: Vec<u32>,
    face_cells: Vec<[u32; 2]>,
) -> FaceTable {
    let mut counts = vec![0u32; nc + 1];
    for &[o, n] in &face_cells {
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
    for (f, &[o, n]) in face_cells.iter().enumerate() {
        for c in [o, n] {
            if c != NO_CELL {
                cell_faces[fill[c as usize] as usize] = f as u32;
                fill[c as usize] += 1;
            }
        }
    }
    FaceTable {
        face_offsets,
        face_vertices,
        face_cells,
        cell_offsets,
        cell_faces,
    }
}

fn check_points(points: &[DVec3]) -> Result<(), CellMeshError> {
    match points.iter().position(|p| !p.is_finite()) {
        Some(v) => Err(CellMeshError::NonFinitePoint { vertex: v as u32 }),
        None => Ok(()),
    }
}

/// What the cells of a [`CellMesh`] are, beyond their faces.
#[derive(Clone, Debug, PartialEq)]
pub enum CellShapes {
    /// Only the faces are known ([`CellMeshBuilder`], [`CellMesh::hex_grid`]): the mesh can
    /// be ordered but not drawn.
    FacesOnly,
    /// Tetrahedra: cell `c` has the vertex ids `tets[c]`, positively oriented.
    Tetrahedra(Vec<[u32; 4]>),
    /// The axis-aligned boxes of a rectilinear lattice.
    Lattice(LatticeCells),
}

/// The boxes of a rectilinear lattice with coordinates `axes[0] × axes[1] × axes[2]`, each
/// axis strictly monotone (increasing, or decreasing for a flipped axis).
///
/// Point `(i, j, k)` is vertex `i + nx·(j + ny·k)` (x fastest, as VTK and NRRD store
/// samples); box `(i, j, k)`, between points `i..=i+1` along x and so on, is cell
/// `i + (nx − 1)·(j + (ny − 1)·k)`.
#[derive(Clone, Debug, PartialEq)]
pub struct LatticeCells {
    axes: [Vec<f64>; 3],
    flipped: [bool; 3],
    corners: Vec<[u32; 8]>,
}

impl LatticeCells {
    /// The coordinates along x, y and z.
    #[must_use]
    pub fn axes(&self) -> [&[f64]; 3] {
        [&self.axes[0], &self.axes[1], &self.axes[2]]
    }

    /// Whether each axis's coordinates decrease.
    #[must_use]
    pub fn flipped(&self) -> [bool; 3] {
        self.flipped
    }

    /// Points along x, y and z.
    #[must_use]
    pub fn dims(&self) -> [usize; 3] {
        self.axes.each_ref().map(Vec::len)
    }

    /// Boxes along x, y and z.
    #[must_use]
    pub fn cell_dims(&self) -> [usize; 3] {
        self.dims().map(|n| n - 1)
    }

    /// The index of box `(i, j, k)`.
    #[must_use]
    #[inline]
    pub fn cell_index(&self, [i, j, k]: [usize; 3]) -> usize {
        let [cx, cy, _] = self.cell_dims();
        i + cx * (j + cy * k)
    }

    /// The lattice position `(i, j, k)` of box `c`.
    #[must_use]
    #[inline]
    pub fn cell_position(&self, c: usize) -> [usize; 3] {
        let [cx, cy, _] = self.cell_dims();
        [c % cx, (c / cx) % cy, c / (cx * cy)]
    }

    /// The corner ids of box `c` in VTK hexahedron order (corner 0 the box's minimum corner).
    #[must_use]
    #[inline]
    pub fn corners(&self, c: usize) -> [u32; 8] {
        self.corners[c]
    }

    /// The corner ids of every box, in cell order.
    #[must_use]
    pub fn all_corners(&self) -> &[[u32; 8]] {
        &self.corners
    }

    /// Whether corner 0 of box `c` has an even lattice index sum `i + j + k` (which of the
    /// two [`FIVE_TETS`] splits the box takes).
    #[must_use]
    pub fn corner0_even(&self, c: usize) -> bool {
        let [nx, ny, _] = self.dims();
        let v = self.corners[c][0] as usize;
        (v % nx + (v / nx) % ny + v / (nx * ny)).is_multiple_of(2)
    }

    /// Box `c` as five positively oriented tetrahedra by the odd/even rule ([`five_tets`]).
    #[must_use]
    pub fn five_tets(&self, c: usize) -> [[u32; 4]; 5] {
        five_tets(self.corners[c], self.corner0_even(c))
    }

    /// The neighbour of box `c` across its [`HEX_FACES`] face `face`, or [`NO_CELL`].
    #[must_use]
    pub fn neighbor(&self, c: usize, face: usize) -> u32 {
        let (axis, high) = HEX_FACE_SIDES[face];
        let mut p = self.cell_position(c);
        // In index terms, the box's high side is the lower index along a flipped axis.
        let up = high != self.flipped[axis];
        let n = self.cell_dims()[axis];
        if up {
            if p[axis] + 1 == n {
                return NO_CELL;
            }
            p[axis] += 1;
        } else {
            if p[axis] == 0 {
                return NO_CELL;
            }
            p[axis] -= 1;
        }
        self.cell_index(p) as u32
    }

    /// The faces of the lattice: interior faces once (owned by the lower cell index),
    /// boundary faces with [`NO_CELL`].
    fn face_table(&self) -> FaceTable {
        let nc = self.corners.len();
        let mut offsets = Vec::with_capacity(3 * nc + 1);
        let mut vertices = Vec::with_capacity(12 * nc);
        let mut cells = Vec::with_capacity(3 * nc);
        offsets.push(0u32);
        for (c, corners) in self.corners.iter().enumerate() {
            for (f, slots) in HEX_FACES.iter().enumerate() {
                let n = self.neighbor(c, f);
                if n == NO_CELL || n as usize > c {
                    vertices.extend(slots.iter().map(|&s| corners[s]));
                    offsets.push(vertices.len() as u32);
                    cells.push([c as u32, n]);
                }
            }
        }
        face_table(nc, offsets, vertices, cells)
    }
}

/// A mesh of convex cells with face adjacency (see the module docs).
#[derive(Clone, Debug)]
pub struct CellMesh {
    points: Vec<DVec3>,
    num_cells: usize,
    shapes: CellShapes,
    faces: OnceLock<FaceTable>,
}

impl PartialEq for CellMesh {
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points
            && self.num_cells == other.num_cells
            && self.shapes == other.shapes
            && self.faces() == other.faces()
    }
}

impl CellMesh {
    /// The tetrahedra of `mesh` as cells: each interior face once (owned by the lower tet
    /// index), each hull face as a boundary face.
    ///
    /// # Errors
    ///
    /// If `mesh` has out-of-range ids or non-finite points.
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
        b.build_with(CellShapes::Tetrahedra(mesh.tets.clone()))
    }

    /// The boxes of a rectilinear lattice with the given coordinates along x, y and z (each
    /// at least 2, finite, strictly increasing or strictly decreasing). Points are numbered
    /// x fastest ([`LatticeCells`]).
    ///
    /// # Errors
    ///
    /// [`CellMeshError::ShortAxis`], [`CellMeshError::BadAxis`], or
    /// [`CellMeshError::TooLarge`] for more than `u32::MAX` points.
    ///
    /// ```
    /// use tetcloud_geom::cells::{CellMesh, NO_CELL};
    /// let l = CellMesh::lattice([vec![0.0, 1.0, 2.0], vec![0.0, 1.0], vec![1.0, 0.0]]).unwrap();
    /// assert_eq!(l.num_cells(), 2);
    /// assert_eq!(l.points().len(), 12);
    /// // Corner 0 of every box is its minimum corner, also along the decreasing z axis.
    /// assert_eq!(l.points()[l.cell_vertices(0)[0] as usize].to_array(), [0.0, 0.0, 0.0]);
    /// assert_eq!(l.num_faces(), 11);
    /// ```
    pub fn lattice(axes: [Vec<f64>; 3]) -> Result<CellMesh, CellMeshError> {
        let mut flipped = [false; 3];
        for (a, coords) in axes.iter().enumerate() {
            if coords.len() < 2 {
                return Err(CellMeshError::ShortAxis {
                    axis: a,
                    len: coords.len(),
                });
            }
            flipped[a] = coords[1] < coords[0];
            let bad = |i: usize| CellMeshError::BadAxis {
                axis: a,
                index: i,
                value: coords[i],
            };
            if !coords[0].is_finite() {
                return Err(bad(0));
            }
            for i in 1..coords.len() {
                let ok = if flipped[a] {
                    coords[i] < coords[i - 1]
                } else {
                    coords[i] > coords[i - 1]
                };
                if !ok || !coords[i].is_finite() {
                    return Err(bad(i));
                }
            }
        }
        let [nx, ny, nz] = axes.each_ref().map(Vec::len);
        let num_points = nx.checked_mul(ny).and_then(|n| n.checked_mul(nz));
        if num_points.is_none_or(|n| n > u32::MAX as usize) {
            return Err(CellMeshError::TooLarge);
        }
        let mut points = Vec::with_capacity(nx * ny * nz);
        for &z in &axes[2] {
            for &y in &axes[1] {
                for &x in &axes[0] {
                    points.push(DVec3::new(x, y, z));
                }
            }
        }
        let (cx, cy, cz) = (nx - 1, ny - 1, nz - 1);
        let v = |i: usize, j: usize, k: usize| (i + nx * (j + ny * k)) as u32;
        // Per axis, the index offset of the box's low and high side.
        let lo = flipped.map(usize::from);
        let hi = flipped.map(|f| usize::from(!f));
        let mut corners = Vec::with_capacity(cx * cy * cz);
        for k in 0..cz {
            for j in 0..cy {
                for i in 0..cx {
                    let (x0, x1) = (i + lo[0], i + hi[0]);
                    let (y0, y1) = (j + lo[1], j + hi[1]);
                    let (z0, z1) = (k + lo[2], k + hi[2]);
                    corners.push([
                        v(x0, y0, z0),
                        v(x1, y0, z0),
                        v(x1, y1, z0),
                        v(x0, y1, z0),
                        v(x0, y0, z1),
                        v(x1, y0, z1),
                        v(x1, y1, z1),
                        v(x0, y1, z1),
                    ]);
                }
            }
        }
        Ok(CellMesh {
            points,
            num_cells: corners.len(),
            shapes: CellShapes::Lattice(LatticeCells {
                axes,
                flipped,
                corners,
            }),
            faces: OnceLock::new(),
        })
    }

    /// The hexahedra of a structured (possibly curvilinear) grid with `dims` vertices along
    /// x, y and z, known by their faces ([`CellShapes::FacesOnly`]: for ordering; to draw a
    /// curvilinear grid, split it into tetrahedra, see [`crate::split`]).
    /// `points[i + nx·(j + ny·k)]` is vertex `(i, j, k)`. Cell `(i, j, k)` has index
    /// `i + (nx−1)·(j + (ny−1)·k)`. Faces are oriented for a right-handed grid; a left-handed
    /// one (its first cell negatively oriented) is flipped as a whole.
    ///
    /// # Errors
    ///
    /// [`CellMeshError::GridSize`] when the points do not match `dims`.
    ///
    /// ```
    /// use tetcloud_geom::{cells::CellMesh, DVec3};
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

    /// What the cells are.
    #[must_use]
    pub fn shapes(&self) -> &CellShapes {
        &self.shapes
    }

    /// The lattice, when the cells are the boxes of one.
    #[must_use]
    pub fn lattice_cells(&self) -> Option<&LatticeCells> {
        match &self.shapes {
            CellShapes::Lattice(l) => Some(l),
            _ => None,
        }
    }

    /// The vertex ids of cell `c` (4 for a tetrahedron, 8 for a box in VTK hexahedron order),
    /// empty for [`CellShapes::FacesOnly`].
    #[must_use]
    #[inline]
    pub fn cell_vertices(&self, c: usize) -> &[u32] {
        match &self.shapes {
            CellShapes::FacesOnly => &[],
            CellShapes::Tetrahedra(t) => &t[c],
            CellShapes::Lattice(l) => &l.corners[c],
        }
    }

    /// The faces of cell `c` as local slots into [`CellMesh::cell_vertices`], outward
    /// ([`TET_FACES`], [`HEX_FACES`]); empty for [`CellShapes::FacesOnly`].
    #[must_use]
    #[inline]
    pub fn cell_local_faces(&self, _c: usize) -> &'static [&'static [usize]] {
        match &self.shapes {
            CellShapes::FacesOnly => &[],
            CellShapes::Tetrahedra(_) => TET_FACES,
            CellShapes::Lattice(_) => HEX_FACES,
        }
    }

    fn faces(&self) -> &FaceTable {
        self.faces.get_or_init(|| match &self.shapes {
            CellShapes::Lattice(l) => l.face_table(),
            // Meshes of the other kinds are built with their table.
            CellShapes::FacesOnly | CellShapes::Tetrahedra(_) => FaceTable::default(),
        })
    }

    /// Number of faces (interior faces once, plus boundary faces).
    #[must_use]
    pub fn num_faces(&self) -> usize {
        self.faces().face_cells.len()
    }

    /// The vertex loop of face `f`, oriented outward from its owner.
    #[must_use]
    #[inline]
    pub fn face_vertices(&self, f: usize) -> &[u32] {
        let t = self.faces();
        &t.face_vertices[t.face_offsets[f] as usize..t.face_offsets[f + 1] as usize]
    }

    /// `[owner, neighbor]` of face `f`; `neighbor` is [`NO_CELL`] on the boundary.
    #[must_use]
    #[inline]
    pub fn face_cells(&self, f: usize) -> [u32; 2] {
        self.faces().face_cells[f]
    }

    /// The faces of cell `c`.
    #[must_use]
    #[inline]
    pub fn cell_faces(&self, c: usize) -> &[u32] {
        let t = self.faces();
        &t.cell_faces[t.cell_offsets[c] as usize..t.cell_offsets[c + 1] as usize]
    }

    /// A point inside convex cell `c`, used to locate reports: the mean of its vertices, or
    /// for [`CellShapes::FacesOnly`] the mean of its faces' vertices (each face's vertices
    /// counted once per face).
    #[must_use]
    pub fn cell_centroid(&self, c: usize) -> DVec3 {
        let verts = self.cell_vertices(c);
        if !verts.is_empty() {
            let sum: DVec3 = verts.iter().map(|&v| self.points[v as usize]).sum();
            return sum / verts.len() as f64;
        }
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

    /// The first fan triangle of face `f` whose corners are not collinear (the plane that
    /// stands for the face in exact tests).
    #[must_use]
    pub fn face_triangle(&self, f: usize) -> Option<[DVec3; 3]> {
        let vs = self.face_vertices(f);
        let p = |k: usize| self.points[vs[k] as usize];
        (1..vs.len() - 1)
            .map(|i| [p(0), p(i), p(i + 1)])
            .find(|t| !collinear(t[0], t[1], t[2]))
    }

    /// Indices of the boundary faces.
    #[must_use]
    pub fn boundary_faces(&self) -> Vec<u32> {
        let t = self.faces();
        (0..t.face_cells.len() as u32)
            .filter(|&f| t.face_cells[f as usize][1] == NO_CELL)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplex::signed_volume;

    fn unit_cube() -> Vec<DVec3> {
        [
            [0, 0, 0],
            [1, 0, 0],
            [1, 1, 0],
            [0, 1, 0],
            [0, 0, 1],
            [1, 0, 1],
            [1, 1, 1],
            [0, 1, 1],
        ]
        .map(|c| DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])))
        .to_vec()
    }

    #[test]
    fn five_tet_tables_are_positive_and_fill_the_cube() {
        let p = unit_cube();
        for table in FIVE_TETS {
            let mut volume = 0.0;
            for t in table {
                let v = signed_volume(t.map(|s| p[s]));
                assert!(v > 0.0, "{t:?}");
                volume += v;
            }
            assert!((volume - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn hex_faces_point_outward() {
        let p = unit_cube();
        let centre = DVec3::splat(0.5);
        for (f, face) in HEX_FACES.iter().enumerate() {
            let [a, b, c] = [p[face[0]], p[face[1]], p[face[2]]];
            assert_eq!(orient3d(a, b, c, centre), Orientation::Negative, "face {f}");
            let (axis, high) = HEX_FACE_SIDES[f];
            let n = (b - a).cross(c - a);
            assert_eq!(n[axis] > 0.0, high, "face {f}");
        }
    }

    #[test]
    fn lattice_boxes_are_positive_with_any_flips() {
        for flips in 0..8u32 {
            let axis = |a: u32, coords: [f64; 3]| {
                let mut c = coords.to_vec();
                if flips & (1 << a) != 0 {
                    c.reverse();
                }
                c
            };
            let l = CellMesh::lattice([
                axis(0, [0.0, 1.0, 3.0]),
                axis(1, [-2.0, -1.5, 0.0]),
                axis(2, [5.0, 5.25, 6.0]),
            ])
            .expect("lattice");
            let lat = l.lattice_cells().expect("boxes");
            assert_eq!(lat.flipped(), [0, 1, 2].map(|a| flips & (1 << a) != 0));
            for c in 0..l.num_cells() {
                let v = l.cell_vertices(c);
                let p = |s: usize| l.points()[v[s] as usize];
                assert!(p(0).cmplt(p(6)).all(), "corner 0 is the minimum");
                for t in lat.five_tets(c) {
                    assert!(signed_volume(t.map(|v| l.points()[v as usize])) > 0.0);
                }
            }
            // Faces: 2·3·... interior faces shared by exactly the cells the structure says,
            // and every face outward from its owner.
            for f in 0..l.num_faces() {
                let [o, n] = l.face_cells(f);
                let tri = l.face_triangle(f).expect("a quad");
                let inside = l.cell_centroid(o as usize);
                assert_eq!(
                    orient3d(tri[0], tri[1], tri[2], inside),
                    Orientation::Negative
                );
                if n != NO_CELL {
                    let other = l.cell_centroid(n as usize);
                    assert_eq!(
                        orient3d(tri[0], tri[1], tri[2], other),
                        Orientation::Positive
                    );
                }
            }
            assert_eq!(l.num_faces(), 3 * 8 + 3 * 4);
        }
    }

    #[test]
    fn bad_lattice_axes_are_errors() {
        let ok = vec![0.0, 1.0];
        assert!(matches!(
            CellMesh::lattice([vec![0.0], ok.clone(), ok.clone()]),
            Err(CellMeshError::ShortAxis { axis: 0, len: 1 })
        ));
        assert!(matches!(
            CellMesh::lattice([ok.clone(), vec![0.0, 1.0, 1.0], ok.clone()]),
            Err(CellMeshError::BadAxis {
                axis: 1,
                index: 2,
                ..
            })
        ));
        assert!(matches!(
            CellMesh::lattice([ok.clone(), ok.clone(), vec![0.0, f64::NAN]]),
            Err(CellMeshError::BadAxis {
                axis: 2,
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            CellMesh::lattice([ok.clone(), ok, vec![2.0, 1.0, 3.0]]),
            Err(CellMeshError::BadAxis {
                axis: 2,
                index: 2,
                ..
            })
        ));
    }
}
