#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| swingtwist::fuzzing::devices(data));
