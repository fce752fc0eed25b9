//! Rust errors as Python exceptions, with the command line's messages.
//!
//! The CLI prints an error with its chain of causes; here the same chain becomes one message,
//! `"cause: its cause: …"` (anyhow's alternate format). An I/O error anywhere in the chain makes
//! an `OSError` (the subclass Python would raise for that error kind: `FileNotFoundError`,
//! `PermissionError`, …); everything else is bad input, a `ValueError`.

use std::io::ErrorKind;

use pyo3::exceptions::{
    PyFileExistsError, PyFileNotFoundError, PyIsADirectoryError, PyNotADirectoryError, PyOSError,
    PyPermissionError, PyUserWarning, PyValueError,
};
use pyo3::prelude::*;

pyo3::create_exception!(
    tetcloud,
    TetcloudWarning,
    PyUserWarning,
    "Something tetcloud did that the caller should know about, as the command line reports it: duplicate points merged, invalid rows skipped, a contour value outside the data."
);

/// The message the CLI prints for `err` (the error and its causes), on one line: the causes
/// joined by `": "`, leaving out a cause whose text the message already ends with (an I/O
/// error's text is often repeated by the error that wraps it).
#[must_use]
pub fn message(err: &anyhow::Error) -> String {
    let mut msg = String::new();
    for cause in err.chain() {
        let text = cause.to_string().trim_end().to_string();
        if msg.is_empty() {
            msg = text;
        } else if !msg
            .trim_end_matches('.')
            .ends_with(text.trim_end_matches('.'))
        {
            msg.push_str(": ");
            msg.push_str(&text);
        }
    }
    msg
}

/// `err` as a Python exception: an `OSError` subclass when an I/O error is in its chain, else
/// `ValueError`.
#[must_use]
pub fn to_py(err: anyhow::Error) -> PyErr {
    let msg = message(&err);
    match err
        .chain()
        .find_map(|e| e.downcast_ref::<std::io::Error>())
        .map(std::io::Error::kind)
    {
        Some(ErrorKind::NotFound) => PyFileNotFoundError::new_err(msg),
        Some(ErrorKind::PermissionDenied) => PyPermissionError::new_err(msg),
        Some(ErrorKind::AlreadyExists) => PyFileExistsError::new_err(msg),
        Some(ErrorKind::IsADirectory) => PyIsADirectoryError::new_err(msg),
        Some(ErrorKind::NotADirectory) => PyNotADirectoryError::new_err(msg),
        Some(_) => PyOSError::new_err(msg),
        None => PyValueError::new_err(msg),
    }
}

/// A `ValueError` with `msg`.
#[must_use]
pub fn value(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Issues a [`TetcloudWarning`] (what the CLI prints as `warning: …`).
///
/// # Errors
/// When the warning filters turn warnings into errors.
pub fn warn(py: Python<'_>, msg: &str) -> PyResult<()> {
    let category = py.get_type::<TetcloudWarning>();
    let text = std::ffi::CString::new(msg.replace('\0', " "))
        .map_err(|e| value(format!("warning text: {e}")))?;
    PyErr::warn(py, &category, &text, 2)
}

/// `result` with its error converted by [`to_py`].
pub trait ToPy<T> {
    /// Converts the error.
    ///
    /// # Errors
    /// The converted error.
    fn py(self) -> PyResult<T>;
}

impl<T, E: Into<anyhow::Error>> ToPy<T> for Result<T, E> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| to_py(e.into()))
    }
}
