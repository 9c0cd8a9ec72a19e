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
fn forward_the_adaptive_planner_parks_the_range_rover_around_the_obstacle() {
    // Paper Figs. 6-7, in the paper's direction, with the planned parking
    // manoeuvre (one detour, then the entry and a finish in the slot).
    // Not reproduced forward: the static planner parks it as well (Fig. 5b
    // has it collide; see docs/paper.md), so only the reverse test below
    // shows the static planner's crash.
    let ep = common::run(
        "paper-static",
        "range-rover",
        PlannerVariant::Adaptive,
        false,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
    assert!(ep.metrics.avoiding_ticks > 0);
    // The finish after the detour takes in-slot shuffles (6 changes here).
    assert!(ep.metrics.gear_changes <= 10, "{:?}", ep.metrics);
}

#[test]
fn the_small_cars_pass_the_narrow_passage_and_park() {
    // Paper Fig. 9 is not reproduced with the planned parking manoeuvre:
    // the Range Rover now hits a block with every planner (docs/paper.md).
    // What holds: the smaller cars are taken through and park, forward.
    for v in ["city", "i20"] {
        for variant in ALL {
            let ep = common::run("paper-narrow", v, variant, false);
            assert_eq!(
                ep.outcome,
                Outcome::Parked,
                "{v} {variant:?}: {:?}",
                ep.metrics
            );
        }
    }
}

#[test]
fn the_static_planner_crashes_the_range_rover_and_the_vehicle_aware_ones_do_not() {
    // Paper Fig. 5: memberships tuned for the i20 make the large car hit the
    // obstacle (reproduced here in reverse parking, rear sensors leading;
    // the vehicle-aware planners do not hit it, but with the planned
    // manoeuvre they time out instead of parking).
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
