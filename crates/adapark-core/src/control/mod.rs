//! Controllers: the parking controllers (reactive, or a planned manoeuvre
//! tracked), the adaptive motion-planning controller, the decision module and the adaptive factors (eqs. (2)-(12)).

mod avoidance;
mod decision;
mod factors;
mod maneuver;
mod parking;
mod path;
mod planner;
mod reactive;
mod sensing;

pub use avoidance::{distance_variable, rule_consequent, AvoidanceController};
pub use decision::{decide, Mode};
pub use factors::{k_bounds, r1, r2, AdaptiveFactors, R2Reading};
pub use maneuver::{
    s_curves, Clearance, ManeuverPlanner, SCurve, BACKUP_M, FINAL_STRAIGHT_M, FINISH_STRAIGHT_M,
    MIDDLE_STRAIGHT_M, MIN_PLAN_MARGIN_M, PLAN_MARGIN_M, RADIUS_FACTORS, TIGHT_SLOT_LENGTHS,
};
pub use parking::{
    aligned_in_slot, ParkingCommand, ParkingController, ParkingGoal, ALIGN_MARGIN_M,
    ALIGN_TOLERANCE_RAD, BACK_MARGIN_M, CREEP_SPEED_M_S, END_GAP_M, KERB_GAP_M, LOST_M,
    MAX_CORRECTIONS, ON_PLAN_M, ON_PLAN_RAD, RETRY_TICKS, STOP_DISTANCE_M,
};
pub use path::{
    Move, Path, PathSample, PathTracker, Segment, TrackCommand, SAMPLE_STEP_M, STEER_READY_RAD,
    TRACK_HEADING_GAIN, TRACK_LATERAL_GAIN, TRACK_PREVIEW_S,
};
pub use planner::{
    Adaptation, Parking, ParkingMode, Planner, PlannerConfig, PlannerOutput, PlannerVariant,
    UpdatePolicy, DEFAULT_ETA,
};
pub use reactive::{landing_allowance, Leg, ReactiveParking, MAX_SHUFFLES};
pub use sensing::{ModeGuard, SensorModel, GUARD_GOAL_MARGIN_M, GUARD_MARGIN_M, GUARD_STRIDE};
