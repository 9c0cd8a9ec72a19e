//! The goal in the slot and the command vocabulary of the parking
//! controller.

use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::{ParkingSlot, Scenario};

/// Lateral gap left between the kerb and the parked car, metres (less when
/// the slot is too shallow).
pub const KERB_GAP_M: f64 = 0.3;
/// Gap left at the far end of the slot, metres (less in a short slot).
pub const END_GAP_M: f64 = 0.4;
/// Heading tolerance of the controller's own alignment test, radians.
pub const ALIGN_TOLERANCE_RAD: f64 = 0.07;
/// Least margin between the footprint and the slot's sides in the
/// controller's own alignment test, metres: a pose passes only when every
/// corner of the body lies at least this far inside the slot rectangle.
pub const ALIGN_MARGIN_M: f64 = 0.005;

/// The goal of a vehicle in a slot: where the decision module measures the
/// distance G from, and the manoeuvre's preferred end.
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
    /// The goal at the far end of the scenario's slot for `vehicle`: the
    /// body [`END_GAP_M`] from the slot's end (half the spare length when
    /// the slot is shorter than `L + 2 END_GAP_M`) and [`KERB_GAP_M`] from
    /// the kerb (half the spare depth when the slot is shallower).
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let s = &scenario.slot;
        let gap = KERB_GAP_M.min(0.5 * (s.depth_m - vehicle.width_m)).max(0.0);
        let spare = (s.x_max_m - s.x_min_m - vehicle.length_m).max(0.0);
        let end = END_GAP_M.min(0.5 * spare);
        let center_x = s.x_max_m - end - 0.5 * vehicle.length_m;
        let center_y = s.kerb_y_m + gap + 0.5 * vehicle.width_m;
        let heading = if reverse { std::f64::consts::PI } else { 0.0 };
        let axle_x = center_x - heading.cos() * vehicle.center_offset_m();
        ParkingGoal {
            center_x,
            center_y,
            heading,
            axle_x,
        }
    }

    /// The rear-axle pose of the goal.
    pub fn pose(&self) -> Pose {
        Pose {
            x: self.axle_x,
            y: self.center_y,
            heading: self.heading,
        }
    }
}

/// True when a car whose rear axle is at `pose` is parked as far as a
/// controller can tell: heading within [`ALIGN_TOLERANCE_RAD`] of
/// `goal_heading` (radians) either way round and every corner of the
/// footprint (rear axle to body centre `center_offset` metres, half length
/// and half width `half_size` metres) at least [`ALIGN_MARGIN_M`] inside the
/// slot rectangle (so that the episode's own test, footprint inside the
/// slot, also passes).
pub fn aligned_in_slot(
    pose: Pose,
    goal_heading: f64,
    slot: &ParkingSlot,
    center_offset: f64,
    half_size: [f64; 2],
) -> bool {
    let e = wrap_angle(pose.heading - goal_heading).abs();
    if e.min(std::f64::consts::PI - e) > ALIGN_TOLERANCE_RAD {
        return false;
    }
    let (s, c) = pose.heading.sin_cos();
    let center = [pose.x + center_offset * c, pose.y + center_offset * s];
    // Half extents of the footprint's bounding box along x and y.
    let [hl, hw] = half_size;
    let ex = hl * c.abs() + hw * s.abs();
    let ey = hl * s.abs() + hw * c.abs();
    let m = ALIGN_MARGIN_M;
    center[0] - ex >= slot.x_min_m + m
        && center[0] + ex <= slot.x_max_m - m
        && center[1] - ey >= slot.kerb_y_m + m
        && center[1] + ey <= slot.kerb_y_m + slot.depth_m - m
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
    /// The controller has finished: parked, or nothing more it can do
    /// (see [`ParkingCommand::failure`]).
    pub done: bool,
    /// Why the controller gave up, when `done` without being parked.
    pub failure: Option<ManoeuvreFailure>,
}

/// Why the manoeuvre ended without the car parked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManoeuvreFailure {
    /// No plan into the slot clears the bodies the car knows.
    NoPlan,
    /// A body that moves stood in the way for longer than the supervisor
    /// waits.
    Blocked,
    /// The plan was driven to its end and the car is not parked, with no
    /// correction left; or the car stands where its last plan was made and
    /// a new plan would be that plan again.
    Stalled,
}

impl ManoeuvreFailure {
    /// The name used in JSON and tables.
    pub fn as_str(&self) -> &'static str {
        match self {
            ManoeuvreFailure::NoPlan => "no_plan",
            ManoeuvreFailure::Blocked => "blocked",
            ManoeuvreFailure::Stalled => "stalled",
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
    fn alignment_needs_the_whole_footprint_inside_the_slot() {
        let sc = crate::world::embedded("empty").unwrap();
        for name in ["i20", "range-rover"] {
            let v = crate::vehicle::preset(name).unwrap();
            let g = ParkingGoal::new(&sc, &v, false);
            let half = [0.5 * v.length_m, 0.5 * v.width_m];
            let aligned =
                |p: Pose| aligned_in_slot(p, g.heading, &sc.slot, v.center_offset_m(), half);
            let at = |dy: f64, heading: f64| Pose {
                x: g.axle_x,
                y: g.center_y + dy,
                heading,
            };
            assert!(aligned(at(0.0, 0.0)), "{name} at the goal");
            // Shifted until the kerb-side edge is 0.01 m short of the margin.
            let room = g.center_y - 0.5 * v.width_m - sc.slot.kerb_y_m;
            assert!(!aligned(at(-(room - ALIGN_MARGIN_M + 0.01), 0.0)), "{name}");
            assert!(aligned(at(-(room - ALIGN_MARGIN_M - 0.01), 0.0)), "{name}");
            // Turned: the corners swing out even on the goal line.
            assert!(!aligned(at(0.0, 2.0 * ALIGN_TOLERANCE_RAD)), "{name}");
        }
    }
}
