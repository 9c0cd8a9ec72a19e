//! Settings of one episode.

use serde::{Deserialize, Serialize};

use crate::control::PlannerConfig;
use crate::sensors::SensorConfig;

use super::RewardConfig;

/// Everything about an episode except the scenario and the vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EpisodeConfig {
    /// Control tick, seconds.
    pub dt_s: f64,
    /// Ticks before the episode ends as a timeout.
    pub max_ticks: u32,
    /// Reverse parking: the car starts turned round and drives the route
    /// backwards, rear sensors leading.
    pub reverse: bool,
    /// Largest heading error accepted as parked, radians.
    pub heading_tolerance_rad: f64,
    /// Sensor model.
    pub sensors: SensorConfig,
    /// Planner.
    pub planner: PlannerConfig,
    /// Reward weights.
    pub reward: RewardConfig,
    /// Keep a per-tick trace of pose, factors and mode (for plots).
    pub record_trace: bool,
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        EpisodeConfig {
            dt_s: 0.05,
            max_ticks: 2400,
            reverse: false,
            heading_tolerance_rad: 5f64.to_radians(),
            sensors: SensorConfig::default(),
            planner: PlannerConfig::default(),
            reward: RewardConfig::default(),
            record_trace: false,
        }
    }
}

impl EpisodeConfig {
    /// Checks every field; the message names it.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.dt_s.is_finite() && self.dt_s >= 0.001 && self.dt_s <= 1.0) {
            return Err(format!("dt_s must be in [0.001, 1] s, got {}", self.dt_s));
        }
        if self.max_ticks == 0 || self.max_ticks > 10_000_000 {
            return Err(format!(
                "max_ticks must be in [1, 10000000], got {}",
                self.max_ticks
            ));
        }
        if !(self.heading_tolerance_rad.is_finite()
            && self.heading_tolerance_rad > 0.0
            && self.heading_tolerance_rad < 1.6)
        {
            return Err(format!(
                "heading_tolerance_rad must be in (0, 1.6), got {}",
                self.heading_tolerance_rad
            ));
        }
        self.sensors.validate()?;
        self.planner.validate()?;
        self.reward.validate()?;
        Ok(())
    }
}
