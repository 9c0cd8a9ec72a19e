//! The parking controller (φ1): the approach to the slot and the planned
//! manoeuvre into it.
//!
//! One concept a file: the goal and the command vocabulary ([`goal`]), the
//! approach's lane pursuit ([`approach`]), moves and paths ([`moves`]),
//! the tracker ([`tracker`]), the clearance check of planned footprints
//! ([`clearance`]), Reeds-Shepp words ([`reeds_shepp`]), the planner
//! ([`planner`]), its roots ([`roots`]) and its search ([`search`]), what the plan knows and the
//! supervision ([`supervisor`]), and the controller that runs the two
//! phases ([`controller`]). docs/parking.md describes them for users.

pub mod approach;
pub mod clearance;
pub mod controller;
pub mod goal;
pub mod moves;
pub mod planner;
pub mod reeds_shepp;
pub mod roots;
pub mod search;
pub mod supervisor;
pub mod tracker;

pub use approach::Approach;
pub use clearance::Clearance;
pub use controller::{ParkingController, Phase, CREEP_SPEED_M_S};
pub use goal::{
    aligned_in_slot, ManoeuvreFailure, ParkingCommand, ParkingGoal, ALIGN_MARGIN_M,
    ALIGN_TOLERANCE_RAD, END_GAP_M, KERB_GAP_M,
};
pub use moves::{Move, Path, PathSample, Segment, SAMPLE_STEP_M};
pub use planner::{ManeuverPlanner, Plan, PLAN_LOCK, PLAN_MARGIN_M};
pub use roots::Root;
pub use supervisor::Supervisor;
pub use tracker::{PathTracker, TrackCommand};
