//! The `tetcloud` command line.

use std::process::ExitCode;

/// Runs the command line and maps errors to an exit code.
#[must_use]
pub fn main() -> ExitCode {
    ExitCode::SUCCESS
}
