//! VTK XML poly data (`.vtp`) for triangle surfaces, in the layout of the `.vtu` writer: raw
//! appended little-endian arrays with `UInt64` headers.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::DVec3;

use super::xml::escape_attr;
use crate::atomic_write;
use crate::error::{Format, Location, Problem, ReadError};
use crate::surface::{io_error, validate, SurfaceError, SurfaceView};

/// A triangle surface as read back from a `.vtp` file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VtkPolyData {
    /// Vertex positions.
    pub points: Vec<DVec3>,
    /// The `Normals` point array.
    pub normals: Vec<DVec3>,
    /// The scalar point array.
    pub values: Vec<f64>,
    /// The scalar's name.
    pub value_name: String,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// Writes `surface` as VTK XML poly data: `Float64` points, point data `Normals` (3
/// components, the active normals) and the value (the active scalars, named
/// `surface.value_name`), triangles as `Polys` with `Int64` connectivity and offsets.
///
/// # Errors
///
/// [`SurfaceError`] when the input is inconsistent (checked before any file is created) or
/// writing fails; no file is left at `path` then.
///
/// # Example
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use tetcloud_geom::DVec3;
/// use tetcloud_io::surface::SurfaceView;
/// use tetcloud_io::vtk::{read_vtp, write_vtp};
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("triangle.vtp");
/// let positions = [DVec3::ZERO, DVec3::X, DVec3::Y];
/// write_vtp(&path, &SurfaceView {
///     positions: &positions,
///     normals: &[DVec3::Z; 3],
///     values: &[0.5; 3],
///     value_name: "temperature",
///     triangles: &[[0, 1, 2]],
/// })?;
/// let back = read_vtp(&path)?;
/// assert_eq!(back.points, positions);
/// assert_eq!(back.triangles, vec![[0, 1, 2]]);
/// assert_eq!(back.value_name, "temperature");
/// # Ok(()) }
/// ```
pub fn write_vtp(path: &Path, surface: &SurfaceView<'_>) -> Result<(), SurfaceError> {
    validate(path, surface)?;
    let n = surface.positions.len() as u64;
    let m = surface.triangles.len() as u64;
    let name = escape_attr(surface.value_name);
    // Normals are named "Normals"; a scalar of that name would clash.
    let name = if name == "Normals" {
        "Normals value".to_owned()
    } else {
        name
    };
    let sizes = [8 * n, 24 * n, 24 * n, 24 * m, 8 * m];
    let mut offsets = [0u64; 5];
    for k in 1..5 {
        offsets[k] = offsets[k - 1] + 8 + sizes[k - 1];
    }
    atomic_write(path, |w: &mut dyn Write| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" \
             header_type=\"UInt64\">"
        )?;
        writeln!(w, "  <PolyData>")?;
        writeln!(
            w,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" \
             NumberOfStrips=\"0\" NumberOfPolys=\"{m}\">"
        )?;
        writeln!(
            w,
            "      <PointData Scalars=\"{name}\" Normals=\"Normals\">"
        )?;
        writeln!(
            w,
            "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"1\" \
             format=\"appended\" offset=\"{}\"/>",
            offsets[0]
        )?;
        writeln!(
            w,
            "        <DataArray type=\"Float64\" Name=\"Normals\" NumberOfComponents=\"3\" \
             format=\"appended\" offset=\"{}\"/>",
            offsets[1]
        )?;
        writeln!(w, "      </PointData>")?;
        writeln!(w, "      <Points>")?;
        writeln!(
            w,
            "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" \
             format=\"appended\" offset=\"{}\"/>",
            offsets[2]
        )?;
        writeln!(w, "      </Points>")?;
        writeln!(w, "      <Polys>")?;
        for (k, array) in ["connectivity", "offsets"].into_iter().enumerate() {
            writeln!(
                w,
                "        <DataArray type=\"Int64\" Name=\"{array}\" format=\"appended\" \
                 offset=\"{}\"/>",
                offsets[k + 3]
            )?;
        }
        writeln!(w, "      </Polys>")?;
        writeln!(w, "    </Piece>")?;
        writeln!(w, "  </PolyData>")?;
        writeln!(w, "  <AppendedData encoding=\"raw\">")?;
        w.write_all(b"   _")?;
        w.write_all(&sizes[0].to_le_bytes())?;
        for v in surface.values {
            w.write_all(&v.to_le_bytes())?;
        }
        for (k, data) in [surface.normals, surface.positions].into_iter().enumerate() {
            w.write_all(&sizes[k + 1].to_le_bytes())?;
            for p in data {
                for c in [p.x, p.y, p.z] {
                    w.write_all(&c.to_le_bytes())?;
                }
            }
        }
        w.write_all(&sizes[3].to_le_bytes())?;
        for t in surface.triangles {
            for &v in t {
                w.write_all(&i64::from(v).to_le_bytes())?;
            }
        }
        w.write_all(&sizes[4].to_le_bytes())?;
        for k in 1..=m {
            w.write_all(&(3 * k).to_le_bytes())?;
        }
        writeln!(w)?;
        writeln!(w, "  </AppendedData>")?;
        writeln!(w, "</VTKFile>")?;
        Ok(())
    })
    .map_err(io_error(path))
}

/// One `<DataArray …/>` of the header: section, name, type, components, offset.
struct ArrayInfo {
    section: &'static str,
    name: String,
    ty: String,
    components: usize,
    offset: usize,
}

/// The value of attribute `key` in the tag text `tag`, unescaped.
fn attr(tag: &str, key: &str) -> Option<String> {
    let pattern = format!(" {key}=\"");
    let start = tag.find(&pattern)? + pattern.len();
    let len = tag[start..].find('"')?;
    Some(
        tag[start..start + len]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .replace("&amp;", "&"),
    )
}

/// A `.vtp` file as [`write_vtp`] writes it: one piece, raw appended `UInt64`-headed
/// little-endian arrays.
struct PolyFile<'a> {
    path: &'a Path,
    piece: &'a str,
    /// Byte offset of the appended data (after the `_`).
    data_at: usize,
    data: &'a [u8],
    arrays: Vec<ArrayInfo>,
}

impl<'a> PolyFile<'a> {
    fn error(path: &Path, at: Location, expected: &str, found: String) -> ReadError {
        ReadError::Format {
            path: path.to_owned(),
            format: Format::Vtu,
            at,
            problem: Problem::Unexpected {
                expected: expected.to_owned(),
                found,
            },
        }
    }

    fn fail(&self, expected: &str, found: String) -> ReadError {
        Self::error(
            self.path,
            Location::Byte(self.data_at as u64),
            expected,
            found,
        )
    }

    fn parse(path: &'a Path, bytes: &'a [u8]) -> Result<Self, ReadError> {
        let head = |expected: &str, found: &str| {
            Self::error(path, Location::Line(1), expected, found.to_owned())
        };
        let marker = b"<AppendedData encoding=\"raw\">";
        let tag_at = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .ok_or_else(|| head("a raw <AppendedData> block", "none"))?;
        let header = std::str::from_utf8(&bytes[..tag_at])
            .map_err(|_| head("a UTF-8 XML header", "other bytes"))?;
        let underscore = bytes[tag_at + marker.len()..]
            .iter()
            .position(|&b| b == b'_')
            .ok_or_else(|| head("'_' before the appended data", "none"))?;
        let data_at = tag_at + marker.len() + underscore + 1;
        if !header.contains("type=\"PolyData\"")
            || !header.contains("byte_order=\"LittleEndian\"")
            || !header.contains("header_type=\"UInt64\"")
        {
            return Err(head(
                "a little-endian PolyData with header_type=\"UInt64\"",
                "another <VTKFile>",
            ));
        }
        let piece_at = header
            .find("<Piece ")
            .ok_or_else(|| head("a <Piece> element", "none"))?;
        let piece = &header[piece_at..piece_at + header[piece_at..].find('>').unwrap_or(0)];
        let mut arrays = Vec::new();
        let mut rest = header;
        let mut section = "";
        while let Some(at) = rest.find('<') {
            let end = rest[at..].find('>').map_or(rest.len(), |e| at + e + 1);
            let tag = &rest[at..end];
            if let Some(open) = ["PointData", "Points", "Polys"].into_iter().find(|s| {
                tag.strip_prefix('<')
                    .and_then(|t| t.strip_prefix(s))
                    .is_some_and(|t| t.starts_with([' ', '>']))
                    && !tag.ends_with("/>")
            }) {
                section = open;
            } else if tag.starts_with("</") {
                section = "";
            } else if tag.starts_with("<DataArray") {
                arrays.push(ArrayInfo {
                    section,
                    name: attr(tag, "Name").unwrap_or_default(),
                    ty: attr(tag, "type").unwrap_or_default(),
                    components: attr(tag, "NumberOfComponents")
                        .and_then(|c| c.parse().ok())
                        .unwrap_or(1),
                    offset: attr(tag, "offset")
                        .and_then(|c| c.parse().ok())
                        .ok_or_else(|| head("a DataArray with an offset", tag))?,
                });
            }
            rest = &rest[end..];
        }
        Ok(PolyFile {
            path,
            piece,
            data_at,
            data: &bytes[data_at..],
            arrays,
        })
    }

    fn count(&self, key: &str) -> Result<usize, ReadError> {
        attr(self.piece, key)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| {
                Self::error(
                    self.path,
                    Location::Line(1),
                    &format!("a <Piece> {key}"),
                    self.piece.to_owned(),
                )
            })
    }

    fn array(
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
            .ok_or_else(|| self.fail(&format!("a DataArray named {name:?}"), "none".to_owned()))?;
        if info.ty != ty || info.components != components {
            return Err(self.fail(
                &format!("DataArray {name:?} of {ty} x {components}"),
                format!("{} x {}", info.ty, info.components),
            ));
        }
        let block = self.data.get(info.offset..info.offset + 8).ok_or_else(|| {
            self.fail(
                &format!("DataArray {name:?}"),
                "the end of the file".to_owned(),
            )
        })?;
        let len = u64::from_le_bytes(block.try_into().unwrap_or_default()) as usize;
        self.data
            .get(info.offset + 8..info.offset + 8 + len)
            .ok_or_else(|| {
                self.fail(
                    &format!("all of DataArray {name:?}"),
                    "the end of the file".to_owned(),
                )
            })
    }
}

fn f64s(raw: &[u8]) -> Vec<f64> {
    raw.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or_default()))
        .collect()
}

fn i64s(raw: &[u8]) -> Vec<i64> {
    raw.chunks_exact(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap_or_default()))
        .collect()
}

/// Reads a `.vtp` file as [`write_vtp`] writes it: one piece of triangles (`Polys` with
/// offsets `3, 6, …`), `Float64` points, normals and scalar (the first point-data array), raw
/// appended little-endian arrays with `UInt64` headers. For round trips; not a general poly
/// data reader.
///
/// # Errors
///
/// [`ReadError`] when the file is not of that shape.
pub fn read_vtp(path: &Path) -> Result<VtkPolyData, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_owned(),
        source,
    })?;
    let file = PolyFile::parse(path, &bytes)?;
    let n = file.count("NumberOfPoints")?;
    let m = file.count("NumberOfPolys")?;
    let value_name = file
        .arrays
        .iter()
        .find(|a| a.section == "PointData" && a.name != "Normals")
        .map(|a| a.name.clone())
        .ok_or_else(|| file.fail("a scalar point-data array", "none".to_owned()))?;
    let values = f64s(file.array("PointData", &value_name, "Float64", 1)?);
    let vec3s = |raw: &[u8]| -> Vec<DVec3> {
        f64s(raw)
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect()
    };
    let has_normals = file
        .arrays
        .iter()
        .any(|a| a.section == "PointData" && a.name == "Normals");
    let normals = if has_normals {
        vec3s(file.array("PointData", "Normals", "Float64", 3)?)
    } else {
        Vec::new()
    };
    let points = vec3s(file.array("Points", "Points", "Float64", 3)?);
    let connectivity = i64s(file.array("Polys", "connectivity", "Int64", 1)?);
    let offsets = i64s(file.array("Polys", "offsets", "Int64", 1)?);
    if values.len() != n || points.len() != n || (has_normals && normals.len() != n) {
        return Err(file.fail(
            &format!("{n} points, values and normals"),
            format!("{} points", points.len()),
        ));
    }
    if connectivity.len() != 3 * m || offsets.len() != m {
        return Err(file.fail(
            &format!("{m} triangles"),
            format!("{} offsets", offsets.len()),
        ));
    }
    if let Some(k) = (0..m).find(|&k| offsets[k] != 3 * (k as i64 + 1)) {
        return Err(file.fail(
            "triangles only",
            format!("polygon {k} ending at {}", offsets[k]),
        ));
    }
    let mut triangles = Vec::with_capacity(m);
    for (k, c) in connectivity.chunks_exact(3).enumerate() {
        let mut t = [0u32; 3];
        for (slot, &v) in t.iter_mut().zip(c) {
            *slot = u32::try_from(v)
                .ok()
                .filter(|&v| (v as usize) < n)
                .ok_or_else(|| {
                    file.fail(
                        &format!("point ids below {n}"),
                        format!("{v} in triangle {k}"),
                    )
                })?;
        }
        triangles.push(t);
    }
    Ok(VtkPolyData {
        points,
        normals,
        values,
        value_name,
        triangles,
    })
}
