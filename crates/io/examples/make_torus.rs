//! Generates the torus test data sets of `data/` (see `data/README.md`):
//!
//! * `torus.csv`: 3000 seeded uniform random points in the box
//!   `[-1.6, 1.6] × [-1.6, 1.6] × [-0.8, 0.8]`, coordinates rounded to 6 decimals;
//! * `torus_lattice.csv`: the 17 × 17 × 17 lattice over the same box (16³ = 4096 cubes, the
//!   size of Max, Hanrahan & Crawfis's test grid).
//!
//! The value is the paper's torus test field, a decreasing function of the distance `d` from
//! the unit circle in the `z = 0` plane: `f = exp(-(d / 0.35)²)`, evaluated at the stored
//! (rounded) coordinates and written with 17 significant digits.
//!
//! Run: `cargo run -p tetcloud-io --example make_torus -- data` (the argument is the output
//! directory, default `data`). The output is deterministic (a fixed seed and a portable RNG);
//! only `exp` comes from the platform's maths library and may differ in the last bit on
//! another platform than the one the committed files were made on (x86-64 Linux).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Radius of the circle the field is centred on.
const RADIUS: f64 = 1.0;
/// Width of the field's Gaussian falloff.
const WIDTH: f64 = 0.35;
/// Half extents of the sampling box.
const HALF: [f64; 3] = [1.6, 1.6, 0.8];
/// Number of scattered points.
const SCATTERED: usize = 3000;
/// Lattice vertices per axis.
const LATTICE: usize = 17;
/// Seed of the scattered sample.
const SEED: u64 = 1990;

/// The torus field at `(x, y, z)`.
fn torus_field(x: f64, y: f64, z: f64) -> f64 {
    let rho = x.hypot(y) - RADIUS;
    let d = rho.hypot(z);
    (-(d / WIDTH).powi(2)).exp()
}

fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

fn push_row(text: &mut String, [x, y, z]: [f64; 3]) {
    // `{:?}` is the shortest text that reads back as the same f64.
    let _ = writeln!(text, "{x:?},{y:?},{z:?},{:?}", torus_field(x, y, z));
}

fn header(what: &str) -> String {
    format!(
        "# {what}\n# f = exp(-(d/{WIDTH})^2), d = distance from the circle of radius {RADIUS} in \
         the z = 0 plane\n# made by crates/io/examples/make_torus.rs; see data/README.md\nx,y,z,f\n"
    )
}

fn scattered() -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let mut text = header(&format!(
        "{SCATTERED} seeded uniform random points in [-1.6,1.6]x[-1.6,1.6]x[-0.8,0.8]"
    ));
    for _ in 0..SCATTERED {
        let p = HALF.map(|h| round6(rng.gen_range(-h..=h)));
        push_row(&mut text, p);
    }
    text
}

fn lattice() -> String {
    let mut text = header(&format!(
        "{LATTICE}x{LATTICE}x{LATTICE} lattice over [-1.6,1.6]x[-1.6,1.6]x[-0.8,0.8]"
    ));
    // Vertex n of an axis is at (n - 8) / divisor: -1.6, -1.4, …, 1.6 in x and y, -0.8, -0.7,
    // …, 0.8 in z. An integer over 5 or 10 is the correctly rounded decimal.
    let divisor = [5.0, 5.0, 10.0];
    let centre = (LATTICE / 2) as f64;
    for k in 0..LATTICE {
        for j in 0..LATTICE {
            for i in 0..LATTICE {
                let n = [i, j, k].map(|n| n as f64 - centre);
                push_row(
                    &mut text,
                    [n[0] / divisor[0], n[1] / divisor[1], n[2] / divisor[2]],
                );
            }
        }
    }
    text
}

fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    let path = dir.join(name);
    tetcloud_io::atomic_write(&path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| format!("could not write {}: {e}", path.display()))?;
    println!("wrote {} ({} bytes)", path.display(), text.len());
    Ok(())
}

fn main() -> ExitCode {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "data".into()));
    let result = write(&dir, "torus.csv", &scattered())
        .and_then(|()| write(&dir, "torus_lattice.csv", &lattice()));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
