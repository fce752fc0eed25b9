//! End-to-end tests of `tetcloud render` on the shipped data: what a user types.

#![allow(clippy::unwrap_used)]

use std::path::Path;

mod common;
use common::{root, run_ok, tetcloud};

fn pixels(path: &Path) -> image::RgbaImage {
    image::open(path).unwrap().to_rgba8()
}

/// The figure 1a scene: PNG and EXR written, `render: <s> s` first on stdout, the picture
/// not empty; `--fast` gives a close but different picture.
#[test]
fn render_writes_png_and_exr_and_fast_mode_is_close() {
    let dir = tempfile::tempdir().unwrap();
    let (exact, fast, exr) = (
        dir.path().join("exact.png"),
        dir.path().join("fast.png"),
        dir.path().join("exact.exr"),
    );
    let input = root("data/torus_lattice.csv");
    let scene = root("examples/fig1a_torus.toml");
    let args = [
        "render",
        input.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
        "--timings",
    ];
    let out = run_ok(
        tetcloud()
            .args(args)
            .arg("-o")
            .arg(&exact)
            .arg("--exr")
            .arg(&exr),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let first = stdout.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("render: ") && first.ends_with(" s"),
        "{stdout}"
    );
    assert!(std::fs::metadata(&exr).unwrap().len() > 1000);
    run_ok(tetcloud().args(args).arg("--fast").arg("-o").arg(&fast));
    let (a, b) = (pixels(&exact), pixels(&fast));
    assert_eq!(a.dimensions(), (500, 500));
    assert_eq!(a.dimensions(), b.dimensions());
    let (mut lit, mut diff, mut max) = (0usize, 0u64, 0u8);
    for (p, q) in a.pixels().zip(b.pixels()) {
        lit += usize::from(p.0[..3].iter().any(|&c| c > 40));
        for k in 0..3 {
            let d = p.0[k].abs_diff(q.0[k]);
            diff += u64::from(d);
            max = max.max(d);
        }
    }
    eprintln!(
        "fast vs exact PNG: mean |Δ| {:.3}/255, max {max}/255",
        diff as f64 / 750_000.0
    );
    assert!(lit > 20_000, "only {lit} lit pixels");
    let mean = diff as f64 / (3.0 * 500.0 * 500.0);
    assert!(max > 0, "fast and exact should differ");
    // Measured: mean 0.60/255, max 14/255 (8-bit sRGB over black).
    assert!(
        mean < 0.9 && max < 21,
        "fast vs exact: mean |Δ| {mean:.2}/255, max {max}"
    );
}

/// A typo in the scene file stops the run before any work, naming the key.
#[test]
fn bad_scene_key_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bad.toml");
    std::fs::write(&scene, "[camera]\neye = [0, -4, 2]\nfov = 30\n").unwrap();
    let png = dir.path().join("out.png");
    let out = tetcloud()
        .args([
            "render",
            root("data/torus.csv").to_str().unwrap(),
            "--scene",
            scene.to_str().unwrap(),
            "-o",
        ])
        .arg(&png)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("fov"), "{err}");
    assert!(!png.exists());
}
