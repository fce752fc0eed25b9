//! The fuzz targets' checks on seeded proptest inputs, so CI catches regressions without
//! nightly or cargo fuzz: raw bytes, and mutations (byte changes, truncation, insertion,
//! repetition) of the committed seed corpora in `fuzz/corpus/<target>`. Every corpus file is
//! also replayed as it is. `TETCLOUD_SOAK_CASES` and `TETCLOUD_SOAK_SEED` run longer soaks.

use std::path::PathBuf;

use proptest::prelude::*;
use tetcloud_testkit::proptest_config;

/// The committed corpus of a fuzz target, sorted by name.
fn corpus(target: &str) -> Vec<Vec<u8>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a corpus entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} is empty", dir.display());
    files
        .iter()
        .map(|p| std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect()
}

/// One edit of a byte string, positions taken modulo its length.
#[derive(Clone, Debug)]
enum Edit {
    Set(usize, u8),
    Truncate(usize),
    Insert(usize, Vec<u8>),
    Repeat(usize, usize, u8),
    Remove(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i, b)),
        1 => any::<usize>().prop_map(Edit::Truncate),
        2 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..12))
            .prop_map(|(i, v)| Edit::Insert(i, v)),
        1 => (any::<usize>(), 1..64usize, 1..8u8).prop_map(|(i, n, k)| Edit::Repeat(i, n, k)),
        1 => (any::<usize>(), 1..64usize).prop_map(|(i, n)| Edit::Remove(i, n)),
    ]
}

fn apply(file: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut out = file.to_vec();
    for e in edits {
        let len = out.len().max(1);
        match e {
            Edit::Set(i, b) => {
                if !out.is_empty() {
                    let k = i % len;
                    out[k] = *b;
                }
            }
            Edit::Truncate(i) => out.truncate(i % len),
            Edit::Insert(i, v) => {
                let k = i % (out.len() + 1);
                out.splice(k..k, v.iter().copied());
            }
            Edit::Repeat(i, n, times) => {
                let k = i % len;
                let end = (k + n).min(out.len());
                let piece = out.get(k..end).unwrap_or(&[]).to_vec();
                for _ in 0..*times {
                    out.splice(end..end, piece.iter().copied());
                }
            }
            Edit::Remove(i, n) => {
                let k = i % len;
                let end = (k + n).min(out.len());
                if k < end {
                    out.drain(k..end);
                }
            }
        }
    }
    out
}

/// A corpus file of `target`, mutated.
fn mutated(target: &'static str) -> impl Strategy<Value = Vec<u8>> {
    let files = corpus(target);
    let n = files.len();
    (0..n, prop::collection::vec(edit(), 0..6)).prop_map(move |(k, edits)| apply(&files[k], &edits))
}

macro_rules! target_tests {
    ($target:ident, $replay:ident, $raw:ident, $mutated:ident, $cases:expr, $seed:expr) => {
        #[test]
        fn $replay() {
            for file in corpus(stringify!($target)) {
                tetcloud_hostile::$target::check(&file);
            }
        }

        proptest! {
            #![proptest_config(proptest_config($cases, $seed))]

            #[test]
            fn $raw(data in prop::collection::vec(any::<u8>(), 0..512)) {
                tetcloud_hostile::$target::check(&data);
            }

            #[test]
            fn $mutated(data in mutated(stringify!($target))) {
                tetcloud_hostile::$target::check(&data);
            }
        }
    };
}

target_tests!(
    csv,
    csv_corpus_replays,
    csv_on_raw_bytes,
    csv_on_mutated_corpus,
    300,
    0x6373_7631
);
target_tests!(
    readers,
    readers_corpus_replays,
    readers_on_raw_bytes,
    readers_on_mutated_corpus,
    300,
    0x7264_7231
);
target_tests!(
    scene,
    scene_corpus_replays,
    scene_on_raw_bytes,
    scene_on_mutated_corpus,
    300,
    0x7363_6e31
);
target_tests!(
    points,
    points_corpus_replays,
    points_on_raw_bytes,
    points_on_mutated_corpus,
    300,
    0x7074_7331
);
