//! Loading a 1M-row `x,y,z,value` CSV file (17 significant digits per number), the speed
//! target of issue 2 ("well under a second in release mode").
//!
//! The file is generated from a seeded RNG into a temporary directory once per run. Run with
//! `cargo bench -p tetcloud-io --bench load_csv`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_io::{load_csv, CsvOptions};

const ROWS: usize = 1_000_000;

/// `v` with 17 significant digits in positional notation, as `%.17g` prints most values.
fn push_17(out: &mut String, v: f64) {
    let magnitude = if v == 0.0 {
        0
    } else {
        v.abs().log10().floor() as i32
    };
    let decimals = usize::try_from(16 - magnitude).unwrap_or(0);
    let _ = write!(out, "{v:.decimals$}");
}

/// Writes `rows` rows of four numbers separated by `delimiter`, each number enclosed in double
/// quotes when `quoted` (which sends the file through the `csv` crate instead of the fast path).
fn write_file(path: &Path, rows: usize, delimiter: char, quoted: bool) {
    let mut rng = ChaCha8Rng::seed_from_u64(20_240_601);
    let mut text = String::with_capacity(rows * 90);
    let _ = writeln!(text, "x{delimiter}y{delimiter}z{delimiter}value");
    for _ in 0..rows {
        for k in 0..4 {
            if k > 0 {
                text.push(delimiter);
            }
            if quoted {
                text.push('"');
            }
            push_17(&mut text, rng.gen_range(-1.6..1.6));
            if quoted {
                text.push('"');
            }
        }
        text.push('\n');
    }
    std::fs::write(path, text).expect("write the benchmark input");
}

fn bench_load(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let mut group = c.benchmark_group("load_csv");
    group.sample_size(10);
    group.throughput(Throughput::Elements(ROWS as u64));
    for (name, delimiter, quoted) in [
        ("comma_1M", ',', false),
        ("whitespace_1M", ' ', false),
        ("quoted_comma_1M", ',', true),
    ] {
        let path = dir.path().join(format!("{name}.csv"));
        write_file(&path, ROWS, delimiter, quoted);
        group.bench_function(name, |b| {
            b.iter(|| {
                let cloud = load_csv(black_box(&path), &CsvOptions::default()).expect("load");
                assert_eq!(cloud.len(), ROWS);
                cloud
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
