//! One episode: tick, collision, parking success, metrics, reward and
//! observation.

mod config;
mod episode;
mod error;
mod metrics;
mod observation;
mod reward;
mod summary;

pub use config::EpisodeConfig;
pub use episode::{Control, Episode, Outcome, MAX_SUBSTEP_M};
pub use error::SimError;
pub use metrics::{Metrics, TraceRow};
pub use observation::{observation_bounds, K_OBS_MAX, OBS_NAMES, OBS_SIZE, SPEED_OBS_MAX};
pub use reward::{RewardConfig, RewardTerms, REWARD_PRESET_NAMES};
pub use summary::{BodyOutline, BodySummary, EpisodeSummary, TraceColumns};
