//! Real data with the defaults (issue 9): each shipped real data set, and a synthetic
//! heavy-tailed particle set made here, renders with default options plus at most the column
//! names (and `--geo` for degrees) into a picture with structure and no warning; forcing the
//! old failure (true proportions of degrees against decibars, a linear mapping of a heavy tail)
//! makes the warning fire. The PNG's legend and axes are read back by OCR.
//!
//! **Structure** is measured on the EXR (no annotations): at least [`MIN_COVERED`] (3%) of
//! the pixels reach alpha 0.02 (a visible veil, five times the PNG's first step) — six times
//! the warning's share of 0.5% at its lower alpha, about 90 × 90 pixels of a 512² frame; the
//! default view gives the data's box roughly a third of the frame and the default transfer
//! function shows the upper half of the values, so a thin warm layer (the CTD casts' upper
//! ocean) covers 5%, a filled hull 10–30% — and those pixels are not one flat blob: the
//! spread between their 10th and 90th percentiles of luminance is at least [`MIN_SPREAD`] of
//! the brightest.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

mod common;
use common::{data, read_exr, run_ok, stderr, tetcloud};

#[path = "../crates/annotate/tests/annotate/ocr_support.rs"]
#[allow(dead_code)]
mod ocr_support;

const MIN_COVERED: f64 = 0.03;
const MIN_SPREAD: f64 = 0.2;

/// Renders `input` with `args` to an annotated PNG and an EXR; returns their paths and the
/// standard error.
fn render(dir: &Path, name: &str, input: &Path, args: &[&str]) -> (PathBuf, PathBuf, String) {
    let (png, exr) = (
        dir.join(format!("{name}.png")),
        dir.join(format!("{name}.exr")),
    );
    let out = run_ok(
        tetcloud()
            .arg("render")
            .arg(input)
            .args(args)
            .arg("-o")
            .arg(&png)
            .arg("--exr")
            .arg(&exr),
    );
    (png, exr, stderr(&out))
}

/// `(covered share, luminance spread)` of an EXR (module doc).
fn structure(exr: &Path) -> (f64, f64) {
    let img = read_exr(exr);
    let mut lum: Vec<f32> = img
        .pixels
        .iter()
        .filter(|p| p[3] >= 0.02)
        .map(|p| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])
        .collect();
    let share = lum.len() as f64 / img.pixels.len() as f64;
    if lum.is_empty() {
        return (0.0, 0.0);
    }
    lum.sort_by(f32::total_cmp);
    let q = |f: f64| f64::from(lum[((lum.len() - 1) as f64 * f) as usize]);
    let top = f64::from(lum[lum.len() - 1]).max(1e-12);
    (share, (q(0.9) - q(0.1)) / top)
}

fn assert_readable(what: &str, exr: &Path, err: &str) {
    let (share, spread) = structure(exr);
    eprintln!(
        "{what}: {:.1}% covered, spread {spread:.2}\n{err}",
        100.0 * share
    );
    assert!(!err.contains("warning:"), "{what}: {err}");
    assert!(share >= MIN_COVERED, "{what}: only {share:.3} covered");
    assert!(spread >= MIN_SPREAD, "{what}: flat, spread {spread:.3}");
}

fn ctd() -> PathBuf {
    data("ctd-gulf-of-mexico/ctd_casts_1dbar.csv")
}

const CTD_COLUMNS: [&str; 8] = [
    "--x",
    "lon_deg",
    "--y",
    "lat_deg",
    "--z",
    "pressure_dbar",
    "--value",
    "temperature_ITS90_C",
];

#[test]
fn ctd_casts_are_readable_by_default_and_thin_in_true_proportions() {
    let dir = tempfile::tempdir().unwrap();
    let (_, exr, err) = render(dir.path(), "ctd", &ctd(), &CTD_COLUMNS);
    assert!(err.contains("grows downwards"), "{err}");
    assert!(err.contains("the view rescales"), "{err}");
    assert_readable("CTD", &exr, &err);
    let mut geo = CTD_COLUMNS.to_vec();
    geo.push("--geo");
    let (_, exr, err) = render(dir.path(), "ctd_geo", &ctd(), &geo);
    assert!(err.contains("equirectangular at latitude 28.4"), "{err}");
    assert_readable("CTD --geo", &exr, &err);
    // The old picture: degrees against decibars in true proportions.
    let mut old = CTD_COLUMNS.to_vec();
    old.extend(["--scale", "1,1,1"]);
    let (_, _, err) = render(dir.path(), "ctd_old", &ctd(), &old);
    assert!(err.contains("warning: almost nothing was drawn"), "{err}");
    assert!(err.contains("thinner than a pixel"), "{err}");
    assert!(err.contains("--scale"), "{err}");
}

#[test]
fn earthquakes_and_probes_are_readable_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let quakes = data("usgs-earthquakes-week/earthquakes.csv");
    let cols = [
        "--x", "lon_deg", "--y", "lat_deg", "--z", "depth_km", "--geo",
    ];
    let mut mag = cols.to_vec();
    mag.extend(["--value", "mag"]);
    let (_, exr, err) = render(dir.path(), "quakes", &quakes, &mag);
    assert_readable("earthquakes, magnitude", &exr, &err);
    let mut dtfe = cols.to_vec();
    dtfe.extend(["--value", "dtfe"]);
    let (_, exr, err) = render(dir.path(), "quakes_dtfe", &quakes, &dtfe);
    assert!(err.contains("value mapping: log"), "{err}");
    assert_readable("earthquakes, DTFE", &exr, &err);
    let (_, exr, err) = render(
        dir.path(),
        "probes",
        &data("thermal-probes/probes.csv"),
        &[],
    );
    assert_readable("thermal probes", &exr, &err);
}

/// The synthetic heavy-tailed set: clustered points whose DTFE density spans 8+ decades.
#[test]
fn clustered_particles_need_the_log_mapping() {
    let dir = tempfile::tempdir().unwrap();
    let points = tetcloud_testkit::clustered_particles(11, 6000);
    let mut text = String::from("x,y,z\n");
    for p in &points {
        text.push_str(&format!("{},{},{}\n", p.x, p.y, p.z));
    }
    let csv = dir.path().join("particles.csv");
    std::fs::write(&csv, text).unwrap();
    let (_, exr, err) = render(dir.path(), "particles", &csv, &[]);
    assert!(err.contains("DTFE density"), "{err}");
    // The density's spread, as the mapping line reports it (q05 to max), is 8+ decades.
    let decades: f64 = err
        .split("span ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!(decades >= 8.0, "{err}");
    assert!(err.contains("value mapping: log"), "{err}");
    assert_readable("particles", &exr, &err);
    let (_, _, err) = render(
        dir.path(),
        "particles_linear",
        &csv,
        &["--scale-values", "linear"],
    );
    assert!(err.contains("warning: almost nothing was drawn"), "{err}");
    assert!(err.contains("--scale-values log"), "{err}");
}

/// OCR of the annotated CTD picture: the legend's title, its ticks (the nice values of the
/// data's temperature range, which the legend was built from) and the pressure ticks.
#[test]
fn legend_and_axes_read_back() {
    if !ocr_support::available("legend_and_axes_read_back") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut geo = CTD_COLUMNS.to_vec();
    geo.push("--geo");
    let (png, exr, _) = render(dir.path(), "ctd_geo", &ctd(), &geo);
    let img = image::open(&png).unwrap().to_rgba8();
    ocr_support::keep(&img, "cli_ctd_geo");
    // The temperature range of the file.
    let text = std::fs::read_to_string(ctd()).unwrap();
    let temps: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap().parse().unwrap())
        .collect();
    let (lo, hi) = temps
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &t| (a.min(t), b.max(t)));
    let ticks = tetcloud_annotate::linear_ticks(lo, hi, 4);
    assert!(!ticks.labels.is_empty());
    // The legend's strip, read on its own (sparse text).
    let (w, h) = img.dimensions();
    let strip = image::imageops::crop_imm(&img, w * 3 / 5, 0, w - w * 3 / 5, h).to_image();
    let any = ocr_support::read(&strip, 4, 11, ocr_support::Alphabet::Any);
    let nums = ocr_support::read(&strip, 4, 11, ocr_support::Alphabet::Numbers);
    let words = ocr_support::words(&format!("{any}\n{nums}"));
    for t in &ticks.labels {
        assert!(words.contains(t), "legend tick {t} not read: {words:?}");
    }
    assert!(
        words.iter().any(|w| w.starts_with("temperature")),
        "{words:?}"
    );
    // Pressure ticks along the box: multiples of 500 dbar.
    let left = image::imageops::crop_imm(&img, 0, 0, w * 3 / 5, h).to_image();
    let nums = ocr_support::read(&left, 4, 12, ocr_support::Alphabet::Numbers);
    let any = ocr_support::read(&left, 4, 12, ocr_support::Alphabet::Any);
    let words = ocr_support::words(&format!("{nums}\n{any}"));
    assert!(
        ["500", "1000", "1500"]
            .iter()
            .any(|t| words.iter().any(|w| w == t)),
        "no pressure tick read: {words:?}"
    );
    // The EXR has no annotations: its alpha is 0 in the legend's corner.
    let e = read_exr(&exr);
    let corner = e.pixels[(e.height / 2) * e.width + e.width - 20];
    assert_eq!(corner[3], 0.0);
}

/// `[cloud] label` titles the legend instead of the value column's name, and reads back as
/// written; a blank one is refused with the key's name before anything is drawn.
#[test]
fn scene_label_titles_the_legend() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("label.toml");
    std::fs::write(&scene, "[cloud]\nlabel = \"Potential energy\"\n").unwrap();
    let scene_arg = scene.to_str().unwrap();
    let (png, _, _) = render(
        dir.path(),
        "label",
        &data("torus.csv"),
        &["--scene", scene_arg],
    );
    if ocr_support::available("scene_label_titles_the_legend") {
        let img = image::open(&png).unwrap().to_rgba8();
        ocr_support::keep(&img, "cli_scene_label");
        let (w, h) = img.dimensions();
        let strip = image::imageops::crop_imm(&img, w * 3 / 5, 0, w - w * 3 / 5, h).to_image();
        let any = ocr_support::read(&strip, 4, 11, ocr_support::Alphabet::Any);
        let words = ocr_support::words(&any);
        for want in ["potential", "energy"] {
            assert!(
                words.iter().any(|w| w.to_lowercase() == want),
                "{want} not read: {words:?}"
            );
        }
    }
    std::fs::write(&scene, "[cloud]\nlabel = \" \"\n").unwrap();
    let out = dir.path().join("blank.png");
    let err = common::run_fails(
        tetcloud()
            .arg("render")
            .arg(data("torus.csv"))
            .args(["--scene", scene_arg, "-o"])
            .arg(&out),
        1,
    );
    assert!(err.contains("cloud.label must not be blank"), "{err}");
    assert!(!out.exists());
}

/// `--orbit N`: N numbered PNGs beside `-o` and a looping GIF of N frames; the first frame
/// is the single render's picture.
#[test]
fn orbit_writes_numbered_frames_and_a_gif() {
    let dir = tempfile::tempdir().unwrap();
    let input = data("torus.csv");
    let out = dir.path().join("spin.png");
    let o = run_ok(
        tetcloud()
            .arg("render")
            .arg(&input)
            .args(["--orbit", "3", "--timings", "-o"])
            .arg(&out),
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("orbit frame render: mean "), "{stdout}");
    for k in 0..3 {
        assert!(dir.path().join(format!("spin_00{k}.png")).is_file());
    }
    assert!(
        !out.exists(),
        "the frames are numbered; -o itself is not written"
    );
    let gif = std::fs::File::open(dir.path().join("spin.gif")).unwrap();
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(gif)).unwrap();
    use image::AnimationDecoder;
    let frames = decoder.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 3);
    // Frame 0 is the single render of the same view.
    let single = dir.path().join("single.png");
    run_ok(tetcloud().arg("render").arg(&input).arg("-o").arg(&single));
    let a = image::open(&single).unwrap().to_rgb8();
    let b = image::open(dir.path().join("spin_000.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(a, b);
    // Frames 1 and 2 look from elsewhere.
    let c = image::open(dir.path().join("spin_001.png"))
        .unwrap()
        .to_rgb8();
    assert_ne!(a, c);
    // --orbit wants -o and no EXR.
    let e = common::run_fails(
        tetcloud()
            .arg("render")
            .arg(&input)
            .args(["--orbit", "3", "--exr"])
            .arg(dir.path().join("x.exr")),
        1,
    );
    assert!(e.contains("--orbit"), "{e}");
}

/// `tetcloud info` on the probes: counts, bounds, values, quality and a suggestion that
/// renders.
#[test]
fn info_describes_the_probes() {
    let o = run_ok(
        tetcloud()
            .arg("info")
            .arg(data("thermal-probes/probes.csv")),
    );
    let text = String::from_utf8_lossy(&o.stdout);
    for want in [
        "points: 245",
        "x_m: ",
        "aspect: ",
        "value temperature_C: ",
        "quantiles: 1%: ",
        "histogram (12 bins):",
        "hull volume: ",
        "smallest dihedral angle ",
        "radius ratio",
        "suggested: tetcloud render ",
    ] {
        assert!(text.contains(want), "{want:?} missing:\n{text}");
    }
    // The CTD casts in degrees: the suggestion pins the rescaled, flipped z.
    let o = run_ok(
        tetcloud()
            .arg("info")
            .arg(data("ctd-gulf-of-mexico/ctd_casts_1dbar.csv"))
            .args(CTD_COLUMNS),
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("points: 7419"), "{text}");
    let line = text.lines().find(|l| l.starts_with("suggested: ")).unwrap();
    assert!(line.contains("--scale 1,1,-0.001"), "{line}");
}
