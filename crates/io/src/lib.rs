//! File input and output for tetcloud.
//!
//! * [`csv`](mod@csv): scattered `(x, y, z, value)` samples from CSV-like files, with errors that
//!   name file, line, column and text, and deterministic duplicate merging.
//! * [`vtk`]: the tetrahedral mesh with its point values as VTK files ParaView opens
//!   (XML `.vtu` with raw binary data, legacy ASCII `.vtk`), and readers for the files written.
//! * [`surface`]: triangle surfaces (isosurfaces) as binary PLY, VTK XML poly data and OBJ.
//! * [`atomic`]: [`atomic_write`], which writes a file through a temporary file in the same
//!   directory and a rename, so a failed write never leaves a partial file. Every writer here
//!   uses it; image writers elsewhere may too.

pub mod atomic;
pub mod csv;
pub mod surface;
pub mod vtk;

pub use atomic::atomic_write;
pub use csv::{load_csv, parse_csv, CsvOptions, Delimiter, LoadError, PointCloud};
