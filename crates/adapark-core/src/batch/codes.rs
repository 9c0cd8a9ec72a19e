//! The numeric codes the batch writes per lane: outcome codes and the
//! columns of the reward terms.

use crate::sim::{Outcome, RewardTerms};

/// Names of the reward terms, in the column order of [`reward_term_row`].
pub const REWARD_TERM_NAMES: [&str; 5] = ["progress", "clearance", "time", "success", "collision"];

/// Names of the outcomes, indexed by [`outcome_code`].
pub const OUTCOME_NAMES: [&str; 4] = ["running", "parked", "collision", "timeout"];

/// The code of an outcome: its index in [`OUTCOME_NAMES`].
pub fn outcome_code(outcome: Outcome) -> u8 {
    match outcome {
        Outcome::Running => 0,
        Outcome::Parked => 1,
        Outcome::Collision => 2,
        Outcome::Timeout => 3,
    }
}

/// The reward terms as one row, in the order of [`REWARD_TERM_NAMES`]
/// (reward units).
pub fn reward_term_row(t: &RewardTerms) -> [f64; REWARD_TERM_NAMES.len()] {
    [t.progress, t.clearance, t.time, t.success, t.collision]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_index_the_names() {
        for o in [
            Outcome::Running,
            Outcome::Parked,
            Outcome::Collision,
            Outcome::Timeout,
        ] {
            assert_eq!(OUTCOME_NAMES[outcome_code(o) as usize], o.as_str());
        }
    }
}
