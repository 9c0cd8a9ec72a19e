//! Grouping of the sensors into d1, d2, d3.

use super::SENSOR_COUNT;

/// Indices (0-based: S1 is 0) of the sensors in the left, front and right
/// groups for forward motion: d1 = min(S1, S2, S3), d2 = min(S3, S4, S5),
/// d3 = min(S5, S6, S7): eq. (1).
pub const FORWARD_GROUPS: [[usize; 3]; 3] = [[0, 1, 2], [2, 3, 4], [4, 5, 6]];

/// The same for reverse motion, in the frame of the direction of travel:
/// "left" is then the car's right side. d1 = min(S7, S8, S9),
/// d2 = min(S9, S10, S11), d3 = min(S11, S12, S1).
pub const REVERSE_GROUPS: [[usize; 3]; 3] = [[6, 7, 8], [8, 9, 10], [10, 11, 0]];

/// The group distances [d1, d2, d3] (metres) of the readings for the given
/// direction of travel.
#[inline]
pub fn group_distances(readings: &[f64; SENSOR_COUNT], reverse: bool) -> [f64; 3] {
    let groups = if reverse {
        &REVERSE_GROUPS
    } else {
        &FORWARD_GROUPS
    };
    groups.map(|g| readings[g[0]].min(readings[g[1]]).min(readings[g[2]]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_sensors_belong_to_two_groups() {
        let mut r = [5.0; SENSOR_COUNT];
        r[2] = 1.0; // S3
        assert_eq!(group_distances(&r, false), [1.0, 1.0, 5.0]);
        r[2] = 5.0;
        r[4] = 0.7; // S5
        assert_eq!(group_distances(&r, false), [5.0, 0.7, 0.7]);
        let mut r = [5.0; SENSOR_COUNT];
        r[9] = 0.4; // S10, the rear sensor
        assert_eq!(group_distances(&r, true), [5.0, 0.4, 5.0]);
        assert_eq!(group_distances(&r, false), [5.0, 5.0, 5.0]);
    }
}
