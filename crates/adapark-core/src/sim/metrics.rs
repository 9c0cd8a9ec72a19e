//! What an episode records.

use serde::{Deserialize, Serialize};

use crate::control::Mode;

/// Metrics of one episode (SI units).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Metrics {
    /// Control ticks done.
    pub steps: u32,
    /// Distance travelled by the rear axle, metres.
    pub path_length_m: f64,
    /// Smallest distance between the footprint and any wall or obstacle
    /// over the episode, metres (0 on a collision).
    pub min_clearance_m: f64,
    /// Distance from the final body centre to the goal, metres (set at the
    /// end).
    pub final_position_error_m: f64,
    /// Absolute final heading error, radians (set at the end).
    pub final_heading_error_rad: f64,
    /// Sum of the absolute steering changes, radians.
    pub steering_effort_rad: f64,
    /// Ticks driven by the avoidance controller.
    pub avoiding_ticks: u32,
    /// K1, K2, K3 at the latest tick.
    pub final_k: [f64; 3],
    /// The manoeuvre was driven to its end and the car is not parked, with
    /// no correction left.
    pub stalled: bool,
    /// What the car hit, on a collision.
    pub collided_with: Option<String>,
    /// Direction changes: ticks whose speed's sign differs from the last
    /// non-zero speed's (each stop between a forward and a reverse move).
    pub gear_changes: u32,
    /// Time from the start to the parked stop, seconds (`None` unless
    /// parked).
    pub time_to_park_s: Option<f64>,
    /// Plans the manoeuvre made (found or not).
    pub plans: u32,
    /// Time of the hand-over from the approach to the manoeuvre, seconds
    /// (`None` while the approach lasts).
    pub handover_s: Option<f64>,
    /// Phase the episode ended in unparked: `"approach"` or `"manoeuvre"`
    /// (`None` when parked or running).
    pub failure_phase: Option<String>,
    /// Why the episode ended unparked: `"obstacle"`, `"parked_car"`,
    /// `"moving_obstacle"`, `"wall"` or `"kerb"` (collisions), `"no_plan"`,
    /// `"blocked"`, `"stalled"` or `"timeout"` (`None` when parked or
    /// running).
    pub failure_cause: Option<String>,
}

/// One tick of the trace (for plots of the path and of the factors).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Time, seconds.
    pub time_s: f64,
    /// Body-centre x, metres.
    pub x_m: f64,
    /// Body-centre y, metres.
    pub y_m: f64,
    /// Heading, radians.
    pub heading_rad: f64,
    /// Steering angle, radians.
    pub steer_rad: f64,
    /// Signed speed, metres per second.
    pub speed_m_s: f64,
    /// K1, K2, K3.
    pub k: [f64; 3],
    /// d1, d2, d3, metres.
    pub groups_m: [f64; 3],
    /// Controller in charge.
    pub mode: Mode,
}
