//! The numerical corpus of issue 12, each case through `tetcloud render --check` with the
//! defaults: the mesh is validated and the order verified exactly, the picture is finite and
//! shows the data; a NaN value is an error naming the row and column.

#![allow(clippy::unwrap_used)]

use std::io::Write as _;
use std::path::{Path, PathBuf};

mod common;
use common::{read_exr, run_fails, run_ok, stderr, tetcloud};

/// 500 seeded points in the unit cube, mapped by `point`, with the value `value(x, y, z)` of
/// the unit-cube point.
fn csv(
    dir: &Path,
    name: &str,
    point: impl Fn(f64, f64, f64) -> [f64; 3],
    value: impl Fn(f64, f64, f64) -> String,
) -> PathBuf {
    let path = dir.join(name);
    let mut f = std::fs::File::create(&path).unwrap();
    writeln!(f, "x,y,z,f").unwrap();
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..500 {
        let (x, y, z) = (next(), next(), next());
        let [a, b, c] = point(x, y, z);
        writeln!(f, "{a:e},{b:e},{c:e},{}", value(x, y, z)).unwrap();
    }
    path
}

/// Renders with `--check`; the proofs are reported, every pixel is finite and some of the
/// frame shows the data.
fn renders_checked(dir: &Path, input: &Path) -> String {
    let exr = dir.join("out.exr");
    let out = run_ok(
        tetcloud()
            .arg("render")
            .arg(input)
            .args(["--check", "--exr"])
            .arg(&exr),
    );
    let err = stderr(&out);
    assert!(
        err.contains("check: Delaunay tetrahedralization valid"),
        "{err}"
    );
    assert!(err.contains("check: visibility order exact"), "{err}");
    let img = read_exr(&exr);
    assert!(img.pixels.iter().flatten().all(|v| v.is_finite()), "{err}");
    let shown = img.pixels.iter().filter(|p| p[3] > 0.05).count();
    assert!(
        shown > img.pixels.len() / 50,
        "{shown} pixels show data: {err}"
    );
    err
}

#[test]
fn coordinates_scales_and_values_that_stress_the_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let linear = |x: f64, y: f64, _: f64| format!("{:e}", x + y);
    // Translated to 1e8: coordinates keep only ~27 bits of their offsets.
    renders_checked(
        d,
        &csv(d, "far.csv", |x, y, z| [x + 1e8, y + 1e8, z + 1e8], linear),
    );
    // Spacings mixing 1e-6 and 1e6: the view rescales the box and says so.
    let err = renders_checked(
        d,
        &csv(d, "mixed.csv", |x, y, z| [x * 1e-6, y * 1e6, z], linear),
    );
    assert!(err.contains("the view rescales"), "{err}");
    // Values of 1e30 and of 1e-30.
    for (name, k) in [("big.csv", 1e30), ("tiny.csv", 1e-30)] {
        renders_checked(
            d,
            &csv(
                d,
                name,
                |x, y, z| [x, y, z],
                |x, y, _| format!("{:e}", (x + y) * k),
            ),
        );
    }
    // A constant field: one band, the whole hull shown.
    renders_checked(
        d,
        &csv(
            d,
            "constant.csv",
            |x, y, z| [x, y, z],
            |_, _, _| "2.5".into(),
        ),
    );
    // A thin sliver of a hull (1e-4 thick).
    renders_checked(d, &csv(d, "sliver.csv", |x, y, z| [x, y, z * 1e-4], linear));
}

#[test]
fn a_nan_value_names_its_row() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = csv(
        d,
        "nan.csv",
        |x, y, z| [x, y, z],
        |x, y, _| format!("{:e}", x + y),
    );
    // The 8th data row (file line 9) gets a NaN value.
    let mut text = std::fs::read_to_string(&input).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let cells: Vec<&str> = lines[8].split(',').collect();
    lines[8] = format!("{},{},{},NaN", cells[0], cells[1], cells[2]);
    text = lines.join("\n") + "\n";
    std::fs::write(&input, text).unwrap();
    let png = d.join("nan.png");
    let err = run_fails(tetcloud().arg("render").arg(&input).arg("-o").arg(&png), 1);
    assert!(
        err.contains("nan.csv:9:4: the cell \"NaN\" in column 4 (\"f\")"),
        "{err}"
    );
    assert!(!png.exists());
}
