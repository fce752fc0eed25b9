//! Writing triangle surfaces (isosurfaces) for ParaView, Blender and 3D printers.
//!
//! * [`write_ply`]: binary little-endian PLY through the `ply-rs-bw` crate: element `vertex`
//!   with `float` properties `x y z nx ny nz value`, element `face` with
//!   `list uchar int vertex_indices`. Single precision, as PLY consumers expect; the value
//!   property is named `value` whatever the data's column is called (PLY readers look for
//!   fixed names).
//! * [`write_vtp`](crate::vtk::write_vtp): VTK XML `PolyData` (`.vtp`), raw appended binary like
//!   the `.vtu` writer, `Float64` points, `Normals` and the value as point data, triangles as
//!   `Polys`; it round-trips bit for bit ([`read_vtp`](crate::vtk::read_vtp)).
//! * [`write_obj`]: Wavefront OBJ text, `v x y z`, `vn nx ny nz` and `f a//a b//b c//c`
//!   (1-based, vertex and normal sharing an index), numbers in Rust's shortest round-trip
//!   form. OBJ has no place for the value; a comment line states it.
//! * [`write_surface`] picks the format from the extension ([`SurfaceFormat::from_path`]).
//!
//! Triangles are written as given: tetcloud's isosurfaces are counter-clockwise seen from the
//! side of increasing values, the outward side for a surface enclosing a maximum. Every
//! writer validates its input first (matching lengths, finite numbers, vertex ids in range)
//! and writes through [`atomic_write`](crate::atomic_write): no partial file on any error.

mod obj;
mod ply;

use std::path::{Path, PathBuf};

use tetcloud_geom::DVec3;

pub use obj::write_obj;
pub use ply::write_ply;

/// A triangle surface to write, borrowed from whoever built it.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceView<'a> {
    /// Vertex positions.
    pub positions: &'a [DVec3],
    /// Unit vertex normals, one per vertex.
    pub normals: &'a [DVec3],
    /// A scalar per vertex (for an isosurface: its isovalue).
    pub values: &'a [f64],
    /// The scalar's name (used where the format has names: VTP, and the OBJ comment).
    pub value_name: &'a str,
    /// Triangles as vertex ids.
    pub triangles: &'a [[u32; 3]],
}

/// A surface file format, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SurfaceFormat {
    /// Binary little-endian PLY, `.ply`.
    Ply,
    /// VTK XML poly data, `.vtp`.
    Vtp,
    /// Wavefront OBJ, `.obj`.
    Obj,
}

impl SurfaceFormat {
    /// The format for `path`'s extension (`.ply`, `.vtp` or `.obj`, case-insensitively). Call
    /// it before expensive work to reject a bad output name early.
    ///
    /// # Errors
    ///
    /// [`SurfaceError::UnsupportedExtension`] for any other extension.
    ///
    /// ```
    /// use std::path::Path;
    /// use tetcloud_io::surface::SurfaceFormat;
    /// assert_eq!(SurfaceFormat::from_path(Path::new("out/iso.PLY")).ok(), Some(SurfaceFormat::Ply));
    /// assert!(SurfaceFormat::from_path(Path::new("iso.stl")).is_err());
    /// ```
    pub fn from_path(path: &Path) -> Result<Self, SurfaceError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("ply") => Ok(Self::Ply),
            Some("vtp") => Ok(Self::Vtp),
            Some("obj") => Ok(Self::Obj),
            _ => Err(SurfaceError::UnsupportedExtension {
                path: path.to_owned(),
            }),
        }
    }
}

/// Why a surface file could not be written. Nothing is left at the path in any case.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SurfaceError {
    /// The path's extension names no supported format.
    #[error(
        "cannot write {}: unknown surface format; use a file name ending in .ply (binary \
         PLY), .vtp (VTK XML poly data) or .obj (Wavefront OBJ).",
        path.display()
    )]
    UnsupportedExtension {
        /// The path.
        path: PathBuf,
    },
    /// The per-vertex arrays differ in length.
    #[error(
        "cannot write {}: {positions} positions but {normals} normals and {values} values.",
        path.display()
    )]
    LengthMismatch {
        /// The path.
        path: PathBuf,
        /// Number of positions.
        positions: usize,
        /// Number of normals.
        normals: usize,
        /// Number of values.
        values: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "cannot write {}: triangle {triangle} refers to vertex {vertex}, but the surface has \
         only {vertices} vertices.",
        path.display()
    )]
    BadVertex {
        /// The path.
        path: PathBuf,
        /// Index of the triangle.
        triangle: usize,
        /// The out-of-range vertex id.
        vertex: u32,
        /// Number of vertices.
        vertices: usize,
    },
    /// A number is NaN or infinite.
    #[error("cannot write {}: {what} {index} is not finite ({text}).", path.display())]
    NonFinite {
        /// The path.
        path: PathBuf,
        /// `"position"`, `"normal"` or `"value"`.
        what: &'static str,
        /// Its index.
        index: usize,
        /// The offending number(s).
        text: String,
    },
    /// The surface has more vertices than the format's indices can address.
    #[error(
        "cannot write {}: {vertices} vertices are more than the format's indices can address.",
        path.display()
    )]
    TooLarge {
        /// The path.
        path: PathBuf,
        /// Number of vertices.
        vertices: usize,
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

/// Writes `surface` in the format given by `path`'s extension.
///
/// # Errors
///
/// [`SurfaceError::UnsupportedExtension`] for an unknown extension, else as the chosen
/// writer.
pub fn write_surface(path: &Path, surface: &SurfaceView<'_>) -> Result<(), SurfaceError> {
    match SurfaceFormat::from_path(path)? {
        SurfaceFormat::Ply => write_ply(path, surface),
        SurfaceFormat::Vtp => crate::vtk::write_vtp(path, surface),
        SurfaceFormat::Obj => write_obj(path, surface),
    }
}

/// The checks every writer makes before creating any file.
pub(crate) fn validate(path: &Path, s: &SurfaceView<'_>) -> Result<(), SurfaceError> {
    let n = s.positions.len();
    if s.normals.len() != n || s.values.len() != n {
        return Err(SurfaceError::LengthMismatch {
            path: path.to_owned(),
            positions: n,
            normals: s.normals.len(),
            values: s.values.len(),
        });
    }
    for (what, data) in [("position", s.positions), ("normal", s.normals)] {
        if let Some(index) = data.iter().position(|p| !p.is_finite()) {
            let p = data[index];
            return Err(SurfaceError::NonFinite {
                path: path.to_owned(),
                what,
                index,
                text: format!("{} {} {}", p.x, p.y, p.z),
            });
        }
    }
    if let Some(index) = s.values.iter().position(|v| !v.is_finite()) {
        return Err(SurfaceError::NonFinite {
            path: path.to_owned(),
            what: "value",
            index,
            text: s.values[index].to_string(),
        });
    }
    for (triangle, t) in s.triangles.iter().enumerate() {
        if let Some(&vertex) = t.iter().find(|&&v| v as usize >= n) {
            return Err(SurfaceError::BadVertex {
                path: path.to_owned(),
                triangle,
                vertex,
                vertices: n,
            });
        }
    }
    Ok(())
}

pub(crate) fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> SurfaceError + '_ {
    move |source| SurfaceError::Io {
        path: path.to_owned(),
        source,
    }
}

#[cfg(test)]
mod tests;
