//! Criterion benchmarks of the simulation core.
//!
//! * `tick/<scenario>/<vehicle>`: one `Episode::tick` under the planner
//!   (12 sensors, decision module and both fuzzy controllers) on the embedded
//!   `paper-static` and `empty` scenarios. Episodes end after a few hundred
//!   ticks; finished episodes are replaced by a clone of a fresh one outside
//!   the timed region, and the episode carries over between samples so that
//!   every sample sees ticks from all phases of an episode.
//! * `batch/run_to_end`: `Batch::run_to_end` of 256 random scenarios (seeds
//!   0..256, i20); throughput in ticks executed.
//! * `batch/step/<lanes>`: one `Batch::step` of 256 and of 1024 lanes by one
//!   tick; finished lanes are restarted outside the timed region; throughput
//!   in lane-ticks.
//! * `episode/new` and `episode/reseeded`: starting an episode of the i20
//!   on `paper-static` with `Episode::new` and by copying a fresh template
//!   (`Episode::reseeded`, what the vector envs do on a restart).
//!
//! `cargo bench -p adapark-core --bench tick`

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use adapark_core::batch::{Batch, LaneStep};
use adapark_core::control::Adaptation;
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, OBS_SIZE};
use adapark_core::vehicle::{preset, VehicleSpec};
use adapark_core::world::{embedded, GeneratorConfig, Scenario};
use criterion::{
    criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode, Throughput,
};

/// Lane counts of the `batch/step` benchmark.
const LANES: [usize; 2] = [256, 1024];

/// The planner with its default adaptation input, as `Batch::run_to_end` uses.
fn planner() -> Control {
    Control::Planner(Adaptation::default())
}

fn vehicle(name: &str) -> VehicleSpec {
    preset(name).expect("vehicle preset is embedded")
}

fn episode(scenario: Scenario, vehicle: VehicleSpec, seed: u64) -> Episode {
    Episode::new(Arc::new(scenario), vehicle, EpisodeConfig::default(), seed)
        .expect("episode of an embedded preset starts")
}

/// Runs `iters` planner ticks on `ep`, restarting it from `fresh` whenever it
/// ends; only the ticks themselves are timed (one timer pair per episode
/// segment, not per tick).
fn timed_ticks(ep: &mut Episode, fresh: &Episode, iters: u64) -> Duration {
    let mut total = Duration::ZERO;
    let control = planner();
    let mut done = 0u64;
    let mut errors = 0u64;
    while done < iters {
        if ep.outcome != Outcome::Running {
            *ep = fresh.clone();
        }
        let start = Instant::now();
        while done < iters && ep.outcome == Outcome::Running {
            if black_box(ep.tick(black_box(control))).is_err() {
                errors += 1;
            }
            done += 1;
        }
        total += start.elapsed();
    }
    assert_eq!(errors, 0, "a tick of a running episode failed");
    total
}

fn bench_tick(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    group.throughput(Throughput::Elements(1));
    for scenario in ["paper-static", "empty"] {
        for car in ["range-rover", "i20"] {
            let s = embedded(scenario).expect("scenario is embedded");
            let fresh = episode(s, vehicle(car), 0);
            let mut ep = fresh.clone();
            group.bench_function(BenchmarkId::new(scenario, car), |b| {
                b.iter_custom(|iters| timed_ticks(&mut ep, &fresh, iters));
            });
        }
    }
    group.finish();
}

/// Episodes of i20 on the random scenarios of seeds `0..n`.
fn random_lanes(n: u64) -> Vec<Episode> {
    let generator = GeneratorConfig::default();
    (0..n)
        .map(|seed| {
            let s = generator
                .generate(seed)
                .expect("default generator makes a valid scenario");
            episode(s, vehicle("i20"), seed)
        })
        .collect()
}

fn bench_batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("batch");

    // run_to_end: the number of ticks is fixed by the seeds, so count it once.
    let fresh = Batch::new(random_lanes(256));
    let mut probe = fresh.clone();
    probe.run_to_end();
    let total_ticks: u64 = probe.lanes.iter().map(|l| u64::from(l.ticks)).sum();
    drop(probe);
    eprintln!(
        "batch/run_to_end: {total_ticks} ticks over {} episodes",
        fresh.len()
    );
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    group.throughput(Throughput::Elements(total_ticks));
    group.bench_function("run_to_end", |b| {
        b.iter_batched(
            || fresh.clone(),
            |mut batch| {
                batch.run_to_end();
                batch
            },
            BatchSize::PerIteration,
        );
    });

    // step: one tick of every lane; finished lanes restart untimed.
    group.sampling_mode(SamplingMode::Auto);
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(5));
    for lanes in LANES {
        let fresh_lanes = random_lanes(lanes as u64);
        let mut batch = Batch::new(fresh_lanes.clone());
        let controls = vec![planner(); lanes];
        let mut obs = vec![0f32; lanes * OBS_SIZE];
        let mut out = vec![LaneStep::default(); lanes];
        group.throughput(Throughput::Elements(lanes as u64));
        group.bench_function(BenchmarkId::new("step", lanes), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut errors = 0u64;
                for _ in 0..iters {
                    for (lane, fresh) in batch.lanes.iter_mut().zip(&fresh_lanes) {
                        if lane.outcome != Outcome::Running {
                            *lane = fresh.clone();
                        }
                    }
                    let start = Instant::now();
                    if black_box(batch.step(black_box(&controls), 1, &mut obs, &mut out)).is_err() {
                        errors += 1;
                    }
                    total += start.elapsed();
                    black_box((&obs, &out));
                }
                assert_eq!(errors, 0, "a step of running lanes failed");
                total
            });
        });
    }
    group.finish();
}

fn bench_episode(c: &mut Criterion) {
    let mut group = c.benchmark_group("episode");
    let scenario = Arc::new(embedded("paper-static").expect("scenario is embedded"));
    let car = vehicle("i20");
    let template = Episode::new(
        Arc::clone(&scenario),
        car.clone(),
        EpisodeConfig::default(),
        0,
    )
    .expect("episode of an embedded preset starts");
    let mut seed = 0u64;
    group.bench_function("new", |b| {
        b.iter(|| {
            seed += 1;
            Episode::new(
                Arc::clone(&scenario),
                car.clone(),
                EpisodeConfig::default(),
                black_box(seed),
            )
            .expect("episode starts")
        });
    });
    group.bench_function("reseeded", |b| {
        b.iter(|| {
            seed += 1;
            template
                .reseeded(black_box(seed))
                .expect("a fresh episode is a template")
        });
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    targets = bench_tick, bench_batch, bench_episode
}
criterion_main!(benches);
