//! The decision module: which controller drives this tick (paper Fig. 2,
//! Algorithm 1).

use serde::{Deserialize, Serialize};

/// The controller in charge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The parking controller (φ1).
    #[default]
    Parking,
    /// The adaptive motion-planning controller (φ2).
    Avoiding,
}

/// The paper's rule: if the distance to the goal `goal_distance_m` exceeds
/// `goal_threshold_m` and the front or right group reads below its threshold
/// (`d` and `thresholds` in metres, [left, front, right]), avoid; else park.
#[inline]
pub fn decide(
    goal_distance_m: f64,
    goal_threshold_m: f64,
    d: [f64; 3],
    thresholds: [f64; 3],
) -> Mode {
    if goal_distance_m > goal_threshold_m && (d[2] < thresholds[2] || d[1] < thresholds[1]) {
        Mode::Avoiding
    } else {
        Mode::Parking
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_algorithm_1() {
        let th = [1.0; 3];
        assert_eq!(
            decide(10.0, 5.0, [0.5, 2.0, 2.0], th),
            Mode::Parking,
            "left alone does not switch"
        );
        assert_eq!(decide(10.0, 5.0, [2.0, 0.5, 2.0], th), Mode::Avoiding);
        assert_eq!(decide(10.0, 5.0, [2.0, 2.0, 0.5], th), Mode::Avoiding);
        assert_eq!(
            decide(4.0, 5.0, [2.0, 0.5, 0.5], th),
            Mode::Parking,
            "near the goal: park"
        );
    }
}
