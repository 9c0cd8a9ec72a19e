//! Controllers: the decision module (Algorithm 1), the adaptive
//! motion-planning controller and the adaptive factors (eqs. (2)-(12)) of
//! the approach, and the parking controller with its planned manoeuvre
//! ([`parking`]).

mod avoidance;
mod decision;
mod factors;
pub mod parking;
mod planner;

pub use avoidance::{distance_variable, rule_consequent, AvoidanceController};
pub use decision::{decide, Mode};
pub use factors::{k_bounds, r1, r2, AdaptiveFactors, R2Reading};
pub use parking::{
    aligned_in_slot, ManeuverPlanner, ManoeuvreFailure, ParkingCommand, ParkingController,
    ParkingGoal, Path, PathTracker, Phase, Segment,
};
pub use planner::{
    Adaptation, Planner, PlannerConfig, PlannerOutput, PlannerVariant, UpdatePolicy, DEFAULT_ETA,
};
