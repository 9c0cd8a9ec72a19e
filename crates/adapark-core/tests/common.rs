//! Helpers shared by the integration tests (included with `mod common`).
#![allow(dead_code)]

use std::sync::Arc;

use adapark_core::control::{PlannerConfig, PlannerVariant};
use adapark_core::sim::{Episode, EpisodeConfig};
use adapark_core::vehicle::preset;
use adapark_core::world::embedded;

/// Runs one planner episode to its end.
pub fn run(scenario: &str, vehicle: &str, variant: PlannerVariant, reverse: bool) -> Episode {
    let config = EpisodeConfig {
        reverse,
        record_trace: true,
        planner: PlannerConfig::variant(variant),
        ..Default::default()
    };
    run_with(scenario, vehicle, config, 0)
}

/// Runs one planner episode with a configuration and seed to its end.
pub fn run_with(scenario: &str, vehicle: &str, config: EpisodeConfig, seed: u64) -> Episode {
    let sc = Arc::new(embedded(scenario).expect("embedded scenario"));
    let v = preset(vehicle).expect("preset");
    let mut ep = Episode::new(sc, v, config, seed).expect("episode");
    ep.run_to_end().expect("tick");
    ep
}

/// The rectangle of the car with its rear axle at `pose` that meets a body,
/// as parry's pose and shape: the body's, or against a low body (the kerb,
/// `Body::low`) the wheels' — a tyre radius beyond each axle and the tyre
/// inset inside each side, within the body. Built here from the spec,
/// apart from the crate's `Footprint`, so that tests check it
/// independently.
pub fn car_rect(
    v: &adapark_core::vehicle::VehicleSpec,
    pose: adapark_core::vehicle::Pose,
    low: bool,
) -> (parry2d_f64::math::Pose, parry2d_f64::shape::Cuboid) {
    use adapark_core::world::{TYRE_INSET_M, TYRE_RADIUS_M};
    use parry2d_f64::math::{Pose as PPose, Vector};
    use parry2d_f64::shape::Cuboid;
    let (s, c) = pose.heading.sin_cos();
    let (along, half) = if low {
        // From a tyre radius behind the rear axle to one ahead of the front
        // axle, 5 cm inside each side, but never beyond the body (a car
        // shorter than its wheelbase and two tyre radii).
        let rear = (-TYRE_RADIUS_M).max(-v.rear_overhang_m);
        let front = (v.wheelbase_m + TYRE_RADIUS_M)
            .min(v.length_m - v.rear_overhang_m)
            .max(rear);
        (
            0.5 * (front + rear),
            [
                0.5 * (front - rear),
                (0.5 * v.width_m - TYRE_INSET_M).max(0.25 * v.width_m),
            ],
        )
    } else {
        (v.center_offset_m(), [0.5 * v.length_m, 0.5 * v.width_m])
    };
    (
        PPose::new(
            Vector::new(pose.x + along * c, pose.y + along * s),
            pose.heading,
        ),
        Cuboid::new(Vector::new(half[0], half[1])),
    )
}
