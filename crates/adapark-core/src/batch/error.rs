//! Errors of batches: what a caller of the lane engine got wrong, sorted by
//! whom to blame (the bindings map each variant to one Python exception).

use crate::sim::SimError;

/// Why a batch cannot be built, reset or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// A setting is invalid: lane count, ticks per step, action mode or
    /// bounds, a pickled state (the message names it).
    #[error("{0}")]
    Config(String),
    /// An action array has the wrong shape or a value that is not finite.
    #[error("{0}")]
    Action(String),
    /// Methods called in the wrong order (a step before the first reset,
    /// after a lane ended, after `close`).
    #[error("{0}")]
    CallOrder(String),
    /// Generated scenarios kept blocking the start of a vehicle.
    #[error("{0}")]
    Scenario(String),
    /// The vehicles given do not match the lanes reset.
    #[error("{0}")]
    Vehicle(String),
    /// An episode could not be made or stepped.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl From<crate::world::ScenarioError> for BatchError {
    fn from(e: crate::world::ScenarioError) -> Self {
        BatchError::Sim(SimError::Scenario(e))
    }
}

impl From<crate::vehicle::VehicleError> for BatchError {
    fn from(e: crate::vehicle::VehicleError) -> Self {
        BatchError::Sim(SimError::Vehicle(e))
    }
}
