//! Running Debian's `tesseract` on rendered images, as a person reading the picture would.

use std::io::Write;
use std::process::Command;

use image::{imageops, RgbaImage};

/// The install line CI needs for the OCR tests.
pub const INSTALL: &str = "apt-get update && apt-get install -y tesseract-ocr";

/// Whether `tesseract` runs; prints why the calling test is skipped when it does not. With
/// `TETCLOUD_REQUIRE_OCR` set (CI, after installing it) a missing binary fails the test
/// instead, so the OCR checks cannot silently stop running.
pub fn available(test: &str) -> bool {
    match Command::new("tesseract").arg("--version").output() {
        Ok(out) if out.status.success() => true,
        _ => {
            let why = format!("the `tesseract` binary is not installed ({INSTALL})");
            assert!(
                std::env::var_os("TETCLOUD_REQUIRE_OCR").is_none(),
                "{test}: TETCLOUD_REQUIRE_OCR is set but {why}"
            );
            // Straight to the standard error stream: the test harness captures `eprintln!`
            // of passing tests, and a skip must be seen.
            let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {why}");
            false
        }
    }
}

/// What tesseract may read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Alphabet {
    /// Anything (words: titles, axis names).
    Any,
    /// The characters of numbers as labels print them: `0-9 . - e`. Without it tesseract's
    /// English model reads the `1` of `1e3` as the letter `l` ("le3"), as no person would.
    Numbers,
}

/// The text tesseract reads in `img` scaled up `scale` times (Catmull–Rom), with page
/// segmentation mode `psm` (12: sparse text anywhere; 7: one line; 6: a block).
///
/// Upscaling adds no detail; it brings the digits' height (about 10 px at 512²) to the 30–40 px
/// that tesseract reads best.
pub fn read(img: &RgbaImage, scale: u32, psm: u32, alphabet: Alphabet) -> String {
    let big = imageops::resize(
        img,
        img.width() * scale,
        img.height() * scale,
        imageops::FilterType::CatmullRom,
    );
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("ocr.png");
    big.save(&path).expect("write PNG");
    let out = Command::new("tesseract")
        .arg(&path)
        .arg("stdout")
        .args(["--psm", &psm.to_string()])
        .args(match alphabet {
            Alphabet::Any => vec![],
            Alphabet::Numbers => vec!["-c", "tessedit_char_whitelist=0123456789.-e"],
        })
        .output()
        .expect("tesseract runs");
    assert!(
        out.status.success(),
        "tesseract failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Saves `img` as `NAME.png` in `$TETCLOUD_ANNOTATE_OUT`, when that is set (to look at what
/// the tests read).
pub fn keep(img: &RgbaImage, name: &str) {
    if let Some(dir) = std::env::var_os("TETCLOUD_ANNOTATE_OUT") {
        let path = std::path::Path::new(&dir).join(format!("{name}.png"));
        img.save(&path).expect("save test image");
    }
}

/// The words of OCR output, with stray punctuation at their ends removed (a tick mark read as
/// `:` or `|`); `-` and `.` are kept, so `-0.5` and `0.5` stay different words.
pub fn words(text: &str) -> Vec<String> {
    text.split_whitespace()
        .map(|w| {
            w.trim_matches(|c: char| {
                !(c.is_ascii_alphanumeric() || c == '-' || c == '.' || c == '_')
            })
            .trim_end_matches('.')
            .to_string()
        })
        .filter(|w| !w.is_empty())
        .collect()
}
