//! VTK XML unstructured grid (`.vtu`) with raw appended binary arrays.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::{DVec3, TetMesh};

use super::{io_error, validate, ReadError, VtkTetGrid, WriteError, VTK_TETRA};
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

fn unescape_attr(text: &str) -> String {
    text.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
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

/// One `<DataArray …/>` of the header.
struct ArrayInfo {
    /// The enclosing element, e.g. `PointData`, `Points`, `Cells` or `Polys`.
    section: &'static str,
    name: String,
    ty: String,
    components: usize,
    offset: usize,
}

/// The value of attribute `key` in the tag text `tag`.
fn attr(tag: &str, key: &str) -> Option<String> {
    let pattern = format!(" {key}=\"");
    let start = tag.find(&pattern)? + pattern.len();
    let len = tag[start..].find('"')?;
    Some(unescape_attr(&tag[start..start + len]))
}

/// A VTK XML file with one piece and raw appended `UInt64`-headed little-endian arrays, as
/// this crate's writers produce: the header's arrays, found by section and name. Shared by
/// the `.vtu` and `.vtp` readers.
pub(crate) struct AppendedFile<'a> {
    path: &'a Path,
    piece: &'a str,
    /// 1-based line of the `<AppendedData>` tag.
    tag_line: u64,
    data: &'a [u8],
    arrays: Vec<ArrayInfo>,
    /// The name of the first `PointData` array.
    first_point_array: Option<String>,
}

impl<'a> AppendedFile<'a> {
    /// Parses the header of `bytes` (read from `path`), which must declare `grid_type`
    /// (`UnstructuredGrid`, `PolyData`); `sections` are the elements whose arrays are kept.
    pub(crate) fn parse(
        path: &'a Path,
        bytes: &'a [u8],
        grid_type: &str,
        sections: &[&'static str],
    ) -> Result<Self, ReadError> {
        let fail = |line: u64, message: String| ReadError::Format {
            path: path.to_owned(),
            line,
            message,
        };
        let marker = b"<AppendedData encoding=\"raw\">";
        let tag_at = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .ok_or_else(|| fail(1, "no raw <AppendedData> block".to_owned()))?;
        let header = std::str::from_utf8(&bytes[..tag_at])
            .map_err(|_| fail(1, "the XML header is not UTF-8".to_owned()))?;
        let tag_line = 1 + header.matches('\n').count() as u64;
        let underscore = bytes[tag_at + marker.len()..]
            .iter()
            .position(|&b| b == b'_')
            .ok_or_else(|| fail(tag_line, "no '_' starts the appended data".to_owned()))?;
        let data = &bytes[tag_at + marker.len() + underscore + 1..];

        if !header.contains(&format!("type=\"{grid_type}\""))
            || !header.contains("byte_order=\"LittleEndian\"")
            || !header.contains("header_type=\"UInt64\"")
        {
            return Err(fail(
                2,
                format!("expected a little-endian {grid_type} with header_type=\"UInt64\""),
            ));
        }
        let piece_at = header
            .find("<Piece ")
            .ok_or_else(|| fail(1, "no <Piece> element".to_owned()))?;
        let piece = &header[piece_at..piece_at + header[piece_at..].find('>').unwrap_or(0)];

        let mut arrays = Vec::new();
        let mut rest = header;
        let mut section = "";
        let mut first_point_array = None;
        while let Some(at) = rest.find('<') {
            let end = rest[at..].find('>').map_or(rest.len(), |e| at + e + 1);
            let tag = &rest[at..end];
            if let Some(open) = sections.iter().copied().find(|s| {
                tag.strip_prefix('<')
                    .and_then(|t| t.strip_prefix(s))
                    .is_some_and(|t| t.starts_with([' ', '>']))
                    && !tag.ends_with("/>")
            }) {
                section = open;
            } else if tag.starts_with("</") {
                section = "";
            } else if tag.starts_with("<DataArray") {
                let info = ArrayInfo {
                    section,
                    name: attr(tag, "Name").unwrap_or_default(),
                    ty: attr(tag, "type").unwrap_or_default(),
                    components: attr(tag, "NumberOfComponents")
                        .and_then(|c| c.parse().ok())
                        .unwrap_or(1),
                    offset: attr(tag, "offset")
                        .and_then(|c| c.parse().ok())
                        .ok_or_else(|| fail(1, format!("a DataArray has no offset: {tag}")))?,
                };
                if section == "PointData" && first_point_array.is_none() {
                    first_point_array = Some(info.name.clone());
                }
                arrays.push(info);
            }
            rest = &rest[end..];
        }
        Ok(AppendedFile {
            path,
            piece,
            tag_line,
            data,
            arrays,
            first_point_array,
        })
    }

    /// A format error at `line`.
    pub(crate) fn fail(&self, line: u64, message: String) -> ReadError {
        ReadError::Format {
            path: self.path.to_owned(),
            line,
            message,
        }
    }

    /// A format error in the appended data.
    pub(crate) fn fail_data(&self, message: String) -> ReadError {
        self.fail(self.tag_line, message)
    }

    /// The `<Piece>` attribute `key` as a count.
    pub(crate) fn count(&self, key: &str) -> Result<usize, ReadError> {
        attr(self.piece, key)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| self.fail(1, format!("the <Piece> has no valid {key}")))
    }

    /// The name of the first point-data array.
    pub(crate) fn first_point_array(&self) -> Result<String, ReadError> {
        self.first_point_array
            .clone()
            .ok_or_else(|| self.fail(1, "no point-data array".to_owned()))
    }

    /// Whether `section` has an array named `name`.
    pub(crate) fn has(&self, section: &str, name: &str) -> bool {
        self.arrays
            .iter()
            .any(|a| a.section == section && a.name == name)
    }

    /// The raw bytes of array `name` in `section`, which must be `ty` × `components`.
    pub(crate) fn array(
        &self,
        section: &str,
        name: &str,
        ty: &str,
        components: usize,
    ) -> Result<&'a [u8], ReadError> {
        let info = self
            .arrays
            .iter()
            .find(|a| a.section == section && a.name == name)
            .ok_or_else(|| self.fail(1, format!("no DataArray named {name:?}")))?;
        if info.ty != ty || info.components != components {
            return Err(self.fail(
                1,
                format!(
                    "DataArray {name:?} is {} x {}, expected {ty} x {components}",
                    info.ty, info.components
                ),
            ));
        }
        let block = self
            .data
            .get(info.offset..info.offset + 8)
            .ok_or_else(|| self.fail_data(format!("DataArray {name:?} lies past the end")))?;
        let len = u64::from_le_bytes(block.try_into().unwrap_or_default()) as usize;
        self.data
            .get(info.offset + 8..info.offset + 8 + len)
            .ok_or_else(|| self.fail_data(format!("DataArray {name:?} is cut short")))
    }
}

/// Little-endian `f64`s.
pub(crate) fn f64s(raw: &[u8]) -> Vec<f64> {
    raw.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or_default()))
        .collect()
}

/// Little-endian `i64`s.
pub(crate) fn i64s(raw: &[u8]) -> Vec<i64> {
    raw.chunks_exact(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap_or_default()))
        .collect()
}

/// Reads a `.vtu` file as [`write_vtu`] writes it: one piece, raw appended `UInt64`-headed
/// little-endian arrays, `Float64` points and scalar, `Int64` connectivity and offsets,
/// `UInt8` types, all cells `VTK_TETRA`.
///
/// # Errors
///
/// [`ReadError`] when the file is not of that shape.
pub fn read_vtu(path: &Path) -> Result<VtkTetGrid, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_owned(),
        source,
    })?;
    let file = AppendedFile::parse(
        path,
        &bytes,
        "UnstructuredGrid",
        &["PointData", "Points", "Cells"],
    )?;
    let n = file.count("NumberOfPoints")?;
    let m = file.count("NumberOfCells")?;
    let value_name = file.first_point_array()?;
    let values = f64s(file.array("PointData", &value_name, "Float64", 1)?);
    let coords = f64s(file.array("Points", "Points", "Float64", 3)?);
    let connectivity = i64s(file.array("Cells", "connectivity", "Int64", 1)?);
    let cell_offsets = i64s(file.array("Cells", "offsets", "Int64", 1)?);
    let types = file.array("Cells", "types", "UInt8", 1)?;
    if values.len() != n || coords.len() != 3 * n {
        return Err(file.fail_data(format!("expected {n} points and values")));
    }
    if connectivity.len() != 4 * m || cell_offsets.len() != m || types.len() != m {
        return Err(file.fail_data(format!("expected {m} tetrahedra")));
    }
    if let Some(k) = types.iter().position(|&t| t != VTK_TETRA) {
        return Err(file.fail_data(format!("cell {k} has type {}, not VTK_TETRA", types[k])));
    }
    if let Some(k) = (0..m).find(|&k| cell_offsets[k] != 4 * (k as i64 + 1)) {
        return Err(file.fail_data(format!("cell {k} does not have 4 vertices")));
    }
    let mut tets = Vec::with_capacity(m);
    for (k, c) in connectivity.chunks_exact(4).enumerate() {
        let mut tet = [0u32; 4];
        for (slot, &v) in tet.iter_mut().zip(c) {
            *slot = u32::try_from(v)
                .ok()
                .filter(|&v| (v as usize) < n)
                .ok_or_else(|| {
                    file.fail_data(format!("cell {k} has vertex id {v} out of range"))
                })?;
        }
        tets.push(tet);
    }
    Ok(VtkTetGrid {
        points: coords
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect(),
        tets,
        values,
        value_name,
    })
}
