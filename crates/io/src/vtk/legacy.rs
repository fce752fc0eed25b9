//! Legacy ASCII VTK (`.vtk`), `UNSTRUCTURED_GRID` with `VTK_TETRA` cells.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::{DVec3, TetMesh};

use super::{io_error, validate, ReadError, VtkTetGrid, WriteError, VTK_TETRA};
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

/// Whitespace-separated tokens with their 1-based line numbers.
struct Tokens<'a> {
    text: &'a str,
    pos: usize,
    line: u64,
    path: &'a Path,
}

impl<'a> Tokens<'a> {
    fn error(&self, message: String) -> ReadError {
        ReadError::Format {
            path: self.path.to_owned(),
            line: self.line,
            message,
        }
    }

    /// The rest of the current line (used for the free-form header lines).
    fn line_rest(&mut self) -> &'a str {
        let rest = &self.text[self.pos..];
        let len = rest.find('\n').unwrap_or(rest.len());
        self.pos += (len + 1).min(rest.len());
        self.line += 1;
        rest[..len].trim_end_matches('\r')
    }

    fn next(&mut self, what: &str) -> Result<&'a str, ReadError> {
        let bytes = self.text.as_bytes();
        while self.pos < bytes.len() && bytes[self.pos].is_ascii_whitespace() {
            if bytes[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < bytes.len() && !bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(self.error(format!("the file ends where {what} should be")));
        }
        Ok(&self.text[start..self.pos])
    }

    fn keyword(&mut self, expected: &str) -> Result<(), ReadError> {
        let token = self.next(expected)?;
        if token.eq_ignore_ascii_case(expected) {
            Ok(())
        } else {
            Err(self.error(format!("expected {expected}, found {token:?}")))
        }
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, ReadError> {
        let token = self.next(what)?;
        token
            .parse()
            .map_err(|_| self.error(format!("expected {what}, found {token:?}")))
    }
}

/// Reads a legacy ASCII VTK unstructured grid of tetrahedra with one point scalar, as
/// [`write_legacy_vtk`] writes it. Only `VTK_TETRA` cells are accepted; sections other than
/// `POINTS`, `CELLS`, `CELL_TYPES` and one `SCALARS` array of `POINT_DATA` are rejected.
///
/// # Errors
///
/// [`ReadError`] naming the line of the first problem.
pub fn read_legacy_vtk(path: &Path) -> Result<VtkTetGrid, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_owned(),
        source,
    })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| ReadError::Format {
        path: path.to_owned(),
        line: 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64,
        message: "the file is not ASCII text".to_owned(),
    })?;
    let mut t = Tokens {
        text,
        pos: 0,
        line: 1,
        path,
    };
    let version = t.line_rest();
    if !version.starts_with("# vtk DataFile Version") {
        return Err(ReadError::Format {
            path: path.to_owned(),
            line: 1,
            message: format!("not a legacy VTK file: the first line is {version:?}"),
        });
    }
    let _title = t.line_rest();
    let encoding = t.line_rest().trim();
    if !encoding.eq_ignore_ascii_case("ASCII") {
        return Err(ReadError::Format {
            path: path.to_owned(),
            line: 3,
            message: format!("only ASCII legacy files are supported, not {encoding:?}"),
        });
    }
    t.keyword("DATASET")?;
    t.keyword("UNSTRUCTURED_GRID")?;

    let mut grid = VtkTetGrid::default();
    t.keyword("POINTS")?;
    let n: usize = t.number("the number of points")?;
    let _type = t.next("the point type")?;
    grid.points.reserve(n);
    for _ in 0..n {
        let x = t.number("an x coordinate")?;
        let y = t.number("a y coordinate")?;
        let z = t.number("a z coordinate")?;
        grid.points.push(DVec3::new(x, y, z));
    }

    t.keyword("CELLS")?;
    let m: usize = t.number("the number of cells")?;
    let _size: usize = t.number("the cell list size")?;
    grid.tets.reserve(m);
    for _ in 0..m {
        let count: usize = t.number("a cell's vertex count")?;
        if count != 4 {
            return Err(t.error(format!(
                "a cell has {count} vertices; only tetrahedra (4) are supported"
            )));
        }
        let mut tet = [0u32; 4];
        for v in &mut tet {
            *v = t.number("a vertex id")?;
            if *v as usize >= n {
                return Err(t.error(format!("vertex id {v} is out of range (0..{n})")));
            }
        }
        grid.tets.push(tet);
    }

    t.keyword("CELL_TYPES")?;
    let m2: usize = t.number("the number of cell types")?;
    if m2 != m {
        return Err(t.error(format!("CELL_TYPES lists {m2} cells but CELLS has {m}")));
    }
    for _ in 0..m {
        let ty: u8 = t.number("a cell type")?;
        if ty != VTK_TETRA {
            return Err(t.error(format!("cell type {ty} is not VTK_TETRA ({VTK_TETRA})")));
        }
    }

    t.keyword("POINT_DATA")?;
    let n2: usize = t.number("the number of point values")?;
    if n2 != n {
        return Err(t.error(format!("POINT_DATA lists {n2} values but POINTS has {n}")));
    }
    t.keyword("SCALARS")?;
    grid.value_name = t.next("the scalar's name")?.to_owned();
    let _type = t.next("the scalar type")?;
    // Optional component count, then LOOKUP_TABLE name.
    let mut token = t.next("LOOKUP_TABLE")?;
    if token != "LOOKUP_TABLE" {
        if token != "1" {
            return Err(t.error(format!(
                "only 1-component scalars are supported, not {token:?}"
            )));
        }
        token = t.next("LOOKUP_TABLE")?;
    }
    if token != "LOOKUP_TABLE" {
        return Err(t.error(format!("expected LOOKUP_TABLE, found {token:?}")));
    }
    let _table = t.next("the lookup table's name")?;
    grid.values.reserve(n);
    for _ in 0..n {
        grid.values.push(t.number("a point value")?);
    }
    if let Ok(extra) = t.next("") {
        return Err(t.error(format!("unexpected {extra:?} after the point data")));
    }
    Ok(grid)
}
