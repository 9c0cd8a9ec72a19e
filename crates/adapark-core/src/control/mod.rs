//! Controllers: the parking controller, the adaptive motion-planning
//! controller, the decision module and the adaptive factors (eqs. (2)-(12)).

mod avoidance;
mod decision;
mod factors;
mod parking;
mod planner;

pub use avoidance::{distance_variable, rule_consequent, AvoidanceController};
pub use decision::{decide, Mode};
pub use factors::{k_bounds, r1, r2, AdaptiveFactors, R2Reading};
pub use parking::{
    ParkingCommand, ParkingController, ParkingGoal, CREEP_SPEED_M_S, END_GAP_M, KERB_GAP_M,
    STOP_DISTANCE_M,
};
pub use planner::{
    Adaptation, Planner, PlannerConfig, PlannerOutput, PlannerVariant, UpdatePolicy, DEFAULT_ETA,
};
