//! The paper's qualitative outcomes on `paper-static` (Figs. 5-7) and
//! `paper-narrow` (Fig. 9), as far as this build reproduces them (see the
//! docs/paper.md and docs/results.md for the rest).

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
fn static_crashes_the_range_rover_where_adaptive_parks_it() {
    // Paper Figs. 5-7, reproduced in reverse parking (rear sensors leading).
    let ep = common::run("paper-static", "range-rover", PlannerVariant::Static, true);
    assert_eq!(ep.outcome, Outcome::Collision, "{:?}", ep.metrics);
    let ep = common::run(
        "paper-static",
        "range-rover",
        PlannerVariant::Adaptive,
        true,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
}

#[test]
fn adaptive_takes_the_range_rover_through_the_narrow_passage() {
    // Paper Fig. 9: the adaptive planner parks the large car beyond the
    // passage. The paper's failing baseline there is a repulsive potential
    // field, which this project does not model; the static and
    // dimension-aware planners take it through as well.
    let ep = common::run(
        "paper-narrow",
        "range-rover",
        PlannerVariant::Adaptive,
        false,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
    assert!(ep.metrics.min_clearance_m > 0.0);
    assert!(
        ep.metrics.avoiding_ticks > 0,
        "the passage is the approach's"
    );
}

#[test]
fn forward_every_planner_parks_the_i20_and_the_adaptive_planner_the_range_rover() {
    // Paper Figs. 5(a), 6 and 7 in the paper's direction. Fig. 5(b), the
    // static planner's Range Rover colliding forward, is not reproduced:
    // its approach passes the road works (docs/parking.md).
    for variant in ALL {
        let ep = common::run("paper-static", "i20", variant, false);
        assert_eq!(ep.outcome, Outcome::Parked, "{variant:?}: {:?}", ep.metrics);
    }
    let ep = common::run(
        "paper-static",
        "range-rover",
        PlannerVariant::Adaptive,
        false,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
    assert!(ep.metrics.avoiding_ticks > 0);
    assert!(ep.metrics.gear_changes <= 6, "{:?}", ep.metrics);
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
