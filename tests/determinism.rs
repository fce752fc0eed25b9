//! Determinism end to end (issue 12): the same input and scene give bit-identical EXR files
//! across runs, thread counts and `--samples` (whose supersampled frame is tiled differently
//! at each thread count), for a scene with the cloud, two contours, a light and a clip plane.

#![allow(clippy::unwrap_used)]

use std::path::Path;

mod common;
use common::{data, read_exr, run_ok, tetcloud};

const SCENE: &str = r#"
[camera]
eye = [3.0, -4.0, 2.5]
target = [0.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 28.0
width = 61
height = 47

[cloud]
density_scale = 3.0
[[cloud.band]]
range = [0.2, 0.6]
color = [1.0, 0.5, 0.2]
color_hi = [0.2, 0.5, 1.0]
density = [0.0, 1.0]
sigma = [1.0, 0.5, 2.0]
[[cloud.band]]
range = [0.6, 1.1]
color = [0.9, 0.9, 0.4]
density = [1.0, 0.2]

[[contour]]
value = 0.5
color = [0.9, 0.9, 1.0]
glass = 0.3
[[contour]]
value = 0.8
color = [1.0, 0.6, 0.6]
opacity = 0.5

[[light]]
direction = [-1.0, 1.0, -2.0]

[[clip]]
point = [0.0, 0.1, 0.0]
normal = [0.0, -1.0, 0.2]
cap = true
"#;

fn render(dir: &Path, name: &str, args: &[&str]) -> Vec<u8> {
    let scene = dir.join("scene.toml");
    if !scene.exists() {
        std::fs::write(&scene, SCENE).unwrap();
    }
    let exr = dir.join(format!("{name}.exr"));
    run_ok(
        tetcloud()
            .args(["render", data("torus.csv").to_str().unwrap()])
            .args(["--scene", scene.to_str().unwrap()])
            .args(["--exr", exr.to_str().unwrap()])
            .args(args),
    );
    std::fs::read(exr).unwrap()
}

#[test]
fn exr_is_bit_identical_across_runs_threads_and_samples() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = render(d, "a", &["--threads", "2"]);
    assert!(
        base == render(d, "b", &["--threads", "2"]),
        "two runs differ"
    );
    for threads in ["1", "3"] {
        assert!(
            base == render(d, &format!("t{threads}"), &["--threads", threads]),
            "{threads} threads differ from 2"
        );
    }
    let exr = read_exr(&d.join("a.exr"));
    assert!(
        exr.pixels.iter().any(|p| p[3] > 0.1),
        "the scene shows something"
    );
    let s3 = render(d, "s3", &["--samples", "3", "--threads", "1"]);
    for threads in ["2", "3"] {
        assert!(
            s3 == render(
                d,
                &format!("s3t{threads}"),
                &["--samples", "3", "--threads", threads]
            ),
            "--samples 3 with {threads} threads differs from 1 thread"
        );
    }
    assert!(s3 != base, "--samples 3 changes the picture");
    // The scene's samples key and the flag are the same thing.
    std::fs::write(
        d.join("scene.toml"),
        SCENE.replace("height = 47", "height = 47\nsamples = 3"),
    )
    .unwrap();
    assert!(
        s3 == render(d, "key", &["--threads", "2"]),
        "samples = 3 differs from --samples 3"
    );
}
