//! Parking on the empty road, forward and reverse.

mod common;

use adapark_core::control::PlannerVariant;
use adapark_core::sim::Outcome;
use adapark_core::vehicle::preset_names;

#[test]
fn reverse_parking_succeeds_on_empty_for_every_preset() {
    for v in preset_names() {
        let ep = common::run("empty", v, PlannerVariant::Adaptive, true);
        assert_eq!(ep.outcome, Outcome::Parked, "{v}: {:?}", ep.metrics);
        assert!(ep.metrics.final_heading_error_rad < 5f64.to_radians());
        assert!(ep.metrics.min_clearance_m > 0.0);
    }
}

#[test]
fn forward_parking_succeeds_on_empty_for_every_preset() {
    // The wide cars (Range Rover: 0.14 m between body and kerb) too: the
    // descent lands above the goal line and the corrections finish it.
    for v in preset_names() {
        for variant in [
            PlannerVariant::Static,
            PlannerVariant::DimensionAware,
            PlannerVariant::Adaptive,
        ] {
            let ep = common::run("empty", v, variant, false);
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
fn parked_cars_end_inside_the_slot() {
    let ep = common::run("empty", "i20", PlannerVariant::Adaptive, true);
    let s = &ep.world.scenario.slot;
    for c in ep.corners() {
        assert!(
            c[0] >= s.x_min_m
                && c[0] <= s.x_max_m
                && c[1] >= s.kerb_y_m
                && c[1] <= s.kerb_y_m + s.depth_m
        );
    }
    assert!(ep.metrics.path_length_m > 5.0);
    assert!(ep.metrics.steps > 0);
}
