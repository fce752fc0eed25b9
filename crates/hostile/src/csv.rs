//! The CSV loader on arbitrary bytes and options ([`check`]).

use std::path::Path;

use tetcloud_io::{
    detect_lattice, parse_csv, CsvOptions, Delimiter, PointCloud, ValueColumn, ZColumn,
};

use crate::input::Input;

/// Column names the options may ask for: the usual ones, a unit-suffixed one, a missing one.
const NAMES: &[&str] = &["x", "y", "z", "f", "value", "X (km)", "temperature", "nope"];

/// The options encoded by the first bytes of `input`: delimiter, skipping, a merge
/// tolerance (any number, so invalid ones too) and column names.
pub fn options(input: &mut Input<'_>) -> CsvOptions {
    let flags = input.u8();
    let delimiter = match flags % 5 {
        0 => None,
        1 => Some(Delimiter::Comma),
        2 => Some(Delimiter::Semicolon),
        3 => Some(Delimiter::Tab),
        _ => Some(Delimiter::Whitespace),
    };
    let merge_tolerance = (flags & 0x08 != 0).then(|| input.number().abs());
    let merge_tolerance = match (merge_tolerance, flags & 0x10 != 0) {
        (Some(t), true) => Some(-t),
        (t, _) => t,
    };
    let names = flags & 0x20 != 0;
    let name = |input: &mut Input<'_>| if names { input.name(NAMES) } else { None };
    CsvOptions {
        x: name(input),
        y: name(input),
        z: name(input),
        value: name(input),
        delimiter,
        skip_invalid: flags & 0x40 != 0,
        merge_tolerance,
        // The top bit: planar files (no z column) and files without a value column load.
        z_column: if flags & 0x80 != 0 {
            ZColumn::Optional
        } else {
            ZColumn::Required
        },
        value_column: if flags & 0x80 != 0 {
            ValueColumn::Optional
        } else {
            ValueColumn::Required
        },
    }
}

/// Parses `data` (options first, then the file) as `fuzz.csv` and checks the result: a
/// loaded cloud holds finite, pairwise distinct points (merged exactly, or within the
/// tolerance) with one finite value each; an error names the file and a line within it.
///
/// # Panics
/// When a property fails: that is a bug.
pub fn check(data: &[u8]) {
    let mut input = Input::new(data);
    let opts = options(&mut input);
    let text = input.rest();
    let path = Path::new("fuzz.csv");
    match parse_csv(text, path, &opts) {
        Ok(cloud) => check_cloud(&cloud, &opts, path),
        Err(e) => {
            assert_eq!(e.path(), path, "{e}");
            let message = e.to_string();
            assert!(message.contains("fuzz.csv"), "{message}");
            let lines = text.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
            if let Some(line) = e.line() {
                assert!(
                    (1..=lines).contains(&line),
                    "line {line} of {lines}: {message}"
                );
            }
        }
    }
}

fn check_cloud(cloud: &PointCloud, opts: &CsvOptions, path: &Path) {
    if let Some(tol) = opts.merge_tolerance {
        assert!(tol.is_finite() && tol >= 0.0, "tolerance {tol} accepted");
    }
    assert_eq!(cloud.path, path);
    assert_eq!(cloud.points.len(), cloud.values.len());
    assert!(!cloud.points.is_empty(), "a loaded cloud is not empty");
    assert!(cloud.points.iter().all(|p| p.is_finite()));
    assert!(
        cloud.values.iter().all(|v| v.is_finite()),
        "{:?}",
        cloud.values
    );
    if !opts.skip_invalid {
        assert_eq!(cloud.skipped_rows, 0);
    }
    assert_eq!(
        cloud.skipped_messages.len(),
        cloud
            .skipped_rows
            .min(tetcloud_io::csv::MAX_SKIPPED_MESSAGES)
    );
    // Exact duplicates are always merged: no two points are equal (as f64, so 0 == -0).
    let mut keys: Vec<[u64; 3]> = cloud
        .points
        .iter()
        .map(|p| p.to_array().map(|c| (c + 0.0).to_bits()))
        .collect();
    keys.sort_unstable();
    let n = keys.len();
    keys.dedup();
    assert_eq!(keys.len(), n, "exact duplicates left in the cloud");
    if let Some(lattice) = detect_lattice(&cloud.points, &cloud.values) {
        assert_eq!(lattice.num_points(), n);
        assert_eq!(lattice.values.len(), n);
        assert!(lattice.spacing.min_element() > 0.0);
    }
}
