//! Runs planner ticks of one scenario and vehicle, restarting finished
//! episodes by a clone of a fresh one: a fixed workload for
//! `valgrind --tool=callgrind --toggle-collect='*Episode*tick*'`, whose
//! instruction count divided by the ticks printed is the cost of a tick.
//!
//! `cargo run --release -p adapark-core --example tick_loop -- [SCENARIO] [VEHICLE] [TICKS] [reverse]`
//! (defaults: paper-static, range-rover, 20000, forward; the configuration
//! of the criterion `tick` benchmark)

use std::hint::black_box;
use std::sync::Arc;

use adapark_core::control::{Adaptation, PlannerConfig};
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::preset;
use adapark_core::world::embedded;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scenario = args.get(1).map(String::as_str).unwrap_or("paper-static");
    let vehicle = args.get(2).map(String::as_str).unwrap_or("range-rover");
    let ticks: u64 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(20_000);
    let reverse = args.get(4).is_some_and(|a| a == "reverse");
    let fresh = Episode::new(
        Arc::new(embedded(scenario).expect("embedded scenario")),
        preset(vehicle).expect("vehicle preset"),
        EpisodeConfig {
            reverse,
            planner: PlannerConfig {
                ..PlannerConfig::default()
            },
            ..EpisodeConfig::default()
        },
        0,
    )
    .expect("episode starts");
    let mut ep = fresh.clone();
    let control = Control::Planner(Adaptation::default());
    let mut episodes = 1u64;
    for _ in 0..ticks {
        if ep.outcome != Outcome::Running {
            ep = fresh.clone();
            episodes += 1;
        }
        black_box(ep.tick(black_box(control)).expect("tick"));
    }
    let direction = if reverse { "reverse" } else { "forward" };
    println!("{ticks} ticks over {episodes} episodes of {scenario} / {vehicle} / {direction}");
}
