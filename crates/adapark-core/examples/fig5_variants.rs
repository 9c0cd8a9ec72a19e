//! Outcomes of `paper-static` with the road works changed: for each variant
//! (top edge y, length along the road, centre x, appearance x; the bottom
//! edge stays on the parking lane at y = 6.0 unless BOTTOM is set), the
//! i20 and the Range Rover, static / dimension-aware / adaptive, forward and
//! reverse: P parked, C collision, T timeout (s stalled), with the ticks.
//!
//! `cargo run --release -p adapark-core --example fig5_variants -- [TOP LEN CX APPEAR_X]...`
//! (groups of four numbers; none: the built-in list). `BOTTOM` sets the
//! bottom edge, `BASE` a scenario JSON other than `paper-static`, `UPPER`
//! the upper wall's y (default 12.0), `LANE` the lane line's y and the
//! start's (default 8.6); `SEEDS=n NOISE=sd` runs n seeds with Gaussian
//! sensor noise sd metres (default 0.01) and prints parked/collision/timeout
//! counts; `HALF_ANGLE` the sensors' beam half-angle in degrees.

use std::sync::Arc;

use adapark_core::control::{PlannerConfig, PlannerVariant};
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::preset;
use adapark_core::world::{load, Appearance, Scenario, ShapeSpec};

fn variant(base: &Scenario, top: f64, bottom: f64, len: f64, cx: f64, appear_x: f64) -> Scenario {
    let mut s = base.clone();
    let o = &mut s.obstacles[0];
    o.shape = ShapeSpec::Box {
        center: [cx, 0.5 * (top + bottom)],
        size: [len, top - bottom],
        angle_rad: 0.0,
    };
    o.appear = Appearance::WhenCarPasses { x_m: appear_x };
    // UPPER: the y of the upper wall's face (walls[1], default 12.0).
    if let Some(upper) = std::env::var("UPPER")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        s.walls[1].from[1] = upper;
        s.walls[1].to[1] = upper;
    }
    // LANE: the lane line's y (default 8.6); the start moves with it.
    if let Some(lane) = std::env::var("LANE")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        s.lane_y_m = lane;
        s.start.y_m = lane;
    }
    s
}

fn main() {
    let base =
        load(&std::env::var("BASE").unwrap_or_else(|_| "paper-static".into())).expect("scenario");
    let bottom: f64 = std::env::var("BOTTOM")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(6.0);
    let nums: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("number"))
        .collect();
    let list: Vec<[f64; 4]> = if nums.is_empty() {
        let mut v = Vec::new();
        for top in [7.9, 8.1, 8.3, 8.5, 8.7] {
            v.push([top, 0.8, 8.5, 3.0]);
        }
        v
    } else {
        nums.chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect()
    };
    // SEEDS=n NOISE=sd: n seeds with sensor noise sd (m); cells then read
    // parked/collision/timeout counts.
    let seeds: u64 = std::env::var("SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let noise: f64 = std::env::var("NOISE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.01);
    // HALF_ANGLE: the sensors' beam half-angle, degrees (default 15).
    let half_angle_deg: Option<f64> = std::env::var("HALF_ANGLE")
        .ok()
        .and_then(|v| v.parse().ok());
    let lane_edge = base.slot.kerb_y_m + base.slot.depth_m;
    println!(
        "{:>5} {:>4} {:>4} {:>4} {:>5} | {:<28} | {:<28} || {:<28} | {:<28}",
        "top",
        "into",
        "len",
        "cx",
        "app",
        "fwd i20 st/dim/ad",
        "fwd RR st/dim/ad",
        "rev i20 st/dim/ad",
        "rev RR st/dim/ad"
    );
    for [top, len, cx, appear_x] in list {
        let sc = Arc::new(variant(&base, top, bottom, len, cx, appear_x));
        let mut line = format!(
            "{:5.2} {:4.2} {:4.2} {:4.2} {:5.2} |",
            top,
            top - lane_edge,
            len,
            cx,
            appear_x
        );
        for reverse in [false, true] {
            for v in ["i20", "range-rover"] {
                let mut cell = String::new();
                for pv in [
                    PlannerVariant::Static,
                    PlannerVariant::DimensionAware,
                    PlannerVariant::Adaptive,
                ] {
                    let mut config = EpisodeConfig {
                        reverse,
                        planner: PlannerConfig::variant(pv),
                        ..Default::default()
                    };
                    if let Some(deg) = half_angle_deg {
                        config.sensors.half_angle_rad = deg.to_radians();
                    }
                    if seeds > 0 {
                        config.sensors.noise_std_m = noise;
                        let (mut p, mut c, mut t) = (0, 0, 0);
                        for seed in 0..seeds {
                            let mut ep = Episode::new(
                                Arc::clone(&sc),
                                preset(v).unwrap(),
                                config.clone(),
                                seed,
                            )
                            .expect("episode");
                            ep.run_to_end().expect("tick");
                            match ep.outcome {
                                Outcome::Parked => p += 1,
                                Outcome::Collision => c += 1,
                                _ => t += 1,
                            }
                        }
                        cell += &format!(" {:>8}", format!("{p}/{c}/{t}"));
                        continue;
                    }
                    let s = match Episode::new(Arc::clone(&sc), preset(v).unwrap(), config, 0) {
                        Ok(mut ep) => {
                            ep.run_to_end().expect("tick");
                            let o = match (ep.outcome, ep.metrics.stalled) {
                                (Outcome::Parked, _) => "P",
                                (Outcome::Collision, _) => "C",
                                (_, true) => "s",
                                _ => "T",
                            };
                            format!("{o}{}", ep.ticks)
                        }
                        Err(_) => "start!".into(),
                    };
                    cell += &format!("{s:>9}");
                }
                line += &format!(" {cell} |");
            }
            line += "|";
        }
        println!("{line}");
    }
}
