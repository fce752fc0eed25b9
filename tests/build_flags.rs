//! README and ARCHITECTURE claim that the x86-64-v3 build (`.cargo/config.toml`, for the
//! target `x86_64-unknown-linux-gnu` only) renders bit-identically to a baseline x86-64 build.
//! `.ci/run` builds a baseline binary with `RUSTFLAGS="-C target-cpu=x86-64"` (which replaces
//! the config's flags) and runs this test with `TETCLOUD_BASELINE_BIN` pointing at it; without
//! that variable the test says SKIPPED and passes.
//!
//! The default build is this test's own `tetcloud` binary (compiled with the config's flags).
//! The decoded pixels must agree bit for bit, and so must the PNG files. The EXR files'
//! bytes are not compared: the `exr` crate's run-length encoder writes the same pixels as
//! different (valid) bytes in the two builds.

#![allow(clippy::unwrap_used)]

use std::path::Path;

mod common;
use common::{read_exr, root, run_ok, tetcloud};

fn render(bin: &mut std::process::Command, dir: &Path, name: &str) {
    run_ok(
        bin.args(["render"])
            .arg(root("data/torus_lattice.csv"))
            .arg("--scene")
            .arg(root("examples/fig1a_torus.toml"))
            .arg("-o")
            .arg(dir.join(format!("{name}.png")))
            .arg("--exr")
            .arg(dir.join(format!("{name}.exr"))),
    );
}

#[test]
fn baseline_build_renders_the_same_pixels() {
    let Some(baseline) = std::env::var_os("TETCLOUD_BASELINE_BIN") else {
        eprintln!("SKIPPED baseline_build_renders_the_same_pixels: TETCLOUD_BASELINE_BIN is not set (.ci/run sets it)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    render(&mut tetcloud(), dir.path(), "default");
    render(
        &mut std::process::Command::new(baseline),
        dir.path(),
        "baseline",
    );
    let (a, b) = (
        read_exr(&dir.path().join("default.exr")),
        read_exr(&dir.path().join("baseline.exr")),
    );
    assert_eq!((a.width, a.height), (b.width, b.height));
    let differing = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(p, q)| p.map(f32::to_bits) != q.map(f32::to_bits))
        .count();
    assert_eq!(differing, 0, "{differing} pixels differ between the builds");
    let lit = a.pixels.iter().filter(|p| p[3] > 0.5).count();
    assert!(
        lit > 10_000,
        "the comparison must see a real picture ({lit})"
    );
    let png = |n: &str| std::fs::read(dir.path().join(format!("{n}.png"))).unwrap();
    assert!(png("default") == png("baseline"), "the PNG files differ");
    eprintln!(
        "the default and baseline builds give bit-identical pixels ({} px)",
        a.pixels.len()
    );
}
