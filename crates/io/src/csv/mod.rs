//! Loading scattered `(x, y, z, value)` samples from CSV-like text files.
//!
//! # Format
//!
//! * **Header.** The first line that is neither blank nor a comment names the columns. A
//!   header whose cells are all numbers is rejected ([`LoadError::MissingHeader`]): data
//!   without a header would silently lose its first row.
//! * **Delimiter.** Sniffed from the header line: the first of comma, semicolon and tab found
//!   outside double quotes (in that order of preference); otherwise runs of whitespace.
//!   [`CsvOptions::delimiter`] overrides the guess. Spaces around fields are trimmed.
//! * **Comments and blank lines.** A line whose first non-blank character is `#` is a
//!   comment. Comments, blank lines and lines of blank cells only (`,,,`, as spreadsheets
//!   export) are skipped anywhere, and still count for line numbers. Only `\n` ends a line (a
//!   `\r` before it is trimmed with the field).
//! * **Quotes.** A field may be enclosed in double quotes, with `""` standing for a quote
//!   inside it (RFC 4180). A leading UTF-8 byte-order mark is ignored.
//! * **Coordinate columns.** Given by name ([`CsvOptions::x`] etc.: an exact match, else the
//!   one case-insensitive match), or else found by the rule: a column named `x`
//!   (case-insensitively); failing that, the one column whose name is `x` followed by `_`, a
//!   space, `(` or `[` — so `x_m`, `X (km)` and `x[m]` are x coordinates. Likewise `y`, `z`.
//!   A file without a z column is an error unless [`CsvOptions::z_column`] is
//!   [`ZColumn::Optional`]: then it is planar data with `z = 0`.
//! * **Value column.** [`CsvOptions::value`] by name, else the first column that is not a
//!   coordinate. Only the coordinate and value columns must hold numbers; other columns may
//!   hold anything (but every row must have as many fields as the header).
//! * **Numbers.** What Rust's `f64::from_str` accepts (`1`, `-2.5`, `.5`, `3e-7`), finite
//!   only: NaN and infinities are errors.
//!
//! # Errors
//!
//! The first problem stops the load with a [`LoadError`] naming the file, the physical line
//! (1-based, counting comments and blank lines), the column (1-based index and header name)
//! and the offending text. With [`CsvOptions::skip_invalid`], rows with a bad cell or the wrong
//! number of fields are skipped instead; [`PointCloud::skipped_rows`] counts them and
//! [`PointCloud::skipped_messages`] keeps the first [`MAX_SKIPPED_MESSAGES`] messages.
//!
//! # Duplicates
//!
//! Exact duplicate points are merged into the first occurrence, their values averaged;
//! [`CsvOptions::merge_tolerance`] also merges points closer than a distance (with an
//! R*-tree from `rstar`). See `merge.rs` for the deterministic rule; the count is
//! [`PointCloud::merged_duplicates`]. The Delaunay stage therefore never sees two equal points.
//!
//! # Speed
//!
//! The file is read into memory in one go. Delimited text without any `"` is split by a
//! one-pass byte loop into borrowed field ranges; text with quotes goes through the `csv`
//! crate's `ByteRecord` reader (one reused record, so no allocation per row). A test checks
//! that both give identical results and errors. Only the four used cells are converted, with
//! `f64::from_str` (Eisel–Lemire; correctly rounded, so 17 significant digits round-trip).
//! Exact duplicates are found with an open-addressing table of row numbers. `benches/load_csv.rs`
//! measures 1M rows of `x,y,z,value` with 17 significant digits (80 MB): about 0.3 s on this
//! project's 2-core machine when it is quiet, 0.5 s under a full load of parallel builds.

mod columns;
mod error;
mod merge;
mod records;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

use tetcloud_geom::DVec3;

pub use error::{CellLocation, ColumnRole, LoadError};

use columns::{resolve_columns, sniff_delimiter};
use error::shorten;
use records::{is_blank_or_comment, line_text, RecordStart, Records, Row, Splitter};

/// How many messages about skipped rows [`PointCloud::skipped_messages`] keeps.
pub const MAX_SKIPPED_MESSAGES: usize = 10;

/// The longest cell or row text quoted in an error message, in characters.
const MAX_QUOTED_CHARS: usize = 80;

/// The field separator of a CSV-like file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Delimiter {
    /// `,`
    Comma,
    /// `;`
    Semicolon,
    /// A tab character.
    Tab,
    /// Runs of spaces and tabs.
    Whitespace,
}

impl Delimiter {
    /// The delimiter byte, `None` for runs of whitespace.
    #[must_use]
    pub fn byte(self) -> Option<u8> {
        match self {
            Self::Comma => Some(b','),
            Self::Semicolon => Some(b';'),
            Self::Tab => Some(b'\t'),
            Self::Whitespace => None,
        }
    }
}

/// Whether a file must have a z column.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ZColumn {
    /// A file without a z column is an error ([`LoadError::MissingColumn`]).
    #[default]
    Required,
    /// A file with x and y columns but no z column (by the naming rule; an explicitly named z
    /// must exist) is *planar* data: every point gets `z = 0` and
    /// [`PointCloud::coordinate_names`] has no z name.
    Optional,
}

/// Options for [`load_csv`]. The default finds the columns by name, skips nothing and merges
/// exact duplicates only.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CsvOptions {
    /// Name of the x column; `None` applies the naming rule of the module doc.
    pub x: Option<String>,
    /// Name of the y column; `None` applies the naming rule of the module doc.
    pub y: Option<String>,
    /// Name of the z column; `None` applies the naming rule of the module doc.
    pub z: Option<String>,
    /// Name of the value column; `None` takes the first column that is not a coordinate.
    pub value: Option<String>,
    /// The delimiter; `None` sniffs it from the header line.
    pub delimiter: Option<Delimiter>,
    /// Skip rows with bad cells or the wrong number of fields instead of failing.
    pub skip_invalid: bool,
    /// Also merge points closer than this distance (must be finite and `>= 0`).
    pub merge_tolerance: Option<f64>,
    /// Whether the z column may be missing (planar data).
    pub z_column: ZColumn,
}

/// Scattered samples loaded from a file, duplicates merged.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    /// Sample positions, pairwise distinct, in order of first occurrence in the file.
    pub points: Vec<DVec3>,
    /// `values[i]` is the value at `points[i]` (the mean over merged rows).
    pub values: Vec<f64>,
    /// The header name of the value column.
    pub value_name: String,
    /// The header names of the x, y and z columns; `None` for a z column the file does not
    /// have ([`ZColumn::Optional`]: then every z is 0).
    pub coordinate_names: [Option<String>; 3],
    /// Number of rows skipped as invalid (only with [`CsvOptions::skip_invalid`]).
    pub skipped_rows: usize,
    /// The messages of the first [`MAX_SKIPPED_MESSAGES`] skipped rows.
    pub skipped_messages: Vec<String>,
    /// Number of rows folded into an earlier point (exact duplicates and, with a tolerance,
    /// near ones).
    pub merged_duplicates: usize,
    /// The file the samples came from.
    pub path: PathBuf,
}

impl PointCloud {
    /// Number of (distinct) points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are no points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// Loads a point cloud from a CSV-like file (format and rules in the [module doc](self)).
///
/// # Errors
///
/// A [`LoadError`] naming the file, line, column and text of the first problem.
///
/// # Example
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use tetcloud_io::{load_csv, CsvOptions};
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("points.csv");
/// std::fs::write(&path, "x,y,z,density\n0,0,0,1.5\n1,0,0,2\n0,0,0,2.5\n")?;
/// let cloud = load_csv(&path, &CsvOptions::default())?;
/// assert_eq!(cloud.len(), 2);
/// assert_eq!(cloud.values, [2.0, 2.0]); // the duplicate origin is averaged
/// assert_eq!(cloud.merged_duplicates, 1);
/// assert_eq!(cloud.value_name, "density");
/// # Ok(()) }
/// ```
pub fn load_csv(path: &Path, opts: &CsvOptions) -> Result<PointCloud, LoadError> {
    let data = std::fs::read(path).map_err(|source| LoadError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_csv(&data, path, opts)
}

/// Parses CSV-like text already in memory, as [`load_csv`] does; `path` is only used in
/// messages and stored in the result.
///
/// # Errors
///
/// As [`load_csv`], except for I/O errors.
pub fn parse_csv(data: &[u8], path: &Path, opts: &CsvOptions) -> Result<PointCloud, LoadError> {
    parse_with(data, path, opts, Splitter::Auto)
}

fn parse_with(
    data: &[u8],
    path: &Path,
    opts: &CsvOptions,
    splitter: Splitter,
) -> Result<PointCloud, LoadError> {
    if let Some(tol) = opts.merge_tolerance {
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(LoadError::InvalidOption {
                path: path.to_owned(),
                message: format!("the merge tolerance must be a finite distance >= 0, not {tol}"),
            });
        }
    }
    let data = data.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(data);

    // The header is the first line that is neither blank nor a comment.
    let mut header_line = 1u64;
    let mut offset = 0usize;
    let header_text = loop {
        if offset >= data.len() {
            return Err(LoadError::Empty {
                path: path.to_owned(),
            });
        }
        let rest = &data[offset..];
        let len = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        if !is_blank_or_comment(&rest[..len]) {
            break &rest[..len];
        }
        offset += len + 1;
        header_line += 1;
    };
    let delimiter = opts
        .delimiter
        .unwrap_or_else(|| sniff_delimiter(header_text));
    let data = &data[offset..];
    let mut records = Records::new(data, delimiter, header_line, splitter);

    let Some((header_start, header)) = records.next_row(path)? else {
        return Err(LoadError::Empty {
            path: path.to_owned(),
        });
    };
    let header_line = header_start.line;
    let names: Vec<String> = (0..header.len())
        .map(|i| String::from_utf8_lossy(header.get(i).trim_ascii()).into_owned())
        .collect();
    if names.iter().all(|n| parse_number(n.as_bytes()).is_ok()) {
        return Err(LoadError::MissingHeader {
            path: path.to_owned(),
            line: header_line,
            column: 1,
            text: shorten(&names[0], MAX_QUOTED_CHARS),
        });
    }
    let columns = resolve_columns(&names, opts, path, header_line)?;
    let order = columns.in_file_order();

    let mut points = Vec::new();
    let mut values = Vec::new();
    let mut skipped_rows = 0usize;
    let mut skipped_messages = Vec::new();
    let mut rows = 0usize;
    loop {
        let row = match records.next_row(path) {
            Ok(None) => break,
            Ok(Some((start, row))) => {
                rows += 1;
                parse_row(row, start, &names, &order, data, path)
            }
            Err(e) => {
                rows += 1;
                Err(e)
            }
        };
        match row {
            Ok((p, v)) => {
                points.push(p);
                values.push(v);
            }
            Err(e) if opts.skip_invalid && e.is_row_error() => {
                skipped_rows += 1;
                if skipped_messages.len() < MAX_SKIPPED_MESSAGES {
                    skipped_messages.push(e.to_string());
                }
            }
            Err(e) => return Err(e),
        }
    }
    if points.is_empty() {
        return Err(match skipped_messages.into_iter().next() {
            Some(first) => LoadError::AllRowsInvalid {
                path: path.to_owned(),
                skipped: skipped_rows,
                first,
            },
            None => LoadError::NoDataRows {
                path: path.to_owned(),
                line: header_line,
            },
        });
    }
    debug_assert_eq!(rows, points.len() + skipped_rows);

    let merged_duplicates = merge::merge_duplicates(&mut points, &mut values, opts.merge_tolerance);
    Ok(PointCloud {
        points,
        values,
        value_name: names[columns.value].clone(),
        coordinate_names: columns.xyz.map(|c| names.get(c).cloned()),
        skipped_rows,
        skipped_messages,
        merged_duplicates,
        path: path.to_owned(),
    })
}

/// Why a cell is not a usable number.
enum CellProblem {
    Empty,
    NotANumber,
    NonFinite,
}

#[inline]
fn parse_number(cell: &[u8]) -> Result<f64, CellProblem> {
    let cell = cell.trim_ascii();
    if cell.is_empty() {
        return Err(CellProblem::Empty);
    }
    let v: f64 = std::str::from_utf8(cell)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or(CellProblem::NotANumber)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CellProblem::NonFinite)
    }
}

/// Checks one data record and converts its coordinate and value cells.
fn parse_row(
    record: Row<'_>,
    start: RecordStart,
    names: &[String],
    order: &[(usize, usize); 4],
    data: &[u8],
    path: &Path,
) -> Result<(DVec3, f64), LoadError> {
    if record.len() != names.len() {
        let found = record.len();
        let column = found.min(names.len()) + 1;
        return Err(LoadError::Ragged {
            path: path.to_owned(),
            line: start.line,
            column,
            column_name: names.get(found).cloned(),
            expected: names.len(),
            found,
            text: shorten(&line_text(data, start.byte), MAX_QUOTED_CHARS),
        });
    }
    let cell = |i: usize| -> Result<f64, LoadError> {
        let text = record.get(i);
        parse_number(text).map_err(|problem| {
            let at = CellLocation {
                line: start.line,
                column: i + 1,
                column_name: names[i].clone(),
            };
            let path = path.to_owned();
            let text = shorten(
                &String::from_utf8_lossy(text.trim_ascii()),
                MAX_QUOTED_CHARS,
            );
            match problem {
                CellProblem::Empty => LoadError::EmptyCell { path, at },
                CellProblem::NotANumber => LoadError::NotANumber { path, at, text },
                CellProblem::NonFinite => LoadError::NonFinite { path, at, text },
            }
        })
    };
    // Report the leftmost bad cell first.
    let mut out = [0.0; 4];
    for &(col, slot) in order {
        if col != columns::NO_COLUMN {
            out[slot] = cell(col)?;
        }
    }
    Ok((DVec3::new(out[0], out[1], out[2]), out[3]))
}
