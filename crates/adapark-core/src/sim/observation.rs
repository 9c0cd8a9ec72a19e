//! The observation vector of the RL environments.

use super::Episode;
use crate::control::Mode;
use crate::sensors::SENSOR_COUNT;

/// Length of the observation vector.
pub const OBS_SIZE: usize = 26;

/// Names of the observation entries, in order, with units.
pub const OBS_NAMES: [&str; OBS_SIZE] = [
    "d1_m",
    "d2_m",
    "d3_m",
    "s1_m",
    "s2_m",
    "s3_m",
    "s4_m",
    "s5_m",
    "s6_m",
    "s7_m",
    "s8_m",
    "s9_m",
    "s10_m",
    "s11_m",
    "s12_m",
    "k1",
    "k2",
    "k3",
    "goal_distance_m",
    "goal_bearing_rad",
    "heading_error_rad",
    "speed_m_s",
    "gear",
    "length_m",
    "width_m",
    "mode",
];

impl Episode {
    /// Writes the observation (see [`OBS_NAMES`]) into `out`: group
    /// distances d1..d3 (m, frame of travel), raw readings S1..S12 (m),
    /// K1..K3, distance (m) and bearing (rad, frame of travel) of the goal,
    /// heading error to the goal heading (rad), signed speed (m/s), gear
    /// (+1 forward, −1 reverse, from the direction of travel), L and W (m),
    /// and the mode (0 parking, 1 avoiding).
    pub fn observe(&self, out: &mut [f32]) {
        debug_assert!(out.len() >= OBS_SIZE);
        let c = self.center();
        let g = &self.planner.parking.goal;
        let travel = if self.reverse() {
            self.pose.heading + std::f64::consts::PI
        } else {
            self.pose.heading
        };
        let bearing =
            crate::vehicle::wrap_angle((g.center_y - c[1]).atan2(g.center_x - c[0]) - travel);
        let mut v = [0f64; OBS_SIZE];
        v[0..3].copy_from_slice(&self.groups);
        v[3..3 + SENSOR_COUNT].copy_from_slice(&self.readings);
        v[15..18].copy_from_slice(&self.planner.factors.k);
        v[18] = self.goal_distance();
        v[19] = bearing;
        v[20] = self.heading_error();
        v[21] = self.speed_m_s;
        v[22] = if self.reverse() { -1.0 } else { 1.0 };
        v[23] = self.vehicle.length_m;
        v[24] = self.vehicle.width_m;
        v[25] = if self.mode == Mode::Avoiding {
            1.0
        } else {
            0.0
        };
        for (o, x) in out.iter_mut().zip(v) {
            *o = x as f32;
        }
    }
}
