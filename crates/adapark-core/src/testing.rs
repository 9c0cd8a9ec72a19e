//! Helpers shared by the unit tests.

/// Uniform numbers in [0, 1) from a 64-bit linear congruential generator
/// (Knuth's MMIX constants) started at `seed`: the same stream on every
/// platform and every `rand` release, so a test's cases never move.
pub(crate) fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64) / ((1u64 << 53) as f64)
    }
}
