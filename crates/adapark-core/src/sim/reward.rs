//! The reward of the RL environments: its terms, their weights and the named
//! presets of those weights.

use serde::{Deserialize, Serialize};

/// Names of the reward presets of [`RewardConfig::preset`]: `"shaped"` (the
/// default weights) and `"success"` (+1 when parked, nothing else).
pub const REWARD_PRESET_NAMES: [&str; 2] = ["shaped", "success"];

/// Weights of the reward terms. Per tick:
/// `progress · (previous − current goal distance, m)`
/// `− clearance · Σi max(0, dis − di)/dis` over the three groups,
/// `− time` per tick; at the end `+ success` when parked and
/// `− collision` on a collision.
///
/// The default is the `"shaped"` preset. Its episode return is not ordered
/// like the parked rate (time and clearance penalties and progress compete
/// with parking); the `"success"` preset's episode return is 1 when the
/// episode parks and 0 otherwise, so a mean return is a parked rate.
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
    /// The shaped weights (the default): progress 1 per metre, clearance
    /// 0.1, time 0.01 per tick, success 10, collision 10.
    pub fn shaped() -> Self {
        RewardConfig::default()
    }

    /// Success only: +1 when parked; collisions, timeouts, time, progress and
    /// clearance are worth 0. A collision is not penalised on purpose: any
    /// penalty lets a policy that parks less but collides less have the
    /// higher expected return.
    pub fn success_only() -> Self {
        RewardConfig {
            progress: 0.0,
            clearance: 0.0,
            time: 0.0,
            success: 1.0,
            collision: 0.0,
        }
    }

    /// The preset of this name (one of [`REWARD_PRESET_NAMES`]), or None.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "shaped" => Some(RewardConfig::shaped()),
            "success" => Some(RewardConfig::success_only()),
            _ => None,
        }
    }

    /// The weights by field name, in declaration order.
    pub fn weights(&self) -> [(&'static str, f64); 5] {
        [
            ("progress", self.progress),
            ("clearance", self.clearance),
            ("time", self.time),
            ("success", self.success),
            ("collision", self.collision),
        ]
    }

    /// Checks that every weight is finite and not negative.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in self.weights() {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_named_and_valid() {
        for name in REWARD_PRESET_NAMES {
            let preset = RewardConfig::preset(name).unwrap();
            preset.validate().unwrap();
        }
        assert_eq!(
            RewardConfig::preset("shaped"),
            Some(RewardConfig::default())
        );
        assert_eq!(RewardConfig::preset("sparse"), None);
    }

    #[test]
    fn weights_name_every_field() {
        let w = RewardConfig::default().weights();
        let json = serde_json::to_value(RewardConfig::default()).unwrap();
        let fields = json.as_object().unwrap();
        assert_eq!(fields.len(), w.len());
        for (name, v) in w {
            assert_eq!(fields[name].as_f64(), Some(v));
        }
    }

    #[test]
    fn validate_names_the_weight() {
        let bad = RewardConfig {
            time: f64::NAN,
            ..RewardConfig::success_only()
        };
        assert!(bad.validate().unwrap_err().contains("reward.time"));
    }
}
