//! Long runs keep no memory: after thousands of episodes of generated
//! scenarios, batches and restarts, every byte they allocated is freed.
//! Counted with a global allocator (exact, unlike the process's RSS, which
//! `scripts/soak` reports).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};
use std::sync::Arc;

use adapark_core::batch::Batch;
use adapark_core::control::Adaptation;
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, SimError, OBS_SIZE};
use adapark_core::vehicle::VehicleSpec;
use adapark_core::world::GeneratorConfig;

/// Bytes allocated and not yet freed, by every thread.
static LIVE: AtomicIsize = AtomicIsize::new(0);

struct Counting;

// SAFETY: forwards to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_add(
            new_size as isize - layout.size() as isize,
            Ordering::Relaxed,
        );
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A batch of `n` generated episodes from `seed`, stepped `steps` times with
/// restarts of the lanes that end, then dropped.
fn run(seed: u64, n: usize, steps: usize) -> usize {
    let generator = GeneratorConfig {
        obstacle_count: [1, 3],
        appear_probability: 0.5,
        moving_probability: 0.3,
        ..GeneratorConfig::default()
    };
    let make = |s: u64| -> Option<Episode> {
        let scenario = Arc::new(generator.generate(s).expect("generate"));
        let l = 3.0 + (s % 30) as f64 * 0.1;
        let vehicle = VehicleSpec::from_length_width(l, 1.7).expect("vehicle");
        let config = EpisodeConfig {
            reverse: s % 2 == 0,
            max_ticks: 250,
            ..Default::default()
        };
        match Episode::new(scenario, vehicle, config, s) {
            Ok(ep) => Some(ep),
            Err(SimError::StartBlocked { .. }) => None,
            Err(e) => panic!("{e}"),
        }
    };
    let mut next = seed;
    let mut fresh = || loop {
        next += 1;
        if let Some(ep) = make(next) {
            return ep;
        }
    };
    let mut batch = Batch::new((0..n).map(|_| fresh()).collect());
    let mut obs = vec![0f32; n * OBS_SIZE];
    let mut out = vec![Default::default(); n];
    let mut episodes = n;
    for t in 0..steps {
        let eta = 0.001 * (t % 7) as f64;
        let controls = vec![Control::Planner(Adaptation::Eta([eta; 3])); n];
        batch.step(&controls, 1, &mut obs, &mut out).expect("step");
        for lane in &mut batch.lanes {
            if lane.outcome != Outcome::Running {
                *lane = fresh();
                episodes += 1;
            }
        }
    }
    episodes
}

#[test]
fn thousands_of_generated_episodes_leave_no_allocation_behind() {
    // The first run builds what lives for the process (the shared rule
    // base, rayon's pool and its threads).
    run(0, 70, 50);
    let baseline = LIVE.load(Ordering::SeqCst);
    let mut episodes = 0;
    for round in 1..=4 {
        episodes += run(round * 1_000_000, 70, 1000);
    }
    let after = LIVE.load(Ordering::SeqCst);
    assert!(episodes > 1000, "only {episodes} episodes");
    // The test harness's other threads may hold a few bytes meanwhile.
    assert!(
        (after - baseline).abs() < 4096,
        "{} bytes still allocated after {episodes} episodes",
        after - baseline
    );
}
