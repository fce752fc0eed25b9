//! [`atomic_write`]: all-or-nothing file output.
//!
//! The content is written to a fresh temporary file in the destination's directory (so the
//! final `rename` stays on one file system and is atomic), flushed, and renamed over the
//! destination. If the writer fails, or panics, the temporary file is removed and the
//! destination is left as it was: no partial output, and an existing file is not clobbered.
//! The temporary file is created with the process's default permissions (not `0600`), so the
//! result has the same mode as a file written directly.
//!
//! A command that writes several files (an image as PNG and EXR) checks each destination with
//! [`check_writable`] before its slow work and writes them with [`atomic_write_all`]: all
//! temporaries first, the renames only once every one is complete, so a failure leaves none.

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

/// Checks, before any slow work, that a file can be written at `path`: its directory exists,
/// is a directory, and accepts a new file (a probe file is created there and removed), and
/// `path` itself is not a directory. Nothing is left behind.
///
/// # Errors
///
/// An error whose message names the path and what is wrong with it.
///
/// ```
/// # fn main() -> std::io::Result<()> {
/// let dir = tempfile::tempdir()?;
/// tetcloud_io::atomic::check_writable(&dir.path().join("out.png"))?;
/// assert!(tetcloud_io::atomic::check_writable(&dir.path().join("missing/out.png")).is_err());
/// assert_eq!(std::fs::read_dir(dir.path())?.count(), 0);
/// # Ok(()) }
/// ```
pub fn check_writable(path: &Path) -> io::Result<()> {
    let dir = directory_of(path);
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return Err(io::Error::new(
                io::ErrorKind::NotADirectory,
                format!("{} is not a directory", dir.display()),
            ))
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Err(io::Error::new(
                io::ErrorKind::NotFound,
                format!("the directory {} does not exist", dir.display()),
            ))
        }
        Err(e) => {
            return Err(io::Error::new(
                e.kind(),
                format!("cannot use the directory {}: {e}", dir.display()),
            ))
        }
    }
    if std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            format!("{} is a directory", path.display()),
        ));
    }
    let (tmp, file) = create_temp(path).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!("cannot create a file in {}: {e}", dir.display()),
        )
    })?;
    drop(file);
    std::fs::remove_file(&tmp)
}

/// Writes several files all or none: every file is first written to its own temporary file
/// (as [`atomic_write`] does) and flushed; only when all of them are complete are they
/// renamed over their destinations. If creating or writing any temporary fails, all
/// temporaries are removed and no destination is touched. A rename failing after that (rare:
/// each temporary sits in its destination's directory) removes the destinations already
/// renamed that did not exist before; one that existed has been replaced by then.
///
/// # Errors
///
/// The first I/O error, with the path it concerns in its message.
///
/// ```
/// # fn main() -> std::io::Result<()> {
/// let dir = tempfile::tempdir()?;
/// let (a, b) = (dir.path().join("a.txt"), dir.path().join("missing/b.txt"));
/// assert!(tetcloud_io::atomic::atomic_write_all(&[(&a, b"a"), (&b, b"b")]).is_err());
/// assert!(!a.exists()); // all or none
/// tetcloud_io::atomic::atomic_write_all(&[(&a, b"a")])?;
/// assert_eq!(std::fs::read(&a)?, b"a");
/// # Ok(()) }
/// ```
pub fn atomic_write_all(files: &[(&Path, &[u8])]) -> io::Result<()> {
    let with_path = |path: &Path, e: io::Error| {
        io::Error::new(e.kind(), format!("cannot write {}: {e}", path.display()))
    };
    let mut guards = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        let (tmp, file) = create_temp(path).map_err(|e| with_path(path, e))?;
        guards.push(TempGuard {
            path: Some(tmp.clone()),
        });
        let write = || -> io::Result<()> {
            let mut out = BufWriter::with_capacity(1 << 16, file);
            out.write_all(bytes)?;
            let file = out.into_inner().map_err(io::IntoInnerError::into_error)?;
            file.sync_all()
        };
        write().map_err(|e| with_path(path, e))?;
    }
    let mut created: Vec<&Path> = Vec::new();
    for (guard, &(path, _)) in guards.iter_mut().zip(files) {
        let existed = std::fs::symlink_metadata(path).is_ok();
        let Some(tmp) = guard.path.clone() else {
            continue;
        };
        if let Err(e) = std::fs::rename(&tmp, path) {
            for p in created {
                let _ = std::fs::remove_file(p);
            }
            return Err(with_path(path, e));
        }
        guard.path = None;
        if !existed {
            created.push(path);
        }
    }
    Ok(())
}
