//! The planned parking manoeuvre (`PlannerConfig::parking = Planned`,
//! issue 13): obstacle-free parking within the move bound and the paper's
//! scenarios, in the paper's direction where it shows. The reactive
//! controller, the default, is what tests/paper.rs and tests/parking.rs
//! check.

mod common;

use adapark_core::control::{ParkingMode, PlannerConfig, PlannerVariant};
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::preset_names;

const ALL: [PlannerVariant; 3] = [
    PlannerVariant::Static,
    PlannerVariant::DimensionAware,
    PlannerVariant::Adaptive,
];

fn planned(scenario: &str, vehicle: &str, variant: PlannerVariant, reverse: bool) -> Episode {
    let config = EpisodeConfig {
        reverse,
        record_trace: true,
        planner: PlannerConfig {
            parking: ParkingMode::Planned,
            ..PlannerConfig::variant(variant)
        },
        ..Default::default()
    };
    common::run_with(scenario, vehicle, config, 0)
}

#[test]
fn the_reactive_controller_is_the_default_and_the_mode_parses() {
    assert_eq!(PlannerConfig::default().parking, ParkingMode::Reactive);
    let c: PlannerConfig = serde_json::from_str(r#"{"parking": "planned"}"#).unwrap();
    assert_eq!(c.parking, ParkingMode::Planned);
    assert_eq!("planned".parse::<ParkingMode>(), Ok(ParkingMode::Planned));
    let err = "plan".parse::<ParkingMode>().unwrap_err();
    assert!(err.contains("parking") && err.contains("plan"), "{err}");
    assert!(serde_json::from_str::<PlannerConfig>(r#"{"parking": "plan"}"#).is_err());
}

#[test]
fn every_preset_parks_on_empty_in_a_few_moves_both_ways() {
    for v in preset_names() {
        // Reversing, the rear leads and the S lands on the goal line: one
        // move.
        let ep = planned("empty", v, PlannerVariant::Adaptive, true);
        assert_eq!(ep.outcome, Outcome::Parked, "{v}: {:?}", ep.metrics);
        assert_eq!(ep.metrics.gear_changes, 0, "{v}: {:?}", ep.metrics);
        assert!(ep.metrics.time_to_park_s.is_some_and(|t| t <= 30.0));
        assert!(ep.metrics.min_clearance_m > 0.0);
        // Forward the entry lands above the goal line (the front would dip
        // into the kerb); one S in reverse and a straight forward finish
        // it: at most two gear changes.
        for variant in ALL {
            let ep = planned("empty", v, variant, false);
            assert_eq!(
                ep.outcome,
                Outcome::Parked,
                "{v} {variant:?}: {:?}",
                ep.metrics
            );
            assert!(ep.metrics.gear_changes <= 2, "{v}: {:?}", ep.metrics);
            assert!(ep.metrics.time_to_park_s.is_some_and(|t| t <= 30.0));
        }
    }
}

#[test]
fn paper_static_every_planner_parks_the_i20_both_ways() {
    for reverse in [false, true] {
        for variant in ALL {
            let ep = planned("paper-static", "i20", variant, reverse);
            assert_eq!(
                ep.outcome,
                Outcome::Parked,
                "{variant:?} {reverse}: {:?}",
                ep.metrics
            );
            assert!(ep.metrics.avoiding_ticks > 0, "the road works are avoided");
        }
    }
}

#[test]
fn paper_static_forward_the_adaptive_planner_parks_the_range_rover() {
    // Paper Figs. 6-7 in the paper's direction: one detour, then the entry
    // and a finish in the slot. Fig. 5(b)'s collision of the static planner
    // is not shown forward (it parks as well: docs/paper.md), only in
    // reverse, below.
    let ep = planned(
        "paper-static",
        "range-rover",
        PlannerVariant::Adaptive,
        false,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
    assert!(ep.metrics.avoiding_ticks > 0);
    assert!(ep.metrics.gear_changes <= 4, "{:?}", ep.metrics);
    let ep = planned("paper-static", "range-rover", PlannerVariant::Static, true);
    assert_eq!(ep.outcome, Outcome::Collision, "{:?}", ep.metrics);
    let ep = planned(
        "paper-static",
        "range-rover",
        PlannerVariant::Adaptive,
        true,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
}

#[test]
fn paper_narrow_the_adaptive_planner_takes_the_range_rover_through() {
    // Paper Fig. 9, forward: memberships from the car take it through the
    // passage and it parks; the i20's memberships hit the block.
    let ep = planned(
        "paper-narrow",
        "range-rover",
        PlannerVariant::Adaptive,
        false,
    );
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
    assert!(ep.metrics.min_clearance_m > 0.0);
    let ep = planned("paper-narrow", "range-rover", PlannerVariant::Static, false);
    assert_eq!(ep.outcome, Outcome::Collision, "{:?}", ep.metrics);
}
