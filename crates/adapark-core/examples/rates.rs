//! Success, collision and timeout rates of the three planner variants for
//! every preset over randomised scenarios (seeds 0..N, default 200), as a
//! Markdown table.
//!
//! `cargo run --release -p adapark-core --example rates [N] [reverse]`
//!
//! `FIRST_SEED=S` starts the seeds at S (seeds S..S+N), so that a change
//! tuned on one range of scenarios can be judged on another;
//! `VARIANTS=static,adaptive` (any of static, dimension-aware, adaptive)
//! runs only those planners.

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
    // GENERATOR: a GeneratorConfig JSON replacing the defaults.
    let generator: GeneratorConfig = match std::env::var("GENERATOR") {
        Ok(text) => serde_json::from_str(&text).expect("GENERATOR is a GeneratorConfig JSON"),
        Err(_) => GeneratorConfig::default(),
    };
    // PLANNER: a PlannerConfig JSON whose fields (but the variant) replace
    // the defaults, for experiments.
    let base: PlannerConfig = match std::env::var("PLANNER") {
        Ok(text) => serde_json::from_str(&text).expect("PLANNER is a PlannerConfig JSON"),
        Err(_) => PlannerConfig::default(),
    };
    let first: u64 = std::env::var("FIRST_SEED")
        .map(|t| t.parse().expect("FIRST_SEED is an unsigned integer"))
        .unwrap_or(0);
    // Each car gets its own scenarios: a bounded slot (GENERATOR with
    // parked_cars_probability > 0) is sized for the car; every other draw is
    // the same for every car.
    let scenarios_for = |length_m: f64| -> Vec<_> {
        (first..first + n)
            .map(|s| {
                Arc::new(
                    generator
                        .generate_for(s, length_m)
                        .expect("generated scenario"),
                )
            })
            .collect()
    };
    println!("| vehicle | planner | parked | collision | timeout |");
    println!("|---|---|---|---|---|");
    let variants: Vec<PlannerVariant> = match std::env::var("VARIANTS") {
        Ok(list) => list
            .split(',')
            .map(|v| {
                serde_json::from_value(serde_json::Value::String(v.trim().to_string()))
                    .expect("VARIANTS lists static, dimension-aware or adaptive")
            })
            .collect(),
        Err(_) => vec![
            PlannerVariant::Static,
            PlannerVariant::DimensionAware,
            PlannerVariant::Adaptive,
        ],
    };
    for v in all_presets() {
        let scenarios = scenarios_for(v.length_m);
        for &variant in &variants {
            let config = EpisodeConfig {
                reverse,
                planner: PlannerConfig {
                    variant,
                    ..base.clone()
                },
                ..Default::default()
            };
            let lanes = scenarios
                .iter()
                .enumerate()
                .map(|(i, sc)| {
                    Episode::new(Arc::clone(sc), v.clone(), config.clone(), i as u64)
                        .expect("generated scenarios start clear for every preset")
                })
                .collect::<Vec<_>>();
            let started = lanes.len() as f64;
            let mut batch = Batch::new(lanes);
            batch.run_to_end();
            let rate = |o: Outcome| {
                batch.lanes.iter().filter(|l| l.outcome == o).count() as f64 / started * 100.0
            };
            if std::env::var("DETAIL").is_ok() {
                let seeds = |o: Outcome| {
                    batch
                        .lanes
                        .iter()
                        .enumerate()
                        .filter(|(_, l)| l.outcome == o)
                        .map(|(i, _)| (first + i as u64).to_string())
                        .collect::<Vec<_>>()
                        .join(",")
                };
                let walls = batch
                    .lanes
                    .iter()
                    .filter(|l| {
                        l.outcome == Outcome::Collision
                            && l.metrics.collided_with.as_deref() == Some("a wall")
                    })
                    .count();
                let stalled = batch.lanes.iter().filter(|l| l.metrics.stalled).count();
                // Collisions by cause: a moving obstacle, a static one, the
                // kerb (a wall touched with a corner at the kerb), another
                // wall.
                let mut causes = [0usize; 4];
                for l in batch
                    .lanes
                    .iter()
                    .filter(|l| l.outcome == Outcome::Collision)
                {
                    let sc = &l.world.scenario;
                    let what = l.metrics.collided_with.as_deref().unwrap_or("");
                    let obstacle = what
                        .strip_prefix("obstacles[")
                        .and_then(|r| r.split(']').next())
                        .and_then(|k| k.parse::<usize>().ok());
                    let cause = match obstacle {
                        Some(k) if sc.obstacles.get(k).is_some_and(|o| o.motion.is_some()) => 0,
                        Some(_) => 1,
                        None if l.corners().iter().any(|c| c[1] < sc.slot.kerb_y_m + 0.1) => 2,
                        None => 3,
                    };
                    causes[cause] += 1;
                }
                eprintln!(
                    "{} {variant:?} collision [{}] ({walls} with a wall; moving obstacle {}, \
                     obstacle {}, kerb {}, other wall {}) timeout [{}] ({stalled} stalled)",
                    v.name,
                    seeds(Outcome::Collision),
                    causes[0],
                    causes[1],
                    causes[2],
                    causes[3],
                    seeds(Outcome::Timeout)
                );
            }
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
