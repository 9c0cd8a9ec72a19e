//! The observation vector of the RL environments.

use super::Episode;
use crate::control::Mode;
use crate::sensors::SENSOR_COUNT;
use crate::vehicle::{MAX_CRUISE_SPEED_M_S, MAX_LENGTH_M, MAX_WIDTH_M, MIN_DIMENSION_M};

/// Upper bound of the K observations unless the vehicle's L/W is larger
/// (eq. (8) bounds Ki by L/W).
pub const K_OBS_MAX: f64 = 20.0;

/// Bound of the speed observation, metres per second: the largest cruise
/// speed a vehicle may have.
pub const SPEED_OBS_MAX: f64 = MAX_CRUISE_SPEED_M_S;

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

/// Lower and upper bounds of the observation (see [`OBS_NAMES`]) as the
/// environments declare them: readings up to the sensors' `max_range_m`
/// (m), K up to [`K_OBS_MAX`] or the largest L/W of the vehicles
/// (`max_aspect`), the goal distance up to the diagonal of a world of
/// `world_size_m` (width, height in m), L and W within what a vehicle may
/// measure. In float64; the environments store them as float32.
pub fn observation_bounds(
    max_range_m: f64,
    world_size_m: [f64; 2],
    max_aspect: f64,
) -> ([f64; OBS_SIZE], [f64; OBS_SIZE]) {
    let pi = std::f64::consts::PI;
    // `max` as Python's: a NaN aspect leaves the K bound at K_OBS_MAX.
    let k_max = if max_aspect > K_OBS_MAX {
        max_aspect
    } else {
        K_OBS_MAX
    };
    let diag = world_size_m[0].hypot(world_size_m[1]);
    let mut low = [0.0; OBS_SIZE];
    let mut high = [0.0; OBS_SIZE];
    high[..3 + SENSOR_COUNT].fill(max_range_m);
    high[15..18].fill(k_max);
    high[18] = diag;
    (low[19], high[19]) = (-pi, pi);
    (low[20], high[20]) = (-pi, pi);
    (low[21], high[21]) = (-SPEED_OBS_MAX, SPEED_OBS_MAX);
    (low[22], high[22]) = (-1.0, 1.0);
    (low[23], high[23]) = (MIN_DIMENSION_M, MAX_LENGTH_M);
    (low[24], high[24]) = (MIN_DIMENSION_M, MAX_WIDTH_M);
    high[25] = 1.0;
    (low, high)
}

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
        let g = self.planner.parking.goal;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_follow_range_aspect_and_world() {
        let (low, high) = observation_bounds(4.0, [30.0, 40.0], 2.0);
        assert!(low.iter().zip(&high).all(|(l, h)| l <= h));
        assert_eq!(high[0], 4.0);
        assert_eq!(high[15], K_OBS_MAX);
        assert_eq!(high[18], 50.0);
        assert_eq!(observation_bounds(4.0, [30.0, 40.0], 25.0).1[17], 25.0);
        assert_eq!(
            observation_bounds(4.0, [30.0, 40.0], f64::NAN).1[17],
            K_OBS_MAX
        );
    }
}
