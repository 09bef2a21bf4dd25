#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| swingtwist::fuzzing::joint_file(data));
