//! Errors of episodes.

use super::Outcome;
use crate::vehicle::VehicleError;
use crate::world::ScenarioError;

/// Why an episode cannot be created or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The vehicle is invalid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A setting is invalid (the message names it).
    #[error("invalid configuration: {0}")]
    Config(String),
    /// The car's footprint at the start overlaps something.
    #[error("the start pose overlaps {what}; move the start or the obstacle")]
    StartBlocked {
        /// What it overlaps.
        what: String,
    },
    /// An action is not usable (the message says why).
    #[error("invalid action: {0}")]
    BadAction(String),
    /// The episode has ended; reset it first.
    #[error("the episode has already ended ({}); reset before stepping again", outcome.as_str())]
    Finished {
        /// How it ended.
        outcome: Outcome,
    },
}
