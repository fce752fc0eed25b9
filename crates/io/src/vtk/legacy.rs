//! Writing legacy ASCII VTK (`.vtk`), `UNSTRUCTURED_GRID` with `VTK_TETRA` cells.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::TetMesh;

use super::{io_error, validate, WriteError, VTK_TETRA};
use crate::atomic_write;

/// The legacy format allows no blanks in an array name: they become `_` (and an empty name
/// becomes `value`).
fn legacy_name(name: &str) -> String {
    let name: String = name
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if name.is_empty() {
        "value".to_owned()
    } else {
        name
    }
}

/// Writes `mesh` with `values` as a legacy ASCII VTK file (see the [module doc](super)).
/// Blanks in `value_name` become `_`, since the format does not allow them.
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
/// use tetcloud_io::vtk::{read_legacy_vtk, write_legacy_vtk};
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     tets: vec![[0, 1, 2, 3]],
///     neighbors: vec![[NO_NEIGHBOR; 4]],
/// };
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("tet.vtk");
/// write_legacy_vtk(&path, &mesh, &[0.0, 0.1, 0.2, 0.3], "f")?;
/// let back = read_legacy_vtk(&path)?;
/// assert_eq!(back.points, mesh.points);
/// assert_eq!(back.tets, mesh.tets);
/// assert_eq!(back.values, [0.0, 0.1, 0.2, 0.3]);
/// # Ok(()) }
/// ```
pub fn write_legacy_vtk(
    path: &Path,
    mesh: &TetMesh,
    values: &[f64],
    value_name: &str,
) -> Result<(), WriteError> {
    validate(path, mesh, values)?;
    let name = legacy_name(value_name);
    atomic_write(path, |w: &mut dyn Write| {
        writeln!(w, "# vtk DataFile Version 3.0")?;
        writeln!(w, "tetcloud tetrahedral mesh")?;
        writeln!(w, "ASCII")?;
        writeln!(w, "DATASET UNSTRUCTURED_GRID")?;
        writeln!(w, "POINTS {} double", mesh.points.len())?;
        for p in &mesh.points {
            writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
        }
        let m = mesh.tets.len();
        writeln!(w, "CELLS {m} {}", 5 * m)?;
        for [a, b, c, d] in &mesh.tets {
            writeln!(w, "4 {a} {b} {c} {d}")?;
        }
        writeln!(w, "CELL_TYPES {m}")?;
        for _ in 0..m {
            writeln!(w, "{VTK_TETRA}")?;
        }
        writeln!(w, "POINT_DATA {}", values.len())?;
        writeln!(w, "SCALARS {name} double 1")?;
        writeln!(w, "LOOKUP_TABLE default")?;
        for v in values {
            writeln!(w, "{v:?}")?;
        }
        Ok(())
    })
    .map_err(io_error(path))
}
