//! Runs the episodes of a held-out-like suite one after the other: a fixed
//! workload for callgrind, whose instruction count divided by the episodes
//! printed is the cost of an episode (the cost bound of docs/parking.md).
//!
//! `cargo run --release -p adapark-core --example episode_cost -- [EPISODES]`
//!
//! The bench's held-out generator (`HELD_OUT_GENERATOR` of
//! python/adapark/bench/suites.py) on seeds from 2,000,000, car sizes drawn
//! from its range (L 3.4-6.2 m, W 1.55-2.3 m), forward and reverse in turn,
//! the adaptive planner; `PARKED=P` adds parked cars with probability P.

use std::sync::Arc;

use adapark_core::sim::{Episode, EpisodeConfig};
use adapark_core::vehicle::VehicleSpec;
use adapark_core::world::GeneratorConfig;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let mut generator = GeneratorConfig {
        obstacle_count: [2, 3],
        obstacle_length_m: [0.6, 1.5],
        corridor_width_m: 2.8,
        start_y_offset_m: [-0.4, 0.4],
        ..GeneratorConfig::default()
    };
    if let Ok(p) = std::env::var("PARKED") {
        generator.parked_cars_probability = p.parse().expect("PARKED is a probability");
    }
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let (mut ticks, mut parked) = (0u64, 0u64);
    for k in 0..n {
        let v = VehicleSpec::from_length_width(
            rng.random_range(3.4..=6.2),
            rng.random_range(1.55..=2.3),
        )
        .expect("sizes in range");
        let seed = 2_000_000 + k;
        let sc = Arc::new(generator.generate_for(seed, v.length_m).expect("scenario"));
        let config = EpisodeConfig {
            reverse: k % 2 == 1,
            ..EpisodeConfig::default()
        };
        let mut ep = Episode::new(sc, v, config, seed).expect("episode");
        ep.run_to_end().expect("tick");
        ticks += u64::from(ep.ticks);
        parked += u64::from(ep.outcome == adapark_core::sim::Outcome::Parked);
    }
    println!("{n} episodes, {ticks} ticks, {parked} parked");
}
