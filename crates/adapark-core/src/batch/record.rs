//! Lane records: how a lane was started and what it was given since,
//! enough to replay it exactly (pickling).

use super::VehicleChoice;

/// How a lane was started and what it was given since.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneRecord {
    /// Seed of the lane's episode.
    pub seed: u64,
    /// The lane's vehicle, as given.
    pub vehicle: VehicleChoice,
    /// Action rows since the reset, clipped, `dim` values each.
    pub actions: Vec<f32>,
    /// Steps since the reset.
    pub steps: u32,
    /// `run_to_end` was called after those steps.
    pub ran_to_end: bool,
}

impl LaneRecord {
    /// The record of a lane just reset with `seed` and `vehicle`.
    pub fn new(seed: u64, vehicle: VehicleChoice) -> Self {
        LaneRecord {
            seed,
            vehicle,
            actions: Vec::new(),
            steps: 0,
            ran_to_end: false,
        }
    }
}
