#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| moving_mass_fuzz::scenario(data));
