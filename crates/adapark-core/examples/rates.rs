//! Success, collision and timeout rates of the three planner variants for
//! every preset over randomised scenarios (seeds 0..N, default 200), as a
//! Markdown table.
//!
//! `cargo run --release -p adapark-core --example rates [N] [reverse]`

use std::sync::Arc;

use adapark_core::batch::Batch;
use adapark_core::control::{PlannerConfig, PlannerVariant};
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::all_presets;
use adapark_core::world::GeneratorConfig;

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let reverse = std::env::args().nth(2).is_some_and(|a| a == "reverse");
    let generator = GeneratorConfig::default();
    let scenarios: Vec<_> = (0..n)
        .map(|s| Arc::new(generator.generate(s).expect("generated scenario")))
        .collect();
    println!("| vehicle | planner | parked | collision | timeout |");
    println!("|---|---|---|---|---|");
    for v in all_presets() {
        for variant in [
            PlannerVariant::Static,
            PlannerVariant::DimensionAware,
            PlannerVariant::Adaptive,
        ] {
            let config = EpisodeConfig {
                reverse,
                planner: PlannerConfig::variant(variant),
                ..Default::default()
            };
            let lanes = scenarios
                .iter()
                .enumerate()
                .filter_map(|(i, sc)| {
                    Episode::new(Arc::clone(sc), v.clone(), config.clone(), i as u64).ok()
                })
                .collect::<Vec<_>>();
            let started = lanes.len() as f64;
            let mut batch = Batch::new(lanes);
            batch.run_to_end();
            let rate = |o: Outcome| {
                batch.lanes.iter().filter(|l| l.outcome == o).count() as f64 / started * 100.0
            };
            println!(
                "| {} | {} | {:.1}% | {:.1}% | {:.1}% |",
                v.name,
                match variant {
                    PlannerVariant::Static => "static",
                    PlannerVariant::DimensionAware => "dimension-aware",
                    PlannerVariant::Adaptive => "adaptive",
                },
                rate(Outcome::Parked),
                rate(Outcome::Collision),
                rate(Outcome::Timeout)
            );
        }
    }
}
