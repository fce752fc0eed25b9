//! End-to-end tests of `tetcloud render` on the shipped data: what a user types.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

mod common;
use common::{data, files_in, read_exr, root, run_fails, run_ok, srgb8, stderr, tetcloud};

fn pixels(path: &Path) -> image::RgbaImage {
    image::open(path).unwrap().to_rgba8()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// README's first command, exactly (`render data/torus.csv -o torus.png`, run from a folder
/// holding `data/torus.csv`): the default camera and transfer function give a 512² picture
/// of the torus, framed with a dark margin, with a fair share of lit pixels.
#[test]
fn readme_first_command() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("data")).unwrap();
    std::fs::copy(data("torus.csv"), dir.path().join("data/torus.csv")).unwrap();
    run_ok(tetcloud().current_dir(dir.path()).args([
        "render",
        "data/torus.csv",
        "-o",
        "torus.png",
    ]));
    let img = pixels(&dir.path().join("torus.png"));
    assert_eq!(img.dimensions(), (512, 512));
    let lit = img
        .pixels()
        .filter(|p| p.0[..3].iter().any(|&c| c > 40))
        .count();
    let share = lit as f64 / (512.0 * 512.0);
    eprintln!("README command: {:.1}% lit pixels", 100.0 * share);
    // Measured 20%: the torus fills a good part of the frame, and not all of it.
    assert!((0.12..0.5).contains(&share), "{share}");
    // The framing leaves a margin: the border rows and columns are background (black).
    for k in 0..512 {
        for (i, j) in [(k, 0), (k, 511), (0, k), (511, k)] {
            assert_eq!(img.get_pixel(i, j).0, [0, 0, 0, 255], "({i}, {j})");
        }
    }
    // The torus has a hole: the centre is darker than the ring to its left.
    let luma = |i: u32, j: u32| {
        img.get_pixel(i, j).0[..3]
            .iter()
            .map(|&c| u32::from(c))
            .sum::<u32>()
    };
    assert!(
        luma(256, 256) < luma(150, 256),
        "{} vs {}",
        luma(256, 256),
        luma(150, 256)
    );
    assert_eq!(files_in(dir.path()), ["data", "torus.png"]);
}

/// The figure 1a scene: PNG and EXR written, `render: <s> s` first on stdout; the EXR read
/// back holds linear premultiplied RGBA in 32-bit floats consistent with the optics and with
/// the PNG; `--fast` gives a close but different picture where cells are small on screen.
#[test]
fn render_writes_png_and_exr_and_fast_mode_is_close() {
    let dir = tempfile::tempdir().unwrap();
    let (exact, fast, exr) = (
        dir.path().join("exact.png"),
        dir.path().join("fast.png"),
        dir.path().join("exact.exr"),
    );
    let scene = root("examples/fig1a_torus.toml");
    // The PNG is compared with the EXR pixel for pixel: no annotations on it.
    let args = |input: &str| {
        [
            "render".to_string(),
            root(input).display().to_string(),
            "--scene".to_string(),
            scene.display().to_string(),
            "--timings".to_string(),
            "--no-annotations".to_string(),
        ]
    };
    let out = run_ok(
        tetcloud()
            .args(args("data/torus_lattice.csv"))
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
    check_exr_against_png(&exr, &exact);
    // The fast mode interpolates tetrahedra of at most 16 pixels on screen: the 3000 random
    // points' Delaunay tetrahedra, not the lattice's boxes (drawn exactly).
    run_ok(
        tetcloud()
            .args(args("data/torus.csv"))
            .arg("-o")
            .arg(&exact),
    );
    run_ok(
        tetcloud()
            .args(args("data/torus.csv"))
            .arg("--fast")
            .arg("-o")
            .arg(&fast),
    );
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
        "fast vs exact PNG: mean |Δ| {:.4}/255, max {max}/255",
        diff as f64 / 750_000.0
    );
    assert!(lit > 20_000, "only {lit} lit pixels");
    let mean = diff as f64 / (3.0 * 500.0 * 500.0);
    assert!(max > 0, "fast and exact should differ");
    // Measured: mean 0.0011/255, max 5/255 (8-bit sRGB over black).
    assert!(
        mean < 0.01 && max < 8,
        "fast vs exact: mean |Δ| {mean:.4}/255, max {max}"
    );
}

/// The EXR of the figure 1a scene, read back: 500×500, channels R, G, B, A as `f32`; alpha in
/// `[0, 1]`; the premultiplied colour at most `alpha` times the brightest emission of the
/// scene's bands (a grey density emitter gives `Σ T_acc·C·(1 − T) ≤ C_max·(1 − T_total)`);
/// a good part of the image opaque-ish; and the PNG the sRGB encoding of the same colour
/// over the scene's black background.
fn check_exr_against_png(exr: &Path, png: &Path) {
    let img = read_exr(exr);
    assert_eq!((img.width, img.height), (500, 500));
    assert_eq!(img.channels, ["A", "B", "G", "R"]);
    // The brightest colour of examples/fig1a_torus.toml's bands, per channel.
    let c_max = [1.0f32, 0.9, 0.6];
    let (mut dense, mut max_alpha) = (0usize, 0.0f32);
    for (n, p) in img.pixels.iter().enumerate() {
        let a = p[3];
        assert!((0.0..=1.0).contains(&a), "pixel {n}: alpha {a}");
        for k in 0..3 {
            assert!(
                p[k] >= 0.0 && p[k] <= c_max[k] * a + 1e-6,
                "pixel {n}: channel {k} = {} > {} · alpha {a}",
                p[k],
                c_max[k]
            );
        }
        dense += usize::from(a > 0.5);
        max_alpha = max_alpha.max(a);
    }
    eprintln!("EXR: {dense} pixels with alpha > 0.5, max alpha {max_alpha}");
    assert!(dense > 10_000 && max_alpha > 0.9, "{dense}, {max_alpha}");
    let png = pixels(png);
    let mut worst = 0u8;
    for (n, p) in img.pixels.iter().enumerate() {
        let q = png.get_pixel((n % 500) as u32, (n / 500) as u32);
        for (&c, &b) in p[..3].iter().zip(&q.0[..3]) {
            worst = worst.max(srgb8(f64::from(c)).abs_diff(b));
        }
    }
    // The EXR stores f32, the PNG was encoded from f64: at most one step apart.
    assert!(worst <= 1, "PNG and EXR differ by {worst}/255");
}

/// A CSV with the rows of `data/torus.csv` and `extra` lines appended.
fn torus_plus(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let mut text = std::fs::read_to_string(data("torus.csv")).unwrap();
    text.push_str(extra);
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A small render of `input` with extra arguments; returns the PNG's bytes and the stderr.
fn small_render(input: &Path, out: &Path, extra: &[&str]) -> (Vec<u8>, String) {
    let scene = root("tests/small.toml");
    let o = run_ok(
        tetcloud()
            .args(["render", s(input), "--scene", s(&scene), "-o", s(out)])
            .args(extra),
    );
    (std::fs::read(out).unwrap(), stderr(&o))
}

#[test]
fn bad_input_names_file_line_and_column_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let csv = torus_plus(dir.path(), "bad.csv", "0.1,0.2,zero,0.5\n");
    let (png, exr) = (dir.path().join("out.png"), dir.path().join("out.exr"));
    let err = run_fails(
        tetcloud().args(["render", s(&csv), "-o", s(&png), "--exr", s(&exr)]),
        1,
    );
    // Three comment lines, the header and 3000 rows: the appended row is line 3005; column 3
    // is z.
    assert!(
        err.contains("bad.csv:3005:3:") && err.contains("\"zero\""),
        "{err}"
    );
    assert_eq!(files_in(dir.path()), ["bad.csv"]);
    // With --skip-invalid the row is skipped and counted, and the picture is the one of the
    // clean file, byte for byte.
    let (skipped, log) = small_render(&csv, &png, &["--skip-invalid"]);
    assert!(log.contains("skipped 1 invalid rows"), "{log}");
    let (clean, _) = small_render(&data("torus.csv"), &dir.path().join("clean.png"), &[]);
    assert!(skipped == clean, "--skip-invalid changed the picture");
}

#[test]
fn merge_tolerance_merges_near_duplicates() {
    let dir = tempfile::tempdir().unwrap();
    // Three rows 1e-9 away from rows of the file, with the same values.
    let text = std::fs::read_to_string(data("torus.csv")).unwrap();
    let extra: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .step_by(1000)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            format!("{},{},{},{}\n", f[0] + 1e-9, f[1], f[2], f[3])
        })
        .collect();
    assert_eq!(extra.lines().count(), 3);
    let csv = torus_plus(dir.path(), "near.csv", &extra);
    let png = dir.path().join("out.png");
    let (_, log) = small_render(&csv, &png, &[]);
    assert!(
        log.contains("loaded 3003 points") && log.contains("merged 0 duplicate rows"),
        "{log}"
    );
    let (_, log) = small_render(&csv, &png, &["--merge-tolerance", "1e-6"]);
    assert!(
        log.contains("loaded 3000 points") && log.contains("merged 3 duplicate rows"),
        "{log}"
    );
    let err = run_fails(
        tetcloud().args([
            "render",
            s(&csv),
            "-o",
            s(&png),
            "--merge-tolerance",
            "wide",
        ]),
        2,
    );
    assert!(err.contains("--merge-tolerance"), "{err}");
}

#[test]
fn value_picks_the_column() {
    let dir = tempfile::tempdir().unwrap();
    // Two value columns: `g` first (so the default), `f` second.
    let text = std::fs::read_to_string(data("torus.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap();
    assert_eq!(header.trim(), "x,y,z,f");
    let mut two = String::from("x,y,z,g,f\n");
    for l in lines {
        let (xyz, f) = l.rsplit_once(',').unwrap();
        let g: f64 = 1.0 - f.trim().parse::<f64>().unwrap();
        two.push_str(&format!("{xyz},{g},{f}\n"));
    }
    let csv = dir.path().join("two.csv");
    std::fs::write(&csv, two).unwrap();
    let (picked, log) = small_render(&csv, &dir.path().join("f.png"), &["--value", "f"]);
    assert!(log.contains("value column \"f\""), "{log}");
    let (clean, _) = small_render(&data("torus.csv"), &dir.path().join("clean.png"), &[]);
    assert!(
        picked == clean,
        "--value f differs from the file with f alone"
    );
    let (default, log) = small_render(&csv, &dir.path().join("g.png"), &[]);
    assert!(log.contains("value column \"g\""), "{log}");
    assert!(default != clean);
    let err = run_fails(
        tetcloud().args([
            "render",
            s(&csv),
            "--value",
            "h",
            "-o",
            s(&dir.path().join("h.png")),
        ]),
        1,
    );
    assert!(err.contains("\"h\""), "{err}");
    assert!(!dir.path().join("h.png").exists());
}

/// One worker thread and two give the same EXR, byte for byte; `--threads 0` is refused.
#[test]
fn threads_do_not_change_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let scene = root("tests/small.toml");
    let run = |threads: &str| {
        let exr = dir.path().join(format!("t{threads}.exr"));
        run_ok(tetcloud().args([
            "render",
            s(&data("torus.csv")),
            "--scene",
            s(&scene),
            "--threads",
            threads,
            "--exr",
            s(&exr),
        ]));
        std::fs::read(exr).unwrap()
    };
    assert!(run("1") == run("2"), "1 and 2 threads differ");
    let png = dir.path().join("zero.png");
    let err = run_fails(
        tetcloud().args([
            "render",
            s(&data("torus.csv")),
            "--threads",
            "0",
            "-o",
            s(&png),
        ]),
        2,
    );
    assert!(err.contains("at least 1"), "{err}");
    assert!(!png.exists());
}

/// Outputs are checked before the work and written all or none.
#[test]
fn outputs_are_all_or_none() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("out.png");
    let input = data("torus.csv");
    for (exr, why) in [
        (dir.path().join("missing/out.exr"), "does not exist"),
        (dir.path().to_path_buf().join("sub.exr"), "is a directory"),
        (dir.path().join("file.txt/out.exr"), "is not a directory"),
    ] {
        std::fs::create_dir_all(dir.path().join("sub.exr")).unwrap();
        std::fs::write(dir.path().join("file.txt"), "x").unwrap();
        let err = run_fails(
            tetcloud().args(["render", s(&input), "-o", s(&png), "--exr", s(&exr)]),
            1,
        );
        assert!(err.contains(why) && err.contains("cannot write"), "{err}");
        // Refused before loading anything.
        assert!(!err.contains("loaded"), "{err}");
        assert!(!png.exists());
    }
    // Unknown extension, no output at all: refused before any work.
    let err = run_fails(tetcloud().args(["render", s(&input), "-o", "x.jpg"]), 1);
    assert!(err.contains(".png"), "{err}");
    let err = run_fails(tetcloud().args(["render", s(&input)]), 1);
    assert!(err.contains("nothing to write"), "{err}");
    assert_eq!(files_in(dir.path()), ["file.txt", "sub.exr"]);
}

/// Scene mistakes stop the run before any work, naming the key; things the renderer does
/// not draw yet get one warning.
#[test]
fn scene_errors_and_warnings_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    let png = dir.path().join("out.png");
    let input = data("torus.csv");
    for (text, want) in [
        ("[camera]\neye = [0, -4, 2]\nfov = 30\n", "unknown field `fov`"),
        (
            "[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nopacity = 1.5\n",
            "contour[0].opacity: expected a number in [0, 1], found 1.5",
        ),
        (
            "[cloud]\nmode = \"constant\"\n[[cloud.band]]\nrange = [0.2, 0.6]\ncolor = [1, 1, 1]\ncolor_hi = [1, 0, 0]\ndensity = [0, 1]\n",
            "cloud.band[0].color_hi",
        ),
        (
            "[[cloud.band]]\nrange = [0.2, 0.6]\ncolor = [1, -1, 1]\ndensity = [0, 1]\n",
            "cloud.band[0].color: expected three finite non-negative numbers, found [1.0, -1.0, 1.0]",
        ),
        ("[[light]]\ndirection = [0, 0, 0]\n", "light[0].direction"),
        ("[camera]\nsamples = 20\n", "camera.samples"),
    ] {
        std::fs::write(&scene, text).unwrap();
        let err = run_fails(
            tetcloud().args(["render", s(&input), "--scene", s(&scene), "-o", s(&png)]),
            1,
        );
        assert!(err.contains(want) && err.contains("scene.toml"), "{text}\n{err}");
        assert!(!err.contains("loaded"), "checked before loading: {err}");
        assert!(!png.exists());
    }
    std::fs::write(
        &scene,
        "[camera]\nwidth = 64\nsamples = 2\n[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\n[[contour]]\nvalue = 7.0\ncolor = [1, 1, 1]\n[[light]]\ndirection = [0, 0, -1]\n[[clip]]\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\n",
    )
    .unwrap();
    let out = run_ok(tetcloud().args(["render", s(&input), "--scene", s(&scene), "-o", s(&png)]));
    let err = stderr(&out);
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("contour[1].value = 7.0 is outside"),
        "{err}"
    );
    // The surfaces, the clip plane and the samples are rendered and reported.
    assert!(
        err.contains("with surface layers")
            && err.contains("clipped away")
            && err.contains("with 2x2 samples"),
        "{err}"
    );
    assert!(png.exists());
    // --samples overrides the scene.
    let out = run_ok(tetcloud().args([
        "render",
        s(&input),
        "--scene",
        s(&scene),
        "--samples",
        "1",
        "-o",
        s(&png),
    ]));
    assert!(!stderr(&out).contains("2x2 samples"), "{}", stderr(&out));
    let err = run_fails(
        tetcloud().args(["render", s(&input), "--samples", "0", "-o", s(&png)]),
        2,
    );
    assert!(err.contains("from 1 to 16"), "{err}");
}

/// An image too big for the machine is refused with a sentence, not an allocation abort.
#[test]
fn huge_image_is_refused_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("huge.toml");
    std::fs::write(&scene, "[camera]\nwidth = 40000\nheight = 40000\n").unwrap();
    let png = dir.path().join("huge.png");
    let out = tetcloud()
        .args([
            "render",
            s(&data("torus.csv")),
            "--scene",
            s(&scene),
            "-o",
            s(&png),
        ])
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    // 40000² pixels at 48 + 9 bytes: about 85 GiB, more than any machine this runs on.
    assert!(
        err.contains("a 40000x40000 image needs about 84.9 GiB") && err.contains("make it smaller"),
        "{err}"
    );
    assert!(!err.contains("loaded") && !png.exists(), "{err}");
}

#[test]
fn help_says_what_the_command_reads() {
    let out = run_ok(tetcloud().args(["render", "--help"]));
    let help = String::from_utf8_lossy(&out.stdout);
    for format in ["CSV", "NRRD", "legacy VTK", ".vtu", "--delaunay"] {
        assert!(help.contains(format), "{format} not in {help}");
    }
    assert!(
        help.contains("--samples") && help.contains("at least 1"),
        "{help}"
    );
}

/// `--check` proves what the picture rests on and says so: for scattered points the
/// Delaunay validators and the face-by-face order check, for a lattice the order check of its
/// boxes; the picture is the one without `--check`.
#[test]
fn check_proves_the_mesh_and_the_order() {
    let dir = tempfile::tempdir().unwrap();
    let scene = root("tests/small.toml");
    for (input, cells) in [("torus.csv", "tetrahedron"), ("torus_lattice.csv", "box")] {
        let (checked, plain) = (dir.path().join("c.exr"), dir.path().join("p.exr"));
        let out = run_ok(tetcloud().args([
            "render",
            s(&data(input)),
            "--scene",
            s(&scene),
            "--check",
            "--exr",
            s(&checked),
        ]));
        let err = stderr(&out);
        let delaunay = err.contains("check: Delaunay tetrahedralization valid");
        assert_eq!(delaunay, cells == "tetrahedron", "{input}: {err}");
        assert!(
            err.contains(&format!(
                "check: visibility order exact for this view (every {cells} once"
            )),
            "{input}: {err}"
        );
        run_ok(tetcloud().args([
            "render",
            s(&data(input)),
            "--scene",
            s(&scene),
            "--exr",
            s(&plain),
        ]));
        assert_eq!(
            std::fs::read(&checked).unwrap(),
            std::fs::read(&plain).unwrap()
        );
    }
}

/// `--max-memory`: a point set whose estimate exceeds it is refused before the
/// triangulation, with the estimate and the limit, and nothing is written; a bad size is
/// refused by name.
#[test]
fn max_memory_refuses_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    let err = run_fails(
        tetcloud().args([
            "render",
            s(&data("torus.csv")),
            "--max-memory",
            "15M",
            "-o",
            s(&png),
        ]),
        1,
    );
    assert!(err.contains("3000 points need about"), "{err}");
    assert!(
        err.contains("more than the 15 MiB of --max-memory"),
        "{err}"
    );
    assert!(!png.exists());
    let err = run_fails(
        tetcloud().args([
            "render",
            s(&data("torus.csv")),
            "--max-memory",
            "lots",
            "-o",
            s(&png),
        ]),
        2,
    );
    assert!(err.contains("expected a memory size"), "{err}");
    run_ok(tetcloud().args([
        "render",
        s(&data("torus.csv")),
        "--max-memory",
        "1G",
        "-o",
        s(&png),
    ]));
    assert!(png.exists());
}
