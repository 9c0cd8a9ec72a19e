//! The reactive parking controller: the fallback of the planned one.
//!
//! Where no collision-free manoeuvre exists from where obstacle avoidance
//! left the car (a detour that ends too close to the slot for an entry, a
//! body across every candidate), the planning controller hands the wheel
//! to this one until a plan is found again. It is geometric and reactive,
//! so that it can take over anywhere: pure pursuit of a reference line for
//! the rear axle (the reference point of the kinematic model) that runs
//! along the lane, descends to the goal line on a half-cosine between
//! `step_x` and `end_x` whose largest curvature is that of a circle of
//! 1.5 × the car's smallest turning radius, and then runs straight to the
//! goal. Speed is the cruise speed, tapering to a creep on the last metres,
//! and the car stops at the goal.
//!
//! Going forward with little room between the parked car and the kerb, the
//! descent lands on a line above the goal line ([`landing_allowance`]) so
//! that the turned body's leading corner clears the kerb. A car that reaches
//! the goal's station not parked backs up along an S-shaped leg towards the
//! goal line and tries again, at most [`MAX_SHUFFLES`] times.
//!
//! This was the project's only parking controller before the planned
//! manoeuvre (issue 13); docs/rates.md keeps its measured rates.

use super::parking::{
    aligned_in_slot, ParkingCommand, ParkingGoal, ALIGN_MARGIN_M, CREEP_SPEED_M_S,
    LOOKAHEAD_FACTOR, STOP_DISTANCE_M, STOP_GAIN,
};
use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::{ParkingSlot, Scenario};

/// Radius of the descent's sharpest bend as a multiple of the smallest
/// turning radius.
pub const DESCENT_RADIUS_FACTOR: f64 = 1.5;
/// Cross-track gain of the forward (Stanley) tracking, metres per second
/// per metre.
pub const STANLEY_GAIN: f64 = 1.5;
/// Forward settling run in wheelbases (see `settle`).
pub const SETTLE_WHEELBASES: f64 = 1.0;
/// Most back-and-forth corrections at the goal.
pub const MAX_SHUFFLES: u32 = 12;
/// Longest correction run back along the goal line, metres.
pub const SHUFFLE_M: f64 = 4.0;
/// Largest angle at which the tracked axle approaches the reference line,
/// radians (about 17°, so the leading corner stays clear of the kerb).
pub const MAX_APPROACH_RAD: f64 = 0.3;
/// Radius of the bends of a correction leg as a multiple of the smallest
/// turning radius.
pub const CORRECTION_RADIUS_FACTOR: f64 = 1.1;
/// Straight run on the goal line before the goal, metres.
pub const SETTLE_M: f64 = 0.5;
/// A half-cosine reference from (x0, y0) to (x1, y1) for the tracked axle,
/// flat before and after; x1 may be below x0 (driving towards −x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Start x, metres.
    pub x0: f64,
    /// End x, metres.
    pub x1: f64,
    /// y before the start, metres.
    pub y0: f64,
    /// y after the end, metres.
    pub y1: f64,
}

impl Leg {
    #[inline]
    fn u(&self, x: f64) -> f64 {
        let span = self.x1 - self.x0;
        if span.abs() < 1e-9 {
            return 1.0;
        }
        ((x - self.x0) / span).clamp(0.0, 1.0)
    }

    /// y of the reference at `x`, metres.
    #[inline]
    pub fn y(&self, x: f64) -> f64 {
        let blend = 0.5 * (1.0 - (std::f64::consts::PI * self.u(x)).cos());
        self.y0 + blend * (self.y1 - self.y0)
    }

    /// Slope dy/dx of the reference at `x`.
    #[inline]
    pub fn slope(&self, x: f64) -> f64 {
        let span = self.x1 - self.x0;
        let u = self.u(x);
        if span.abs() < 1e-9 || u <= 0.0 || u >= 1.0 {
            return 0.0;
        }
        0.5 * std::f64::consts::PI / span * (std::f64::consts::PI * u).sin() * (self.y1 - self.y0)
    }
}

/// The reactive parking controller: pure pursuit of a reference line.
#[derive(Debug, Clone)]
pub struct ReactiveParking {
    /// The goal.
    pub goal: ParkingGoal,
    /// y of the lane line for the rear axle, metres.
    pub lane_y: f64,
    /// x where the reference line leaves the lane, metres.
    pub step_x: f64,
    /// x where the reference line reaches the goal line, metres.
    pub end_x: f64,
    /// Pursuit distance, metres.
    pub lookahead_m: f64,
    /// y where the main descent ends, metres: the goal line, or going
    /// forward with little room at the kerb a line above it (see
    /// `landing_allowance`); the corrections at the goal finish the rest.
    pub landing_y: f64,
    r_min: f64,
    lead_offset: f64,
    shuffles: u32,
    backing: bool,
    back_station: f64,
    leg: Leg,
    reverse: bool,
    wheelbase: f64,
    max_steer: f64,
    cruise: f64,
    slot: ParkingSlot,
    center_offset: f64,
    half_size: [f64; 2],
}

impl ReactiveParking {
    /// The controller for `vehicle` in `scenario`.
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let goal = ParkingGoal::new(scenario, vehicle, reverse);
        let r_min = vehicle.min_turn_radius_m();
        let lookahead_m = LOOKAHEAD_FACTOR * r_min;
        let lateral = (scenario.lane_y_m - goal.center_y).abs();
        // A half-cosine of height A over length T has largest curvature
        // A·π²/(2T²); make that 1/(1.5 R_min).
        let descent = std::f64::consts::PI * (lateral * DESCENT_RADIUS_FACTOR * r_min / 2.0).sqrt();
        let lead_offset = if reverse { 0.0 } else { vehicle.wheelbase_m };
        let end_x = goal.axle_x + lead_offset - settle(reverse, vehicle.wheelbase_m);
        let step_x = end_x - descent;
        let landing_y = goal.center_y
            + (scenario.lane_y_m - goal.center_y).signum()
                * landing_allowance(scenario, vehicle, &goal, reverse, lateral, descent);
        // Backing up during a correction stops with the trailing bumper
        // 0.3 m inside the slot's start.
        let trailing = if reverse {
            vehicle.length_m - vehicle.rear_overhang_m
        } else {
            vehicle.rear_overhang_m
        };
        let back_station = (goal.axle_x - SHUFFLE_M)
            .max(scenario.slot.x_min_m + 0.3 + trailing)
            .min(goal.axle_x - 0.5);
        ReactiveParking {
            goal,
            lane_y: scenario.lane_y_m,
            step_x,
            end_x,
            lookahead_m,
            landing_y,
            r_min,
            lead_offset,
            shuffles: 0,
            backing: false,
            back_station,
            leg: Leg {
                x0: 0.0,
                x1: 0.0,
                y0: goal.center_y,
                y1: goal.center_y,
            },
            reverse,
            wheelbase: vehicle.wheelbase_m,
            max_steer: vehicle.max_steer_rad,
            cruise: vehicle.cruise_speed_m_s,
            slot: scenario.slot,
            center_offset: vehicle.center_offset_m(),
            half_size: [0.5 * vehicle.length_m, 0.5 * vehicle.width_m],
        }
    }

    /// Replans the descent from the rear axle at `pose`: the reference line
    /// now leaves from the current position (used when the parking
    /// controller takes over again after obstacle avoidance). Keeps the
    /// planned shape when the car is still before the original descent.
    pub fn replan(&mut self, pose: Pose) {
        let lead = self.lead(pose);
        if lead[0] <= self.step_x && (lead[1] - self.lane_y).abs() < 0.05 {
            return;
        }
        self.lane_y = lead[1];
        let lateral = (lead[1] - self.landing_y).abs();
        let descent =
            std::f64::consts::PI * (lateral * DESCENT_RADIUS_FACTOR * self.r_min / 2.0).sqrt();
        // Keep the bend no sharper than planned: when there is not room
        // enough, the descent runs past the goal's station and the
        // corrections at the goal finish it.
        let planned_end =
            self.goal.axle_x + self.lead_offset - settle(self.reverse, self.wheelbase);
        self.step_x = lead[0].max(planned_end - descent);
        self.end_x = self.step_x + descent.max(0.1);
    }

    /// The tracked point: the front axle going forward, the rear axle in
    /// reverse (the leading axle), metres.
    #[inline]
    pub fn lead(&self, pose: Pose) -> [f64; 2] {
        let (s, c) = pose.heading.sin_cos();
        [pose.x + self.lead_offset * c, pose.y + self.lead_offset * s]
    }

    /// The main reference: along the lane, down to the goal line.
    #[inline]
    pub fn main_leg(&self) -> Leg {
        Leg {
            x0: self.step_x,
            x1: self.end_x,
            y0: self.lane_y,
            y1: self.landing_y,
        }
    }

    /// y of the reference line at `x`, metres.
    #[inline]
    pub fn reference_y(&self, x: f64) -> f64 {
        self.main_leg().y(x)
    }

    /// Steering that tracks the line `y = reference(x)` (slope `slope(x)`)
    /// while moving along `dir` (+1: +x, −1: −x) in the given gear. Forward
    /// gear: Stanley control of the front axle; reverse gear: pure pursuit
    /// of the rear axle, the sign of the steering flipped. Returns the
    /// steering (radians) and the bearing of the pursuit point in the frame
    /// of travel (radians, positive left).
    fn track(&self, pose: Pose, forward_gear: bool, dir: f64, leg: Leg) -> (f64, f64) {
        let offset = if forward_gear { self.wheelbase } else { 0.0 };
        let (s, c) = pose.heading.sin_cos();
        let lead = [pose.x + offset * c, pose.y + offset * s];
        let travel_heading = if forward_gear {
            pose.heading
        } else {
            wrap_angle(pose.heading + std::f64::consts::PI)
        };
        let y_at = |x: f64| leg.y(x);
        // Far from the line, look further ahead so that the approach angle
        // stays near MAX_APPROACH_RAD.
        let cross = (lead[1] - y_at(lead[0])).abs();
        let look = self.lookahead_m.max(cross / MAX_APPROACH_RAD.tan());
        let px = lead[0] + dir * look;
        let py = y_at(px);
        let bearing = wrap_angle((py - lead[1]).atan2(px - lead[0]) - travel_heading);
        let steer = if forward_gear {
            let slope = leg.slope(lead[0]);
            let path_heading = (slope * dir).atan2(dir);
            let left_offset = dir * (lead[1] - y_at(lead[0]));
            let approach = (STANLEY_GAIN * left_offset / (self.cruise + 0.5))
                .atan()
                .clamp(-MAX_APPROACH_RAD, MAX_APPROACH_RAD);
            wrap_angle(path_heading - pose.heading) - approach
        } else {
            let dist = ((px - lead[0]).powi(2) + (py - lead[1]).powi(2))
                .sqrt()
                .max(1e-6);
            -(2.0 * bearing.sin() / dist * self.wheelbase).atan()
        };
        (steer.clamp(-self.max_steer, self.max_steer), bearing)
    }

    /// True when the car whose rear axle is at `pose` is parked as far as
    /// the controller can tell (see [`aligned_in_slot`]).
    pub fn aligned(&self, pose: Pose) -> bool {
        aligned_in_slot(
            pose,
            self.goal.heading,
            &self.slot,
            self.center_offset,
            self.half_size,
        )
    }

    /// The command for a car whose rear axle is at `pose`. Updates the
    /// shuffle state: a car that reaches the goal's station misaligned backs
    /// up along the goal line and tries again, up to `MAX_SHUFFLES` times.
    pub fn command(&mut self, pose: Pose) -> ParkingCommand {
        let travel_forward = !self.reverse;
        let remaining = self.goal.axle_x - pose.x;
        if !self.backing
            && remaining <= STOP_DISTANCE_M
            && !self.aligned(pose)
            && self.shuffles < MAX_SHUFFLES
        {
            self.backing = true;
            self.shuffles += 1;
            self.leg = self.correction_leg(pose, !travel_forward, self.back_station);
        }
        if self.backing {
            let back_remaining = pose.x - self.back_station;
            if back_remaining <= STOP_DISTANCE_M {
                self.backing = false;
                self.leg = self.correction_leg(pose, travel_forward, self.goal.axle_x);
            } else {
                let (steer, bearing) = self.track(pose, !travel_forward, -1.0, self.leg);
                let speed = (STOP_GAIN * back_remaining).clamp(CREEP_SPEED_M_S, self.cruise);
                return ParkingCommand {
                    steer_rad: steer,
                    speed_m_s: if travel_forward { -speed } else { speed },
                    target_bearing_rad: bearing,
                    done: false,
                };
            }
        }
        let remaining = self.goal.axle_x - pose.x;
        let leg = if self.shuffles > 0 {
            self.leg
        } else {
            self.main_leg()
        };
        let (steer, bearing) = self.track(pose, travel_forward, 1.0, leg);
        let done = remaining <= STOP_DISTANCE_M;
        let speed = if done {
            0.0
        } else {
            (STOP_GAIN * remaining).clamp(CREEP_SPEED_M_S, self.cruise)
        };
        ParkingCommand {
            steer_rad: steer,
            speed_m_s: if travel_forward { speed } else { -speed },
            target_bearing_rad: bearing,
            done,
        }
    }

    /// Bearing of this controller's pursuit point in the frame of travel
    /// for the rear axle at `pose`, radians (positive left), without
    /// changing its state: the target-steer input the avoidance controller
    /// is given while the planned manoeuvre is interrupted.
    pub fn bearing(&self, pose: Pose) -> f64 {
        let leg = if self.shuffles > 0 {
            self.leg
        } else {
            self.main_leg()
        };
        self.track(pose, !self.reverse, 1.0, leg).1
    }

    /// The S-shaped leg of a correction from `pose` to the rear-axle station
    /// `station_x`, in the given gear: a lateral shift towards the goal line
    /// as large as a bend of [`CORRECTION_RADIUS_FACTOR`] × R_min allows over
    /// the leg, for the axle that gear tracks.
    fn correction_leg(&self, pose: Pose, forward_gear: bool, station_x: f64) -> Leg {
        let offset = if forward_gear { self.wheelbase } else { 0.0 };
        let (s, c) = pose.heading.sin_cos();
        let lead = [pose.x + offset * c, pose.y + offset * s];
        let end_x = station_x + offset * self.goal.heading.cos();
        let half = 0.5 * (end_x - lead[0]).abs();
        let radius = CORRECTION_RADIUS_FACTOR * self.r_min;
        // Two arcs of this radius over 2·half shift by 2R(1 − cos θ),
        // sin θ = half / R.
        let max_shift = if half >= radius {
            2.0 * radius
        } else {
            2.0 * radius * (1.0 - (1.0 - (half / radius).powi(2)).sqrt())
        };
        let shift = (self.goal.center_y - lead[1]).clamp(-max_shift, max_shift);
        Leg {
            x0: lead[0],
            x1: end_x,
            y0: lead[1],
            y1: lead[1] + shift,
        }
    }
}

/// How far above the goal line (towards the lane, metres) the forward
/// descent of `lateral` metres over `descent` metres should end so that the
/// leading corner nearest the kerb stays [`ALIGN_MARGIN_M`] clear of it
/// while the body is still turned: 0 in reverse, where the rear axle leads
/// and the heading follows the reference's own slope.
///
/// Tracking the front axle, the body's heading lags the reference's slope
/// by about a wheelbase, so when the front axle lands on the line the
/// heading is about the slope there, `h ≈ π²·A·wb / (2T²)` for the
/// half-cosine of height A over T; the front corner then sits
/// `f·sin h − (W/2)(1 − cos h)` below an aligned car's (f the front
/// overhang). The allowance is that drop, with a quarter more for the
/// tracking error, less the room between the parked car and the kerb.
pub fn landing_allowance(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    goal: &ParkingGoal,
    reverse: bool,
    lateral: f64,
    descent: f64,
) -> f64 {
    if reverse || descent <= 0.0 {
        return 0.0;
    }
    let wb = vehicle.wheelbase_m;
    let h = (std::f64::consts::PI.powi(2) * lateral * wb / (2.0 * descent * descent)).min(0.5);
    let hw = 0.5 * vehicle.width_m;
    let drop = vehicle.front_overhang_m() * h.sin() - hw * (1.0 - h.cos());
    let room = goal.center_y - hw - scenario.slot.kerb_y_m - ALIGN_MARGIN_M;
    (1.25 * drop - room).clamp(0.0, lateral)
}

/// Straight run on the goal line before the goal, metres: [`SETTLE_M`] in
/// reverse; going forward the front axle leads, and the rear needs about
/// `SETTLE_WHEELBASES` wheelbases to line up behind it.
fn settle(reverse: bool, wheelbase_m: f64) -> f64 {
    if reverse {
        SETTLE_M
    } else {
        SETTLE_M.max(SETTLE_WHEELBASES * wheelbase_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_forward_descent_lands_higher_the_smaller_the_kerb_gap() {
        let sc = crate::world::embedded("empty").unwrap();
        let i20 = crate::vehicle::preset("i20").unwrap();
        let rr = crate::vehicle::preset("range-rover").unwrap();
        let c = ReactiveParking::new(&sc, &i20, false);
        let small = c.landing_y - c.goal.center_y;
        assert!((0.0..0.05).contains(&small), "0.3 m at the kerb: {small}");
        let c = ReactiveParking::new(&sc, &rr, false);
        let large = c.landing_y - c.goal.center_y;
        assert!(large > 0.1 && c.landing_y < sc.lane_y_m, "0.14 m: {large}");
        let c = ReactiveParking::new(&sc, &rr, true);
        assert_eq!(c.landing_y, c.goal.center_y, "reversing, the rear leads");
    }

    #[test]
    fn steers_towards_the_reference_and_stops_at_the_goal() {
        let sc = crate::world::embedded("empty").unwrap();
        let v = crate::vehicle::preset("i20").unwrap();
        let mut c = ReactiveParking::new(&sc, &v, false);
        let above = c.command(Pose {
            x: c.step_x,
            y: sc.lane_y_m,
            heading: 0.0,
        });
        assert!(above.steer_rad < 0.0 && above.speed_m_s > 0.0);
        let at_goal = c.command(Pose {
            x: c.goal.axle_x,
            y: c.goal.center_y,
            heading: 0.0,
        });
        assert!(at_goal.done && at_goal.speed_m_s == 0.0);
        let mut rc = ReactiveParking::new(&sc, &v, true);
        let cmd = rc.command(Pose {
            x: rc.step_x,
            y: sc.lane_y_m,
            heading: std::f64::consts::PI,
        });
        assert!(cmd.speed_m_s < 0.0);
        // Reversing, the route's right is reached by steering left.
        assert!(cmd.steer_rad > 0.0, "{}", cmd.steer_rad);
    }
}
