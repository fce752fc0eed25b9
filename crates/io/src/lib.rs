//! File input and output for tetcloud.
//!
//! * [`load_any`] reads any supported input, detected by content ([`detect_format`]), into a
//!   [`Dataset`]: scattered points (CSV), a [`Lattice`] (NRRD, legacy VTK `STRUCTURED_POINTS`,
//!   or a CSV of lattice rows, see [`detect_lattice`]), a [`CurvilinearGrid`] (VTK
//!   `STRUCTURED_GRID`) or an [`UnstructuredMesh`] (legacy VTK `UNSTRUCTURED_GRID`, `.vtu`).
//!   Errors are [`ReadError`]s naming the file, the line or byte offset, the format and what
//!   was expected against what was found.
//! * [`csv`](mod@csv): scattered `(x, y, z, value)` samples from CSV-like files, with errors that
//!   name file, line, column and text, and deterministic duplicate merging.
//! * [`vtk`]: the tetrahedral mesh with its point values as VTK files ParaView opens
//!   (XML `.vtu` with raw binary data, legacy ASCII `.vtk`); the general legacy VTK and VTU
//!   readers.
//! * [`nrrd`]: NRRD volumes, attached or detached, raw, gzip or ASCII.
//! * [`surface`]: triangle surfaces (isosurfaces) as binary PLY, VTK XML poly data and OBJ.
//! * [`atomic`]: [`atomic_write`], which writes a file through a temporary file in the same
//!   directory and a rename, so a failed write never leaves a partial file. Every writer here
//!   uses it; image writers elsewhere may too. [`atomic_write_all`] writes several files all or
//!   none, and [`check_writable`] checks a destination before slow work.
//!
//! The VTK and NRRD readers are written by hand, not taken from a crate: `vtkio` fails on this
//! project's files (see [`vtk`]), and no permissive NRRD crate is usable.

mod arrays;
pub mod atomic;
mod binary;
pub mod csv;
pub mod dataset;
mod error;
pub mod grid_csv;
pub mod load;
pub mod nrrd;
pub mod surface;
pub mod vtk;

pub use atomic::{atomic_write, atomic_write_all, check_writable};
pub use csv::{load_csv, parse_csv, CsvOptions, Delimiter, LoadError, PointCloud, ZColumn};
pub use dataset::{
    CellType, CurvilinearGrid, Dataset, Lattice, SampleType, UnstructuredMesh, ValueLocation,
};
pub use error::{Format, Location, Problem, ReadError};
pub use grid_csv::detect_lattice;
pub use load::{detect_format, load_any, parse_any, parse_as, LoadOptions};
