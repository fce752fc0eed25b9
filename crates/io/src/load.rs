//! [`load_any`]: one entry point for every input format, chosen by content.
//!
//! # Detection ([`detect_format`])
//!
//! The first bytes decide (after a UTF-8 byte-order mark, if any):
//!
//! 1. `# vtk DataFile` → legacy VTK;
//! 2. `NRRD000` and a digit → NRRD (attached `.nrrd` or detached `.nhdr`);
//! 3. XML (`<?xml`, or a first element) whose root element is `<VTKFile` → VTU;
//! 4. anything else is CSV — unless the extension names another format (`.vtk`, `.vtu`,
//!    `.nrrd`, `.nhdr`), in which case the file is read as that format and its error says what
//!    the file should have started with. So the extension only breaks the tie when the
//!    content matches no format; a `.csv` holding a legacy VTK file is read as VTK.
//!
//! # Values
//!
//! [`LoadOptions::value`] names the point (or cell) data array, or the CSV column, to use as
//! the value, like `--value COLUMN`. Without it, the first 1-component point data array is
//! used, else the first 1-component cell data array (converted to point data by averaging
//! over the cells around each point; see [`crate::dataset`]). A missing name is an error that
//! lists the arrays the file has.
//!
//! # CSV lattices
//!
//! With [`LoadOptions::detect_csv_lattice`] (the default), a CSV file whose points form a
//! complete regular lattice ([`detect_lattice`](crate::detect_lattice)) is returned as
//! [`Dataset::Lattice`] instead of [`Dataset::Points`], so it can skip the Delaunay stage.

use std::path::Path;

use crate::csv::{parse_csv, CsvOptions};
use crate::dataset::Dataset;
use crate::error::{Format, ReadError};

/// Options for [`load_any`].
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// The value array (VTK, VTU) or column (CSV) by exact name; `None` takes the first
    /// scalar point data array (VTK, VTU), the first non-coordinate column (CSV). For CSV it
    /// overrides `csv.value` when set. NRRD files hold one unnamed array, so a name is
    /// ignored there.
    pub value: Option<String>,
    /// Options for CSV files (columns, delimiter, invalid rows, duplicate merging).
    pub csv: CsvOptions,
    /// Return a CSV file whose points form a complete lattice as [`Dataset::Lattice`].
    pub detect_csv_lattice: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            value: None,
            csv: CsvOptions::default(),
            detect_csv_lattice: true,
        }
    }
}

impl LoadOptions {
    /// The options with `value` as the value's name.
    #[must_use]
    pub fn with_value(mut self, value: impl Into<String>) -> Self {
        self.value = Some(value.into());
        self
    }
}

/// The format of a file from its first bytes `head` (a few kilobytes are enough), with the
/// extension of `path` as the tie-breaker (rules in the [module doc](self)).
///
/// ```
/// use std::path::Path;
/// use tetcloud_io::{detect_format, Format};
/// let p = Path::new("volume.dat");
/// assert_eq!(detect_format(p, b"# vtk DataFile Version 3.0\n"), Format::LegacyVtk);
/// assert_eq!(detect_format(p, b"NRRD0004\ntype: uchar\n"), Format::Nrrd);
/// assert_eq!(detect_format(p, b"<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">"), Format::Vtu);
/// assert_eq!(detect_format(p, b"x,y,z,f\n0,0,0,1\n"), Format::Csv);
/// assert_eq!(detect_format(Path::new("broken.vtk"), b"x,y,z\n"), Format::LegacyVtk);
/// ```
#[must_use]
pub fn detect_format(path: &Path, head: &[u8]) -> Format {
    let head = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    if head.starts_with(b"# vtk DataFile") {
        return Format::LegacyVtk;
    }
    if head.len() >= 8 && head.starts_with(b"NRRD000") && head[7].is_ascii_digit() {
        return Format::Nrrd;
    }
    if xml_root(head).is_some_and(|root| root == b"VTKFile") {
        return Format::Vtu;
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("vtk") => Format::LegacyVtk,
        Some("vtu") => Format::Vtu,
        Some("nrrd" | "nhdr") => Format::Nrrd,
        _ => Format::Csv,
    }
}

/// The name of the first element of an XML text, skipping the declaration, comments,
/// processing instructions and a doctype; `None` if the text does not start like XML.
fn xml_root(head: &[u8]) -> Option<&[u8]> {
    let mut rest = head;
    loop {
        rest = rest.trim_ascii_start();
        if !rest.starts_with(b"<") {
            return None;
        }
        let skip_to = |end: &[u8], rest: &[u8]| {
            rest.windows(end.len())
                .position(|w| w == end)
                .map(|k| k + end.len())
        };
        if rest.starts_with(b"<?") {
            rest = &rest[skip_to(b"?>", rest)?..];
        } else if rest.starts_with(b"<!--") {
            rest = &rest[skip_to(b"-->", rest)?..];
        } else if rest.starts_with(b"<!") {
            rest = &rest[skip_to(b">", rest)?..];
        } else {
            let name = &rest[1..];
            let len = name
                .iter()
                .position(|&b| b.is_ascii_whitespace() || b == b'>' || b == b'/')
                .unwrap_or(name.len());
            return Some(&name[..len]);
        }
    }
}

/// Loads any supported file: detects its format ([`detect_format`]) and reads it with
/// [`parse_as`].
///
/// # Errors
///
/// [`ReadError::Io`] when the file cannot be read; otherwise as [`parse_as`].
///
/// # Example
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use tetcloud_io::{load_any, Dataset, LoadOptions};
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("grid.vtk");
/// std::fs::write(&path, "# vtk DataFile Version 3.0\ntwo cubes\nASCII\n\
///     DATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 2\nORIGIN 0 0 0\nSPACING 0.5 1 1\n\
///     POINT_DATA 12\nSCALARS f float\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7 8 9 10 11\n")?;
/// let Dataset::Lattice(lattice) = load_any(&path, &LoadOptions::default())? else {
///     panic!("a lattice")
/// };
/// assert_eq!(lattice.dims, [3, 2, 2]);
/// assert_eq!(lattice.point(2, 1, 1).to_array(), [1.0, 1.0, 1.0]);
/// assert_eq!(lattice.values[lattice.index(2, 1, 1)], 11.0);
/// # Ok(()) }
/// ```
pub fn load_any(path: &Path, options: &LoadOptions) -> Result<Dataset, ReadError> {
    let data = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_any(&data, path, options)
}

/// Reads a file already in memory as [`load_any`] does; `path` names it in messages and
/// locates a detached NRRD header's data file.
///
/// # Errors
///
/// As [`parse_as`] for the detected format.
pub fn parse_any(data: &[u8], path: &Path, options: &LoadOptions) -> Result<Dataset, ReadError> {
    let head = &data[..data.len().min(4096)];
    parse_as(data, path, detect_format(path, head), options)
}

/// Reads `data` as `format`, whatever its content.
///
/// # Errors
///
/// A [`ReadError::Format`] naming the file, the line or byte offset, the format and what was
/// expected against what was found; [`ReadError::Csv`] for CSV files; [`ReadError::Io`] when
/// a NRRD header's data file cannot be read.
pub fn parse_as(
    data: &[u8],
    path: &Path,
    format: Format,
    options: &LoadOptions,
) -> Result<Dataset, ReadError> {
    let value = options.value.as_deref();
    match format {
        Format::LegacyVtk => crate::vtk::legacy_reader::parse_legacy(data, path, value),
        Format::Vtu => crate::vtk::vtu_reader::parse_vtu(data, path, value),
        Format::Nrrd => crate::nrrd::parse_nrrd(data, path),
        Format::Csv => {
            let mut csv = options.csv.clone();
            if options.value.is_some() {
                csv.value.clone_from(&options.value);
            }
            let cloud = parse_csv(data, path, &csv)?;
            if options.detect_csv_lattice {
                if let Some(lattice) = cloud.to_lattice() {
                    return Ok(Dataset::Lattice(lattice));
                }
            }
            Ok(Dataset::Points(cloud))
        }
    }
}
