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
