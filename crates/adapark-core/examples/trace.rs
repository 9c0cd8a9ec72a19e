//! Prints the trace of one episode.
//!
//! `cargo run --release -p adapark-core --example trace -- SCENARIO VEHICLE VARIANT [forward|reverse] [ETA]`
//! (VEHICLE: a preset's name or `custom-LxW`, metres)
//! (SCENARIO: an embedded name, a JSON path, or `random-SEED` for a generated one;
//! `GENERATOR` a GeneratorConfig JSON for the generated ones)

use std::sync::Arc;

use adapark_core::control::{PlannerConfig, PlannerVariant};
use adapark_core::sim::{Episode, EpisodeConfig};
use adapark_core::vehicle::preset;
use adapark_core::world::{load, GeneratorConfig};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(String::as_str).unwrap_or("paper-static");
    // `random-SEED` is the generated scenario of that seed.
    // A preset's name, or `custom-LxW` (the sizes the `parking` example prints).
    let vehicle_name = args.get(2).map(String::as_str).unwrap_or("i20");
    let vehicle = match vehicle_name
        .strip_prefix("custom-")
        .and_then(|size| size.split_once('x'))
    {
        Some((l, w)) => adapark_core::vehicle::VehicleSpec::from_length_width(
            l.parse().expect("custom-LxW: L in metres"),
            w.parse().expect("custom-LxW: W in metres"),
        )
        .expect("custom vehicle"),
        None => preset(vehicle_name).expect("vehicle"),
    };
    // GENERATOR: a GeneratorConfig JSON for `random-SEED` (default: the
    // defaults); a bounded slot is sized for this vehicle.
    let generator: GeneratorConfig = match std::env::var("GENERATOR") {
        Ok(text) => serde_json::from_str(&text).expect("GENERATOR is a GeneratorConfig JSON"),
        Err(_) => GeneratorConfig::default(),
    };
    let scenario = Arc::new(match name.strip_prefix("random-").map(str::parse::<u64>) {
        Some(Ok(seed)) => generator
            .generate_for(seed, vehicle.length_m)
            .expect("generated scenario"),
        _ => load(name).expect("scenario"),
    });
    let variant = match args.get(3).map(String::as_str).unwrap_or("adaptive") {
        "static" => PlannerVariant::Static,
        "dimension-aware" => PlannerVariant::DimensionAware,
        _ => PlannerVariant::Adaptive,
    };
    let reverse = args.get(4).is_some_and(|a| a == "reverse");
    let config = EpisodeConfig {
        reverse,
        record_trace: true,
        planner: PlannerConfig {
            eta: match args.get(5).and_then(|a| a.parse::<f64>().ok()) {
                Some(eta) => [eta; 3],
                None => PlannerConfig::default().eta,
            },
            ..PlannerConfig::variant(variant)
        },
        ..Default::default()
    };
    let mut ep = Episode::new(scenario, vehicle, config, 0).expect("episode");
    ep.run_to_end().expect("tick");
    for (i, r) in ep.trace.iter().enumerate() {
        if i % 5 == 0 || i + 1 == ep.trace.len() || std::env::var("ALL").is_ok() {
            println!(
                "t{:6.2} x{:6.2} y{:6.2} h{:6.1} st{:6.1} v{:5.2} d[{:4.2} {:4.2} {:4.2}] k[{:.2} {:.2} {:.2}] {:?}",
                r.time_s, r.x_m, r.y_m, r.heading_rad.to_degrees(), r.steer_rad.to_degrees(), r.speed_m_s,
                r.groups_m[0], r.groups_m[1], r.groups_m[2], r.k[0], r.k[1], r.k[2], r.mode
            );
        }
    }
    println!(
        "{} {:?} goal ({:.2},{:.2}) plans {}",
        ep.outcome.as_str(),
        ep.metrics,
        ep.planner.parking.goal.center_x,
        ep.planner.parking.goal.center_y,
        ep.planner.parking.plans
    );
}
