//! Prints the approach of one episode tick by tick: the body centre, heading,
//! steering, mode and phase, d1..d3 against the avoidance thresholds
//! 1.25·Ri·Ki, the least distance of the footprint to the first obstacle
//! (the road works on `paper-static`) and to the upper wall, until the
//! car's trailing end is past that obstacle (then every tick to the end is
//! summarised on one line).
//!
//! `cargo run --release -p adapark-core --example approach_trace -- SCENARIO VEHICLE VARIANT [forward|reverse] [EVERY]`
//! (SCENARIO: an embedded name or a JSON path; VARIANT static,
//! dimension-aware or adaptive; EVERY: print every n-th tick, default 1,
//! and always the ticks where the mode or phase changes.)
//! `UPPER_WALL_Y` (default 12.0) is the y of the upper wall's face.

use std::sync::Arc;

use adapark_core::control::parking::Phase;
use adapark_core::control::{Mode, PlannerConfig, PlannerVariant};
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::preset;
use adapark_core::world::load;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::ConvexPolygon;

/// Distance between the car's footprint (its corners) and the parts of the
/// scenario's first obstacle, metres (0 when they touch), by parry.
fn obstacle_distance(ep: &Episode, corners: &[[f64; 2]; 4]) -> f64 {
    let points: Vec<Vector> = corners.iter().map(|p| Vector::new(p[0], p[1])).collect();
    let Some(footprint) = ConvexPolygon::from_convex_hull(&points) else {
        return f64::NAN;
    };
    ep.world
        .bodies
        .iter()
        .filter(|b| b.obstacle == Some(0) && b.active)
        .filter_map(|b| {
            query::distance(&Pose::identity(), &footprint, &b.pose(), b.parry.as_ref()).ok()
        })
        .map(|d| d.distance)
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(String::as_str).unwrap_or("paper-static");
    let vehicle =
        preset(args.get(2).map(String::as_str).unwrap_or("range-rover")).expect("vehicle");
    let variant = match args.get(3).map(String::as_str).unwrap_or("static") {
        "static" => PlannerVariant::Static,
        "dimension-aware" => PlannerVariant::DimensionAware,
        _ => PlannerVariant::Adaptive,
    };
    let reverse = args.get(4).is_some_and(|a| a == "reverse");
    let every: usize = args.get(5).and_then(|a| a.parse().ok()).unwrap_or(1);
    let upper_y: f64 = std::env::var("UPPER_WALL_Y")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12.0);
    let scenario = Arc::new(load(name).expect("scenario"));
    let config = EpisodeConfig {
        reverse,
        planner: PlannerConfig::variant(variant),
        ..Default::default()
    };
    let mut ep = Episode::new(scenario, vehicle, config, 0).expect("episode");
    let (obs_x_min, obs_x_max) = ep
        .world
        .bodies
        .iter()
        .filter(|b| b.obstacle == Some(0))
        .map(|b| b.shape.bounding_box())
        .fold((f64::MAX, f64::MIN), |(lo, hi), bb| {
            (lo.min(bb[0]), hi.max(bb[2]))
        });
    let radii = ep.planner.radii;
    let factor = ep.planner.config.avoid_threshold_factor;
    println!(
        "# {} {:?} {} R=[{:.3} {:.3} {:.3}] avoid thresholds 1.25*R*K; goal ({:.2},{:.2}) G threshold {:.2}; obstacle x [{:.2},{:.2}]",
        ep.vehicle.name,
        variant,
        if reverse { "reverse" } else { "forward" },
        radii[0],
        radii[1],
        radii[2],
        ep.planner.parking.goal.center_x,
        ep.planner.parking.goal.center_y,
        ep.planner.goal_threshold_m(),
        obs_x_min,
        obs_x_max
    );
    println!(
        "{:>4} {:>5} {:>6} {:>6} {:>6} {:>6} {:>5} {:>8} {:>4} {:>5} {:>5} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6} {:>6} {:>5}",
        "tick", "t_s", "x", "y", "hd", "steer", "v", "mode", "ph", "d1", "d2", "d3", "th1", "th2", "th3", "obst", "upper", "clear", "G"
    );
    let mut min_obst = f64::INFINITY;
    let mut min_obst_pass = f64::INFINITY;
    let mut min_obst_pass_tick = 0;
    let mut min_obst_tick = 0;
    let mut min_upper = f64::INFINITY;
    let mut min_upper_tick = 0;
    let mut first_avoid: Option<u32> = None;
    let mut handover: Option<u32> = None;
    let mut prev = (Mode::Parking, Phase::Approach);
    let mut past = false;
    let mut max_y = f64::MIN;
    loop {
        let corners = ep.corners();
        let active = ep
            .world
            .bodies
            .iter()
            .any(|b| b.obstacle == Some(0) && b.active);
        let d_obst = if active {
            obstacle_distance(&ep, &corners)
        } else {
            f64::NAN
        };
        let top = corners.iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        let trailing_x = corners.iter().map(|p| p[0]).fold(f64::MAX, f64::min);
        let upper = upper_y - top;
        let phase = ep.planner.parking.phase;
        if active && d_obst < min_obst {
            min_obst = d_obst;
            min_obst_tick = ep.ticks;
        }
        if active && !past && d_obst < min_obst_pass {
            min_obst_pass = d_obst;
            min_obst_pass_tick = ep.ticks;
        }
        if !past && upper < min_upper {
            min_upper = upper;
            min_upper_tick = ep.ticks;
        }
        if !past {
            max_y = max_y.max(ep.center()[1]);
        }
        if ep.mode == Mode::Avoiding && first_avoid.is_none() {
            first_avoid = Some(ep.ticks);
        }
        if phase == Phase::Manoeuvre && handover.is_none() {
            handover = Some(ep.ticks);
        }
        let changed = (ep.mode, phase) != prev;
        prev = (ep.mode, phase);
        if !past && (ep.ticks as usize % every == 0 || changed || ep.outcome != Outcome::Running) {
            let th = ep.planner.scaled_radii().map(|r| r * factor);
            let c = ep.center();
            println!(
                "{:4} {:5.2} {:6.2} {:6.2} {:6.1} {:6.1} {:5.2} {:>8} {:>4} {:5.2} {:5.2} {:5.2} {:5.2} {:5.2} {:5.2} {:6.2} {:6.2} {:6.2} {:5.2}",
                ep.ticks,
                ep.time_s,
                c[0],
                c[1],
                ep.pose.heading.to_degrees(),
                ep.steer_rad.to_degrees(),
                ep.speed_m_s,
                format!("{:?}", ep.mode),
                match phase {
                    Phase::Approach => "appr",
                    Phase::Manoeuvre => "man",
                },
                ep.groups[0],
                ep.groups[1],
                ep.groups[2],
                th[0],
                th[1],
                th[2],
                d_obst,
                upper,
                ep.clearance(),
                ep.goal_distance()
            );
        }
        if !past && trailing_x > obs_x_max + 0.5 {
            past = true;
            println!("# trailing end past the obstacle at tick {}", ep.ticks);
        }
        if ep.outcome != Outcome::Running {
            break;
        }
        ep.tick(Control::Planner(Default::default())).expect("tick");
    }
    println!(
        "# outcome {} ticks {} collided_with {:?}; first avoiding tick {:?}, hand-over tick {:?}; least footprint-obstacle distance {:.3} m (tick {}), before past {:.3} m (tick {}); least upper-wall clearance before past {:.3} m (tick {}); highest centre y {:.2}; avoiding ticks {}; min clearance {:.3}; final K {:.2?}",
        ep.outcome.as_str(),
        ep.ticks,
        ep.metrics.collided_with,
        first_avoid,
        handover,
        min_obst,
        min_obst_tick,
        min_obst_pass,
        min_obst_pass_tick,
        min_upper,
        min_upper_tick,
        max_y,
        ep.metrics.avoiding_ticks,
        ep.metrics.min_clearance_m,
        ep.metrics.final_k
    );
}
