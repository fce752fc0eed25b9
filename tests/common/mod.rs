//! What the end-to-end tests share: the binary, the repository's files, and running a command
//! that must succeed.

#![allow(dead_code, clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `tetcloud` binary under test.
pub fn tetcloud() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tetcloud"))
}

/// A path in the repository.
pub fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A shipped data file.
pub fn data(name: &str) -> PathBuf {
    root("data").join(name)
}

/// Runs `cmd`, which must succeed (its stderr is shown otherwise).
pub fn run_ok(cmd: &mut Command) -> Output {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}
