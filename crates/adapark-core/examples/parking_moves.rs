//! Parking alone: parked share, gear changes (median and 90th percentile)
//! and median time to park of the adaptive planner on obstacle-free
//! generated scenes, for every preset and for random sizes, forward and
//! reverse, as a Markdown table.
//!
//! `cargo run --release -p adapark-core --example parking_moves [SEEDS] [SIZES]`
//! (defaults: 200 seeds per car, 100 random sizes with L 3.4-6.2 m and
//! W 1.55-2.3 m, each over the same seeds)
//!
//! `GENERATOR` takes a `GeneratorConfig` JSON (its `obstacle_count` is
//! forced to `[0, 0]` unless `OBSTACLES=1`); `DETAIL=1` prints the seeds of
//! the failures on stderr. With bounded slots (`parked_cars_probability`
//! above 0) each car gets scenarios sized for it and every row splits into
//! tight slots (shorter than 1.4 L) and the rest (issue 13's two targets).

use std::sync::Arc;

use adapark_core::batch::Batch;
use adapark_core::control::{ParkingMode, PlannerConfig};
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::{all_presets, VehicleSpec};
use adapark_core::world::GeneratorConfig;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The `q`-quantile (nearest rank) of sorted values.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i]
}

struct Tally {
    runs: usize,
    parked: usize,
    collisions: usize,
    gears: Vec<f64>,
    times: Vec<f64>,
}

fn run(
    scenarios: &[Arc<adapark_core::world::Scenario>],
    v: &VehicleSpec,
    reverse: bool,
) -> (Tally, Vec<String>) {
    let config = EpisodeConfig {
        reverse,
        planner: PlannerConfig {
            parking: ParkingMode::from_env().expect("PARKING"),
            ..PlannerConfig::default()
        },
        ..Default::default()
    };
    let lanes: Vec<Episode> = scenarios
        .iter()
        .enumerate()
        .map(|(i, sc)| {
            Episode::new(Arc::clone(sc), v.clone(), config.clone(), i as u64)
                .expect("generated scenarios start clear")
        })
        .collect();
    let mut batch = Batch::new(lanes);
    batch.run_to_end();
    let mut t = Tally {
        runs: batch.lanes.len(),
        parked: 0,
        collisions: 0,
        gears: Vec::new(),
        times: Vec::new(),
    };
    let mut failed = Vec::new();
    for (i, l) in batch.lanes.iter().enumerate() {
        t.gears.push(l.metrics.gear_changes as f64);
        match l.outcome {
            Outcome::Parked => {
                t.parked += 1;
                t.times.push(l.metrics.time_to_park_s.unwrap_or(f64::NAN));
            }
            o => {
                if o == Outcome::Collision {
                    t.collisions += 1;
                }
                failed.push(format!("{i}:{}", o.as_str()));
            }
        }
    }
    t.gears.sort_by(f64::total_cmp);
    t.times.sort_by(f64::total_cmp);
    (t, failed)
}

fn row(name: &str, dir: &str, t: &Tally) {
    println!(
        "| {name} | {dir} | {} | {:.1}% | {:.1}% | {} | {} | {:.1} s |",
        t.runs,
        100.0 * t.parked as f64 / t.runs as f64,
        100.0 * t.collisions as f64 / t.runs as f64,
        quantile(&t.gears, 0.5),
        quantile(&t.gears, 0.9),
        quantile(&t.times, 0.5)
    );
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let sizes: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let mut generator: GeneratorConfig = match std::env::var("GENERATOR") {
        Ok(text) => serde_json::from_str(&text).expect("GENERATOR is a GeneratorConfig JSON"),
        Err(_) => GeneratorConfig::default(),
    };
    if std::env::var("OBSTACLES").is_err() {
        generator.obstacle_count = [0, 0];
    }
    let detail = std::env::var("DETAIL").is_ok();
    let scenarios: Vec<_> = (0..seeds)
        .map(|s| Arc::new(generator.generate(s).expect("generated scenario")))
        .collect();
    println!("| car | direction | runs | parked | collision | gear changes median | p90 | median time to park |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut rng = Pcg64Mcg::seed_from_u64(13);
    let random: Vec<VehicleSpec> = (0..sizes)
        .map(|_| {
            let l = rng.random_range(3.4..=6.2);
            let w = rng.random_range(1.55..=2.3);
            VehicleSpec::from_length_width(l, w).expect("sizes in range")
        })
        .collect();
    let bounded = generator.parked_cars_probability > 0.0;
    for reverse in [false, true] {
        let dir = if reverse { "reverse" } else { "forward" };
        for v in all_presets() {
            if bounded {
                // Scenarios sized for this car, split at 1.4 L.
                let (mut tight, mut roomy) = (Vec::new(), Vec::new());
                for s in 0..seeds {
                    let sc = Arc::new(
                        generator
                            .generate_for(s, v.length_m)
                            .expect("generated scenario"),
                    );
                    if sc.slot.length_m() < 1.4 * v.length_m {
                        tight.push(sc);
                    } else {
                        roomy.push(sc);
                    }
                }
                for (class, set) in [("tight < 1.4 L", &tight), (">= 1.4 L", &roomy)] {
                    if set.is_empty() {
                        continue;
                    }
                    let (t, failed) = run(set, &v, reverse);
                    row(&format!("{} ({class})", v.name), dir, &t);
                    if detail && !failed.is_empty() {
                        eprintln!("{} {class} {dir}: {}", v.name, failed.join(","));
                    }
                }
                continue;
            }
            let (t, failed) = run(&scenarios, &v, reverse);
            row(&v.name, dir, &t);
            if detail && !failed.is_empty() {
                eprintln!("{} {dir}: {}", v.name, failed.join(","));
            }
        }
        if sizes > 0 && !bounded {
            let mut all = Tally {
                runs: 0,
                parked: 0,
                collisions: 0,
                gears: Vec::new(),
                times: Vec::new(),
            };
            let mut worst: Option<(f64, String)> = None;
            for v in &random {
                let (t, failed) = run(&scenarios, v, reverse);
                let share = t.parked as f64 / t.runs as f64;
                if worst.as_ref().is_none_or(|w| share < w.0) {
                    worst = Some((share, v.name.clone()));
                }
                if detail && !failed.is_empty() {
                    eprintln!("{} {dir}: {}", v.name, failed.join(","));
                }
                all.runs += t.runs;
                all.parked += t.parked;
                all.collisions += t.collisions;
                all.gears.extend(t.gears);
                all.times.extend(t.times);
            }
            all.gears.sort_by(f64::total_cmp);
            all.times.sort_by(f64::total_cmp);
            row(&format!("{sizes} random sizes"), dir, &all);
            if let Some((share, name)) = worst {
                eprintln!(
                    "{dir}: least parked random size {name} at {:.1}%",
                    100.0 * share
                );
            }
        }
    }
}
