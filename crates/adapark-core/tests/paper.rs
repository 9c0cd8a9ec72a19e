//! The paper's qualitative outcomes on `paper-static` (Figs. 5-7), as far as
//! this build reproduces them. See the README's results for what is not
//! reproduced yet (the adaptive planner does not yet finish parking the
//! Range Rover within the time limit).

mod common;

use adapark_core::control::PlannerVariant;
use adapark_core::sim::Outcome;

const ALL: [PlannerVariant; 3] = [
    PlannerVariant::Static,
    PlannerVariant::DimensionAware,
    PlannerVariant::Adaptive,
];

#[test]
fn every_planner_parks_the_i20_around_the_obstacle_forward_and_reverse() {
    for reverse in [false, true] {
        for variant in ALL {
            let ep = common::run("paper-static", "i20", variant, reverse);
            assert_eq!(
                ep.outcome,
                Outcome::Parked,
                "{variant:?} reverse={reverse}: {:?}",
                ep.metrics
            );
            assert!(
                ep.metrics.avoiding_ticks > 0,
                "the detour is driven by the avoidance controller"
            );
        }
    }
}

#[test]
fn the_static_planner_crashes_the_range_rover_and_the_vehicle_aware_ones_do_not() {
    // Paper Fig. 5: memberships tuned for the i20 make the large car hit the
    // obstacle (reproduced here in reverse parking, rear sensors leading).
    let ep = common::run("paper-static", "range-rover", PlannerVariant::Static, true);
    assert_eq!(ep.outcome, Outcome::Collision, "{:?}", ep.metrics);
    for variant in [PlannerVariant::DimensionAware, PlannerVariant::Adaptive] {
        let ep = common::run("paper-static", "range-rover", variant, true);
        assert_ne!(
            ep.outcome,
            Outcome::Collision,
            "{variant:?}: {:?}",
            ep.metrics
        );
        assert!(ep.metrics.min_clearance_m > 0.0);
    }
}
