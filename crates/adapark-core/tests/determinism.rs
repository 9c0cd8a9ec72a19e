//! The same seed gives the same episode, bit for bit, alone or in a batch
//! with any number of threads.

use std::sync::Arc;

use adapark_core::batch::Batch;
use adapark_core::sim::{Episode, EpisodeConfig};
use adapark_core::vehicle::preset;
use adapark_core::world::GeneratorConfig;

fn noisy() -> EpisodeConfig {
    let mut c = EpisodeConfig::default();
    c.sensors.noise_std_m = 0.05;
    c.sensors.dropout_probability = 0.02;
    c.record_trace = true;
    c
}

fn episode(seed: u64) -> Episode {
    let sc = Arc::new(GeneratorConfig::default().generate(seed).unwrap());
    Episode::new(sc, preset("golf").unwrap(), noisy(), seed).unwrap()
}

fn finish(mut ep: Episode) -> Episode {
    ep.run_to_end().unwrap();
    ep
}

#[test]
fn same_seed_same_trace() {
    for seed in 0..5 {
        let a = finish(episode(seed));
        let b = finish(episode(seed));
        assert_eq!(a.trace, b.trace);
        assert_eq!(a.metrics, b.metrics);
    }
    assert_ne!(finish(episode(1)).trace, finish(episode(2)).trace);
}

#[test]
fn batch_lanes_match_single_episodes_whatever_the_thread_count() {
    let singles: Vec<Episode> = (0..70).map(|s| finish(episode(s))).collect();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut batch = Batch::new((0..70).map(episode).collect());
        pool.install(|| batch.run_to_end());
        for (lane, single) in batch.lanes.iter().zip(&singles) {
            assert_eq!(lane.trace, single.trace);
            assert_eq!(lane.outcome, single.outcome);
        }
    }
}
