//! Delimiter sniffing and column resolution from the header row.

use std::path::Path;

use super::error::{ColumnRole, LoadError};
use super::{CsvOptions, Delimiter, ZColumn};

/// Picks the delimiter from the header line: the first of `,` `;` tab that occurs outside
/// double quotes, in that order of preference; otherwise runs of whitespace.
#[must_use]
pub(crate) fn sniff_delimiter(header: &[u8]) -> Delimiter {
    let mut in_quotes = false;
    let (mut comma, mut semicolon, mut tab) = (false, false, false);
    for &b in header {
        match b {
            b'"' => in_quotes = !in_quotes,
            b',' if !in_quotes => comma = true,
            b';' if !in_quotes => semicolon = true,
            b'\t' if !in_quotes => tab = true,
            _ => {}
        }
    }
    if comma {
        Delimiter::Comma
    } else if semicolon {
        Delimiter::Semicolon
    } else if tab {
        Delimiter::Tab
    } else {
        Delimiter::Whitespace
    }
}

/// Column index standing for "no z column" (planar files under [`ZColumn::Optional`]).
pub(crate) const NO_COLUMN: usize = usize::MAX;

/// The 0-based indices of the columns used for x, y, z and the value; `xyz[2]` is
/// [`NO_COLUMN`] for a planar file without a z column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Columns {
    pub(crate) xyz: [usize; 3],
    pub(crate) value: usize,
}

impl Columns {
    /// `(column, slot)` pairs for x, y, z, value (slots 0..4) sorted by column, so that the
    /// leftmost bad cell of a row is the one reported (a missing z, [`NO_COLUMN`], sorts
    /// last and is skipped by the row parser).
    #[must_use]
    pub(crate) fn in_file_order(self) -> [(usize, usize); 4] {
        let mut order = [
            (self.xyz[0], 0),
            (self.xyz[1], 1),
            (self.xyz[2], 2),
            (self.value, 3),
        ];
        order.sort_unstable();
        order
    }
}

/// Whether `name` is a coordinate column for `axis` (`'x'`, `'y'` or `'z'`) by the implicit
/// rule: it is the axis letter itself, or starts with it followed by `_`, a space, `(` or `[`
/// (as in `x_m`, `x (m)`, `x[km]`), case-insensitively.
fn is_implicit_axis(name: &str, axis: u8) -> (bool, bool) {
    let b = name.as_bytes();
    let exact = b.len() == 1 && b[0].eq_ignore_ascii_case(&axis);
    let prefixed = b.len() > 1
        && b[0].eq_ignore_ascii_case(&axis)
        && matches!(b[1], b'_' | b' ' | b'(' | b'[');
    (exact, prefixed)
}

/// Finds a column by an explicitly given name: exact match first, then a unique
/// case-insensitive match.
fn find_named(
    names: &[String],
    wanted: &str,
    role: ColumnRole,
    path: &Path,
    line: u64,
) -> Result<usize, LoadError> {
    if let Some(i) = names.iter().position(|n| n == wanted) {
        return Ok(i);
    }
    let matches: Vec<usize> = (0..names.len())
        .filter(|&i| names[i].eq_ignore_ascii_case(wanted))
        .collect();
    match matches.as_slice() {
        [i] => Ok(*i),
        [] => Err(LoadError::MissingColumn {
            path: path.to_owned(),
            line,
            role,
            wanted: format!("named {wanted:?}"),
            available: names.to_vec(),
        }),
        _ => Err(LoadError::AmbiguousColumn {
            path: path.to_owned(),
            line,
            role,
            candidates: matches.iter().map(|&i| names[i].clone()).collect(),
        }),
    }
}

fn find_axis(
    names: &[String],
    axis: u8,
    role: ColumnRole,
    path: &Path,
    line: u64,
) -> Result<usize, LoadError> {
    let exact: Vec<usize> = (0..names.len())
        .filter(|&i| is_implicit_axis(&names[i], axis).0)
        .collect();
    let candidates = if exact.is_empty() {
        (0..names.len())
            .filter(|&i| is_implicit_axis(&names[i], axis).1)
            .collect()
    } else {
        exact
    };
    let letter = char::from(axis);
    match candidates.as_slice() {
        [i] => Ok(*i),
        [] => Err(LoadError::MissingColumn {
            path: path.to_owned(),
            line,
            role,
            wanted: format!("named \"{letter}\" or \"{letter}_<unit>\""),
            available: names.to_vec(),
        }),
        _ => Err(LoadError::AmbiguousColumn {
            path: path.to_owned(),
            line,
            role,
            candidates: candidates.iter().map(|&i| names[i].clone()).collect(),
        }),
    }
}

/// Resolves the coordinate and value columns from the header's names (see the module doc
/// of [`crate::csv`] for the rules).
pub(crate) fn resolve_columns(
    names: &[String],
    opts: &CsvOptions,
    path: &Path,
    line: u64,
) -> Result<Columns, LoadError> {
    let roles = [ColumnRole::X, ColumnRole::Y, ColumnRole::Z];
    let given = [&opts.x, &opts.y, &opts.z];
    let mut xyz = [0; 3];
    for k in 0..3 {
        xyz[k] = match given[k] {
            Some(name) => find_named(names, name, roles[k], path, line)?,
            None => match find_axis(names, b"xyz"[k], roles[k], path, line) {
                // Only a z column that is *absent* makes a planar file; an ambiguous one is
                // still an error.
                Err(LoadError::MissingColumn { .. })
                    if k == 2 && opts.z_column == ZColumn::Optional =>
                {
                    NO_COLUMN
                }
                found => found?,
            },
        };
    }
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        if xyz[a] == xyz[b] && xyz[a] != NO_COLUMN {
            return Err(LoadError::InvalidOption {
                path: path.to_owned(),
                message: format!(
                    "the {} and the {} would both come from column {:?}",
                    roles[a], roles[b], names[xyz[a]]
                ),
            });
        }
    }
    let value =
        match &opts.value {
            Some(name) => find_named(names, name, ColumnRole::Value, path, line)?,
            None => (0..names.len()).find(|i| !xyz.contains(i)).ok_or_else(|| {
                LoadError::MissingColumn {
                    path: path.to_owned(),
                    line,
                    role: ColumnRole::Value,
                    wanted: "besides the coordinates".to_owned(),
                    available: names.to_vec(),
                }
            })?,
        };
    Ok(Columns { xyz, value })
}
