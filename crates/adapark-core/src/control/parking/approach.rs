//! The approach: the parking controller's command while the car drives
//! along the lane to the slot, before the hand-over.
//!
//! Pure pursuit of the lane line (`lane_y_m` of the scenario) by the rear
//! axle, the point the kinematic model turns about, in the gear of travel
//! at cruise speed. Its bearing is the avoidance controller's target-steer
//! input, so after a detour the car is steered back to the lane.

use super::goal::ParkingCommand;
use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::Scenario;

/// Pursuit distance as a multiple of the smallest turning radius.
pub const APPROACH_LOOKAHEAD_FACTOR: f64 = 0.8;

/// The lane pursuit of the approach.
#[derive(Debug, Clone, PartialEq)]
pub struct Approach {
    /// y of the lane line for the rear axle, metres.
    pub lane_y_m: f64,
    /// Pursuit distance, metres.
    pub lookahead_m: f64,
    /// +1 when the slot lies towards +x of the start, −1 towards −x.
    pub direction: f64,
    /// +1 forward, −1 reverse: the gear of travel.
    pub gear: f64,
    wheelbase_m: f64,
    max_steer_rad: f64,
    cruise_m_s: f64,
}

impl Approach {
    /// The approach of `vehicle` in `scenario`, in reverse when `reverse`.
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let slot_x = 0.5 * (scenario.slot.x_min_m + scenario.slot.x_max_m);
        Approach {
            lane_y_m: scenario.lane_y_m,
            lookahead_m: APPROACH_LOOKAHEAD_FACTOR * vehicle.min_turn_radius_m(),
            direction: if slot_x >= scenario.start.x_m {
                1.0
            } else {
                -1.0
            },
            gear: if reverse { -1.0 } else { 1.0 },
            wheelbase_m: vehicle.wheelbase_m,
            max_steer_rad: vehicle.max_steer_rad,
            cruise_m_s: vehicle.cruise_speed_m_s,
        }
    }

    /// Bearing of the pursuit point from the rear axle at `pose` in the
    /// frame of travel, radians (positive left).
    pub fn bearing(&self, pose: Pose) -> f64 {
        let travel = if self.gear > 0.0 {
            pose.heading
        } else {
            pose.heading + std::f64::consts::PI
        };
        let target = [pose.x + self.direction * self.lookahead_m, self.lane_y_m];
        wrap_angle((target[1] - pose.y).atan2(target[0] - pose.x) - travel)
    }

    /// The command for the rear axle at `pose`.
    pub fn command(&self, pose: Pose) -> ParkingCommand {
        let bearing = self.bearing(pose);
        // Pure pursuit in the frame of travel; reversing, the heading turns
        // the other way for the same steering.
        let curvature = 2.0 * bearing.sin() / self.lookahead_m;
        let steer = (curvature * self.wheelbase_m)
            .atan()
            .clamp(-self.max_steer_rad, self.max_steer_rad);
        ParkingCommand {
            steer_rad: self.gear * steer,
            speed_m_s: self.gear * self.cruise_m_s,
            target_bearing_rad: bearing,
            done: false,
            failure: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::advance;

    #[test]
    fn the_pursuit_brings_the_car_onto_the_lane_in_either_gear() {
        let sc = crate::world::embedded("empty").unwrap();
        let v = crate::vehicle::preset("golf").unwrap();
        for reverse in [false, true] {
            let a = Approach::new(&sc, &v, reverse);
            let mut pose = Pose {
                x: 2.0,
                y: sc.lane_y_m + 1.2,
                heading: if reverse { std::f64::consts::PI } else { 0.0 },
            };
            let mut steer = 0.0_f64;
            for _ in 0..300 {
                let c = a.command(pose);
                let step = v.max_steer_rate_rad_s * 0.05;
                steer += (c.steer_rad - steer).clamp(-step, step);
                pose = advance(pose, c.speed_m_s, steer, v.wheelbase_m, 0.05);
            }
            assert!((pose.y - sc.lane_y_m).abs() < 0.05, "{reverse}: {pose:?}");
            assert!(pose.x > 10.0, "{reverse}: it travels towards the slot");
        }
    }
}
