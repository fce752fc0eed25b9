//! [`atomic_write`]: all-or-nothing file output.
//!
//! The content is written to a fresh temporary file in the destination's directory (so the
//! final `rename` stays on one file system and is atomic), flushed, and renamed over the
//! destination. If the writer fails, or panics, the temporary file is removed and the
//! destination is left as it was: no partial output, and an existing file is not clobbered.
//! The temporary file is created with the process's default permissions (not `0600`), so the
//! result has the same mode as a file written directly.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Removes the temporary file unless disarmed.
struct TempGuard {
    path: Option<PathBuf>,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(path) = self.path.take() {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// The directory `path` is in: its parent, or `.` for a bare file name.
pub(crate) fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Creates a new temporary file next to `path`, named `.NAME.tmp-PID-N`.
fn create_temp(path: &Path) -> io::Result<(PathBuf, File)> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = directory_of(path);
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} does not name a file", path.display()),
        )
    })?;
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".tmp-{}-{n}", std::process::id()));
        let tmp = dir.join(tmp_name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Writes `path` all or nothing: `write` fills a buffered temporary file in the same
/// directory, which replaces `path` by a rename only once `write` has succeeded and the data
/// is flushed. On any error the temporary file is removed and `path` is untouched.
///
/// Errors of other kinds can travel through `write` as [`io::Error::other`].
///
/// # Errors
///
/// The first I/O error from creating the temporary file, from `write`, from flushing or from
/// the rename.
///
/// # Example
///
/// ```
/// # fn main() -> std::io::Result<()> {
/// use std::io::Write;
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("hello.txt");
/// tetcloud_io::atomic_write(&path, |w| writeln!(w, "hello"))?;
/// assert_eq!(std::fs::read_to_string(&path)?, "hello\n");
///
/// // A failing writer leaves no file behind.
/// let failed = dir.path().join("failed.txt");
/// let result = tetcloud_io::atomic_write(&failed, |w| {
///     write!(w, "partial")?;
///     Err(std::io::Error::other("encoder gave up"))
/// });
/// assert!(result.is_err());
/// assert!(!failed.exists());
/// # Ok(()) }
/// ```
pub fn atomic_write<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let (tmp, file) = create_temp(path)?;
    let mut guard = TempGuard {
        path: Some(tmp.clone()),
    };
    let mut out = BufWriter::with_capacity(1 << 16, file);
    write(&mut out)?;
    let file = out.into_inner().map_err(io::IntoInnerError::into_error)?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(&tmp, path)?;
    guard.path = None;
    Ok(())
}
