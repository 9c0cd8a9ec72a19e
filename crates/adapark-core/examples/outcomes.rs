//! Prints the outcome of every planner variant on every embedded scenario
//! for every preset, forward and reverse.
//!
//! `cargo run --release -p adapark-core --example outcomes [scenario]`

use std::sync::Arc;

use adapark_core::control::{PlannerConfig, PlannerVariant};
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::all_presets;
use adapark_core::world::{embedded, embedded_names};

fn main() {
    let only: Option<String> = std::env::args().nth(1);
    let brief = std::env::var("BRIEF").is_ok();
    for name in embedded_names() {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let scenario = Arc::new(embedded(name).expect("embedded scenario"));
        for reverse in [false, true] {
            println!("== {name} {}", if reverse { "reverse" } else { "forward" });
            for v in all_presets() {
                let mut line = format!("{:12}", v.name);
                for variant in [
                    PlannerVariant::Static,
                    PlannerVariant::DimensionAware,
                    PlannerVariant::Adaptive,
                ] {
                    let config = EpisodeConfig {
                        reverse,
                        planner: PlannerConfig {
                            ..PlannerConfig::variant(variant)
                        },
                        ..Default::default()
                    };
                    let mut ep =
                        Episode::new(Arc::clone(&scenario), v.clone(), config, 0).expect("episode");
                    ep.run_to_end().expect("tick");
                    let m = &ep.metrics;
                    if brief {
                        line += match (ep.outcome, m.stalled) {
                            (Outcome::Parked, _) => " P",
                            (Outcome::Collision, _) => " C",
                            (_, true) => " s",
                            _ => " T",
                        };
                        continue;
                    }
                    line += &format!(
                        " | {:>15} {:9} t{:4} clr{:5.2} k[{:.2} {:.2} {:.2}]{}",
                        format!("{variant:?}"),
                        ep.outcome.as_str(),
                        m.steps,
                        m.min_clearance_m,
                        m.final_k[0],
                        m.final_k[1],
                        m.final_k[2],
                        if m.stalled { " stalled" } else { "" }
                    );
                }
                println!("{line}");
            }
        }
    }
}
