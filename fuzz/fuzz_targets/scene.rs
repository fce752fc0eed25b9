//! Fuzz target `scene`: [`tetcloud_hostile::scene::check`] on the fuzzer's bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| tetcloud_hostile::scene::check(data));
