//! Hostile input for tetcloud: decoders that turn arbitrary bytes into files, options, scenes
//! and point sets, and checks that run them through the library and assert what must hold
//! (no panic, no hang, typed errors that say where, exact geometric guarantees, finite
//! images). The fuzz targets in `fuzz/` (cargo fuzz, libFuzzer) call these checks on the
//! fuzzer's bytes; `tests/properties.rs` calls the same checks on seeded proptest bytes and on
//! mutations of the committed corpora, so CI catches regressions without nightly.
//!
//! | target | check | what it covers |
//! |---|---|---|
//! | `csv` | [`csv::check`] | `parse_csv` with any options, `detect_lattice` |
//! | `readers` | [`readers::check`] | `parse_as` for each [`tetcloud_io::Format`], `parse_any` with detection |
//! | `scene` | [`scene::check`] | the scene file's `parse`, `check`, `resolve`, and a frame with the result |
//! | `points` | [`points::check`] | `triangulate`, the validators, `PowerSort` + `check_order`, `render_appearance`, `Isosurface::extract` |
//!
//! A check panics only on a bug; every corpus input that once made one panic is kept as a
//! named test in the crate that owns the code.

pub mod csv;
pub mod frame;
pub mod input;
pub mod points;
pub mod readers;
pub mod scene;

pub use input::Input;
