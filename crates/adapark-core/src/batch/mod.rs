//! Many episodes stepped together: the engine of the vector environments.
//!
//! Lanes are independent episodes, each with its own generator, so the
//! result of a lane never depends on the number of lanes or threads. Lanes
//! are stepped on rayon's pool when there are at least
//! [`PARALLEL_MIN_LANES`] of them.

mod action_mode;
mod codes;
mod error;
mod limits;
mod scenario_source;

pub use action_mode::{ActionBounds, ActionMode, DEFAULT_ETA_MAX, DELTA_K_MAX, INITIAL_K_RANGE};
pub use codes::{outcome_code, reward_term_row, OUTCOME_NAMES, REWARD_TERM_NAMES};
pub use error::BatchError;
pub use limits::{
    check_lane_memory, check_sizes, lane_bytes, LANE_BYTES, MAX_LANES, MAX_TICKS_PER_STEP,
};
pub use scenario_source::{redraw_seed, ScenarioSource, MAX_SCENARIO_DRAWS};

use rayon::prelude::*;

use crate::sim::{Control, Episode, Outcome, RewardTerms, SimError, OBS_SIZE};

/// Fewest lanes for which stepping is spread over threads.
pub const PARALLEL_MIN_LANES: usize = 64;

/// One lane's share of a step: its index, episode and control, and its
/// observation row and result.
type LaneWork<'a> = (
    usize,
    (
        (&'a mut Episode, &'a Control),
        (&'a mut [f32], &'a mut LaneStep),
    ),
);

/// Fewest lanes rayon gives one task when stepping in parallel: a tick
/// costs a few microseconds, so smaller tasks would pay more in scheduling
/// than they balance.
const LANES_PER_TASK: usize = 16;

/// A batch of episodes.
#[derive(Debug, Clone, Default)]
pub struct Batch {
    /// The lanes.
    pub lanes: Vec<Episode>,
}

/// Result of one step of one lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LaneStep {
    /// Reward terms summed over the ticks of the step.
    pub terms: RewardTerms,
    /// The episode ended by parking or collision.
    pub terminated: bool,
    /// The episode ended by timeout.
    pub truncated: bool,
}

impl Batch {
    /// A batch of these episodes.
    pub fn new(lanes: Vec<Episode>) -> Self {
        Batch { lanes }
    }

    /// Number of lanes.
    pub fn len(&self) -> usize {
        self.lanes.len()
    }

    /// True when there is no lane.
    pub fn is_empty(&self) -> bool {
        self.lanes.is_empty()
    }

    /// Steps every lane `ticks` control ticks (stopping early in a lane that
    /// ends) with its control, writing observations into `obs` (lanes ×
    /// [`OBS_SIZE`]) and the per-lane results into `out`.
    pub fn step(
        &mut self,
        controls: &[Control],
        ticks: u32,
        obs: &mut [f32],
        out: &mut [LaneStep],
    ) -> Result<(), SimError> {
        self.step_except(controls, ticks, obs, out, &[])
    }

    /// [`step`](Self::step), leaving alone the lanes flagged in `skip`
    /// (their observation rows and results are not written; a `skip`
    /// shorter than the batch leaves the remaining lanes stepped).
    pub fn step_except(
        &mut self,
        controls: &[Control],
        ticks: u32,
        obs: &mut [f32],
        out: &mut [LaneStep],
        skip: &[bool],
    ) -> Result<(), SimError> {
        let n = self.lanes.len();
        if controls.len() != n || out.len() != n || obs.len() != n * OBS_SIZE {
            return Err(SimError::BadAction(format!(
                "batch of {n} lanes needs {n} controls, {n} results and {} observation floats; got {}, {} and {}",
                n * OBS_SIZE,
                controls.len(),
                out.len(),
                obs.len()
            )));
        }
        let work = |(i, ((lane, control), (o, res))): LaneWork<'_>| -> Result<(), SimError> {
            if skip.get(i).copied().unwrap_or(false) {
                return Ok(());
            }
            *res = step_lane(lane, *control, ticks)?;
            lane.observe(o);
            Ok(())
        };
        if n >= PARALLEL_MIN_LANES {
            self.lanes
                .par_iter_mut()
                .zip(controls.par_iter())
                .zip(obs.par_chunks_mut(OBS_SIZE).zip(out.par_iter_mut()))
                .enumerate()
                .with_min_len(LANES_PER_TASK)
                .try_for_each(work)
        } else {
            self.lanes
                .iter_mut()
                .zip(controls.iter())
                .zip(obs.chunks_mut(OBS_SIZE).zip(out.iter_mut()))
                .enumerate()
                .try_for_each(work)
        }
    }

    /// Runs every lane to its end under its planner (no agent), in parallel.
    pub fn run_to_end(&mut self) {
        self.lanes.par_iter_mut().for_each(|lane| {
            while lane.outcome == Outcome::Running {
                if lane.tick(Control::Planner(Default::default())).is_err() {
                    break;
                }
            }
        });
    }
}

/// Steps one lane up to `ticks` ticks.
pub fn step_lane(lane: &mut Episode, control: Control, ticks: u32) -> Result<LaneStep, SimError> {
    let mut res = LaneStep::default();
    for _ in 0..ticks.max(1) {
        let t = lane.tick(control)?;
        res.terms.add(&t);
        if lane.outcome != Outcome::Running {
            break;
        }
    }
    res.terminated = matches!(lane.outcome, Outcome::Parked | Outcome::Collision);
    res.truncated = lane.outcome == Outcome::Timeout;
    Ok(res)
}
