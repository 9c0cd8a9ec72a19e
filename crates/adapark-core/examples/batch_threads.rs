//! Thread scaling of `Batch::step`: the workload of `adapark speed`'s
//! native rows (`paper-static`, i20, η actions drawn uniformly in
//! [0, 5 × DEFAULT_ETA], one tick per step, ended lanes restarted from a
//! reseeded template) without Python, timed on rayon pools of 1 and of 2
//! threads interleaved in one process, so that a load that comes and goes
//! on a shared machine hits both alike. Also prints the memory of a lane
//! and the heap allocations per step, counted by a wrapping allocator.
//!
//! `cargo run --release -p adapark-core --example batch_threads -- [LANES] [STEPS] [REPS]`
//! (defaults 1024, 400, 7)

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use adapark_core::batch::{Batch, LaneStep};
use adapark_core::control::{Adaptation, DEFAULT_ETA};
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, OBS_SIZE};
use adapark_core::vehicle::preset;
use adapark_core::world::embedded;

/// The system allocator, counting calls and live bytes.
struct Counting;

static ALLOCS: AtomicU64 = AtomicU64::new(0);
static LIVE: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is forwarded to `System` unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        LIVE.fetch_add(layout.size() as u64, Ordering::Relaxed);
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as u64, Ordering::Relaxed);
        // SAFETY: forwarded with the caller's pointer and layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        LIVE.fetch_add(new_size as u64, Ordering::Relaxed);
        LIVE.fetch_sub(layout.size() as u64, Ordering::Relaxed);
        // SAFETY: forwarded with the caller's arguments.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A deterministic stream of uniform numbers in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
}

/// One run of the workload: lanes, action pool, output buffers and the
/// seed counter of restarts.
struct Run {
    batch: Batch,
    template: Episode,
    pool: Vec<Vec<Control>>,
    obs: Vec<f32>,
    out: Vec<LaneStep>,
    skip: Vec<bool>,
    next_seed: u64,
}

impl Run {
    fn new(lanes: usize) -> Run {
        let template = Episode::new(
            Arc::new(embedded("paper-static").expect("embedded scenario")),
            preset("i20").expect("vehicle preset"),
            EpisodeConfig::default(),
            0,
        )
        .expect("episode starts");
        let batch = Batch::new(
            (0..lanes as u64)
                .map(|s| template.reseeded(s).expect("template"))
                .collect(),
        );
        let mut rng = Lcg(1);
        let high = 5.0 * DEFAULT_ETA;
        let pool = (0..64)
            .map(|_| {
                (0..lanes)
                    .map(|_| {
                        Control::Planner(Adaptation::Eta([
                            rng.next() * high,
                            rng.next() * high,
                            rng.next() * high,
                        ]))
                    })
                    .collect()
            })
            .collect();
        Run {
            batch,
            template,
            pool,
            obs: vec![0.0; lanes * OBS_SIZE],
            out: vec![LaneStep::default(); lanes],
            skip: vec![false; lanes],
            next_seed: lanes as u64,
        }
    }

    /// `steps` steps on `pool`; returns the seconds inside `Batch::step`.
    fn steps(&mut self, pool: &rayon::ThreadPool, steps: usize, k0: usize) -> f64 {
        let mut inside = 0.0;
        for k in 0..steps {
            let controls = &self.pool[(k0 + k) % self.pool.len()];
            let start = Instant::now();
            let (batch, obs, out, skip) =
                (&mut self.batch, &mut self.obs, &mut self.out, &self.skip);
            pool.install(|| batch.step_except(controls, 1, obs, out, skip))
                .expect("step");
            inside += start.elapsed().as_secs_f64();
            for (i, lane) in self.batch.lanes.iter_mut().enumerate() {
                if lane.outcome != Outcome::Running {
                    *lane = self.template.reseeded(self.next_seed).expect("template");
                    self.next_seed += 1;
                }
                self.skip[i] = false;
            }
        }
        inside
    }
}

/// CPU time run and time spent waiting for a CPU (runnable but not
/// running) summed over the threads of this process, seconds, from
/// `/proc/self/task/*/schedstat` (zeros where that is not readable).
fn sched_times() -> (f64, f64) {
    let mut run = 0u64;
    let mut wait = 0u64;
    if let Ok(tasks) = std::fs::read_dir("/proc/self/task") {
        for t in tasks.flatten() {
            if let Ok(s) = std::fs::read_to_string(t.path().join("schedstat")) {
                let mut f = s.split_whitespace().map(|x| x.parse::<u64>().unwrap_or(0));
                run += f.next().unwrap_or(0);
                wait += f.next().unwrap_or(0);
            }
        }
    }
    (run as f64 * 1e-9, wait as f64 * 1e-9)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `cache`: one thread, a small batch and a large one interleaved, each
/// stepped for the same number of lane-steps: the difference in CPU time
/// per lane-step is what the large batch's memory costs.
fn cache_mode(reps: usize) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let sizes = [32usize, 256, 1024, 4096];
    let mut runs: Vec<Run> = sizes.iter().map(|&n| Run::new(n)).collect();
    let total = 131_072;
    let mut per: Vec<Vec<f64>> = vec![Vec::new(); sizes.len()];
    for r in 0..reps {
        for (k, run) in runs.iter_mut().enumerate() {
            let steps = total / sizes[k];
            let (c0, _) = sched_times();
            run.steps(&one, steps, r * steps);
            let (c1, _) = sched_times();
            per[k].push((c1 - c0) / total as f64);
        }
    }
    for (k, v) in per.iter_mut().enumerate() {
        println!(
            "{:5} lanes, 1 thread: median {:.3} us CPU per lane-step (min {:.3})",
            sizes[k],
            1e6 * median(v),
            1e6 * v[0]
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("cache") {
        cache_mode(args.get(2).and_then(|a| a.parse().ok()).unwrap_or(9));
        return;
    }
    let lanes: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1024);
    let steps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(400);
    let reps: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(7);

    let live0 = LIVE.load(Ordering::Relaxed);
    let mut run = Run::new(lanes);
    let live1 = LIVE.load(Ordering::Relaxed);
    println!(
        "Episode: {} bytes inline; lanes + action pool + buffers {} bytes live ({:.0} bytes a lane)",
        std::mem::size_of::<Episode>(),
        live1 - live0,
        (live1 - live0) as f64 / lanes as f64,
    );
    {
        let (a0, l0) = (ALLOCS.load(Ordering::Relaxed), LIVE.load(Ordering::Relaxed));
        let ep = run.template.reseeded(1).expect("template");
        let (a1, l1) = (ALLOCS.load(Ordering::Relaxed), LIVE.load(Ordering::Relaxed));
        let w = ep.world.clone();
        let l2 = LIVE.load(Ordering::Relaxed);
        let p = ep.planner.clone();
        let l3 = LIVE.load(Ordering::Relaxed);
        println!(
            "a restart (reseeded template): {} allocations, {} heap bytes (world {}, planner {}, {} bodies)",
            a1 - a0,
            l1 - l0,
            l2 - l1,
            l3 - l2,
            w.bodies.len()
        );
        drop((ep, w, p));
    }
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    // Warm-up, then allocations of a measured stretch (restarts included).
    run.steps(&two, steps, 0);
    let a0 = ALLOCS.load(Ordering::Relaxed);
    let restarts0 = run.next_seed;
    run.steps(&two, steps, 0);
    let allocs = ALLOCS.load(Ordering::Relaxed) - a0;
    let restarts = run.next_seed - restarts0;
    println!(
        "{allocs} allocations in {steps} steps of {lanes} lanes ({restarts} restarts, {:.2} per restart)",
        allocs as f64 / restarts.max(1) as f64
    );
    let (mut t1, mut t2) = (Vec::new(), Vec::new());
    let (mut c1, mut c2) = (Vec::new(), Vec::new());
    for r in 0..reps {
        let k0 = r * steps;
        for (pool, t, c) in [(&one, &mut t1, &mut c1), (&two, &mut t2, &mut c2)] {
            let (run0, wait0) = sched_times();
            let wall = run.steps(pool, steps, k0);
            let (run1, wait1) = sched_times();
            t.push(wall / steps as f64);
            c.push((run1 - run0) / steps as f64);
            print!(
                "rep {r}, {} thread(s): {:.3} ms/step wall, {:.3} ms CPU, {:.3} ms waiting for a CPU; ",
                pool.current_num_threads(),
                1e3 * wall / steps as f64,
                1e3 * (run1 - run0) / steps as f64,
                1e3 * (wait1 - wait0) / steps as f64,
            );
        }
        println!();
    }
    println!(
        "median CPU per step: 1 thread {:.3} ms, 2 threads {:.3} ms (includes spinning of idle workers)",
        1e3 * median(&mut c1),
        1e3 * median(&mut c2)
    );
    let (m1, m2) = (median(&mut t1), median(&mut t2));
    println!(
        "median: 1 thread {:.3} ms/step ({:.0} lane-steps/s), 2 threads {:.3} ms/step ({:.0} lane-steps/s), speed-up {:.2}",
        1e3 * m1,
        lanes as f64 / m1,
        1e3 * m2,
        lanes as f64 / m2,
        m1 / m2
    );
}
