//! [`Dataset`]: what [`load_any`](crate::load_any) returns, in plain arrays a renderer can
//! consume without parsing anything again.
//!
//! * [`Lattice`]: a regular axis-aligned grid (`dims`, `origin`, positive `spacing`), values x
//!   fastest.
//! * [`CurvilinearGrid`]: a structured grid with explicit points (VTK `STRUCTURED_GRID`), x
//!   fastest.
//! * [`UnstructuredMesh`]: points and cells in flat arrays (connectivity, offsets, types), the
//!   layout of VTK's own `vtkCellArray`.
//! * [`PointCloud`]: scattered samples from a CSV file.
//!
//! Values are always one `f64` per point. Where a file stores the chosen array as cell data,
//! it is converted to point data: each point gets the plain (unweighted) mean of the values of
//! the cells that use it, and [`ValueLocation::CellsAveraged`] records that it happened.

use std::path::PathBuf;

use tetcloud_geom::{lattice::lattice_points, DVec3, TetMesh};

use crate::PointCloud;

/// The number type a value array was stored as in the file (values are always returned as
/// `f64`; every type here converts exactly, except 64-bit integers beyond 2⁵³).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SampleType {
    /// 8-bit unsigned.
    U8,
    /// 8-bit signed.
    I8,
    /// 16-bit signed.
    I16,
    /// 16-bit unsigned.
    U16,
    /// 32-bit signed.
    I32,
    /// 32-bit unsigned.
    U32,
    /// 64-bit signed.
    I64,
    /// 64-bit unsigned.
    U64,
    /// 32-bit IEEE float.
    F32,
    /// 64-bit IEEE float (also: decimal text, as in CSV files).
    F64,
}

impl SampleType {
    /// Bytes per sample.
    #[must_use]
    pub fn size(self) -> usize {
        match self {
            Self::U8 | Self::I8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::I64 | Self::U64 | Self::F64 => 8,
        }
    }

    /// The name NRRD and most C code use: `uint8`, `int16`, `float32`, …
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::U8 => "uint8",
            Self::I8 => "int8",
            Self::I16 => "int16",
            Self::U16 => "uint16",
            Self::I32 => "int32",
            Self::U32 => "uint32",
            Self::I64 => "int64",
            Self::U64 => "uint64",
            Self::F32 => "float32",
            Self::F64 => "float64",
        }
    }

    /// Whether the type is an integer type.
    #[must_use]
    pub fn is_integer(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }
}

/// A cell type tetcloud reads, with VTK's numbers and point orders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum CellType {
    /// `VTK_TETRA` (10): 4 points.
    Tetra = 10,
    /// `VTK_VOXEL` (11): an axis-aligned box, 8 points in x-fastest order (points 2 and 3,
    /// and 6 and 7, are swapped against [`CellType::Hexahedron`]).
    Voxel = 11,
    /// `VTK_HEXAHEDRON` (12): 8 points, the bottom quad `0 1 2 3` counter-clockwise seen from
    /// the top quad `4 5 6 7` (point `i + 4` above point `i`).
    Hexahedron = 12,
    /// `VTK_WEDGE` (13): 6 points, triangles `0 1 2` and `3 4 5`.
    Wedge = 13,
    /// `VTK_PYRAMID` (14): 5 points, the base quad `0 1 2 3` and the apex `4`.
    Pyramid = 14,
}

impl CellType {
    /// The type for a VTK cell type number, `None` for types tetcloud does not read.
    #[must_use]
    pub fn from_vtk(id: i64) -> Option<Self> {
        Some(match id {
            10 => Self::Tetra,
            11 => Self::Voxel,
            12 => Self::Hexahedron,
            13 => Self::Wedge,
            14 => Self::Pyramid,
            _ => return None,
        })
    }

    /// VTK's number for the type.
    #[must_use]
    pub fn vtk_id(self) -> u8 {
        self as u8
    }

    /// Number of points of a cell of this type.
    #[must_use]
    pub fn num_points(self) -> usize {
        match self {
            Self::Tetra => 4,
            Self::Voxel | Self::Hexahedron => 8,
            Self::Wedge => 6,
            Self::Pyramid => 5,
        }
    }

    /// VTK's name for the type (`VTK_TETRA`, …).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Tetra => "VTK_TETRA",
            Self::Voxel => "VTK_VOXEL",
            Self::Hexahedron => "VTK_HEXAHEDRON",
            Self::Wedge => "VTK_WEDGE",
            Self::Pyramid => "VTK_PYRAMID",
        }
    }
}

/// Where the file stored the chosen value array.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ValueLocation {
    /// Point data: one value per point, used as is.
    Points,
    /// Cell data, converted to point data: each point holds the mean of its cells' values.
    CellsAveraged,
}

/// A regular, axis-aligned lattice of `dims[0] × dims[1] × dims[2]` points
/// `origin + (i, j, k) ⊙ spacing`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// Points per axis, each at least 1.
    pub dims: [usize; 3],
    /// The position of point `(0, 0, 0)`.
    pub origin: DVec3,
    /// The distance between neighbouring points along each axis, every component `> 0`. A
    /// file with a negative spacing (or NRRD space direction) along an axis is flipped on
    /// reading: the origin moves to the other end and the values are reversed along that axis
    /// ([`Lattice::flipped`] says which), so the same point keeps the same value.
    pub spacing: DVec3,
    /// One value per point, x fastest: the value of point `(i, j, k)` is
    /// `values[i + dims[0]·(j + dims[1]·k)]`.
    pub values: Vec<f64>,
    /// The value array's name (for a NRRD file: its `content` field, else `"value"`).
    pub value_name: String,
    /// The number type the values were stored as.
    pub sample_type: SampleType,
    /// Whether the values were point or cell data.
    pub value_location: ValueLocation,
    /// The axes that were flipped to make the spacing positive.
    pub flipped: [bool; 3],
    /// The file read.
    pub path: PathBuf,
}

impl Lattice {
    /// Number of points.
    #[must_use]
    pub fn num_points(&self) -> usize {
        self.dims.iter().product()
    }

    /// Number of cells (`(dims[0] − 1)(dims[1] − 1)(dims[2] − 1)`; 0 for a flat lattice).
    #[must_use]
    pub fn num_cells(&self) -> usize {
        self.dims.iter().map(|&n| n.saturating_sub(1)).product()
    }

    /// The index into [`Lattice::values`] of point `(i, j, k)`.
    #[must_use]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// The position of point `(i, j, k)`.
    #[must_use]
    pub fn point(&self, i: usize, j: usize, k: usize) -> DVec3 {
        self.origin + DVec3::new(i as f64, j as f64, k as f64) * self.spacing
    }

    /// All point positions, x fastest (the order of [`Lattice::values`]).
    #[must_use]
    pub fn points(&self) -> Vec<DVec3> {
        let cells = self.dims.map(|n| n.saturating_sub(1));
        if self.num_points() == 0 {
            return Vec::new();
        }
        lattice_points(cells, self.spacing, self.origin)
    }
}

/// A structured grid with explicit point positions (VTK `STRUCTURED_GRID`): point `(i, j, k)`
/// is `points[i + dims[0]·(j + dims[1]·k)]`, and its cells are the hexahedra between
/// neighbouring points (faces need not be planar).
#[derive(Clone, Debug, PartialEq)]
pub struct CurvilinearGrid {
    /// Points per axis, each at least 1.
    pub dims: [usize; 3],
    /// Point positions, x fastest.
    pub points: Vec<DVec3>,
    /// One value per point, in the order of `points`.
    pub values: Vec<f64>,
    /// The value array's name.
    pub value_name: String,
    /// The number type the values were stored as.
    pub sample_type: SampleType,
    /// Whether the values were point or cell data.
    pub value_location: ValueLocation,
    /// The file read.
    pub path: PathBuf,
}

impl CurvilinearGrid {
    /// The index into [`CurvilinearGrid::points`] of point `(i, j, k)`.
    #[must_use]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }
}

/// Points and cells of any supported [`CellType`], in flat arrays: cell `c` has type
/// `cell_types[c]` and points `connectivity[offsets[c]..offsets[c + 1]]`, in VTK's order for
/// its type. Every point index is in range and every cell has its type's number of points
/// (checked on reading); the orientation of the cells is the file's.
#[derive(Clone, Debug, PartialEq)]
pub struct UnstructuredMesh {
    /// Point positions.
    pub points: Vec<DVec3>,
    /// The point indices of all cells, one after the other.
    pub connectivity: Vec<u32>,
    /// `num_cells() + 1` offsets into `connectivity`, starting at 0.
    pub offsets: Vec<usize>,
    /// The type of each cell.
    pub cell_types: Vec<CellType>,
    /// One value per point.
    pub values: Vec<f64>,
    /// The value array's name.
    pub value_name: String,
    /// The number type the values were stored as.
    pub sample_type: SampleType,
    /// Whether the values were point or cell data.
    pub value_location: ValueLocation,
    /// The file read.
    pub path: PathBuf,
}

impl UnstructuredMesh {
    /// Number of cells.
    #[must_use]
    pub fn num_cells(&self) -> usize {
        self.cell_types.len()
    }

    /// The point indices of cell `c`.
    ///
    /// # Panics
    ///
    /// If `c >= num_cells()`.
    #[must_use]
    pub fn cell(&self, c: usize) -> &[u32] {
        &self.connectivity[self.offsets[c]..self.offsets[c + 1]]
    }

    /// The mesh as a [`TetMesh`] (adjacency rebuilt) when every cell is a tetrahedron, in the
    /// file's vertex order; `None` otherwise.
    #[must_use]
    pub fn to_tet_mesh(&self) -> Option<TetMesh> {
        if self.cell_types.iter().any(|&t| t != CellType::Tetra) {
            return None;
        }
        let tets = self
            .connectivity
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect();
        Some(TetMesh::from_tets(self.points.clone(), tets))
    }

    /// Rewrites every [`CellType::Voxel`] as the [`CellType::Hexahedron`] with the same
    /// points (swapping points 2 ↔ 3 and 6 ↔ 7), so that a consumer needs to know one box
    /// order only.
    pub fn voxels_to_hexahedra(&mut self) {
        for (c, t) in self.cell_types.iter_mut().enumerate() {
            if *t == CellType::Voxel {
                let s = self.offsets[c];
                self.connectivity.swap(s + 2, s + 3);
                self.connectivity.swap(s + 6, s + 7);
                *t = CellType::Hexahedron;
            }
        }
    }
}

/// What a file holds, as [`load_any`](crate::load_any) read it.
#[derive(Clone, Debug, PartialEq)]
pub enum Dataset {
    /// Scattered samples (a CSV file whose points are not a complete lattice).
    Points(PointCloud),
    /// A regular lattice (NRRD, VTK `STRUCTURED_POINTS`, or a CSV of lattice rows).
    Lattice(Lattice),
    /// A curvilinear structured grid (VTK `STRUCTURED_GRID`).
    Curvilinear(CurvilinearGrid),
    /// An unstructured mesh (VTK `UNSTRUCTURED_GRID`, `.vtu`).
    Mesh(UnstructuredMesh),
}

impl Dataset {
    /// The values, one per point.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        match self {
            Self::Points(p) => &p.values,
            Self::Lattice(l) => &l.values,
            Self::Curvilinear(g) => &g.values,
            Self::Mesh(m) => &m.values,
        }
    }

    /// The value's name.
    #[must_use]
    pub fn value_name(&self) -> &str {
        match self {
            Self::Points(p) => &p.value_name,
            Self::Lattice(l) => &l.value_name,
            Self::Curvilinear(g) => &g.value_name,
            Self::Mesh(m) => &m.value_name,
        }
    }

    /// A short description for messages: `"lattice 68 × 68 × 68"`, `"mesh of 8750 cells"`, …
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            Self::Points(p) => format!("{} scattered points", p.len()),
            Self::Lattice(l) => {
                format!("lattice {} × {} × {}", l.dims[0], l.dims[1], l.dims[2])
            }
            Self::Curvilinear(g) => {
                format!(
                    "curvilinear grid {} × {} × {}",
                    g.dims[0], g.dims[1], g.dims[2]
                )
            }
            Self::Mesh(m) => format!(
                "mesh of {} points and {} cells",
                m.points.len(),
                m.num_cells()
            ),
        }
    }
}
