//! The shaped reward of the RL environments.

use serde::{Deserialize, Serialize};

/// Weights of the reward terms. Per tick:
/// `progress · (previous − current goal distance, m)`
/// `− clearance · Σi max(0, dis − di)/dis` over the three groups,
/// `− time` per tick; at the end `+ success` when parked and
/// `− collision` on a collision.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RewardConfig {
    /// Per metre of progress towards the goal.
    pub progress: f64,
    /// Per unit of intrusion below the safe distances.
    pub clearance: f64,
    /// Per tick.
    pub time: f64,
    /// On parking.
    pub success: f64,
    /// On a collision.
    pub collision: f64,
}

impl Default for RewardConfig {
    fn default() -> Self {
        RewardConfig {
            progress: 1.0,
            clearance: 0.1,
            time: 0.01,
            success: 10.0,
            collision: 10.0,
        }
    }
}

impl RewardConfig {
    /// Checks that every weight is finite and not negative.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("progress", self.progress),
            ("clearance", self.clearance),
            ("time", self.time),
            ("success", self.success),
            ("collision", self.collision),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("reward.{name} must be finite and >= 0, got {v}"));
            }
        }
        Ok(())
    }
}

/// The reward of one step split into its terms (their sum is the reward).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RewardTerms {
    /// Progress term.
    pub progress: f64,
    /// Clearance penalty (≤ 0).
    pub clearance: f64,
    /// Time penalty (≤ 0).
    pub time: f64,
    /// Success bonus.
    pub success: f64,
    /// Collision penalty (≤ 0).
    pub collision: f64,
}

impl RewardTerms {
    /// The reward.
    #[inline]
    pub fn total(&self) -> f64 {
        self.progress + self.clearance + self.time + self.success + self.collision
    }

    /// Adds another step's terms (for steps of several ticks).
    #[inline]
    pub fn add(&mut self, o: &RewardTerms) {
        self.progress += o.progress;
        self.clearance += o.clearance;
        self.time += o.time;
        self.success += o.success;
        self.collision += o.collision;
    }
}
