//! The tracker that follows a planned [`Path`] move by move.

use super::moves::{Move, Path, PathSample, SAMPLE_STEP_M};
use crate::vehicle::{wrap_angle, Pose, VehicleSpec};

/// Slowest speed of a move before its stop, metres per second.
pub const CREEP_SPEED_M_S: f64 = 0.25;
/// Deceleration gain towards a stop: speed = gain × remaining distance,
/// per second.
pub const STOP_GAIN: f64 = 2.5;

/// The speed a move is driven at with `remaining_m` metres of it left and
/// the car's cruise speed `cruise_m_s`, metres per second: slowing to its
/// stop, never below [`CREEP_SPEED_M_S`].
pub fn move_speed(remaining_m: f64, cruise_m_s: f64) -> f64 {
    (STOP_GAIN * remaining_m).clamp(CREEP_SPEED_M_S, cruise_m_s.max(CREEP_SPEED_M_S))
}

/// Gain on the lateral error of the tracking law, 1/metres².
pub const TRACK_LATERAL_GAIN: f64 = 1.2;
/// Gain on the heading error of the tracking law, 1/metres.
pub const TRACK_HEADING_GAIN: f64 = 2.2;
/// Time ahead at which the tracker reads the path's curvature, seconds
/// (the steering needs about this long to follow a change).
pub const TRACK_PREVIEW_S: f64 = 0.35;
/// Stretch of path ahead whose steering the speed limit looks at, metres.
pub const STEER_WINDOW_M: f64 = 0.4;
/// Largest steering error at a move's start that the car waits out at a
/// standstill, radians.
pub const STEER_READY_RAD: f64 = 0.02;

/// What the tracker asks for this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackCommand {
    /// Steering angle, radians (positive left).
    pub steer_rad: f64,
    /// Distance left in the current move, metres.
    pub remaining_m: f64,
    /// Gear of the current move (+1 forward, −1 reverse).
    pub gear: f64,
    /// Bearing of a point `lookahead_m` ahead on the path in the frame of
    /// travel, radians (positive left).
    pub bearing_rad: f64,
    /// Lateral distance from the path, metres.
    pub cross_track_m: f64,
    /// Fastest speed at which the wheels can turn as the next
    /// [`STEER_WINDOW_M`] of the path asks, metres per second.
    pub speed_limit_m_s: f64,
}

/// Follows a [`Path`] move by move: the rear axle's lateral and heading
/// errors from the nearest sample are fed back on the path's curvature
/// (a second-order error law in distance travelled, the same in either
/// gear).
#[derive(Debug, Clone, PartialEq)]
pub struct PathTracker {
    /// The path followed.
    pub path: Path,
    /// Index of the current move.
    pub move_index: usize,
    sample_index: usize,
}

impl PathTracker {
    /// A tracker at the start of `path`.
    pub fn new(path: Path) -> Self {
        PathTracker {
            path,
            move_index: 0,
            sample_index: 0,
        }
    }

    /// The current move, if any is left.
    pub fn current(&self) -> Option<&Move> {
        self.path.moves.get(self.move_index)
    }

    /// True when every move has been driven.
    pub fn finished(&self) -> bool {
        self.move_index >= self.path.moves.len()
    }

    /// True once the car has moved off the current move's first sample.
    pub fn started(&self) -> bool {
        self.sample_index > 0
    }

    /// Goes on to the next move.
    pub fn next_move(&mut self) {
        self.move_index += 1;
        self.sample_index = 0;
    }

    /// Samples of the current move from the car's present one on (empty
    /// once the path is finished).
    pub fn current_samples(&self) -> &[PathSample] {
        self.current().map_or(&[], |m| {
            &m.samples[self.sample_index.min(m.samples.len())..]
        })
    }

    /// Samples of the moves not yet finished, from the current one on.
    pub fn remaining_samples(&self) -> impl Iterator<Item = &PathSample> + Clone {
        let skip = self.sample_index;
        self.path
            .moves
            .iter()
            .skip(self.move_index)
            .enumerate()
            .flat_map(move |(i, m)| m.samples.iter().skip(if i == 0 { skip } else { 0 }))
    }

    /// The command for the rear axle of `vehicle` at `pose` moving at
    /// `speed_m_s` (metres per second, magnitude) with the wheels at
    /// `steer_rad` (radians); `lookahead_m` sets the bearing's point.
    /// `None` once the path is finished.
    pub fn command(
        &mut self,
        pose: Pose,
        speed_m_s: f64,
        steer_rad: f64,
        vehicle: &VehicleSpec,
        lookahead_m: f64,
    ) -> Option<TrackCommand> {
        let (wheelbase_m, max_steer_rad) = (vehicle.wheelbase_m, vehicle.max_steer_rad);
        let mv = self.path.moves.get(self.move_index)?;
        let samples = &mv.samples;
        let last = samples.len().checked_sub(1)?;
        let dist2 = |i: usize| {
            let p = samples[i].pose;
            (p.x - pose.x).powi(2) + (p.y - pose.y).powi(2)
        };
        // The nearest sample, searched forward from the last one.
        let mut i = self.sample_index.min(last);
        while i < last && dist2(i + 1) <= dist2(i) {
            i += 1;
        }
        self.sample_index = i;
        let r = samples[i];
        let (s, c) = r.pose.heading.sin_cos();
        let (dx, dy) = (pose.x - r.pose.x, pose.y - r.pose.y);
        let along = dx * c + dy * s;
        let lateral = -dx * s + dy * c;
        let heading_err = wrap_angle(pose.heading - r.pose.heading);
        let total = mv.length_m();
        // Past the last sample the projection counts too.
        let remaining = (total - r.s_m - mv.gear * along).max(0.0);
        let preview_s = r.s_m + speed_m_s * TRACK_PREVIEW_S;
        let ahead = |target: f64| {
            let k = i + ((target - r.s_m) / SAMPLE_STEP_M).max(0.0) as usize;
            samples[k.min(last)]
        };
        let kappa = ahead(preview_s).curvature
            - TRACK_LATERAL_GAIN * lateral
            - TRACK_HEADING_GAIN * mv.gear * heading_err;
        let steer = (kappa * wheelbase_m)
            .atan()
            .clamp(-max_steer_rad, max_steer_rad);
        let p = ahead(r.s_m + lookahead_m).pose;
        let travel = if mv.gear > 0.0 {
            pose.heading
        } else {
            pose.heading + std::f64::consts::PI
        };
        let bearing = wrap_angle((p.y - pose.y).atan2(p.x - pose.x) - travel);
        // Slow enough that the wheels can follow the path's steering over
        // the next STEER_WINDOW_M.
        let window = (STEER_WINDOW_M / SAMPLE_STEP_M) as usize;
        let turn = samples[i..=(i + window).min(last)]
            .iter()
            .map(|q| {
                ((q.curvature * wheelbase_m)
                    .atan()
                    .clamp(-max_steer_rad, max_steer_rad)
                    - steer_rad)
                    .abs()
            })
            .fold(0.0, f64::max);
        let speed_limit = vehicle.max_steer_rate_rad_s * STEER_WINDOW_M / turn.max(1e-9);
        Some(TrackCommand {
            speed_limit_m_s: speed_limit,
            steer_rad: steer,
            remaining_m: remaining,
            gear: mv.gear,
            bearing_rad: bearing,
            cross_track_m: lateral.abs(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::moves::Segment;
    use super::*;
    use crate::vehicle::advance;

    #[test]
    fn the_tracker_brings_the_car_back_onto_the_path_in_either_gear() {
        for gear in [1.0, -1.0] {
            let start = Pose {
                x: 0.0,
                y: 0.0,
                heading: 0.0,
            };
            let path = Path::from_segments(
                start,
                &[Segment {
                    gear,
                    curvature: 0.0,
                    length_m: 12.0,
                }],
            );
            let mut t = PathTracker::new(path);
            let v = crate::vehicle::preset("i20").unwrap();
            let (wb, max) = (v.wheelbase_m, v.max_steer_rad);
            let mut pose = Pose {
                x: 0.0,
                y: 0.4,
                heading: 0.0,
            };
            let mut steer = 0.0_f64;
            for _ in 0..400 {
                let Some(cmd) = t.command(pose, 1.0, steer, &v, 1.0) else {
                    break;
                };
                if cmd.remaining_m < 0.05 {
                    break;
                }
                steer += (cmd.steer_rad - steer).clamp(-0.06, 0.06);
                pose = advance(pose, gear, steer, wb, 0.05);
            }
            assert!(pose.y.abs() < 0.05, "gear {gear}: {pose:?}");
            assert!(pose.heading.abs() < 0.05, "gear {gear}: {pose:?}");
            let _ = max;
        }
    }
}
