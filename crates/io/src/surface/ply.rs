//! Binary little-endian PLY through `ply-rs-bw`: the header from its element definitions,
//! then every vertex and face streamed through its little-endian element writer (no
//! per-element property maps are built).

use std::io::Write;
use std::path::Path;

use ply_rs_bw::ply::{
    Addable, ElementDef, Encoding, Header, PropertyAccess, PropertyDef, PropertyType, ScalarType,
};
use ply_rs_bw::writer::Writer;

use super::{io_error, validate, SurfaceError, SurfaceView};
use crate::atomic_write;

/// The vertex properties, in file order.
const VERTEX_PROPERTIES: [&str; 7] = ["x", "y", "z", "nx", "ny", "nz", "value"];

/// One vertex row, in single precision.
struct Vertex([f32; 7]);

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex([0.0; 7])
    }
    fn get_float(&self, name: &str) -> Option<f32> {
        let k = VERTEX_PROPERTIES.iter().position(|&p| p == name)?;
        Some(self.0[k])
    }
}

/// One face row.
struct Face([i32; 3]);

impl PropertyAccess for Face {
    fn new() -> Self {
        Face([0; 3])
    }
    fn get_list_int(&self, name: &str) -> Option<&[i32]> {
        (name == "vertex_indices").then_some(&self.0[..])
    }
}

/// The PLY header for `vertices` vertices and `faces` triangles.
fn header(vertices: usize, faces: usize) -> Header {
    let mut header = Header::new();
    header.encoding = Encoding::BinaryLittleEndian;
    header
        .comments
        .push("tetcloud isosurface: counter-clockwise towards increasing value".to_owned());
    let mut vertex = ElementDef::new("vertex".to_owned());
    vertex.count = vertices;
    for name in VERTEX_PROPERTIES {
        vertex.properties.add(PropertyDef::new(
            name.to_owned(),
            PropertyType::Scalar(ScalarType::Float),
        ));
    }
    header.elements.add(vertex);
    let mut face = ElementDef::new("face".to_owned());
    face.count = faces;
    face.properties.add(PropertyDef::new(
        "vertex_indices".to_owned(),
        PropertyType::List(ScalarType::UChar, ScalarType::Int),
    ));
    header.elements.add(face);
    header
}

/// Writes `surface` as binary little-endian PLY (see the [module doc](super)).
///
/// # Errors
///
/// [`SurfaceError`] when the input is inconsistent (checked before any file is created), has
/// more than `i32::MAX` vertices, or writing fails; no file is left at `path` then.
///
/// # Example
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use tetcloud_geom::DVec3;
/// use tetcloud_io::surface::{write_ply, SurfaceView};
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("triangle.ply");
/// write_ply(&path, &SurfaceView {
///     positions: &[DVec3::ZERO, DVec3::X, DVec3::Y],
///     normals: &[DVec3::Z; 3],
///     values: &[0.5; 3],
///     value_name: "f",
///     triangles: &[[0, 1, 2]],
/// })?;
/// let bytes = std::fs::read(&path)?;
/// assert!(bytes.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
/// # Ok(()) }
/// ```
pub fn write_ply(path: &Path, surface: &SurfaceView<'_>) -> Result<(), SurfaceError> {
    validate(path, surface)?;
    let n = surface.positions.len();
    if i32::try_from(n).is_err() {
        return Err(SurfaceError::TooLarge {
            path: path.to_owned(),
            vertices: n,
        });
    }
    let header = header(n, surface.triangles.len());
    let (Some(vertex_def), Some(face_def)) =
        (header.elements.get("vertex"), header.elements.get("face"))
    else {
        return Err(io_error(path)(std::io::Error::other(
            "the PLY header lost an element",
        )));
    };
    atomic_write(path, |mut w: &mut dyn Write| {
        let vertices = Writer::<Vertex>::new();
        vertices.write_header(&mut w, &header)?;
        for ((p, n), &v) in surface
            .positions
            .iter()
            .zip(surface.normals)
            .zip(surface.values)
        {
            let row = Vertex([p.x, p.y, p.z, n.x, n.y, n.z, v].map(|x| x as f32));
            vertices.write_little_endian_element(&mut w, &row, vertex_def)?;
        }
        let faces = Writer::<Face>::new();
        for t in surface.triangles {
            // Ids are below i32::MAX (checked above).
            let row = Face(t.map(|v| v as i32));
            faces.write_little_endian_element(&mut w, &row, face_def)?;
        }
        Ok(())
    })
    .map_err(io_error(path))
}
