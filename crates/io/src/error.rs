//! [`ReadError`]: every way reading a lattice, grid or mesh file can fail, each naming the
//! file, where in it (line or byte offset), the detected format, and what was expected
//! against what was found.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::csv::LoadError;

/// A file format, as [`detect_format`](crate::detect_format) tells it from the content.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Delimited text with a header row (the fallback).
    Csv,
    /// Legacy VTK (`# vtk DataFile Version …` first line), ASCII or binary.
    LegacyVtk,
    /// VTK XML (`<VTKFile …>` root), read as an unstructured grid.
    Vtu,
    /// NRRD (`NRRD000x` magic), attached `.nrrd` or detached `.nhdr` header.
    Nrrd,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Csv => "CSV",
            Self::LegacyVtk => "legacy VTK",
            Self::Vtu => "VTU",
            Self::Nrrd => "NRRD",
        })
    }
}

/// Where in a file a problem is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// The file as a whole (a problem found only after reading everything).
    File,
    /// A 1-based line of a text part (a header, ASCII data).
    Line(u64),
    /// A 0-based byte offset into the file (binary data); for encoded or compressed VTU
    /// arrays, the offset of the array's start in the file.
    Byte(u64),
}

/// What is wrong with a file's content. Each variant's `Display` is the middle of a sentence
/// that [`ReadError`] completes with the file, the location and the format.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Problem {
    /// A keyword, number, name or other token is not what the format allows here.
    #[error("expected {expected}, found {found}")]
    Unexpected {
        /// What the format allows here.
        expected: String,
        /// What the file has (quoted text, or "the end of the file").
        found: String,
    },
    /// The data ends before everything it announces has been read.
    #[error("{what} needs {needed} bytes, but only {available} are left")]
    Truncated {
        /// The data being read.
        what: String,
        /// Bytes needed.
        needed: u64,
        /// Bytes left in the file (or in the decoded block).
        available: u64,
    },
    /// Two counts that must agree do not.
    #[error("{what}: expected {expected}, found {found}")]
    CountMismatch {
        /// What is counted.
        what: String,
        /// The count the format requires.
        expected: u64,
        /// The count in the file.
        found: u64,
    },
    /// A cell has a VTK cell type tetcloud does not read.
    #[error(
        "cell {cell} has VTK cell type {cell_type} ({}); tetcloud reads tetrahedra (10), \
         voxels (11), hexahedra (12), wedges (13) and pyramids (14)",
        vtk_cell_type_name(*cell_type)
    )]
    UnsupportedCellType {
        /// Index of the cell.
        cell: usize,
        /// Its VTK type number.
        cell_type: i64,
    },
    /// A cell has the wrong number of points for its type.
    #[error("cell {cell} is a {cell_type} and needs {expected} points, but it has {found}")]
    CellSize {
        /// Index of the cell.
        cell: usize,
        /// Its type's name.
        cell_type: &'static str,
        /// Points the type has.
        expected: usize,
        /// Points listed.
        found: usize,
    },
    /// A cell refers to a point that does not exist.
    #[error("cell {cell} refers to point {index}, but there are only {points} points")]
    PointIndexOutOfRange {
        /// Index of the cell.
        cell: usize,
        /// The point index in the file.
        index: i64,
        /// Number of points.
        points: usize,
    },
    /// A coordinate or the chosen value is NaN or infinite.
    #[error("{what} {index} is not finite ({text}); NaN and infinite numbers are not allowed")]
    NonFinite {
        /// `"point"`, `"value"`, …
        what: &'static str,
        /// Its index.
        index: usize,
        /// The number(s) found.
        text: String,
    },
    /// A lattice or grid with no points along some axis.
    #[error(
        "the grid has dimensions {} ({what}); every dimension must be at least 1",
        dims_text(dims)
    )]
    EmptyGrid {
        /// The dimensions found.
        dims: Vec<u64>,
        /// Where they come from (`DIMENSIONS`, `sizes`, …).
        what: &'static str,
    },
    /// A lattice spacing is zero or not finite.
    #[error("the spacing along {axis} is {value}; expected a finite, non-zero number")]
    BadSpacing {
        /// `"x"`, `"y"` or `"z"`.
        axis: &'static str,
        /// The spacing found.
        value: f64,
    },
    /// No point data array has the requested name.
    #[error(
        "there is no data array named {wanted:?}; the file has {}",
        names_text(available)
    )]
    MissingArray {
        /// The requested name.
        wanted: String,
        /// The names of the arrays the file has (point data first, then cell data).
        available: Vec<String>,
    },
    /// The requested (or only) array has more than one component.
    #[error(
        "the data array {name:?} has {components} components; only 1-component (scalar) \
         arrays can be the value"
    )]
    NotScalar {
        /// The array's name.
        name: String,
        /// Its number of components.
        components: usize,
    },
    /// The file has no scalar data to use as the value.
    #[error("the file has no scalar point or cell data to use as the value")]
    NoScalarData,
    /// Cell data cannot be turned into point data because a point is in no cell.
    #[error(
        "the value {name:?} is cell data and point {point} is in no cell, so it cannot be \
         converted to point data (the average over the cells around each point)"
    )]
    IsolatedPoint {
        /// The array's name.
        name: String,
        /// A point in no cell.
        point: usize,
    },
    /// The file uses a feature of its format that tetcloud does not read.
    #[error("{what} is not supported; {supported}")]
    Unsupported {
        /// The feature found.
        what: String,
        /// What is supported instead.
        supported: &'static str,
    },
    /// Encoded or compressed data could not be decoded.
    #[error("{what} could not be decoded: {message}")]
    Decode {
        /// The data.
        what: String,
        /// The decoder's message.
        message: String,
    },
}

/// Why a file could not be read by [`load_any`](crate::load_any) or one of the format readers.
///
/// `Display` is one sentence: `FILE:LINE: FORMAT: problem.` for text, or
/// `FILE: FORMAT, byte OFFSET: problem.` for binary data.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be read.
    #[error("could not read {}: {source}.", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A CSV file could not be loaded.
    #[error(transparent)]
    Csv(#[from] LoadError),
    /// The content is malformed or unsupported.
    #[error("{}{}.", place(path, *format, *at), problem)]
    Format {
        /// The file with the problem (for a detached NRRD header, the header or the data file).
        path: PathBuf,
        /// The format the file was detected as.
        format: Format,
        /// Where in the file.
        at: Location,
        /// What is wrong.
        problem: Problem,
    },
}

impl ReadError {
    /// The file the error is about.
    #[must_use]
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. } | Self::Format { path, .. } => path,
            Self::Csv(e) => e.path(),
        }
    }

    /// The content problem, if the error is one.
    #[must_use]
    pub fn problem(&self) -> Option<&Problem> {
        match self {
            Self::Format { problem, .. } => Some(problem),
            _ => None,
        }
    }

    /// The detected format of a content error ([`Format::Csv`] for CSV errors).
    #[must_use]
    pub fn format(&self) -> Option<Format> {
        match self {
            Self::Format { format, .. } => Some(*format),
            Self::Csv(_) => Some(Format::Csv),
            Self::Io { .. } => None,
        }
    }
}

fn place(path: &Path, format: Format, at: Location) -> String {
    match at {
        Location::File => format!("{}: {format}: ", path.display()),
        Location::Line(line) => format!("{}:{line}: {format}: ", path.display()),
        Location::Byte(offset) => format!("{}: {format}, byte {offset}: ", path.display()),
    }
}

fn dims_text(dims: &[u64]) -> String {
    dims.iter()
        .map(u64::to_string)
        .collect::<Vec<_>>()
        .join(" × ")
}

fn names_text(names: &[String]) -> String {
    if names.is_empty() {
        return "no data arrays".to_owned();
    }
    let list: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    format!("the arrays {}", list.join(", "))
}

/// VTK's name of a cell type number, for messages.
#[must_use]
pub(crate) fn vtk_cell_type_name(t: i64) -> &'static str {
    match t {
        1 => "VTK_VERTEX",
        2 => "VTK_POLY_VERTEX",
        3 => "VTK_LINE",
        4 => "VTK_POLY_LINE",
        5 => "VTK_TRIANGLE",
        6 => "VTK_TRIANGLE_STRIP",
        7 => "VTK_POLYGON",
        8 => "VTK_PIXEL",
        9 => "VTK_QUAD",
        10 => "VTK_TETRA",
        11 => "VTK_VOXEL",
        12 => "VTK_HEXAHEDRON",
        13 => "VTK_WEDGE",
        14 => "VTK_PYRAMID",
        15 => "VTK_PENTAGONAL_PRISM",
        16 => "VTK_HEXAGONAL_PRISM",
        21..=37 => "a quadratic cell",
        42 => "VTK_POLYHEDRON",
        60..=80 => "a higher-order cell",
        _ => "unknown",
    }
}

/// Builds [`ReadError::Format`]s for one file of one format.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ctx<'a> {
    pub path: &'a Path,
    pub format: Format,
}

impl<'a> Ctx<'a> {
    pub fn new(path: &'a Path, format: Format) -> Self {
        Self { path, format }
    }

    pub fn err(&self, at: Location, problem: Problem) -> ReadError {
        ReadError::Format {
            path: self.path.to_owned(),
            format: self.format,
            at,
            problem,
        }
    }

    pub fn unexpected(
        &self,
        at: Location,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> ReadError {
        self.err(
            at,
            Problem::Unexpected {
                expected: expected.into(),
                found: found.into(),
            },
        )
    }

    pub fn unsupported(
        &self,
        at: Location,
        what: impl Into<String>,
        supported: &'static str,
    ) -> ReadError {
        self.err(
            at,
            Problem::Unsupported {
                what: what.into(),
                supported,
            },
        )
    }

    pub fn io(&self, source: std::io::Error) -> ReadError {
        ReadError::Io {
            path: self.path.to_owned(),
            source,
        }
    }
}
