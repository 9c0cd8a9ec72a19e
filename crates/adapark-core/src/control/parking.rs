//! The parking controller (φ1): parallel parking into the slot, forward or
//! reverse.
//!
//! The authors' parking controller comes from their earlier hybrid system
//! and is not printed. Ours is geometric and reactive, so that it can take
//! over again wherever obstacle avoidance leaves the car: pure pursuit of a
//! reference line for the leading axle (the rear axle — the reference point
//! of the kinematic model) that runs along the lane and steps down to the
//! goal line inside the slot at `step_x`, chosen so that the descent ends at
//! the goal. Speed is the cruise speed, tapering to a creep on the last
//! metres, and the car stops at the goal.

use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::Scenario;

/// Lateral gap left between the kerb and the parked car, metres (less when
/// the slot is too shallow).
pub const KERB_GAP_M: f64 = 0.3;
/// Gap left at the far end of the slot, metres.
pub const END_GAP_M: f64 = 0.4;
/// Slowest approach speed before stopping, metres per second.
pub const CREEP_SPEED_M_S: f64 = 0.25;
/// Distance to the goal below which the controller stops, metres.
pub const STOP_DISTANCE_M: f64 = 0.05;

/// The goal of a vehicle in a slot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParkingGoal {
    /// Goal body-centre x, metres.
    pub center_x: f64,
    /// Goal body-centre y, metres.
    pub center_y: f64,
    /// Goal heading, radians (0 forward, π reverse).
    pub heading: f64,
    /// Goal x of the rear axle, metres.
    pub axle_x: f64,
}

impl ParkingGoal {
    /// The goal at the far end of the scenario's slot for `vehicle`.
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let s = &scenario.slot;
        let gap = KERB_GAP_M.min(0.5 * (s.depth_m - vehicle.width_m)).max(0.0);
        let center_x = s.x_max_m - END_GAP_M - 0.5 * vehicle.length_m;
        let center_y = s.kerb_y_m + gap + 0.5 * vehicle.width_m;
        let heading = if reverse { std::f64::consts::PI } else { 0.0 };
        let axle_x = center_x - heading.cos() * vehicle.center_offset_m();
        ParkingGoal { center_x, center_y, heading, axle_x }
    }
}

/// Output of the parking controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParkingCommand {
    /// Steering angle, radians (positive left).
    pub steer_rad: f64,
    /// Signed speed, metres per second (negative in reverse).
    pub speed_m_s: f64,
    /// Bearing of the pursuit point in the frame of travel, radians
    /// (positive left): the target-steer input of the avoidance controller.
    pub target_bearing_rad: f64,
    /// The car has reached the goal's position along the route and stopped.
    pub done: bool,
}

/// Pure-pursuit parking controller.
#[derive(Debug, Clone)]
pub struct ParkingController {
    /// The goal.
    pub goal: ParkingGoal,
    /// y of the lane line for the rear axle, metres.
    pub lane_y: f64,
    /// x where the reference line steps down to the goal line, metres.
    pub step_x: f64,
    /// Pursuit distance, metres.
    pub lookahead_m: f64,
    reverse: bool,
    wheelbase: f64,
    max_steer: f64,
    cruise: f64,
}

impl ParkingController {
    /// The controller for `vehicle` in `scenario`.
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let goal = ParkingGoal::new(scenario, vehicle, reverse);
        let r_min = vehicle.min_turn_radius_m();
        let lookahead_m = (0.9 * r_min).clamp(2.5, 6.0);
        let lateral = (scenario.lane_y_m - goal.center_y).abs();
        // Length of a two-arc lane change of this lateral size at 1.3 R_min.
        let rc = 1.3 * r_min;
        let descent = 2.0 * (lateral * rc - 0.25 * lateral * lateral).max(0.0).sqrt();
        let step_x = goal.axle_x - 0.5 * descent;
        ParkingController {
            goal,
            lane_y: scenario.lane_y_m,
            step_x,
            lookahead_m,
            reverse,
            wheelbase: vehicle.wheelbase_m,
            max_steer: vehicle.max_steer_rad,
            cruise: vehicle.cruise_speed_m_s,
        }
    }

    /// y of the reference line at `x`, metres.
    #[inline]
    pub fn reference_y(&self, x: f64) -> f64 {
        if x < self.step_x {
            self.lane_y
        } else {
            self.goal.center_y
        }
    }

    /// The command for a car whose rear axle is at `pose`.
    pub fn command(&self, pose: Pose) -> ParkingCommand {
        // Direction of travel: +x along the route in both modes.
        let travel_heading = if self.reverse { wrap_angle(pose.heading + std::f64::consts::PI) } else { pose.heading };
        let remaining = self.goal.axle_x - pose.x;
        let look = self.lookahead_m.min(remaining.max(0.0) + 1.0);
        let px = pose.x + look;
        let py = self.reference_y(px);
        let bearing = wrap_angle((py - pose.y).atan2(px - pose.x) - travel_heading);
        let dist = ((px - pose.x).powi(2) + (py - pose.y).powi(2)).sqrt().max(1e-6);
        let curvature = 2.0 * bearing.sin() / dist;
        let mut steer = (curvature * self.wheelbase).atan().clamp(-self.max_steer, self.max_steer);
        if self.reverse {
            steer = -steer;
        }
        let done = remaining <= STOP_DISTANCE_M;
        let speed = if done {
            0.0
        } else {
            (0.8 * remaining).clamp(CREEP_SPEED_M_S, self.cruise)
        };
        ParkingCommand {
            steer_rad: steer,
            speed_m_s: if self.reverse { -speed } else { speed },
            target_bearing_rad: bearing,
            done,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_sits_at_the_far_end_of_the_slot() {
        let sc = crate::world::embedded("empty").unwrap();
        let v = crate::vehicle::preset("i20").unwrap();
        let g = ParkingGoal::new(&sc, &v, false);
        assert!((g.center_x + 0.5 * v.length_m + END_GAP_M - sc.slot.x_max_m).abs() < 1e-12);
        assert!((g.center_y - (sc.slot.kerb_y_m + KERB_GAP_M + 0.5 * v.width_m)).abs() < 1e-12);
        let r = ParkingGoal::new(&sc, &v, true);
        assert!(r.axle_x > r.center_x, "in reverse the rear axle leads");
    }

    #[test]
    fn steers_towards_the_reference_and_stops_at_the_goal() {
        let sc = crate::world::embedded("empty").unwrap();
        let v = crate::vehicle::preset("i20").unwrap();
        let c = ParkingController::new(&sc, &v, false);
        let above = c.command(Pose { x: c.step_x, y: sc.lane_y_m, heading: 0.0 });
        assert!(above.steer_rad < 0.0 && above.speed_m_s > 0.0);
        let at_goal = c.command(Pose { x: c.goal.axle_x, y: c.goal.center_y, heading: 0.0 });
        assert!(at_goal.done && at_goal.speed_m_s == 0.0);
        let rc = ParkingController::new(&sc, &v, true);
        let cmd = rc.command(Pose { x: rc.step_x, y: sc.lane_y_m, heading: std::f64::consts::PI });
        assert!(cmd.speed_m_s < 0.0);
        // Reversing, the route's right is reached by steering left.
        assert!(cmd.steer_rad > 0.0, "{}", cmd.steer_rad);
    }
}
