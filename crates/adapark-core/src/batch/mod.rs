//! Many episodes stepped together: the engine of the vector environments.
//!
//! One concept per file, re-exported flat: [`Batch`] (lanes stepped
//! together), [`ActionMode`] and [`ActionBounds`] (what an
//! action row means, its bounds and clipping), [`ScenarioSource`] (fixed or
//! generated scenarios, seeded redraws), [`LaneRecord`] (replay for
//! pickling), [`BatchEngine`] (resets, restarts, InitialK, ticks per step:
//! the vector environment's engine), the size limits and the outcome and
//! reward-term codes.

mod action_mode;
mod codes;
mod engine;
mod error;
mod lanes;
mod limits;
mod record;
mod scenario_source;
mod vehicle_choice;

pub use action_mode::{ActionBounds, ActionMode, DEFAULT_ETA_MAX, DELTA_K_MAX, INITIAL_K_RANGE};
pub use codes::{outcome_code, reward_term_row, OUTCOME_NAMES, REWARD_TERM_NAMES};
pub use engine::{BatchEngine, BatchSettings, LaneOutputs};
pub use error::BatchError;
pub use lanes::{step_lane, Batch, LaneStep, PARALLEL_MIN_LANES};
pub use limits::{
    check_lane_memory, check_sizes, lane_bytes, LANE_BYTES, MAX_LANES, MAX_TICKS_PER_STEP,
};
pub use record::LaneRecord;
pub use scenario_source::{redraw_seed, ScenarioSource, MAX_SCENARIO_DRAWS};
pub use vehicle_choice::VehicleChoice;
