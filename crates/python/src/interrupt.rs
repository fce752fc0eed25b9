//! Long calls, interruptible: the work runs on a worker thread while the calling thread waits
//! without the GIL (`Python::detach`) and checks for Ctrl-C (`Python::check_signals`) every
//! 50 ms. On Ctrl-C the call raises `KeyboardInterrupt` at once; the worker cannot be stopped
//! from outside, so it finishes in the background and its result is dropped.

use std::sync::mpsc::{channel, RecvTimeoutError};
use std::time::Duration;

use pyo3::exceptions::{PyOSError, PyRuntimeError};
use pyo3::prelude::*;

/// How often the waiting thread looks for signals.
const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a worker thread, without the GIL, and returns its result; raises
/// `KeyboardInterrupt` (or whatever a signal handler raised) if a signal arrives first.
///
/// # Errors
/// The signal handler's exception; `OSError` when no thread can be started; `RuntimeError`
/// if the work panicked (a bug).
pub fn run<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    let (tx, mut rx) = channel();
    std::thread::Builder::new()
        .name("tetcloud-worker".into())
        .spawn(move || {
            // The receiver is gone after an interrupt; the result is then dropped.
            let _ = tx.send(work());
        })
        .map_err(|e| PyOSError::new_err(format!("cannot start a worker thread: {e}")))?;
    loop {
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(value) => return Ok(value),
            Err(RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(RecvTimeoutError::Disconnected) => return Err(PyRuntimeError::new_err(
                "the tetcloud worker thread stopped without a result (a panic: please report it)",
            )),
        }
    }
}
