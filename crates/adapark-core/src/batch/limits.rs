//! How large a batch may be: lanes, ticks per step and the memory the lanes
//! need.

use super::BatchError;
use crate::sim::{EpisodeConfig, TraceRow};

/// Largest number of lanes of a batch.
pub const MAX_LANES: u64 = 1_000_000;

/// Largest number of control ticks per step.
pub const MAX_TICKS_PER_STEP: u64 = 10_000;

/// Memory of one lane after its reset, bytes: an episode of an embedded or
/// generated scenario measures about 18 KiB (RSS over 20000 lanes), with
/// margin; a recorded trace adds one row per tick.
pub const LANE_BYTES: usize = 24 * 1024;

/// Fails unless `num_lanes` is in `[1, MAX_LANES]` and `ticks_per_step` in
/// `[1, MAX_TICKS_PER_STEP]`.
pub fn check_sizes(num_lanes: usize, ticks_per_step: u32) -> Result<(), BatchError> {
    if num_lanes == 0 || num_lanes as u64 > MAX_LANES {
        return Err(BatchError::Config(format!(
            "num_lanes must be in [1, {MAX_LANES}], got {num_lanes}"
        )));
    }
    if ticks_per_step == 0 || u64::from(ticks_per_step) > MAX_TICKS_PER_STEP {
        return Err(BatchError::Config(format!(
            "ticks_per_step must be in [1, {MAX_TICKS_PER_STEP}], got {ticks_per_step}"
        )));
    }
    Ok(())
}

/// Memory one lane of `config` needs, bytes ([`LANE_BYTES`] plus the
/// recorded trace, if any).
pub fn lane_bytes(config: &EpisodeConfig) -> usize {
    let trace = if config.record_trace {
        std::mem::size_of::<TraceRow>().saturating_mul(config.max_ticks as usize)
    } else {
        0
    };
    LANE_BYTES.saturating_add(trace)
}

/// Fails, before anything is allocated, when `num_lanes` episodes of
/// `config` would need more memory than the machine has available now
/// (`MemAvailable` of `/proc/meminfo`; no check where that cannot be read).
pub fn check_lane_memory(num_lanes: usize, config: &EpisodeConfig) -> Result<(), BatchError> {
    match available_memory_bytes() {
        Some(available) => check_memory(num_lanes, config, available),
        None => Ok(()),
    }
}

/// [`check_lane_memory`] against `available` bytes.
fn check_memory(
    num_lanes: usize,
    config: &EpisodeConfig,
    available: u64,
) -> Result<(), BatchError> {
    let per_lane = lane_bytes(config);
    let need = per_lane.saturating_mul(num_lanes);
    if need as u64 > available {
        return Err(BatchError::Config(format!(
            "{num_lanes} lanes need about {} MiB ({per_lane} bytes each{}), more than the {} MiB available; use fewer lanes",
            need >> 20,
            if per_lane > LANE_BYTES { ", with the recorded trace" } else { "" },
            available >> 20
        )));
    }
    Ok(())
}

/// `MemAvailable` of `/proc/meminfo`, bytes.
fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_outside_the_limits_are_config_errors() {
        assert!(check_sizes(1, 1).is_ok());
        assert!(check_sizes(MAX_LANES as usize, MAX_TICKS_PER_STEP as u32).is_ok());
        assert!(matches!(check_sizes(0, 1), Err(BatchError::Config(_))));
        assert!(matches!(
            check_sizes(MAX_LANES as usize + 1, 1),
            Err(BatchError::Config(_))
        ));
        assert!(matches!(check_sizes(1, 0), Err(BatchError::Config(_))));
    }

    #[test]
    fn memory_check_counts_the_trace() {
        let mut config = EpisodeConfig::default();
        assert!(check_memory(10, &config, 10 * LANE_BYTES as u64).is_ok());
        assert!(check_memory(11, &config, 10 * LANE_BYTES as u64).is_err());
        config.record_trace = true;
        assert!(lane_bytes(&config) > LANE_BYTES);
        let e = check_memory(10, &config, 10 * LANE_BYTES as u64).unwrap_err();
        assert!(e.to_string().contains("recorded trace"), "{e}");
    }
}
