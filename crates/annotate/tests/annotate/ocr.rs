//! OCR: tesseract must find, in the annotated PNG, the tick values the legend and axes were
//! built from, and the legend's title.

use image::{Rgba, RgbaImage};
use tetcloud_annotate::{annotate, Annotations, Axes, Drawn, LabelKind, Legend, LegendBand, Scale};
use tetcloud_geom::DVec3;
use tetcloud_render::{Camera, Projection};

use crate::ocr_support::{available, keep, read, words, Alphabet};
use crate::scenes;

/// Lone characters (`0`, `x`) are left to [`assert_each_label_reads`]: tesseract's page
/// layout analysis drops them from a whole picture however clear they are.
///
/// The whole picture read twice (×4, sparse text with orientation detection, `--psm 12`): with any letters, and with the characters
/// of numbers only. Words are looked for in the first reading, numbers in either.
fn read_picture(img: &RgbaImage) -> (String, String) {
    let any = read(img, 4, 12, Alphabet::Any);
    let numbers = read(img, 4, 12, Alphabet::Numbers);
    (any.clone(), format!("{numbers}\n{any}"))
}

/// Every expected string must be a word of the OCR text.
fn assert_found(what: &str, ocr_text: &str, expected: &[&str]) {
    let ws = words(ocr_text);
    let missing: Vec<&&str> = expected
        .iter()
        .filter(|e| !ws.iter().any(|w| w == *e))
        .collect();
    assert!(
        missing.is_empty(),
        "{what}: OCR did not find {missing:?}\nOCR words: {ws:?}"
    );
    println!("{what}: found all of {expected:?} in {ws:?}");
}

/// The distinct texts drawn with the given kinds.
fn distinct(drawn: &Drawn, kinds: &[LabelKind]) -> Vec<String> {
    let mut v: Vec<String> = drawn
        .labels
        .iter()
        .filter(|l| kinds.contains(&l.kind))
        .map(|l| l.text.clone())
        .collect();
    v.sort();
    v.dedup();
    v
}

fn axis_tick_kinds() -> Vec<LabelKind> {
    tetcloud_annotate::Axis::ALL
        .iter()
        .map(|&a| LabelKind::AxisTick(a))
        .collect()
}

/// `img` in the middle of a 10-pixel border of its own mean edge colour: tesseract wants some
/// empty space around a line of text.
fn padded(img: &RgbaImage) -> RgbaImage {
    let (w, h) = img.dimensions();
    let mut sum = [0u64; 3];
    let mut n = 0u64;
    for (x, y, p) in img.enumerate_pixels() {
        if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
            for k in 0..3 {
                sum[k] += u64::from(p[k]);
            }
            n += 1;
        }
    }
    let mean = sum.map(|s| (s / n.max(1)) as u8);
    let mut out = RgbaImage::from_pixel(w + 20, h + 20, Rgba([mean[0], mean[1], mean[2], 255]));
    image::imageops::overlay(&mut out, img, 10, 10);
    out
}

/// Each drawn label, cut out of the picture with a 3-pixel margin, reads as its text.
fn assert_each_label_reads(what: &str, img: &RgbaImage, drawn: &Drawn, kinds: &[LabelKind]) {
    let mut wrong = Vec::new();
    let mut n = 0;
    for l in drawn.labels.iter().filter(|l| kinds.contains(&l.kind)) {
        let r = l.rect.grown(3.0);
        let (x0, y0) = (r.x0.max(0.0) as u32, r.y0.max(0.0) as u32);
        let x1 = (r.x1.ceil() as u32).min(img.width());
        let y1 = (r.y1.ceil() as u32).min(img.height());
        let crop = padded(&image::imageops::crop_imm(img, x0, y0, x1 - x0, y1 - y0).to_image());
        let numeric = matches!(
            l.kind,
            LabelKind::LegendTick | LabelKind::ContourValue | LabelKind::AxisTick(_)
        );
        let alphabet = if numeric {
            Alphabet::Numbers
        } else {
            Alphabet::Any
        };
        // One line; a lone character as a block (as a "line" or "character" tesseract
        // often returns nothing for it).
        let psm = if l.text.chars().count() == 1 { 6 } else { 7 };
        let got = read(&crop, 4, psm, alphabet);
        let got = words(&got).join(" ");
        n += 1;
        if got != l.text {
            keep(
                &crop,
                &format!("misread-{}-{n}", what.replace([' ', ','], "_")),
            );
            wrong.push((l.text.clone(), got));
        }
    }
    assert!(
        wrong.is_empty(),
        "{what}: labels read wrongly (drawn, read): {wrong:?}"
    );
    println!("{what}: all {n} labels read back exactly");
}

#[test]
fn gradient_scene_legend_and_axes_read_back() {
    if !available("gradient_scene_legend_and_axes_read_back") {
        return;
    }
    let mut img = scenes::gradient(512);
    let drawn = annotate(
        &mut img,
        &scenes::camera(512),
        &scenes::gradient_annotations(),
    );
    keep(&img, "gradient");
    // The values the legend was built from: the bar spans [0, 1].
    let legend = drawn.texts(LabelKind::LegendTick);
    assert_eq!(legend, ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    let axes = distinct(&drawn, &axis_tick_kinds());
    assert!(axes.len() >= 4, "{axes:?}");
    for t in &axes {
        assert!(
            ["-1.0", "-0.5", "0", "0.5", "1.0"].contains(&t.as_str()),
            "{t}"
        );
    }
    let (text, numbers) = read_picture(&img);
    let mut expected: Vec<&str> = legend.iter().copied().filter(|t| t.len() > 1).collect();
    expected.extend(axes.iter().map(String::as_str).filter(|t| t.len() > 1));
    assert_found(
        "gradient scene, whole picture, numbers",
        &numbers,
        &expected,
    );
    assert_found(
        "gradient scene, whole picture, words",
        &text,
        &["temperature"],
    );
    let mut kinds = axis_tick_kinds();
    kinds.extend([
        LabelKind::LegendTick,
        LabelKind::LegendTitle,
        LabelKind::ContourValue,
    ]);
    assert_each_label_reads("gradient scene", &img, &drawn, &kinds);
}

#[test]
fn rendered_torus_legend_and_axes_read_back() {
    if !available("rendered_torus_legend_and_axes_read_back") {
        return;
    }
    let mut img = scenes::torus_frame(512);
    let drawn = annotate(&mut img, &scenes::camera(512), &scenes::torus_annotations());
    keep(&img, "torus");
    let legend = drawn.texts(LabelKind::LegendTick);
    assert_eq!(legend, ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    let (text, numbers) = read_picture(&img);
    let mut expected: Vec<&str> = legend.iter().copied().filter(|t| t.len() > 1).collect();
    let axes = distinct(&drawn, &axis_tick_kinds());
    expected.extend(axes.iter().map(String::as_str).filter(|t| t.len() > 1));
    assert_found(
        "rendered torus, whole picture, numbers",
        &numbers,
        &expected,
    );
    assert_found(
        "rendered torus, whole picture, words",
        &text,
        &["torus", "field"],
    );
    let mut kinds = axis_tick_kinds();
    kinds.extend([LabelKind::LegendTick, LabelKind::ContourValue]);
    assert_each_label_reads("rendered torus", &img, &drawn, &kinds);
}

/// A log legend over nine decades and ocean-cast-like axes: long coordinates, a flipped,
/// shrunk pressure axis.
#[test]
fn log_legend_and_scaled_axes_read_back() {
    if !available("log_legend_and_scaled_axes_read_back") {
        return;
    }
    let legend = Legend::new("density", Scale::Log)
        .with_band(LegendBand::new(1e-3, 1e6, [0.1, 0.2, 0.9]).with_color_hi([1.0, 0.9, 0.3]));
    let (lo, hi) = (
        DVec3::new(-88.52, 27.31, 0.0),
        DVec3::new(-88.38, 27.43, 1000.0),
    );
    let scale = DVec3::new(10.0, 10.0, -0.0015);
    let axes = Axes::from_data(lo, hi, scale).with_names("lon_deg", "lat_deg", "pressure_dbar");
    let centre = (axes.world_min + axes.world_max) / 2.0;
    let cam = Camera::new(
        centre + DVec3::new(3.3, -4.6, 2.8),
        centre,
        DVec3::Z,
        Projection::Perspective {
            fov_y_degrees: 30.0,
        },
        512,
        512,
    )
    .unwrap();
    let mut img = RgbaImage::from_pixel(512, 512, Rgba([8, 10, 16, 255]));
    let drawn = annotate(
        &mut img,
        &cam,
        &Annotations::new().with_legend(legend).with_axes(axes),
    );
    keep(&img, "log_scaled");
    let legend = drawn.texts(LabelKind::LegendTick);
    assert_eq!(legend, ["0.01", "1", "100", "1e4", "1e6"]);
    let z = drawn.texts(LabelKind::AxisTick(tetcloud_annotate::Axis::Z));
    assert!(
        z.iter()
            .all(|t| ["0", "200", "400", "600", "800", "1000"].contains(t)),
        "{z:?}"
    );
    let (text, numbers) = read_picture(&img);
    let mut expected: Vec<String> = legend
        .iter()
        .filter(|t| t.len() > 1)
        .map(|s| s.to_string())
        .collect();
    expected.extend(
        distinct(&drawn, &axis_tick_kinds())
            .into_iter()
            .filter(|t| t.len() > 1),
    );
    let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
    assert_found("log legend, scaled axes, numbers", &numbers, &expected);
    assert_found("log legend, scaled axes, words", &text, &["density"]);
    let mut kinds = axis_tick_kinds();
    kinds.extend([LabelKind::LegendTick, LabelKind::LegendTitle]);
    assert_each_label_reads("log legend, scaled axes", &img, &drawn, &kinds);
}
