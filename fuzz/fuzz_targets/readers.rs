//! Fuzz target `readers`: [`tetcloud_hostile::readers::check`] on the fuzzer's bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| tetcloud_hostile::readers::check(data));
