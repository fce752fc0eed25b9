//! Ctrl-C (issue 12): SIGINT during a long triangulation or render stops the process within
//! a second and leaves no output file, partial or temporary. tetcloud installs no handler:
//! the default disposition ends the process at once, and outputs are encoded in memory and
//! only then written to a temporary renamed into place, so a run interrupted before its last
//! step has written nothing.

#![allow(clippy::unwrap_used)]
#![cfg(unix)]

use std::io::Write as _;
use std::process::Stdio;
use std::time::{Duration, Instant};

mod common;
use common::{files_in, tetcloud};

/// A point set big enough that its triangulation and render take seconds (the test binary
/// is the unoptimized build).
fn big_csv(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("big.csv");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    writeln!(f, "x,y,z,f").unwrap();
    let mut s = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..600_000 {
        let (x, y, z) = (next(), next(), next());
        writeln!(f, "{x},{y},{z},{}", x * y + z).unwrap();
    }
    path
}

fn interrupt_after(args: &[&str], dir: &std::path::Path, delay: Duration) {
    let mut child = tetcloud()
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(delay);
    assert!(
        child.try_wait().unwrap().is_none(),
        "{args:?} finished before the interrupt: make the input bigger"
    );
    let sent = Instant::now();
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            sent.elapsed() < Duration::from_secs(1),
            "{args:?} still running a second after SIGINT"
        );
        std::thread::sleep(Duration::from_millis(10));
    };
    assert!(!status.success(), "{status:?}");
    assert_eq!(files_in(dir), ["big.csv"], "{args:?} left files behind");
}

#[test]
fn ctrl_c_stops_a_long_run_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    big_csv(dir.path());
    // During the triangulation (it starts after the CSV is read, well within 1.5 s).
    interrupt_after(
        &["render", "big.csv", "-o", "out.png", "--exr", "out.exr"],
        dir.path(),
        Duration::from_millis(1500),
    );
    interrupt_after(
        &["mesh", "big.csv", "-o", "out.vtu"],
        dir.path(),
        Duration::from_millis(1500),
    );
}
