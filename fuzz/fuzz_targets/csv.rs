//! Fuzz target `csv`: [`tetcloud_hostile::csv::check`] on the fuzzer's bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| tetcloud_hostile::csv::check(data));
