//! Hashes every tick of many episodes (embedded scenarios × presets ×
//! planner variants × direction, generated scenarios with and without
//! sensor noise, agent η and ΔK inputs, direct control): pose, steering,
//! speed, readings, groups, factors, mode, reward terms, observation and
//! the final metrics, bit for bit. Two builds that print the same hashes
//! simulate identically on these episodes; a speed-up that claims to be
//! exact is checked this way against the build before it.
//!
//! `cargo run --release -p adapark-core --example tick_hash [GENERATED]`
//! (GENERATED: number of generated scenarios, default 200)

use std::hash::Hasher;
use std::sync::Arc;

use adapark_core::control::{Adaptation, PlannerConfig, PlannerVariant};
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, OBS_SIZE};
use adapark_core::vehicle::all_presets;
use adapark_core::world::{embedded, embedded_names, GeneratorConfig, Scenario};

/// FNV-1a over 64-bit words: fixed across Rust releases.
struct Fnv(u64);

impl Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
}

fn put(h: &mut Fnv, values: &[f64]) {
    for v in values {
        h.write_u64(v.to_bits());
    }
}

/// Runs `ep` to its end with `control(tick)`, hashing every tick; returns
/// the number of ticks.
fn run(h: &mut Fnv, mut ep: Episode, control: impl Fn(u32) -> Control) -> u64 {
    let mut obs = [0f32; OBS_SIZE];
    while ep.outcome == Outcome::Running {
        let t = ep
            .tick(control(ep.ticks))
            .expect("tick of a running episode");
        put(
            h,
            &[
                ep.pose.x,
                ep.pose.y,
                ep.pose.heading,
                ep.steer_rad,
                ep.speed_m_s,
            ],
        );
        put(h, &ep.readings);
        put(h, &ep.groups);
        put(h, &ep.planner.factors.k);
        put(
            h,
            &[t.progress, t.clearance, t.time, t.success, t.collision],
        );
        h.write_u8(ep.mode as u8);
        ep.observe(&mut obs);
        for o in obs {
            h.write_u32(o.to_bits());
        }
    }
    let m = &ep.metrics;
    put(
        h,
        &[
            m.min_clearance_m,
            m.path_length_m,
            m.steering_effort_rad,
            m.final_position_error_m,
            m.final_heading_error_rad,
        ],
    );
    h.write_u8(ep.outcome as u8);
    h.write_u8(u8::from(m.stalled));
    h.write(m.collided_with.as_deref().unwrap_or("").as_bytes());
    u64::from(ep.ticks)
}

fn main() {
    let generated: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let variants = [
        PlannerVariant::Static,
        PlannerVariant::DimensionAware,
        PlannerVariant::Adaptive,
    ];
    let config = |variant, reverse| EpisodeConfig {
        reverse,
        planner: PlannerConfig::variant(variant),
        ..Default::default()
    };
    let planner = |_| Control::Planner(Adaptation::Configured);
    let mut total = Fnv(0xcbf2_9ce4_8422_2325);
    let mut ticks = 0u64;
    let report = |label: &str, h: Fnv, n: u64, total: &mut Fnv| {
        println!("{label:40} {:016x} {n:8} ticks", h.0);
        total.write_u64(h.0);
    };

    for name in embedded_names() {
        let scenario = Arc::new(embedded(name).expect("embedded scenario"));
        let mut h = Fnv(0xcbf2_9ce4_8422_2325);
        let mut n = 0;
        for v in all_presets() {
            for variant in variants {
                for reverse in [false, true] {
                    let ep = Episode::new(
                        Arc::clone(&scenario),
                        v.clone(),
                        config(variant, reverse),
                        0,
                    )
                    .expect("episode");
                    n += run(&mut h, ep, planner);
                }
            }
        }
        ticks += n;
        report(name, h, n, &mut total);
    }

    let generator = GeneratorConfig::default();
    let presets = all_presets();
    for noisy in [false, true] {
        let mut h = Fnv(0xcbf2_9ce4_8422_2325);
        let mut n = 0;
        for seed in 0..generated {
            let scenario: Arc<Scenario> =
                Arc::new(generator.generate(seed).expect("generated scenario"));
            let v = presets[seed as usize % presets.len()].clone();
            let mut c = config(variants[seed as usize % 3], seed % 2 == 1);
            if noisy {
                c.sensors.noise_std_m = 0.05;
                c.sensors.dropout_probability = 0.02;
            }
            let ep = Episode::new(scenario, v, c, seed).expect("episode");
            n += run(&mut h, ep, planner);
        }
        ticks += n;
        report(
            if noisy {
                "generated, noisy"
            } else {
                "generated"
            },
            h,
            n,
            &mut total,
        );
    }

    // Agent inputs on paper-static: varying η, ΔK and direct control.
    let scenario = Arc::new(embedded("paper-static").expect("embedded scenario"));
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    let mut n = 0;
    for v in all_presets() {
        for reverse in [false, true] {
            let c = config(PlannerVariant::Adaptive, reverse);
            let ep = Episode::new(Arc::clone(&scenario), v.clone(), c.clone(), 3).expect("episode");
            n += run(&mut h, ep, |t| {
                let e = 0.001 * f64::from(t % 7);
                Control::Planner(Adaptation::Eta([e, 2.0 * e, 0.5 * e]))
            });
            let ep = Episode::new(Arc::clone(&scenario), v.clone(), c.clone(), 4).expect("episode");
            n += run(&mut h, ep, |t| {
                let d = 0.01 * (f64::from(t % 11) - 5.0);
                Control::Planner(Adaptation::DeltaK([d, -d, 0.5 * d]))
            });
            let ep = Episode::new(Arc::clone(&scenario), v.clone(), c, 5).expect("episode");
            n += run(&mut h, ep, |t| {
                let x = f64::from(t % 40) / 20.0 - 1.0;
                Control::Direct {
                    steer: x,
                    speed: if reverse { -0.6 } else { 0.6 },
                }
            });
        }
    }
    ticks += n;
    report("agent inputs", h, n, &mut total);
    println!("{:40} {:016x} {ticks:8} ticks", "total", total.0);
}
