//! Episodes stepped with arbitrary actions: never a panic, never a NaN.
#![no_main]

include!("../src/checks.rs");

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    step_actions(data);
});
