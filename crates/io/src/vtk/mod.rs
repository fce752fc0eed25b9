//! VTK files: writing a tetrahedral mesh with one point-data scalar for ParaView, and reading
//! any legacy VTK or `.vtu` file tetcloud can use.
//!
//! # Writing
//!
//! * [`write_vtu`]: VTK XML `UnstructuredGrid` (`.vtu`), with every array stored as raw
//!   little-endian binary in an `<AppendedData encoding="raw">` block (`header_type="UInt64"`;
//!   the layout VTK's own writer uses by default, minus compression). Coordinates and values
//!   are `Float64`, so they round-trip bit for bit; connectivity and offsets are `Int64`.
//! * [`write_legacy_vtk`]: legacy ASCII `.vtk` (`# vtk DataFile Version 3.0`,
//!   `UNSTRUCTURED_GRID`, `CELLS`, `CELL_TYPES`, `POINT_DATA` / `SCALARS`). Numbers are
//!   printed with Rust's shortest round-trip formatting (`{:?}`), so they too read back
//!   bit-exactly.
//! * [`write_vtp`]: a triangle surface as VTK XML `PolyData` (`.vtp`) in the same layout, with
//!   `Normals` and one scalar as point data ([`crate::surface`] has the other surface formats).
//! * [`write_mesh`] picks the format from the extension ([`MeshFormat::from_path`]).
//! * [`write_vtu_cells`]: the same `.vtu` layout for tetrahedra or hexahedra with several
//!   point-data arrays (`tetcloud mesh` writes the value and its gradient).
//!
//! Apart from [`write_vtu_cells`], every cell is `VTK_TETRA` (type 10) with the mesh's vertex order. [`TetMesh`] keeps its
//! tetrahedra positively oriented, `(b − a) × (c − a) · (d − a) > 0`, which is VTK's
//! convention, so no reordering is needed. The adjacency (`neighbors`) is not written.
//!
//! All writers validate their input first (one value per point, vertex ids in range, finite
//! numbers) and write through [`atomic_write`](crate::atomic_write), so no partial file is
//! left on any error.
//!
//! # Reading
//!
//! The readers are written by hand for this crate: `vtkio` (0.7.0-rc2) was tried on this
//! project's files and fails on them (it cannot read tetcloud's own `.vtu`, nor `ironProt.vtk`
//! with its blank header lines, nor `post.vtk` with a `FIELD` block before `POINTS`), and no
//! permissive NRRD crate is usable. The general readers behind
//! [`load_any`](crate::load_any) are described in [`legacy_reader`] (legacy VTK: structured
//! points, structured, rectilinear and unstructured grids, ASCII and binary) and [`vtu_reader`]
//! (`.vtu`: ascii, base64 and raw appended arrays, zlib compression). Each is tested on the
//! real files in `data/`.
//!
//! [`read_vtu`] and [`read_legacy_vtk`] are the general readers narrowed to tetrahedral
//! meshes, returning a [`VtkTetGrid`] (what [`write_mesh`] writes reads back identically).
//! [`read_vtp`] reads back what [`write_vtp`] writes (for round trips; not a general
//! poly data reader).

mod cells_writer;
mod cursor;
mod legacy;
pub mod legacy_reader;
mod polydata;
#[cfg(test)]
mod tests;
pub mod vtu_reader;
mod xml;

use std::path::{Path, PathBuf};

use tetcloud_geom::{DVec3, TetMesh};

pub use crate::error::ReadError;
pub use cells_writer::{write_vtu_cells, PointArray, VtuCells};
pub use legacy::write_legacy_vtk;
pub use polydata::{read_vtp, write_vtp, VtkPolyData};
pub use xml::write_vtu;

use crate::dataset::{CellType, Dataset};
use crate::error::{Ctx, Format, Location};
use crate::load::{parse_as, LoadOptions};

/// VTK's cell type number for a linear tetrahedron.
pub const VTK_TETRA: u8 = 10;

/// A mesh file format, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// VTK XML unstructured grid, `.vtu`.
    Vtu,
    /// Legacy VTK, `.vtk` (ASCII).
    LegacyVtk,
}

impl MeshFormat {
    /// The format for `path`'s extension (`.vtu` or `.vtk`, case-insensitively). Call it
    /// before expensive work to reject a bad output name early.
    ///
    /// # Errors
    ///
    /// [`WriteError::UnsupportedExtension`] for any other extension.
    ///
    /// ```
    /// use std::path::Path;
    /// use tetcloud_io::vtk::MeshFormat;
    /// assert_eq!(MeshFormat::from_path(Path::new("out/mesh.VTU")).ok(), Some(MeshFormat::Vtu));
    /// assert!(MeshFormat::from_path(Path::new("mesh.ply")).is_err());
    /// ```
    pub fn from_path(path: &Path) -> Result<Self, WriteError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("vtu") => Ok(Self::Vtu),
            Some("vtk") => Ok(Self::LegacyVtk),
            _ => Err(WriteError::UnsupportedExtension {
                path: path.to_owned(),
            }),
        }
    }
}

/// Why a mesh file could not be written. Nothing is left at the path in any case.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The path's extension names no supported format.
    #[error(
        "cannot write {}: unknown mesh format; use a file name ending in .vtu (VTK XML) or \
         .vtk (legacy VTK).",
        path.display()
    )]
    UnsupportedExtension {
        /// The path.
        path: PathBuf,
    },
    /// The number of values differs from the number of points.
    #[error(
        "cannot write {}: the mesh has {points} points but {values} values were given.",
        path.display()
    )]
    ValueCount {
        /// The path.
        path: PathBuf,
        /// Number of mesh points.
        points: usize,
        /// Number of values.
        values: usize,
    },
    /// A tetrahedron refers to a vertex that does not exist.
    #[error(
        "cannot write {}: tetrahedron {tet} refers to vertex {vertex}, but the mesh has only \
         {points} points.",
        path.display()
    )]
    BadVertex {
        /// The path.
        path: PathBuf,
        /// Index of the tetrahedron.
        tet: usize,
        /// The out-of-range vertex id.
        vertex: u32,
        /// Number of mesh points.
        points: usize,
    },
    /// A cell refers to a vertex that does not exist.
    #[error(
        "cannot write {}: cell {cell} refers to vertex {vertex}, but the mesh has only \
         {points} points.",
        path.display()
    )]
    BadCellVertex {
        /// The path.
        path: PathBuf,
        /// Index of the cell.
        cell: usize,
        /// The out-of-range vertex id.
        vertex: u32,
        /// Number of mesh points.
        points: usize,
    },
    /// A point-data array does not have its number of components per point.
    #[error(
        "cannot write {}: the array {name:?} has {got} numbers; {expected} were expected.",
        path.display()
    )]
    ArrayLength {
        /// The path.
        path: PathBuf,
        /// The array's name.
        name: String,
        /// Numbers expected (points × components).
        expected: usize,
        /// Numbers given.
        got: usize,
    },
    /// A coordinate or value is NaN or infinite.
    #[error(
        "cannot write {}: {what} {index} is not finite ({text}).",
        path.display()
    )]
    NonFinite {
        /// The path.
        path: PathBuf,
        /// `"point"` or `"value"`.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The offending number(s).
        text: String,
    },
    /// Writing failed.
    #[error("could not write {}: {source}.", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// A tetrahedral grid with one point scalar, as read back from a VTK file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtkTetGrid {
    /// Vertex positions.
    pub points: Vec<DVec3>,
    /// Vertex ids of each tetrahedron, in file order.
    pub tets: Vec<[u32; 4]>,
    /// One value per point.
    pub values: Vec<f64>,
    /// The scalar's name.
    pub value_name: String,
}

/// Reads a `.vtu` file of tetrahedra with its first scalar point data array (the general
/// reader of [`load_any`](crate::load_any), narrowed to tetrahedral meshes).
///
/// # Errors
///
/// [`ReadError`] as [`load_any`](crate::load_any), or when the file holds cells other than
/// tetrahedra.
pub fn read_vtu(path: &Path) -> Result<VtkTetGrid, ReadError> {
    read_tet_grid(path, Format::Vtu)
}

/// Reads a legacy VTK (ASCII or binary) unstructured grid of tetrahedra with its first scalar
/// point data array (the general reader, narrowed to tetrahedral meshes).
///
/// # Errors
///
/// [`ReadError`] as [`load_any`](crate::load_any), or when the file holds another data set
/// type or cells other than tetrahedra.
pub fn read_legacy_vtk(path: &Path) -> Result<VtkTetGrid, ReadError> {
    read_tet_grid(path, Format::LegacyVtk)
}

fn read_tet_grid(path: &Path, format: Format) -> Result<VtkTetGrid, ReadError> {
    let ctx = Ctx::new(path, format);
    let data = std::fs::read(path).map_err(|e| ctx.io(e))?;
    let mesh = match parse_as(&data, path, format, &LoadOptions::default())? {
        Dataset::Mesh(mesh) => mesh,
        other => {
            return Err(ctx.unexpected(
                Location::File,
                "an unstructured grid of tetrahedra",
                other.describe(),
            ))
        }
    };
    if let Some(cell) = mesh.cell_types.iter().position(|&t| t != CellType::Tetra) {
        return Err(ctx.unexpected(
            Location::File,
            "only tetrahedra (VTK_TETRA, type 10)",
            format!("cell {cell} of type {}", mesh.cell_types[cell].name()),
        ));
    }
    Ok(VtkTetGrid {
        tets: mesh
            .connectivity
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect(),
        points: mesh.points,
        values: mesh.values,
        value_name: mesh.value_name,
    })
}

/// Writes `mesh` with `values` (one per point, named `value_name`) in the format given by
/// `path`'s extension: `.vtu` as [`write_vtu`], `.vtk` as [`write_legacy_vtk`].
///
/// # Errors
///
/// [`WriteError::UnsupportedExtension`] for any other extension, else as the chosen writer.
pub fn write_mesh(
    path: &Path,
    mesh: &TetMesh,
    values: &[f64],
    value_name: &str,
) -> Result<(), WriteError> {
    match MeshFormat::from_path(path)? {
        MeshFormat::Vtu => write_vtu(path, mesh, values, value_name),
        MeshFormat::LegacyVtk => write_legacy_vtk(path, mesh, values, value_name),
    }
}

/// The checks every writer makes before creating any file.
fn validate(path: &Path, mesh: &TetMesh, values: &[f64]) -> Result<(), WriteError> {
    let n = mesh.points.len();
    if values.len() != n {
        return Err(WriteError::ValueCount {
            path: path.to_owned(),
            points: n,
            values: values.len(),
        });
    }
    if let Some(index) = mesh.points.iter().position(|p| !p.is_finite()) {
        let p = mesh.points[index];
        return Err(WriteError::NonFinite {
            path: path.to_owned(),
            what: "point",
            index,
            text: format!("{} {} {}", p.x, p.y, p.z),
        });
    }
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(WriteError::NonFinite {
            path: path.to_owned(),
            what: "value",
            index,
            text: values[index].to_string(),
        });
    }
    for (tet, ids) in mesh.tets.iter().enumerate() {
        if let Some(&vertex) = ids.iter().find(|&&v| v as usize >= n) {
            return Err(WriteError::BadVertex {
                path: path.to_owned(),
                tet,
                vertex,
                points: n,
            });
        }
    }
    Ok(())
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> WriteError + '_ {
    move |source| WriteError::Io {
        path: path.to_owned(),
        source,
    }
}
