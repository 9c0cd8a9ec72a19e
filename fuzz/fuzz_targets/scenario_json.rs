//! Scenario and generator JSON of any bytes: never a panic or a hang.
#![no_main]

include!("../src/checks.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    scenario_json(data);
});
