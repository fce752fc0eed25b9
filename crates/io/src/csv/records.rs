//! Splitting the file into records (rows of fields), each with its physical line number.
//!
//! * Delimited text (comma, semicolon, tab) that contains a double quote anywhere goes through
//!   the `csv` crate's `ByteRecord` reader (one reused record), which handles quoting (`""`
//!   escapes, delimiters and line breaks inside quotes) and `#` comments.
//! * Delimited text without any `"` takes a fast path: split at `\n`, then at the delimiter
//!   byte. With no quotes the two give the same fields; a test checks that they do.
//! * Whitespace-separated text is split here, line by line, with the same quoting rules (but
//!   no line breaks inside quotes), since the `csv` crate has no "runs of whitespace" delimiter.
//!
//! All fill a `csv::ByteRecord`, so the rest of the loader sees one kind of record. Fields
//! are not trimmed here: the caller trims what it uses.

use std::path::Path;

use super::error::LoadError;
use super::Delimiter;

/// Iterates over the records of `data`, which starts at the header row.
pub(crate) struct Records<'a> {
    data: &'a [u8],
    source: Source<'a>,
    /// The current record when its fields had to be copied (quotes).
    record: ::csv::ByteRecord,
    /// The current record's fields as byte ranges of `data` (no copy).
    ranges: Vec<(usize, usize)>,
}

enum Source<'a> {
    /// The `csv` crate's reader, for delimited text with quotes.
    Csv {
        reader: ::csv::Reader<&'a [u8]>,
        /// Physical line numbers, counted here: the `csv` crate's own count skips blank and
        /// comment lines. `line` is the line of byte `counted_to`.
        counted_to: usize,
        line: u64,
    },
    /// Line by line, for whitespace-separated text and the quote-free fast path.
    Lines {
        pos: usize,
        line: u64,
        /// The delimiter byte, or `None` for runs of whitespace.
        delimiter: Option<u8>,
    },
}

/// One record's place in the file.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RecordStart {
    /// 1-based physical line where the record starts.
    pub(crate) line: u64,
    /// Byte offset (into the slice given to [`Records::new`]) of the record's start.
    pub(crate) byte: usize,
}

/// A record's fields, untrimmed.
#[derive(Clone, Copy)]
pub(crate) enum Row<'r> {
    Copied(&'r ::csv::ByteRecord),
    Borrowed {
        data: &'r [u8],
        ranges: &'r [(usize, usize)],
    },
}

impl<'r> Row<'r> {
    /// Number of fields.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        match self {
            Self::Copied(r) => r.len(),
            Self::Borrowed { ranges, .. } => ranges.len(),
        }
    }

    /// Field `i` (`i < len()`).
    #[inline]
    pub(crate) fn get(&self, i: usize) -> &'r [u8] {
        match *self {
            Self::Copied(r) => &r[i],
            Self::Borrowed { data, ranges } => &data[ranges[i].0..ranges[i].1],
        }
    }
}

/// Which splitter [`Records::new`] uses for delimited text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Splitter {
    /// The fast path when `data` holds no `"` at all, else the `csv` crate.
    Auto,
    /// Always the `csv` crate (tests compare the two).
    #[cfg_attr(not(test), allow(dead_code))]
    CsvCrate,
}

impl<'a> Records<'a> {
    /// Records of `data`, whose first byte is on physical line `first_line`.
    pub(crate) fn new(
        data: &'a [u8],
        delimiter: Delimiter,
        first_line: u64,
        splitter: Splitter,
    ) -> Self {
        let lines = |delimiter| Source::Lines {
            pos: 0,
            line: first_line,
            delimiter,
        };
        let source = match delimiter.byte() {
            None => lines(None),
            // `<[u8]>::contains` is a word-at-a-time memchr.
            Some(byte) if splitter == Splitter::Auto && !data.contains(&b'"') => lines(Some(byte)),
            Some(byte) => Source::Csv {
                reader: ::csv::ReaderBuilder::new()
                    .delimiter(byte)
                    .has_headers(false)
                    .flexible(true)
                    .comment(Some(b'#'))
                    // Only `\n` ends a line, as on the fast path; a `\r` before it is
                    // trimmed with the field.
                    .terminator(::csv::Terminator::Any(b'\n'))
                    .buffer_capacity(1 << 16)
                    .from_reader(data),
                counted_to: 0,
                line: first_line,
            },
        };
        Self {
            data,
            source,
            record: ::csv::ByteRecord::new(),
            ranges: Vec::new(),
        }
    }

    /// Reads the next record that is not blank or a comment.
    pub(crate) fn next_row(
        &mut self,
        path: &Path,
    ) -> Result<Option<(RecordStart, Row<'_>)>, LoadError> {
        let data = self.data;
        match &mut self.source {
            Source::Csv {
                reader,
                counted_to,
                line,
            } => loop {
                let mut line_of = |byte: Option<u64>| {
                    let byte = byte
                        .and_then(|b| usize::try_from(b).ok())
                        .unwrap_or(*counted_to)
                        .clamp(*counted_to, data.len());
                    *line += data[*counted_to..byte]
                        .iter()
                        .filter(|&&b| b == b'\n')
                        .count() as u64;
                    *counted_to = byte;
                    (*line, byte)
                };
                let more = match reader.read_byte_record(&mut self.record) {
                    Ok(more) => more,
                    Err(e) => {
                        let (line, _) = line_of(e.position().map(::csv::Position::byte));
                        return Err(LoadError::Malformed {
                            path: path.to_owned(),
                            line,
                            message: e.to_string(),
                        });
                    }
                };
                if !more {
                    return Ok(None);
                }
                if self.record.iter().all(|f| f.trim_ascii().is_empty()) {
                    continue; // blank cells only, like `,,,`
                }
                // The crate's position is where its read began, before any comment and
                // blank lines it skipped: step over those to the record's first line.
                let (mut line, mut byte) =
                    line_of(self.record.position().map(::csv::Position::byte));
                while byte < data.len() {
                    let end = line_end(data, byte);
                    let text = &data[byte..end];
                    if !(text.trim_ascii().is_empty() || text.first() == Some(&b'#')) {
                        break;
                    }
                    (line, byte) = line_of(Some((end + 1).min(data.len()) as u64));
                }
                let start = RecordStart { line, byte };
                if is_indented_comment(data, start.byte) {
                    continue;
                }
                return Ok(Some((start, Row::Copied(&self.record))));
            },
            Source::Lines {
                pos,
                line,
                delimiter,
            } => loop {
                let begin = *pos;
                if begin >= data.len() {
                    return Ok(None);
                }
                let start = RecordStart {
                    line: *line,
                    byte: begin,
                };
                *line += 1;
                // Leading blanks decide whether this is a blank or comment line.
                let first = data[begin..]
                    .iter()
                    .position(|&b| !is_blank(b))
                    .map(|k| begin + k);
                match first.map(|k| data[k]) {
                    None => {
                        *pos = data.len();
                        continue;
                    }
                    Some(b'\n') => {
                        *pos = first.unwrap_or(begin) + 1;
                        continue;
                    }
                    Some(b'#') => {
                        *pos = line_end(data, begin) + 1;
                        continue;
                    }
                    Some(_) => {}
                }
                self.ranges.clear();
                let end = match *delimiter {
                    Some(d) => split_delimited(data, begin, d, &mut self.ranges),
                    None => {
                        let end = line_end(data, begin);
                        let text = &data[begin..end];
                        if text.contains(&b'"') {
                            *pos = end + 1;
                            self.record.clear();
                            split_whitespace_quoted(text, &mut self.record).map_err(|message| {
                                LoadError::Malformed {
                                    path: path.to_owned(),
                                    line: start.line,
                                    message,
                                }
                            })?;
                            if self.record.iter().all(|f| f.trim_ascii().is_empty()) {
                                continue;
                            }
                            return Ok(Some((start, Row::Copied(&self.record))));
                        }
                        split_whitespace(data, begin, end, &mut self.ranges);
                        end
                    }
                };
                *pos = end + 1;
                if self
                    .ranges
                    .iter()
                    .all(|&(a, b)| data[a..b].trim_ascii().is_empty())
                {
                    continue; // blank cells only, like `,,,`
                }
                return Ok(Some((
                    start,
                    Row::Borrowed {
                        data,
                        ranges: &self.ranges,
                    },
                )));
            },
        }
    }
}

/// A blank within a line: ASCII whitespace other than `\n` (as `u8::is_ascii_whitespace`).
#[inline]
fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | 0x0C)
}

/// The offset of the `\n` that ends the line starting at `begin`, or `data.len()`.
fn line_end(data: &[u8], begin: usize) -> usize {
    data[begin..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(data.len(), |k| begin + k)
}

/// Splits the line starting at `begin` at `delimiter` in one pass, pushing each field's range
/// (a final `\r` excluded); returns the offset of the line's end.
#[inline]
fn split_delimited(
    data: &[u8],
    begin: usize,
    delimiter: u8,
    ranges: &mut Vec<(usize, usize)>,
) -> usize {
    let mut field_start = begin;
    let mut end = data.len();
    for (k, &b) in data[begin..].iter().enumerate() {
        if b == b'\n' {
            end = begin + k;
            break;
        }
        if b == delimiter {
            ranges.push((field_start, begin + k));
            field_start = begin + k + 1;
        }
    }
    let last = if end > field_start && data[end - 1] == b'\r' {
        end - 1
    } else {
        end
    };
    ranges.push((field_start, last));
    end
}

/// Splits `data[begin..end]` (no quotes) at runs of whitespace.
fn split_whitespace(data: &[u8], begin: usize, end: usize, ranges: &mut Vec<(usize, usize)>) {
    let mut k = begin;
    while k < end {
        if is_blank(data[k]) {
            k += 1;
            continue;
        }
        let field_start = k;
        while k < end && !is_blank(data[k]) {
            k += 1;
        }
        ranges.push((field_start, k));
    }
}

/// Whether a line is blank or a comment: its first non-blank character is `#`.
#[must_use]
pub(crate) fn is_blank_or_comment(line: &[u8]) -> bool {
    match line.iter().find(|b| !b.is_ascii_whitespace()) {
        None => true,
        Some(&b) => b == b'#',
    }
}

/// Whether the line starting at `byte` is blank up to a `#` (the `csv` crate only recognises
/// comments that start in the first column).
fn is_indented_comment(data: &[u8], byte: usize) -> bool {
    let rest = data.get(byte..).unwrap_or_default();
    rest.first().is_some_and(|&b| is_blank(b))
        && rest
            .iter()
            .find(|&&b| !is_blank(b))
            .is_some_and(|&b| b == b'#')
}

/// Splits one line at runs of whitespace into `record`. A field that starts with `"` runs to
/// the matching `"` (with `""` standing for a quote inside) and may hold whitespace.
fn split_whitespace_quoted(line: &[u8], record: &mut ::csv::ByteRecord) -> Result<(), String> {
    let mut i = 0;
    let mut field = Vec::new();
    while i < line.len() {
        if line[i].is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if line[i] == b'"' {
            field.clear();
            i += 1;
            loop {
                match line.get(i) {
                    None => return Err("a quoted field is not closed before the line ends".into()),
                    Some(b'"') if line.get(i + 1) == Some(&b'"') => {
                        field.push(b'"');
                        i += 2;
                    }
                    Some(b'"') => {
                        i += 1;
                        break;
                    }
                    Some(&b) => {
                        field.push(b);
                        i += 1;
                    }
                }
            }
            if line.get(i).is_some_and(|b| !b.is_ascii_whitespace()) {
                return Err(format!(
                    "a quoted field is followed by {:?} instead of whitespace",
                    String::from_utf8_lossy(&line[i..=i])
                ));
            }
            record.push_field(&field);
        } else {
            let start = i;
            while i < line.len() && !line[i].is_ascii_whitespace() {
                i += 1;
            }
            record.push_field(&line[start..i]);
        }
    }
    Ok(())
}

/// The text of the physical line that starts at `byte`, without its line terminator.
#[must_use]
pub(crate) fn line_text(data: &[u8], byte: usize) -> String {
    let rest = data.get(byte..).unwrap_or_default();
    let len = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
    let text = &rest[..len];
    let text = text.strip_suffix(b"\r").unwrap_or(text);
    String::from_utf8_lossy(text).into_owned()
}
