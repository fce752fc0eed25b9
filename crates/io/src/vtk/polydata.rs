//! VTK XML poly data (`.vtp`) for triangle surfaces, in the layout of the `.vtu` writer: raw
//! appended little-endian arrays with `UInt64` headers.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::DVec3;

use super::xml::{escape_attr, f64s, i64s, AppendedFile};
use super::ReadError;
use crate::atomic_write;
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

/// Reads a `.vtp` file as [`write_vtp`] writes it: one piece of triangles (`Polys` with
/// offsets `3, 6, …`), `Float64` points, normals and scalar.
///
/// # Errors
///
/// [`ReadError`] when the file is not of that shape.
pub fn read_vtp(path: &Path) -> Result<VtkPolyData, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_owned(),
        source,
    })?;
    let file = AppendedFile::parse(path, &bytes, "PolyData", &["PointData", "Points", "Polys"])?;
    let n = file.count("NumberOfPoints")?;
    let m = file.count("NumberOfPolys")?;
    let value_name = file.first_point_array()?;
    let values = f64s(file.array("PointData", &value_name, "Float64", 1)?);
    let vec3s = |raw: &[u8]| -> Vec<DVec3> {
        f64s(raw)
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect()
    };
    let normals = if file.has("PointData", "Normals") {
        vec3s(file.array("PointData", "Normals", "Float64", 3)?)
    } else {
        Vec::new()
    };
    let points = vec3s(file.array("Points", "Points", "Float64", 3)?);
    let connectivity = i64s(file.array("Polys", "connectivity", "Int64", 1)?);
    let offsets = i64s(file.array("Polys", "offsets", "Int64", 1)?);
    if values.len() != n || points.len() != n || (!normals.is_empty() && normals.len() != n) {
        return Err(file.fail_data(format!("expected {n} points, values and normals")));
    }
    if connectivity.len() != 3 * m || offsets.len() != m {
        return Err(file.fail_data(format!("expected {m} triangles")));
    }
    if let Some(k) = (0..m).find(|&k| offsets[k] != 3 * (k as i64 + 1)) {
        return Err(file.fail_data(format!("polygon {k} is not a triangle")));
    }
    let mut triangles = Vec::with_capacity(m);
    for (k, c) in connectivity.chunks_exact(3).enumerate() {
        let mut t = [0u32; 3];
        for (slot, &v) in t.iter_mut().zip(c) {
            *slot = u32::try_from(v)
                .ok()
                .filter(|&v| (v as usize) < n)
                .ok_or_else(|| {
                    file.fail_data(format!("triangle {k} has vertex id {v} out of range"))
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
