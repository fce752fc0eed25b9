//! Writing VTK XML unstructured grids (`.vtu`) with raw appended binary arrays.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::TetMesh;

use super::{io_error, validate, WriteError, VTK_TETRA};
use crate::atomic_write;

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
    let n = mesh.points.len() as u64;
    let m = mesh.tets.len() as u64;
    let name = escape_attr(value_name);
    // Each appended block is a UInt64 byte count followed by the data.
    let sizes = [8 * n, 24 * n, 32 * m, 8 * m, m];
    let mut offsets = [0u64; 5];
    for k in 1..5 {
        offsets[k] = offsets[k - 1] + 8 + sizes[k - 1];
    }
    atomic_write(path, |w: &mut dyn Write| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
             header_type=\"UInt64\">"
        )?;
        writeln!(w, "  <UnstructuredGrid>")?;
        writeln!(
            w,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{m}\">"
        )?;
        writeln!(w, "      <PointData Scalars=\"{name}\">")?;
        writeln!(
            w,
            "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"1\" \
             format=\"appended\" offset=\"{}\"/>",
            offsets[0]
        )?;
        writeln!(w, "      </PointData>")?;
        writeln!(w, "      <Points>")?;
        writeln!(
            w,
            "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" \
             format=\"appended\" offset=\"{}\"/>",
            offsets[1]
        )?;
        writeln!(w, "      </Points>")?;
        writeln!(w, "      <Cells>")?;
        for (k, (ty, array)) in [
            ("Int64", "connectivity"),
            ("Int64", "offsets"),
            ("UInt8", "types"),
        ]
        .into_iter()
        .enumerate()
        {
            writeln!(
                w,
                "        <DataArray type=\"{ty}\" Name=\"{array}\" format=\"appended\" \
                 offset=\"{}\"/>",
                offsets[k + 2]
            )?;
        }
        writeln!(w, "      </Cells>")?;
        writeln!(w, "    </Piece>")?;
        writeln!(w, "  </UnstructuredGrid>")?;
        writeln!(w, "  <AppendedData encoding=\"raw\">")?;
        w.write_all(b"   _")?;

        w.write_all(&sizes[0].to_le_bytes())?;
        for v in values {
            w.write_all(&v.to_le_bytes())?;
        }
        w.write_all(&sizes[1].to_le_bytes())?;
        for p in &mesh.points {
            for c in [p.x, p.y, p.z] {
                w.write_all(&c.to_le_bytes())?;
            }
        }
        w.write_all(&sizes[2].to_le_bytes())?;
        for tet in &mesh.tets {
            for &v in tet {
                w.write_all(&i64::from(v).to_le_bytes())?;
            }
        }
        w.write_all(&sizes[3].to_le_bytes())?;
        for k in 1..=m {
            w.write_all(&(4 * k).to_le_bytes())?;
        }
        w.write_all(&sizes[4].to_le_bytes())?;
        let types = vec![VTK_TETRA; 4096];
        let mut left = m as usize;
        while left > 0 {
            let chunk = left.min(types.len());
            w.write_all(&types[..chunk])?;
            left -= chunk;
        }
        writeln!(w)?;
        writeln!(w, "  </AppendedData>")?;
        writeln!(w, "</VTKFile>")?;
        Ok(())
    })
    .map_err(io_error(path))
}
