//! The parking tables of docs/parking.md: parked share, gear changes
//! (median and 90th percentile), median time to park, least clearance and
//! every failure by phase and cause, for every preset and for random sizes
//! (L 3.4-6.2 m, W 1.55-2.3 m), forward and reverse, with the adaptive
//! planner.
//!
//! `cargo run --release -p adapark-core --example parking -- KIND [SEEDS] [SIZES]`
//!
//! KIND is one of
//! - `open`: obstacle-free generated scenes, the slot open to the road's end;
//! - `bounded`: obstacle-free, a parked car behind and one ahead, rows split
//!   into tight slots (L + 1.0 m to 1.4 L) and the rest (1.4 L to 2 L);
//! - `tight`: as `bounded`, every slot tight;
//! - `beyond`: obstacle-free bounded slots of exactly L + 0.5, 0.7 and 0.9 m;
//! - `obstacles`: the generator's defaults (and with `PARKED=P` parked cars
//!   with probability P);
//! - `held-out`: the bench's held-out generator (docs/bench; `PARKED=P` as
//!   above).
//!
//! Defaults: 200 seeds per car, 100 random sizes (each over the same seeds).
//! `FIRST_SEED=S` starts the seeds at S; `DETAIL=1` prints the failing seeds.

use std::collections::BTreeMap;
use std::sync::Arc;

use adapark_core::batch::Batch;
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::{all_presets, VehicleSpec};
use adapark_core::world::{GeneratorConfig, Scenario};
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

#[derive(Default)]
struct Tally {
    runs: usize,
    parked: usize,
    gears: Vec<f64>,
    times: Vec<f64>,
    clearances: Vec<f64>,
    plans: Vec<f64>,
    failures: BTreeMap<String, usize>,
    failed: Vec<String>,
}

impl Tally {
    fn add(&mut self, other: Tally) {
        self.runs += other.runs;
        self.parked += other.parked;
        self.gears.extend(other.gears);
        self.times.extend(other.times);
        self.clearances.extend(other.clearances);
        self.plans.extend(other.plans);
        for (k, v) in other.failures {
            *self.failures.entry(k).or_default() += v;
        }
        self.failed.extend(other.failed);
    }

    fn sort(&mut self) {
        for v in [
            &mut self.gears,
            &mut self.times,
            &mut self.clearances,
            &mut self.plans,
        ] {
            v.sort_by(f64::total_cmp);
        }
    }
}

fn run(scenarios: &[(u64, Arc<Scenario>)], v: &VehicleSpec, reverse: bool) -> Tally {
    let config = EpisodeConfig {
        reverse,
        ..Default::default()
    };
    let lanes: Vec<Episode> = scenarios
        .iter()
        .map(|(seed, sc)| {
            Episode::new(Arc::clone(sc), v.clone(), config.clone(), *seed)
                .expect("generated scenarios start clear")
        })
        .collect();
    let mut batch = Batch::new(lanes);
    batch.run_to_end();
    let mut t = Tally {
        runs: batch.lanes.len(),
        ..Default::default()
    };
    for ((seed, _), l) in scenarios.iter().zip(&batch.lanes) {
        let m = &l.metrics;
        t.plans.push(f64::from(m.plans));
        if l.outcome == Outcome::Parked {
            t.parked += 1;
            t.gears.push(f64::from(m.gear_changes));
            t.times.push(m.time_to_park_s.unwrap_or(f64::NAN));
            t.clearances.push(m.min_clearance_m);
        } else {
            let key = format!(
                "{} {}",
                m.failure_phase.as_deref().unwrap_or("?"),
                m.failure_cause.as_deref().unwrap_or("?")
            );
            *t.failures.entry(key.clone()).or_default() += 1;
            t.failed.push(format!("{} {seed} {key}", v.name));
        }
    }
    t
}

fn header() {
    println!(
        "| car | direction | runs | parked | gear changes median / p90 | time to park median | least clearance min / median | plans median / p99 | failures (phase cause: count) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
}

fn row(name: &str, dir: &str, t: &mut Tally) {
    t.sort();
    let failures: Vec<String> = t
        .failures
        .iter()
        .map(|(k, v)| format!("{k}: {v}"))
        .collect();
    // Measures of parked episodes only: "-" where none parked.
    let parked = |v: String| if t.parked == 0 { "-".to_string() } else { v };
    println!(
        "| {name} | {dir} | {} | {:.1} % | {} | {} | {} | {} / {} | {} |",
        t.runs,
        100.0 * t.parked as f64 / t.runs.max(1) as f64,
        parked(format!(
            "{} / {}",
            quantile(&t.gears, 0.5),
            quantile(&t.gears, 0.9)
        )),
        parked(format!("{:.1} s", quantile(&t.times, 0.5))),
        parked(format!(
            "{:.3} / {:.3} m",
            t.clearances.first().copied().unwrap_or(f64::NAN),
            quantile(&t.clearances, 0.5)
        )),
        quantile(&t.plans, 0.5),
        quantile(&t.plans, 0.99),
        if failures.is_empty() {
            "-".to_string()
        } else {
            failures.join(", ")
        }
    );
    if std::env::var("DETAIL").is_ok() {
        for f in &t.failed {
            eprintln!("{dir} {f}");
        }
    }
}

/// The bench's held-out generator (`HELD_OUT_GENERATOR` of
/// python/adapark/bench/suites.py).
fn held_out() -> GeneratorConfig {
    GeneratorConfig {
        obstacle_count: [2, 3],
        obstacle_length_m: [0.6, 1.5],
        corridor_width_m: 2.8,
        start_y_offset_m: [-0.4, 0.4],
        ..Default::default()
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(String::as_str).unwrap_or("open");
    let seeds: u64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(200);
    let sizes: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(100);
    let first: u64 = std::env::var("FIRST_SEED")
        .map(|t| t.parse().expect("FIRST_SEED is an unsigned integer"))
        .unwrap_or(0);
    let parked: f64 = std::env::var("PARKED")
        .map(|t| t.parse().expect("PARKED is a probability"))
        .unwrap_or(0.0);
    let mut generator = GeneratorConfig::default();
    // Each entry: a class name and the generator of its scenes.
    let classes: Vec<(String, GeneratorConfig)> = match kind {
        "open" => {
            generator.obstacle_count = [0, 0];
            vec![("open road".into(), generator)]
        }
        "bounded" => {
            generator.obstacle_count = [0, 0];
            generator.parked_cars_probability = 1.0;
            vec![("bounded".into(), generator)]
        }
        "tight" => {
            generator.obstacle_count = [0, 0];
            generator.parked_cars_probability = 1.0;
            generator.bounded_slot_roomy_factor = 1.4;
            vec![("tight bounded (L + 1.0 m to 1.4 L)".into(), generator)]
        }
        "beyond" => [0.5, 0.7, 0.9]
            .iter()
            .map(|&extra| {
                let g = GeneratorConfig {
                    obstacle_count: [0, 0],
                    parked_cars_probability: 1.0,
                    bounded_slot_tight_m: extra,
                    bounded_slot_roomy_factor: 1.0,
                    ..GeneratorConfig::default()
                };
                (format!("L + {extra} m"), g)
            })
            .collect(),
        "obstacles" => {
            generator.parked_cars_probability = parked;
            vec![("generator defaults".into(), generator)]
        }
        "held-out" => {
            let mut g = held_out();
            g.parked_cars_probability = parked;
            vec![("held-out".into(), g)]
        }
        other => {
            panic!("unknown KIND {other}: open, bounded, tight, beyond, obstacles or held-out")
        }
    };
    let mut rng = Pcg64Mcg::seed_from_u64(13);
    let random: Vec<VehicleSpec> = (0..sizes)
        .map(|_| {
            let l = rng.random_range(3.4..=6.2);
            let w = rng.random_range(1.55..=2.3);
            VehicleSpec::from_length_width(l, w).expect("sizes in range")
        })
        .collect();
    for (class, generator) in &classes {
        println!("\n{class}, seeds {first}..{}:\n", first + seeds);
        header();
        // Scenes sized for the car: a bounded slot depends on L.
        let scenes = |v: &VehicleSpec| -> Vec<(u64, Arc<Scenario>, bool)> {
            (first..first + seeds)
                .map(|s| {
                    let sc = generator.generate_for(s, v.length_m).expect("scenario");
                    let tight = sc.slot.length_m() < 1.4 * v.length_m;
                    (s, Arc::new(sc), tight)
                })
                .collect()
        };
        let split = kind == "bounded";
        for reverse in [false, true] {
            let dir = if reverse { "reverse" } else { "forward" };
            let mut groups: Vec<(String, Vec<VehicleSpec>)> = all_presets()
                .into_iter()
                .map(|v| (v.name.clone(), vec![v]))
                .collect();
            if sizes > 0 {
                groups.push((format!("{sizes} random sizes"), random.clone()));
            }
            for (name, cars) in &groups {
                let (mut tight, mut roomy) = (Tally::default(), Tally::default());
                for v in cars {
                    let all = scenes(v);
                    let pick = |want: bool| -> Vec<(u64, Arc<Scenario>)> {
                        all.iter()
                            .filter(|(_, _, t)| !split || *t == want)
                            .map(|(s, sc, _)| (*s, Arc::clone(sc)))
                            .collect()
                    };
                    tight.add(run(&pick(true), v, reverse));
                    if split {
                        roomy.add(run(&pick(false), v, reverse));
                    }
                }
                if split {
                    row(&format!("{name}, L + 1.0 m to 1.4 L"), dir, &mut tight);
                    row(&format!("{name}, 1.4 L to 2 L"), dir, &mut roomy);
                } else {
                    row(name, dir, &mut tight);
                }
            }
        }
    }
}
