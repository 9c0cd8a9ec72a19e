//! What the decision module will do along a planned path: a plan is only
//! executable where the decision module leaves the parking controller in
//! charge, so the planner predicts the sensors along each candidate.
//!
//! Beyond the goal threshold the decision module hands over to avoidance
//! as soon as the front or right group (frame of travel) reads below its
//! threshold. [`ModeGuard`] reads the episode's sensor model noise-free at
//! samples of a candidate path that lie beyond the goal threshold (every
//! [`GUARD_STRIDE`]-th sample and the last of each move) against the
//! world's bodies, and rejects the candidate when a group would read below
//! its threshold plus a margin.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use super::path::{Path, PathSample, Segment};
use crate::sensors::{group_distances, SensorConfig, UltrasonicArray, SENSOR_COUNT};
use crate::vehicle::{Pose, VehicleSpec};
use crate::world::World;

/// Samples between two predicted readings (0.2 m of path).
pub const GUARD_STRIDE: usize = 4;
/// Margin above a group's threshold that a predicted reading must keep,
/// metres (tracking error, and the factors drifting while the plan is
/// driven).
pub const GUARD_MARGIN_M: f64 = 0.05;
/// Margin below the goal threshold within which samples are checked too,
/// metres.
pub const GUARD_GOAL_MARGIN_M: f64 = 0.1;

/// The noise-free sensor model of the episode, for predictions.
#[derive(Debug, Clone)]
pub struct SensorModel {
    array: UltrasonicArray,
    reverse: bool,
    center_offset: f64,
}

impl SensorModel {
    /// `config` on `vehicle` without noise or dropout, grouped for the
    /// direction of travel (`reverse`).
    pub fn new(config: &SensorConfig, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let config = SensorConfig {
            noise_std_m: 0.0,
            dropout_probability: 0.0,
            ..config.clone()
        };
        SensorModel {
            array: UltrasonicArray::new(config, vehicle),
            reverse,
            center_offset: vehicle.center_offset_m(),
        }
    }

    /// Body centre of the rear-axle pose `pose`, metres.
    #[inline]
    pub fn center(&self, pose: Pose) -> [f64; 2] {
        let (s, c) = pose.heading.sin_cos();
        [
            pose.x + self.center_offset * c,
            pose.y + self.center_offset * s,
        ]
    }

    /// The group distances [d1, d2, d3] (metres, frame of travel) the car
    /// whose rear axle is at `pose` would read among the bodies of `world`.
    pub fn groups(&self, world: &World, pose: Pose) -> [f64; 3] {
        let mut readings = [0.0; SENSOR_COUNT];
        // No noise: the generator is never drawn from.
        let mut rng = Pcg64Mcg::seed_from_u64(0);
        self.array.read(
            world,
            self.center(pose),
            pose.heading,
            &mut rng,
            &mut readings,
        );
        group_distances(&readings, self.reverse)
    }
}

/// The decision module's view of a candidate path: does the parking
/// controller stay in charge along it?
#[derive(Debug, Clone, Copy)]
pub struct ModeGuard<'a> {
    /// The sensor model.
    pub model: &'a SensorModel,
    /// The world whose bodies the sensors see.
    pub world: &'a World,
    /// Goal body centre, metres.
    pub goal: [f64; 2],
    /// Goal-distance threshold of the decision module, metres.
    pub goal_threshold_m: f64,
    /// Thresholds of the groups [left, front, right], metres.
    pub thresholds: [f64; 3],
    /// Margin a reading keeps above its threshold, metres.
    pub margin_m: f64,
}

impl ModeGuard<'_> {
    /// True when at `pose` the decision module would leave the parking
    /// controller in charge (with the margins).
    pub fn pose_parks(&self, pose: Pose) -> bool {
        let c = self.model.center(pose);
        let g = (c[0] - self.goal[0]).hypot(c[1] - self.goal[1]);
        if g <= self.goal_threshold_m - GUARD_GOAL_MARGIN_M {
            return true;
        }
        let d = self.model.groups(self.world, pose);
        d[1] >= self.thresholds[1] + self.margin_m && d[2] >= self.thresholds[2] + self.margin_m
    }

    /// True along `samples` (every [`GUARD_STRIDE`]-th and the last).
    pub fn samples_park(&self, samples: &[PathSample]) -> bool {
        let n = samples.len();
        samples
            .iter()
            .enumerate()
            .filter(|(i, _)| i % GUARD_STRIDE == 0 || i + 1 == n)
            .all(|(_, s)| self.pose_parks(s.pose))
    }

    /// True along every move of `path`.
    pub fn path_parks(&self, path: &Path) -> bool {
        path.moves.iter().all(|m| self.samples_park(&m.samples))
    }

    /// [`path_parks`](Self::path_parks) on the path from `start` through
    /// `segments` (as [`Path::from_segments`] makes it), making only the
    /// samples it reads.
    pub fn segments_park(&self, start: Pose, segments: &[Segment]) -> bool {
        Path::visit_samples(
            start,
            segments,
            |i, n| i % GUARD_STRIDE == 0 || i + 1 == n,
            |p| self.pose_parks(p),
        )
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::world::{embedded, Obstacle, ShapeSpec};

    #[test]
    fn a_body_ahead_stops_parking_only_beyond_the_goal_threshold() {
        let mut sc = embedded("empty").unwrap();
        let v = crate::vehicle::preset("i20").unwrap();
        let y = sc.lane_y_m;
        sc.obstacles.push(Obstacle {
            name: "block".into(),
            shape: ShapeSpec::Box {
                center: [10.0, y],
                size: [1.0, 1.0],
                angle_rad: 0.0,
            },
            appear: Default::default(),
            motion: None,
        });
        let mut world = World::new(Arc::new(sc));
        world.update(0.0, 0.0);
        let model = SensorModel::new(&SensorConfig::default(), &v, false);
        // Rear axle so that the front bumper is 1 m short of the block.
        let x = 9.5 - 1.0 - (v.length_m - v.rear_overhang_m);
        let pose = Pose { x, y, heading: 0.0 };
        let d = model.groups(&world, pose);
        assert!((d[1] - 1.0).abs() < 0.05, "{d:?}");
        let c = model.center(pose);
        let mut guard = ModeGuard {
            model: &model,
            world: &world,
            goal: [c[0] + 20.0, c[1]],
            goal_threshold_m: 5.0,
            thresholds: [1.5; 3],
            margin_m: GUARD_MARGIN_M,
        };
        assert!(!guard.pose_parks(pose));
        guard.thresholds = [0.9; 3];
        assert!(guard.pose_parks(pose));
        guard.thresholds = [1.5; 3];
        guard.goal = [c[0] + 3.0, c[1]];
        assert!(guard.pose_parks(pose), "inside the goal threshold");
    }
}
