//! [`LoadError`]: every way loading a CSV point cloud can fail, each naming where.

use std::fmt;
use std::path::{Path, PathBuf};

/// Which column a lookup was for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnRole {
    /// The x coordinate.
    X,
    /// The y coordinate.
    Y,
    /// The z coordinate.
    Z,
    /// The scalar value.
    Value,
}

impl fmt::Display for ColumnRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::X => "x coordinate",
            Self::Y => "y coordinate",
            Self::Z => "z coordinate",
            Self::Value => "value",
        })
    }
}

/// A cell's position: physical line in the file (1-based) and column (1-based index and the
/// header's name for it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellLocation {
    /// 1-based physical line of the file.
    pub line: u64,
    /// 1-based column index.
    pub column: usize,
    /// The header's name of that column.
    pub column_name: String,
}

/// Why a CSV point cloud could not be loaded.
///
/// Every variant that concerns the file's content names the file and the 1-based physical
/// line; cell errors also name the column (1-based index and header name) and quote the
/// offending text. `Display` is a full sentence prefixed with `file:line:column:` so the
/// CLI can print it as is.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be read.
    #[error("could not read {}: {source}.", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file holds no header row: it is empty or has only blank and comment lines.
    #[error(
        "{}: the file is empty; expected a header row naming the columns (x, y, z and a \
         value) followed by data rows.",
        path.display()
    )]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// The first row holds a number where a column name is expected.
    #[error(
        "{}:{line}:{column}: the first row should be a header naming the columns, but its \
         cell {text:?} is a number.",
        path.display()
    )]
    MissingHeader {
        /// The file.
        path: PathBuf,
        /// Line of the first row.
        line: u64,
        /// 1-based column of the numeric cell.
        column: usize,
        /// The numeric cell.
        text: String,
    },
    /// The header row is followed by no data row at all.
    #[error("{}:{line}: the header row is not followed by any data rows.", path.display())]
    NoDataRows {
        /// The file.
        path: PathBuf,
        /// Line of the header.
        line: u64,
    },
    /// Every data row was invalid and skipped (`skip_invalid`).
    #[error(
        "{}: all {skipped} data rows are invalid and were skipped; the first problem: {first}",
        path.display()
    )]
    AllRowsInvalid {
        /// The file.
        path: PathBuf,
        /// Number of rows skipped.
        skipped: usize,
        /// The first row's error message.
        first: String,
    },
    /// No column matches the name needed for a coordinate or the value.
    #[error(
        "{}:{line}: no column {wanted} for the {role}; the columns are: {}.",
        path.display(),
        quoted_list(available)
    )]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// Line of the header.
        line: u64,
        /// What the column was for.
        role: ColumnRole,
        /// What was looked for, e.g. `named "x" (or "x_<unit>")`.
        wanted: String,
        /// The header's column names.
        available: Vec<String>,
    },
    /// More than one column matches the name needed for a coordinate or the value.
    #[error(
        "{}:{line}: several columns could be the {role}: {}; name the one to use explicitly.",
        path.display(),
        quoted_list(candidates)
    )]
    AmbiguousColumn {
        /// The file.
        path: PathBuf,
        /// Line of the header.
        line: u64,
        /// What the column was for.
        role: ColumnRole,
        /// The matching column names.
        candidates: Vec<String>,
    },
    /// A cell that must hold a number holds something else.
    #[error(
        "{}:{}:{}: the cell {text:?} in column {} ({:?}) is not a number.",
        path.display(), at.line, at.column, at.column, at.column_name
    )]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// Where.
        at: CellLocation,
        /// The cell's text.
        text: String,
    },
    /// A cell that must hold a number is empty.
    #[error(
        "{}:{}:{}: the cell in column {} ({:?}) is empty; expected a number.",
        path.display(), at.line, at.column, at.column, at.column_name
    )]
    EmptyCell {
        /// The file.
        path: PathBuf,
        /// Where.
        at: CellLocation,
    },
    /// A cell holds NaN or an infinity (or a number too large for an `f64`).
    #[error(
        "{}:{}:{}: the cell {text:?} in column {} ({:?}) is not a finite number; NaN and \
         infinite values are not allowed.",
        path.display(), at.line, at.column, at.column, at.column_name
    )]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Where.
        at: CellLocation,
        /// The cell's text.
        text: String,
    },
    /// A row has a different number of fields than the header.
    #[error(
        "{}:{line}:{column}: the row has {found} fields but the header has {expected}{}; \
         the row is {text:?}.",
        path.display(),
        match column_name {
            Some(name) => format!(" (column {column}, {name:?}, is missing)"),
            None => format!(" (column {column} is extra)"),
        }
    )]
    Ragged {
        /// The file.
        path: PathBuf,
        /// 1-based physical line.
        line: u64,
        /// 1-based column of the first missing or extra field.
        column: usize,
        /// The name of the first missing column, `None` when the row has extra fields.
        column_name: Option<String>,
        /// Number of fields in the header.
        expected: usize,
        /// Number of fields in the row.
        found: usize,
        /// The row's text (shortened when long).
        text: String,
    },
    /// The text cannot be split into fields (an unterminated quote, say).
    #[error("{}:{line}: {message}.", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// 1-based physical line.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// An option of [`crate::CsvOptions`] is out of range.
    #[error("invalid option for loading {}: {message}.", path.display())]
    InvalidOption {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl LoadError {
    /// The file the error is about.
    #[must_use]
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::Empty { path }
            | Self::MissingHeader { path, .. }
            | Self::NoDataRows { path, .. }
            | Self::AllRowsInvalid { path, .. }
            | Self::MissingColumn { path, .. }
            | Self::AmbiguousColumn { path, .. }
            | Self::NotANumber { path, .. }
            | Self::EmptyCell { path, .. }
            | Self::NonFinite { path, .. }
            | Self::Ragged { path, .. }
            | Self::Malformed { path, .. }
            | Self::InvalidOption { path, .. } => path,
        }
    }

    /// The 1-based physical line the error is about, if it is about one.
    #[must_use]
    pub fn line(&self) -> Option<u64> {
        match self {
            Self::MissingHeader { line, .. }
            | Self::NoDataRows { line, .. }
            | Self::MissingColumn { line, .. }
            | Self::AmbiguousColumn { line, .. }
            | Self::Ragged { line, .. }
            | Self::Malformed { line, .. } => Some(*line),
            Self::NotANumber { at, .. }
            | Self::EmptyCell { at, .. }
            | Self::NonFinite { at, .. } => Some(at.line),
            Self::Io { .. }
            | Self::Empty { .. }
            | Self::AllRowsInvalid { .. }
            | Self::InvalidOption { .. } => None,
        }
    }

    /// The 1-based column the error is about, if it is about one.
    #[must_use]
    pub fn column(&self) -> Option<usize> {
        match self {
            Self::MissingHeader { column, .. } | Self::Ragged { column, .. } => Some(*column),
            Self::NotANumber { at, .. }
            | Self::EmptyCell { at, .. }
            | Self::NonFinite { at, .. } => Some(at.column),
            _ => None,
        }
    }

    /// Whether the error concerns one data row only, so `skip_invalid` may skip that row.
    #[must_use]
    pub(crate) fn is_row_error(&self) -> bool {
        matches!(
            self,
            Self::NotANumber { .. }
                | Self::EmptyCell { .. }
                | Self::NonFinite { .. }
                | Self::Ragged { .. }
        )
    }
}

fn quoted_list(names: &[String]) -> String {
    if names.is_empty() {
        return "(none)".to_owned();
    }
    names
        .iter()
        .map(|n| format!("{n:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Shortens `text` to at most `max` characters for an error message, marking the cut.
pub(crate) fn shorten(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_owned(),
    }
}
