//! Python bindings of tetcloud: the extension module `tetcloud._tetcloud`.
//!
//! The public Python API is the package `tetcloud` (`python/tetcloud/__init__.py`), which
//! re-exports these functions and classes and adds the pure-Python pieces (the `Image`
//! array type that Jupyter shows, the contour result tuple). Everything that computes lives
//! in the library crates; this crate converts arrays, releases the GIL, and turns errors into
//! Python exceptions with the command line's messages.
//!
//! * [`triangulation`]: `delaunay(points)` and the `Triangulation` class (scipy's index
//!   conventions: simplices index the input points), point location ([`locate`]), vertex
//!   gradients, visibility order, validators, pyvista conversion.
//! * [`dataset`]: `load(path, …)`, every format `tetcloud_io::load_any` reads.
//! * [`scene`] and [`render`]: scene files or dicts, resolved as the CLI resolves them;
//!   `render` draws the cloud, contours, lights and clip planes.
//! * [`contour`]: isosurfaces by marching tetrahedra.
//! * [`convert`], [`error`], [`interrupt`]: array conversion (any float dtype in, arrays
//!   moved out without copies), exceptions, and long calls run off the Python thread with
//!   Ctrl-C checked while they run.

use pyo3::prelude::*;

pub mod contour;
pub mod convert;
pub mod dataset;
pub mod error;
pub mod interrupt;
pub mod locate;
pub mod render;
pub mod scene;
pub mod triangulation;

/// The native part of the `tetcloud` package.
#[pymodule]
fn _tetcloud(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("TetcloudWarning", py.get_type::<error::TetcloudWarning>())?;
    m.add_class::<triangulation::Triangulation>()?;
    m.add_class::<dataset::Dataset>()?;
    m.add_class::<render::Frame>()?;
    m.add_function(wrap_pyfunction!(triangulation::delaunay, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::load, m)?)?;
    m.add_function(wrap_pyfunction!(render::render_frame, m)?)?;
    m.add_function(wrap_pyfunction!(render::write_png, m)?)?;
    m.add_function(wrap_pyfunction!(render::encode_png, m)?)?;
    m.add_function(wrap_pyfunction!(contour::contour_arrays, m)?)?;
    Ok(())
}
