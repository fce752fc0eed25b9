//! Every lattice and mesh reader on arbitrary bytes ([`check`]): `parse_as` with each forced
//! [`Format`], and `parse_any` with detection under several file names.

use std::path::{Path, PathBuf};

use tetcloud_io::{parse_any, parse_as, Dataset, Format, LoadOptions, Location, ReadError};

use crate::input::Input;

/// The directory the fuzzed files pretend to be in. It does not exist, so a detached NRRD
/// header's relative data file cannot be read (an I/O error, with the path).
pub const FAKE_DIR: &str = "/nonexistent-tetcloud-fuzz";

/// File names for detection: the extension breaks ties when the content matches no format.
const NAMES: &[&str] = &[
    "fuzz.dat",
    "fuzz.csv",
    "fuzz.vtk",
    "fuzz.vtu",
    "fuzz.nrrd",
    "fuzz.nhdr",
];

/// Value array names to ask for (those of the shipped files, and a missing one).
const VALUES: &[&str] = &["temperature", "Temperature", "f", "scalars", "nope"];

/// How `data` is read: `(format forced, or None for detection; path; options)`.
pub fn setup(input: &mut Input<'_>) -> (Option<Format>, PathBuf, LoadOptions) {
    let flags = input.u8();
    let format = match flags % 8 {
        0 => Some(Format::Csv),
        1 => Some(Format::LegacyVtk),
        2 => Some(Format::Vtu),
        3 => Some(Format::Nrrd),
        _ => None,
    };
    let path = Path::new(FAKE_DIR).join(NAMES[input.choose(NAMES.len())]);
    let value = if flags & 0x08 != 0 {
        input.name(VALUES)
    } else {
        None
    };
    let mut options = LoadOptions {
        value,
        detect_csv_lattice: flags & 0x10 == 0,
        ..LoadOptions::default()
    };
    options.csv.skip_invalid = flags & 0x20 != 0;
    (format, path, options)
}

/// Reads `data` (setup bytes first, then the file) and checks the result: every dataset is
/// consistent (one value per point, cell indices in range, positive lattice spacing); every
/// error names the file and, for content errors, a place inside it.
///
/// # Panics
/// When a property fails: that is a bug.
pub fn check(data: &[u8]) {
    let mut input = Input::new(data);
    let (format, path, options) = setup(&mut input);
    let file = input.rest();
    let result = match format {
        Some(f) => parse_as(file, &path, f, &options),
        None => parse_any(file, &path, &options),
    };
    match result {
        Ok(dataset) => check_dataset(&dataset),
        Err(e) => check_error(&e, &path, file),
    }
}

fn check_error(e: &ReadError, path: &Path, file: &[u8]) {
    let message = e.to_string();
    assert!(
        message.contains(&e.path().display().to_string()),
        "the message does not name {}: {message}",
        e.path().display()
    );
    // Errors about a detached header's data file name that file; places are in it.
    if e.path() != path {
        return;
    }
    if let ReadError::Format { at, .. } = e {
        match *at {
            Location::Line(line) => {
                let lines = file.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
                assert!(
                    (1..=lines).contains(&line),
                    "line {line} of {lines}: {message}"
                );
            }
            Location::Byte(offset) => {
                assert!(
                    offset <= file.len() as u64,
                    "byte {offset} of {}: {message}",
                    file.len()
                );
            }
            Location::File => {}
        }
    }
}

/// The invariants [`Dataset`]'s docs promise.
///
/// # Panics
/// When one fails.
pub fn check_dataset(dataset: &Dataset) {
    match dataset {
        Dataset::Points(cloud) => {
            assert_eq!(cloud.points.len(), cloud.values.len());
            assert!(cloud.points.iter().all(|p| p.is_finite()));
        }
        Dataset::Lattice(l) => {
            assert!(l.dims.iter().all(|&n| n >= 1), "{:?}", l.dims);
            assert_eq!(l.num_points(), l.values.len(), "{:?}", l.dims);
            assert!(l.spacing.min_element() > 0.0, "{}", l.spacing);
            assert!(l.spacing.is_finite() && l.origin.is_finite());
        }
        Dataset::Curvilinear(g) => {
            assert!(g.dims.iter().all(|&n| n >= 1), "{:?}", g.dims);
            let n: usize = g.dims.iter().product();
            assert_eq!(g.points.len(), n);
            assert_eq!(g.values.len(), n);
        }
        Dataset::Mesh(m) => {
            assert_eq!(m.points.len(), m.values.len());
            assert_eq!(m.offsets.len(), m.num_cells() + 1);
            assert_eq!(m.offsets.first(), Some(&0));
            assert_eq!(m.offsets.last(), Some(&m.connectivity.len()));
            for (c, t) in m.cell_types.iter().enumerate() {
                let cell = m.cell(c);
                assert_eq!(cell.len(), t.num_points(), "cell {c}");
                assert!(
                    cell.iter().all(|&v| (v as usize) < m.points.len()),
                    "cell {c}"
                );
            }
            if let Some(mesh) = m.to_tet_mesh() {
                assert_eq!(mesh.tets.len(), m.num_cells());
            }
        }
    }
    let _ = dataset.describe();
}
