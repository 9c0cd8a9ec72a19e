//! Sweeps η of the adaptive planner: parked counts on the embedded
//! scenarios (forward and reverse, every preset) and parked rate over
//! randomised scenarios.
//!
//! `cargo run --release -p adapark-core --example eta_sweep [N]`

use std::sync::Arc;

use adapark_core::batch::Batch;
use adapark_core::control::PlannerConfig;
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::all_presets;
use adapark_core::world::{embedded, embedded_names, GeneratorConfig};

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let generator = GeneratorConfig::default();
    let mut scenarios: Vec<(Arc<adapark_core::world::Scenario>, bool)> = Vec::new();
    for name in embedded_names() {
        for reverse in [false, true] {
            scenarios.push((Arc::new(embedded(name).expect("embedded")), reverse));
        }
    }
    let random: Vec<_> = (0..n)
        .map(|s| Arc::new(generator.generate(s).expect("generated")))
        .collect();
    println!(
        "| η | embedded parked (of {}) | random parked |",
        scenarios.len() * all_presets().len()
    );
    println!("|---|---|---|");
    for eta in [0.0, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2] {
        let planner = PlannerConfig {
            eta: [eta; 3],
            ..Default::default()
        };
        let mut lanes = Vec::new();
        for v in all_presets() {
            for (sc, reverse) in &scenarios {
                let config = EpisodeConfig {
                    reverse: *reverse,
                    planner: planner.clone(),
                    ..Default::default()
                };
                lanes.extend(Episode::new(Arc::clone(sc), v.clone(), config, 0).ok());
            }
        }
        let mut batch = Batch::new(lanes);
        batch.run_to_end();
        let embedded_parked = batch
            .lanes
            .iter()
            .filter(|l| l.outcome == Outcome::Parked)
            .count();
        let mut lanes = Vec::new();
        for v in all_presets() {
            for (i, sc) in random.iter().enumerate() {
                let config = EpisodeConfig {
                    planner: planner.clone(),
                    ..Default::default()
                };
                lanes.extend(Episode::new(Arc::clone(sc), v.clone(), config, i as u64).ok());
            }
        }
        let total = lanes.len();
        let mut batch = Batch::new(lanes);
        batch.run_to_end();
        let parked = batch
            .lanes
            .iter()
            .filter(|l| l.outcome == Outcome::Parked)
            .count();
        println!(
            "| {eta} | {embedded_parked} | {:.1}% |",
            parked as f64 / total as f64 * 100.0
        );
    }
}
