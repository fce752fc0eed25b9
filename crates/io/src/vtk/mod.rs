//! Writing a tetrahedral mesh with one point-data scalar as VTK files that ParaView opens,
//! and reading those files back.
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
//!
//! Every cell is `VTK_TETRA` (type 10) with the mesh's vertex order. [`TetMesh`] keeps its
//! tetrahedra positively oriented, `(b − a) × (c − a) · (d − a) > 0`, which is VTK's
//! convention, so no reordering is needed. The adjacency (`neighbors`) is not written.
//!
//! All writers validate their input first (one value per point, vertex ids in range, finite
//! numbers) and write through [`atomic_write`](crate::atomic_write), so no partial file is
//! left on any error.
//!
//! [`read_vtu`], [`read_vtp`] and [`read_legacy_vtk`] read back the files these writers produce (and legacy
//! ASCII files of the same shape written by other tools), for tests and round trips; they are
//! not general VTK readers.

mod legacy;
mod polydata;
#[cfg(test)]
mod tests;
mod xml;

use std::path::{Path, PathBuf};

use tetcloud_geom::{DVec3, TetMesh};

pub use legacy::{read_legacy_vtk, write_legacy_vtk};
pub use polydata::{read_vtp, write_vtp, VtkPolyData};
pub use xml::{read_vtu, write_vtu};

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

/// Why a VTK file could not be read back.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be read.
    #[error("could not read {}: {source}.", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The content is not what the reader understands.
    #[error("{}:{line}: {message}.", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line (for binary `.vtu` data: the line of the `<AppendedData>` tag).
        line: u64,
        /// What is wrong.
        message: String,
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
