//! What the plan knows, and the sensors' supervision of the manoeuvre.
//!
//! The paper's car "does not have any prior information about the
//! environment". The plan knows a body once any ultrasonic reading has
//! returned from it (object level: from then on its shape is known), and at
//! the hand-over the slot as a park-assist measures it while passing: the
//! bodies that bound it (the kerb, the parked cars or the wall at its ends).
//!
//! During the manoeuvre the supervisor reads every tick's readings against
//! what the plan knew:
//! - a reading from a static body the plan did not know (the reading is
//!   shorter than the plan's world predicts there) makes it known; when the
//!   rest of the plan no longer clears it the car stops and replans;
//! - a moving body the sensors have returned from is tracked (its place
//!   read every tick, its velocity from the last two, the ends of its
//!   travel where it turned back), and its course is predicted over the
//!   next [`PREDICTION_S`]: when the body, on its course, would meet the
//!   car where it stands ([`CONTACT_MARGIN_M`]) the car drives on if that
//!   meets it later or never; otherwise it stands while driving on would
//!   come within [`MOVING_MARGIN_M`] of the body, going on or turned back;
//! - after every [`REPLAN_WAIT_TICKS`] of waiting the car plans around
//!   where the bodies travel (once known at both ends), keeping its plan
//!   if there is none; [`MAX_WAIT_TICKS`] of waiting in all end the
//!   manoeuvre (`blocked`).

use super::clearance::{body_box, Clearance};
use super::tracker::{move_speed, PathTracker};
use crate::vehicle::{Pose, VehicleSpec};
use crate::world::{Body, ConvexShape, Footprint, ParkingSlot, ShapeSpec, World};

/// Clearance a moving body must keep from the car, predicted, metres.
pub const MOVING_MARGIN_M: f64 = 0.2;
/// Predicted clearance below which a moving body is taken to meet the car,
/// metres.
pub const CONTACT_MARGIN_M: f64 = 0.1;
/// Horizon over which a moving body's course is predicted, seconds.
pub const PREDICTION_S: f64 = 3.0;
/// Step of the prediction, seconds.
pub const PREDICTION_STEP_S: f64 = 0.1;
/// Ticks of waiting for moving bodies after which the car plans again
/// around where they travel (once each body is seen to turn at both ends).
pub const REPLAN_WAIT_TICKS: u32 = 60;
/// Longest wait for moving bodies in one manoeuvre, all told, ticks.
pub const MAX_WAIT_TICKS: u32 = 600;
/// Reach of the slot's measurement beyond its ends and below its kerb,
/// metres.
pub const SLOT_REACH_M: f64 = 0.6;

/// The bodies the plan knows, and the supervisor's wait.
#[derive(Debug, Clone, Default)]
pub struct Supervisor {
    /// Per body of the world: the plan knows it.
    pub known: Vec<bool>,
    /// Ticks waited for moving bodies so far in the manoeuvre, all told.
    pub waited: u32,
    /// Per body: the track of a moving body the sensors have returned
    /// from, `None` for the others.
    tracks: Vec<Option<Track>>,
    /// Where moving bodies travel (each seen to turn at both ends), with
    /// [`MOVING_MARGIN_M`] about it: static bodies the plan keeps clear of
    /// once the car has waited [`REPLAN_WAIT_TICKS`] for them.
    pub travels: Vec<Body>,
    /// Per body: its travel has been added to `travels` (or tried).
    travel_tried: Vec<bool>,
}

/// A moving body's course as the supervisor reads it: its place every
/// tick, its velocity from the last two readings, and, per axis, the ends
/// of its travel where it has been seen to turn back.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Track {
    /// Displacement at the last reading, metres.
    offset: [f64; 2],
    /// Velocity, metres per second.
    velocity: [f64; 2],
    /// Per axis: the least displacement read, and whether it turned there.
    low: [(f64, bool); 2],
    /// Per axis: the greatest displacement read, and whether it turned there.
    high: [(f64, bool); 2],
}

impl Track {
    fn new(offset: [f64; 2]) -> Track {
        Track {
            offset,
            velocity: [0.0; 2],
            low: offset.map(|o| (o, false)),
            high: offset.map(|o| (o, false)),
        }
    }

    /// The next reading, `tick_s` seconds after the last.
    fn read(&mut self, offset: [f64; 2], tick_s: f64) {
        for (a, &to) in offset.iter().enumerate() {
            let v = (to - self.offset[a]) / tick_s;
            let before = self.velocity[a];
            if before > 0.0 && v <= 0.0 {
                self.high[a].1 = true;
            } else if before < 0.0 && v >= 0.0 {
                self.low[a].1 = true;
            }
            self.velocity[a] = v;
            self.low[a].0 = self.low[a].0.min(to);
            self.high[a].0 = self.high[a].0.max(to);
        }
        self.offset = offset;
    }

    /// The box its bounding box `now` (x min, y min, x max, y max, metres)
    /// sweeps between the ends of its travel, once it has been seen to
    /// turn at both ends of every axis it moves along.
    fn travel(&self, now: [f64; 4]) -> Option<[f64; 4]> {
        let known = (0..2)
            .all(|a| self.high[a].0 - self.low[a].0 < 1e-6 || (self.low[a].1 && self.high[a].1));
        known.then(|| {
            [
                now[0] + self.low[0].0 - self.offset[0],
                now[1] + self.low[1].0 - self.offset[1],
                now[2] + self.high[0].0 - self.offset[0],
                now[3] + self.high[1].0 - self.offset[1],
            ]
        })
    }

    /// Its displacement from where it is now after `t_s` seconds at
    /// `sign` (+1, or −1: turned back) times its velocity, kept within the
    /// ends it has been seen to turn at, metres.
    fn shift(&self, sign: f64, t_s: f64) -> [f64; 2] {
        std::array::from_fn(|a| {
            let mut to = self.offset[a] + sign * self.velocity[a] * t_s;
            if self.high[a].1 {
                to = to.min(self.high[a].0);
            }
            if self.low[a].1 {
                to = to.max(self.low[a].0);
            }
            to - self.offset[a]
        })
    }
}

impl Supervisor {
    /// Marks as known the static bodies that bound `slot` (the slot as
    /// measured at the hand-over).
    pub fn measure_slot(&mut self, world: &World, slot: &ParkingSlot) {
        self.known.resize(world.bodies.len(), false);
        let (x0, x1) = (slot.x_min_m - SLOT_REACH_M, slot.x_max_m + SLOT_REACH_M);
        let (y0, y1) = (slot.kerb_y_m - SLOT_REACH_M, slot.kerb_y_m + slot.depth_m);
        for (k, b) in self.known.iter_mut().zip(&world.bodies) {
            if b.active && !b.moving {
                let [bx0, by0, bx1, by1] = body_box(b);
                if bx0 <= x1 && bx1 >= x0 && by0 <= y1 && by1 >= y0 {
                    *k = true;
                }
            }
        }
    }

    /// Learns the static bodies the sensors have returned from (`seen`, per
    /// body); true when one of them was not known before.
    pub fn learn(&mut self, world: &World, seen: &[bool]) -> bool {
        self.known.resize(world.bodies.len(), false);
        let mut new = false;
        for ((k, &s), b) in self.known.iter_mut().zip(seen).zip(&world.bodies) {
            if s && !*k && b.active && !b.moving {
                *k = true;
                new = true;
            }
        }
        new
    }

    /// The static bodies the plan knows and the travels of moving ones it
    /// keeps clear of, against the footprint of `vehicle`.
    pub fn clearance<'a>(&'a self, world: &'a World, vehicle: &VehicleSpec) -> Clearance<'a> {
        Clearance::among(world, vehicle, |i, b| {
            !b.moving && self.known.get(i).copied().unwrap_or(false)
        })
        .and(&self.travels)
    }

    /// Adds to [`travels`](Self::travels) where each tracked moving body
    /// travels, for those not tried yet whose travel is known; true when
    /// one was added.
    pub fn avoid_travels(&mut self, world: &World) -> bool {
        self.travel_tried.resize(world.bodies.len(), false);
        let mut added = false;
        for (i, t) in self.tracks.iter().enumerate() {
            let Some(t) = t else { continue };
            if self.travel_tried[i] {
                continue;
            }
            let Some(b) = t.travel(body_box(&world.bodies[i])) else {
                continue;
            };
            let m = MOVING_MARGIN_M;
            let spec = ShapeSpec::Box {
                center: [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])],
                size: [b[2] - b[0] + 2.0 * m, b[3] - b[1] + 2.0 * m],
                angle_rad: 0.0,
            };
            if let Some(shape) = ConvexShape::from_spec(&spec) {
                self.travels.push(Body::fixed(shape));
                self.travel_tried[i] = true;
                added = true;
            }
        }
        added
    }

    /// Reads the moving bodies the sensors have returned from (`seen`, per
    /// body) once a tick of `tick_s` seconds: their places, and their
    /// velocities from the reading before.
    pub fn track(&mut self, world: &World, seen: &[bool], tick_s: f64) {
        self.tracks.resize(world.bodies.len(), None);
        for ((t, b), &s) in self.tracks.iter_mut().zip(&world.bodies).zip(seen) {
            if !(b.moving && b.active && s) {
                *t = None;
                continue;
            }
            match t {
                Some(t) => t.read(b.offset, tick_s),
                None => *t = Some(Track::new(b.offset)),
            }
        }
    }

    /// True when the car whose rear axle is at `pose`, following `tracker`
    /// at most at `cruise_m_s` (metres per second), should stand, the
    /// tracked moving bodies' courses predicted over [`PREDICTION_S`]: when
    /// a body on its course would meet the car standing at `pose` (within
    /// [`CONTACT_MARGIN_M`]), only if driving on along the current move
    /// meets it no later; otherwise when driving on would come within
    /// [`MOVING_MARGIN_M`] of a body going on or turned back.
    pub fn moving_in_the_way(
        &self,
        world: &World,
        vehicle: &VehicleSpec,
        pose: Pose,
        tracker: &PathTracker,
        cruise_m_s: f64,
    ) -> bool {
        if self.tracks.iter().all(Option::is_none) {
            return false;
        }
        let samples = tracker.current_samples();
        let Some(first) = samples.first() else {
            return false;
        };
        // No tracked body can come near: every point of the footprint
        // stays within the axle's reach of a rear axle that drives at most
        // the rest of the move.
        let footprint = Footprint::of(vehicle);
        let [hl, hw] = footprint.half;
        let total = samples.last().map_or(0.0, |l| l.s_m);
        let reach = (vehicle.center_offset_m().abs() + hl).hypot(hw)
            + (total - first.s_m).min(cruise_m_s * PREDICTION_S)
            + MOVING_MARGIN_M;
        let may_come_near = |i: usize, t: &Track, car: [f64; 4], slack: f64| {
            let b = body_box(&world.bodies[i]);
            let grow = t.velocity.map(|v| v.abs() * PREDICTION_S + slack);
            !(b[0] - grow[0] > car[2]
                || b[2] + grow[0] < car[0]
                || b[1] - grow[1] > car[3]
                || b[3] + grow[1] < car[1])
        };
        let axle = [pose.x, pose.y, pose.x, pose.y];
        if !self
            .tracks
            .iter()
            .enumerate()
            .any(|(i, t)| t.as_ref().is_some_and(|t| may_come_near(i, t, axle, reach)))
        {
            return false;
        }
        let steps = (PREDICTION_S / PREDICTION_STEP_S).round() as usize;
        // Where the car is at each step driving on (with the sine and
        // cosine of its heading): along the move at the speed the
        // controller commands (slowing to its stop), then standing at its
        // end.
        let here = (pose, pose.heading.sin_cos());
        let mut s = first.s_m;
        let mut ahead = Vec::with_capacity(steps + 1);
        for _ in 0..=steps {
            let k =
                (((s - first.s_m) / super::moves::SAMPLE_STEP_M) as usize).min(samples.len() - 1);
            ahead.push(if k == 0 {
                here
            } else {
                (samples[k].pose, samples[k].sin_cos)
            });
            let speed = move_speed(total - s, cruise_m_s);
            s = (s + speed * PREDICTION_STEP_S).min(total);
        }
        // The tracked bodies that can come near the car over the horizon:
        // the box of the car's footprint at every step against the body's
        // box grown by its travel over the horizon either way.
        let car = ahead.iter().fold(
            [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            |b, (p, sc)| {
                let c = footprint.center(p.x, p.y, *sc);
                let ex = hl * sc.1.abs() + hw * sc.0.abs();
                let ey = hl * sc.0.abs() + hw * sc.1.abs();
                [
                    b[0].min(c[0] - ex),
                    b[1].min(c[1] - ey),
                    b[2].max(c[0] + ex),
                    b[3].max(c[1] + ey),
                ]
            },
        );
        let near: Vec<(Clearance, &Track)> = self
            .tracks
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                let t = t.as_ref()?;
                may_come_near(i, t, car, MOVING_MARGIN_M)
                    .then(|| (Clearance::among(world, vehicle, |j, _| j == i), t))
            })
            .collect();
        if near.is_empty() {
            return false;
        }
        // The first step at which the car, at `at(step)`, comes within the
        // margin of a tracked body (seen from the body: the car moves by
        // minus the body's displacement).
        let first_meeting =
            |at: &dyn Fn(usize) -> (Pose, (f64, f64)), signs: &[f64], margin: f64| {
                let mut soonest = usize::MAX;
                for (clear, track) in &near {
                    if let Some(k) = (0..=steps.min(soonest)).find(|&k| {
                        let t = k as f64 * PREDICTION_STEP_S;
                        let (p, sc) = at(k);
                        signs.iter().any(|sign| {
                            let d = track.shift(*sign, t);
                            let shifted = Pose {
                                x: p.x - d[0],
                                y: p.y - d[1],
                                heading: p.heading,
                            };
                            !clear.pose_clear_with(shifted, sc, margin)
                        })
                    }) {
                        soonest = soonest.min(k);
                    }
                }
                soonest
            };
        let standing = first_meeting(&|_| here, &[1.0], CONTACT_MARGIN_M);
        if standing != usize::MAX {
            // On its course the body meets the car where it stands: drive
            // on when that meets it later.
            return first_meeting(&|k| ahead[k], &[1.0], CONTACT_MARGIN_M) <= standing;
        }
        // Standing is safe: drive on only when that stays safe should the
        // body turn back.
        first_meeting(&|k| ahead[k], &[1.0, -1.0], MOVING_MARGIN_M) != usize::MAX
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::super::moves::{Path, Segment};
    use super::*;
    use crate::vehicle::preset;
    use crate::world::{embedded, Appearance, Obstacle, PathMotion, ShapeSpec};

    #[test]
    fn a_track_turns_back_only_at_the_ends_it_has_been_seen_to_turn_at() {
        let mut t = Track::new([0.0, 0.0]);
        for k in 1..=10 {
            t.read([0.0, 0.03 * k as f64], 0.05);
        }
        // Not seen to turn yet: its course runs on.
        assert!((t.shift(1.0, 1.0)[1] - 0.6).abs() < 1e-9);
        assert!((t.shift(-1.0, 1.0)[1] + 0.6).abs() < 1e-9);
        t.read([0.0, 0.27], 0.05);
        assert!(t.high[1].1 && !t.low[1].1);
        // Turned back at 0.3 m: it goes no higher, and on down at will.
        assert!((t.shift(-1.0, 10.0)[1] - 0.03).abs() < 1e-9);
        assert!((t.shift(1.0, 1.0)[1] + 0.6).abs() < 1e-9);
        assert_eq!(t.shift(1.0, 1.0)[0], 0.0);
    }

    /// The empty road with a 0.5 m box at `center` moving along y at
    /// `speed_y` (metres per second) for 10 m, the world after one
    /// `tick_s` of it, the supervisor tracking it over that tick, and a
    /// straight forward move of 4 m from `start`.
    fn crossing(center: [f64; 2], speed_y: f64, start: Pose) -> (World, Supervisor, PathTracker) {
        let mut sc = embedded("empty").unwrap();
        sc.obstacles.push(Obstacle {
            name: "a trolley".into(),
            shape: ShapeSpec::Box {
                center,
                size: [0.5, 0.5],
                angle_rad: 0.0,
            },
            appear: Appearance::Always,
            motion: Some(PathMotion {
                waypoints: vec![[center[0], center[1] + 10.0 * speed_y.signum()]],
                speed_m_s: speed_y.abs(),
                looped: false,
            }),
        });
        sc.validate().unwrap();
        let mut world = World::new(Arc::new(sc));
        let seen = vec![true; world.bodies.len()];
        let mut sup = Supervisor::default();
        world.update(0.0, 0.0);
        sup.track(&world, &seen, 0.05);
        world.update(0.05, 0.0);
        sup.track(&world, &seen, 0.05);
        let seg = Segment {
            gear: 1.0,
            curvature: 0.0,
            length_m: 4.0,
        };
        let tracker = PathTracker::new(Path::from_segments(start, &[seg]));
        (world, sup, tracker)
    }

    #[test]
    fn the_car_stands_for_a_body_crossing_the_move_ahead_and_drives_away_from_one_coming_at_it() {
        let v = preset("i20").unwrap();
        let start = Pose {
            x: 5.0,
            y: 9.0,
            heading: 0.0,
        };
        // 1.5 m ahead of the front bumper, coming up from below the lane.
        let ahead = [5.0 + v.wheelbase_m + v.front_overhang_m() + 1.5, 7.0];
        let (world, sup, tracker) = crossing(ahead, 0.6, start);
        assert!(sup.moving_in_the_way(&world, &v, start, &tracker, v.cruise_speed_m_s));
        // Lower down, going away from the lane: clear even should it turn
        // back.
        let (world, sup, tracker) = crossing([ahead[0], 5.8], -0.6, start);
        assert!(!sup.moving_in_the_way(&world, &v, start, &tracker, v.cruise_speed_m_s));
        // Coming up at the car's rear, where driving on leaves it behind.
        let (world, sup, tracker) = crossing([5.0 - 0.3, 7.0], 0.6, start);
        assert!(!sup.moving_in_the_way(&world, &v, start, &tracker, v.cruise_speed_m_s));
        // No moving body tracked: nothing in the way.
        let (world, _, tracker) = crossing(ahead, 0.6, start);
        let sup = Supervisor::default();
        assert!(!sup.moving_in_the_way(&world, &v, start, &tracker, v.cruise_speed_m_s));
    }
}
