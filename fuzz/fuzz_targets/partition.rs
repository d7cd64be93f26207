//! Arbitrary agent states in a fixed region: partition and gradients must never panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| gvcover_fuzz::partition(data));
