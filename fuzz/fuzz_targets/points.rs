//! Fuzz target `points`: [`tetcloud_hostile::points::check`] on the fuzzer's bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| tetcloud_hostile::points::check(data));
