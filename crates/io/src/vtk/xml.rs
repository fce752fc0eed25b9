//! Writing VTK XML unstructured grids (`.vtu`) with raw appended binary arrays.

use std::path::Path;

use tetcloud_geom::TetMesh;

use super::{validate, WriteError};

/// Escapes text for an XML attribute value.
pub(crate) fn escape_attr(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Writes `mesh` with `values` as a VTK XML unstructured grid (see the [module doc](super)).
///
/// # Errors
///
/// [`WriteError`] when the input is inconsistent (checked before any file is created) or
/// writing fails; no file is left at `path` then.
///
/// # Example
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_io::vtk::{read_vtu, write_vtu};
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     tets: vec![[0, 1, 2, 3]],
///     neighbors: vec![[NO_NEIGHBOR; 4]],
/// };
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("tet.vtu");
/// write_vtu(&path, &mesh, &[0.0, 0.1, 0.2, 0.3], "temperature (C)")?;
/// let back = read_vtu(&path)?;
/// assert_eq!(back.points, mesh.points);
/// assert_eq!(back.tets, mesh.tets);
/// assert_eq!(back.value_name, "temperature (C)");
/// # Ok(()) }
/// ```
pub fn write_vtu(
    path: &Path,
    mesh: &TetMesh,
    values: &[f64],
    value_name: &str,
) -> Result<(), WriteError> {
    validate(path, mesh, values)?;
    // The general writer, with one scalar array: the same bytes.
    super::write_vtu_cells(
        path,
        &mesh.points,
        super::VtuCells::Tetrahedra(&mesh.tets),
        &[super::PointArray {
            name: value_name,
            components: 1,
            data: values,
        }],
    )
}
