//! Arbitrary bytes as a scenario file: the parser must never panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| gvcover_fuzz::scenario_parser(data));
