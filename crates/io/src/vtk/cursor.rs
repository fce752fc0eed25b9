//! A cursor over a legacy VTK file: whitespace-separated keywords and ASCII numbers with line
//! numbers, and raw byte runs for binary data.

use crate::error::{Ctx, Location, Problem, ReadError};

pub(super) struct Cursor<'a> {
    pub data: &'a [u8],
    pub pos: usize,
    /// 1-based line of `pos` (meaningful while no binary data has been read).
    pub line: u64,
    /// Report byte offsets instead of lines (binary files).
    pub binary: bool,
    pub ctx: Ctx<'a>,
}

impl<'a> Cursor<'a> {
    pub fn new(data: &'a [u8], binary: bool, ctx: Ctx<'a>) -> Self {
        Self {
            data,
            pos: 0,
            line: 1,
            binary,
            ctx,
        }
    }

    /// Where the cursor is, for messages.
    pub fn here(&self) -> Location {
        if self.binary {
            Location::Byte(self.pos as u64)
        } else {
            Location::Line(self.line)
        }
    }

    pub fn err(&self, at: Location, problem: Problem) -> ReadError {
        self.ctx.err(at, problem)
    }

    pub fn unexpected(&self, at: Location, expected: &str, found: &str) -> ReadError {
        self.ctx.unexpected(at, expected, found)
    }

    /// The rest of the current line, without its end; moves to the next line.
    pub fn line_rest(&mut self) -> &'a [u8] {
        let rest = &self.data[self.pos..];
        let len = memchr(b'\n', rest).unwrap_or(rest.len());
        self.pos += (len + 1).min(rest.len());
        // A last line without a line end leaves the cursor on that line, at the end.
        if len < rest.len() {
            self.line += 1;
        }
        let text = &rest[..len];
        text.strip_suffix(b"\r").unwrap_or(text)
    }

    /// The rest of the current line, trimmed, leaving the cursor on its line end.
    pub fn line_tail(&mut self) -> &'a str {
        let rest = &self.data[self.pos..];
        let len = memchr(b'\n', rest).unwrap_or(rest.len());
        self.pos += len;
        std::str::from_utf8(&rest[..len])
            .unwrap_or("\u{FFFD}")
            .trim()
    }

    fn skip_whitespace(&mut self) {
        while let Some(&b) = self.data.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    /// The next token and where it starts, or `None` at the end of the file.
    pub fn try_token(&mut self) -> Option<(&'a str, Location)> {
        self.skip_whitespace();
        let at = self.here();
        let start = self.pos;
        while self
            .data
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        if start == self.pos {
            return None;
        }
        let bytes = &self.data[start..self.pos];
        // A token is ASCII in a valid file; anything else is shown lossily by the caller.
        Some((std::str::from_utf8(bytes).unwrap_or("\u{FFFD}"), at))
    }

    /// The next token, `what` naming it for the error at the end of the file.
    pub fn token(&mut self, what: &str) -> Result<(&'a str, Location), ReadError> {
        match self.try_token() {
            Some(t) => Ok(t),
            None => Err(self.unexpected(self.here(), what, "the end of the file")),
        }
    }

    /// Whether the next token equals `keyword` (case-insensitively), without moving.
    pub fn peek_is(&self, keyword: &str) -> bool {
        let mut p = self.pos;
        while self.data.get(p).is_some_and(u8::is_ascii_whitespace) {
            p += 1;
        }
        let k = keyword.as_bytes();
        self.data
            .get(p..p + k.len())
            .is_some_and(|t| t.eq_ignore_ascii_case(k))
            && self
                .data
                .get(p + k.len())
                .is_none_or(u8::is_ascii_whitespace)
    }

    /// Consumes `keyword` (case-insensitively) or fails.
    pub fn keyword(&mut self, keyword: &str) -> Result<(), ReadError> {
        let (t, at) = self.token(keyword)?;
        if t.eq_ignore_ascii_case(keyword) {
            Ok(())
        } else {
            Err(self.unexpected(at, keyword, &format!("{t:?}")))
        }
    }

    /// A number token of type `T`.
    pub fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, ReadError> {
        let (t, at) = self.token(what)?;
        t.parse()
            .map_err(|_| self.unexpected(at, what, &format!("{t:?}")))
    }

    /// A non-negative count.
    pub fn count(&mut self, what: &str) -> Result<usize, ReadError> {
        self.number::<usize>(what)
    }

    /// Moves past the end of the current line (binary data starts on the next line).
    pub fn next_line(&mut self) -> Result<(), ReadError> {
        match memchr(b'\n', &self.data[self.pos..]) {
            Some(k) => {
                self.pos += k + 1;
                self.line += 1;
                Ok(())
            }
            None => Err(self.unexpected(
                self.here(),
                "binary data after a line end",
                "the end of the file",
            )),
        }
    }

    /// The next `n` bytes of binary data, named `what` for the error when the file is short.
    pub fn take(&mut self, n: u64, what: &str) -> Result<&'a [u8], ReadError> {
        let available = (self.data.len() - self.pos) as u64;
        if n > available {
            return Err(self.err(
                self.here(),
                Problem::Truncated {
                    what: what.to_owned(),
                    needed: n,
                    available,
                },
            ));
        }
        let start = self.pos;
        self.pos += n as usize;
        Ok(&self.data[start..self.pos])
    }

    /// Skips a `METADATA` block (after the keyword): lines up to the first blank one.
    pub fn skip_metadata(&mut self) {
        // The keyword's own line.
        self.line_rest();
        while self.pos < self.data.len() {
            if self.line_rest().iter().all(u8::is_ascii_whitespace) {
                break;
            }
        }
    }
}

/// The index of the first `needle` in `haystack`.
pub(crate) fn memchr(needle: u8, haystack: &[u8]) -> Option<usize> {
    haystack.iter().position(|&b| b == needle)
}
