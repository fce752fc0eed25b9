//! What the end-to-end tests share: the binary, the repository's files, running a command
//! that must succeed or fail, and reading the images it writes.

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

/// Runs `cmd`, which must fail with exit code `code`; returns its stderr.
pub fn run_fails(cmd: &mut Command, code: i32) -> String {
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{cmd:?}\n{err}");
    err
}

/// The standard error of `out`.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// An EXR file as written by `tetcloud render`: its size, its channel names (sorted), and its
/// pixels as `[R, G, B, A]`, row-major. Panics unless every channel holds 32-bit floats.
pub struct Exr {
    pub width: usize,
    pub height: usize,
    pub channels: Vec<String>,
    pub pixels: Vec<[f32; 4]>,
}

pub fn read_exr(path: &Path) -> Exr {
    use exr::prelude::FlatSamples;
    let img = exr::prelude::read_first_flat_layer_from_file(path).unwrap();
    let size = img.layer_data.size;
    let (width, height) = (size.width(), size.height());
    let mut pixels = vec![[f32::NAN; 4]; width * height];
    let mut channels = Vec::new();
    for ch in &img.layer_data.channel_data.list {
        let name = ch.name.to_string();
        let k = ["R", "G", "B", "A"]
            .iter()
            .position(|&c| c == name)
            .unwrap_or_else(|| panic!("unexpected channel {name}"));
        let FlatSamples::F32(samples) = &ch.sample_data else {
            panic!("channel {name} is not 32-bit float");
        };
        assert_eq!(samples.len(), width * height);
        for (p, &v) in pixels.iter_mut().zip(samples) {
            p[k] = v;
        }
        channels.push(name);
    }
    channels.sort();
    Exr {
        width,
        height,
        channels,
        pixels,
    }
}

/// The sRGB encoding of a linear value in `[0, 1]` to 8 bits (IEC 61966-2-1), written out
/// here independently of the renderer.
pub fn srgb8(x: f64) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}
