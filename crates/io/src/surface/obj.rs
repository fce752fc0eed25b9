//! Wavefront OBJ text.

use std::io::Write;
use std::path::Path;

use super::{io_error, validate, SurfaceError, SurfaceView};
use crate::atomic_write;

/// Writes `surface` as Wavefront OBJ (see the [module doc](super)): `v` and `vn` lines in
/// vertex order, then one `f a//a b//b c//c` line per triangle (1-based ids).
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
/// use tetcloud_io::surface::{write_obj, SurfaceView};
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("triangle.obj");
/// write_obj(&path, &SurfaceView {
///     positions: &[DVec3::ZERO, DVec3::X, DVec3::Y],
///     normals: &[DVec3::Z; 3],
///     values: &[0.5; 3],
///     value_name: "f",
///     triangles: &[[0, 1, 2]],
/// })?;
/// let text = std::fs::read_to_string(&path)?;
/// assert!(text.ends_with("vn 0.0 0.0 1.0\nf 1//1 2//2 3//3\n"));
/// # Ok(()) }
/// ```
pub fn write_obj(path: &Path, surface: &SurfaceView<'_>) -> Result<(), SurfaceError> {
    validate(path, surface)?;
    let mut levels: Vec<f64> = surface.values.to_vec();
    levels.sort_unstable_by(f64::total_cmp);
    levels.dedup();
    atomic_write(path, |w: &mut dyn Write| {
        writeln!(
            w,
            "# tetcloud isosurface: {} vertices, {} triangles, counter-clockwise towards \
             increasing {}",
            surface.positions.len(),
            surface.triangles.len(),
            surface.value_name.replace(['\n', '\r'], " ")
        )?;
        if levels.len() <= 16 {
            let list: Vec<String> = levels.iter().map(|v| format!("{v:?}")).collect();
            writeln!(w, "# isovalues: {}", list.join(" "))?;
        }
        for p in surface.positions {
            writeln!(w, "v {:?} {:?} {:?}", p.x, p.y, p.z)?;
        }
        for n in surface.normals {
            writeln!(w, "vn {:?} {:?} {:?}", n.x, n.y, n.z)?;
        }
        for t in surface.triangles {
            let [a, b, c] = t.map(|v| u64::from(v) + 1);
            writeln!(w, "f {a}//{a} {b}//{b} {c}//{c}")?;
        }
        Ok(())
    })
    .map_err(io_error(path))
}
