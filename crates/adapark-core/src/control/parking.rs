//! The parking controller (φ1): a planned parallel-parking manoeuvre into
//! the slot, forward or reverse, tracked move by move.
//!
//! The authors' parking controller comes from their earlier hybrid system
//! and is not printed. Ours plans an arc-and-line manoeuvre for this car
//! (length, width, wheelbase, overhangs, steering limit) with
//! [`ManeuverPlanner`] when it takes charge: at the start, whenever the
//! avoidance controller hands back, when a body appears across the rest of
//! the plan, and, if the car ends a plan not parked, for a correction (at
//! most [`MAX_CORRECTIONS`]). Between those it only tracks the plan
//! ([`PathTracker`]), stopping at the end of each move and turning the
//! wheels for the next one at a standstill. When no plan is free, a plan
//! kept from before is tracked on only while the car is still on it (within
//! [`ON_PLAN_M`]) and its rest clears every body by the planner's margin;
//! otherwise the reactive controller ([`ReactiveParking`], a reference line
//! that can be taken up from anywhere) drives, and planning is tried again
//! every [`RETRY_TICKS`] ticks (the only planning not at a hand-over).
//!
//! A plan is only of use where the decision module lets this controller
//! drive: candidates are checked with [`ModeGuard`], which reads the
//! episode's sensor model noise-free along them beyond the goal threshold.
//! A plan made again from where the last one started (avoidance turned it
//! round) asks a larger sensor margin, and the fallback that avoidance may
//! interrupt is not used for it.

use super::maneuver::{Clearance, Executable, ManeuverPlanner};
use super::path::{Path, PathTracker, Segment, STEER_READY_RAD};
use super::reactive::ReactiveParking;
use super::sensing::{ModeGuard, SensorModel, GUARD_MARGIN_M};
use crate::sensors::SensorConfig;
use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::{ParkingSlot, Scenario, World};

/// Lateral gap left between the kerb and the parked car, metres (less when
/// the slot is too shallow).
pub const KERB_GAP_M: f64 = 0.3;
/// Gap left at the far end of the slot, metres.
pub const END_GAP_M: f64 = 0.4;
/// Slowest approach speed before stopping, metres per second.
pub const CREEP_SPEED_M_S: f64 = 0.25;
/// Pursuit distance as a multiple of the smallest turning radius.
pub const LOOKAHEAD_FACTOR: f64 = 0.3;
/// Heading tolerance of the controller's own alignment test, radians.
pub const ALIGN_TOLERANCE_RAD: f64 = 0.05;
/// Least margin between the footprint and the slot's sides in the
/// controller's own alignment test, metres: a pose passes only when every
/// corner of the body lies at least this far inside the slot rectangle.
pub const ALIGN_MARGIN_M: f64 = 0.02;
/// Deceleration gain towards a stop: speed = gain × remaining distance,
/// per second.
pub const STOP_GAIN: f64 = 1.5;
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
        ParkingGoal {
            center_x,
            center_y,
            heading,
            axle_x,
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
    /// The car has driven the whole plan and stopped.
    pub done: bool,
}

/// Most correction plans after a plan ends with the car not parked.
pub const MAX_CORRECTIONS: u32 = 3;
/// Ticks between attempts while no free plan exists.
pub const RETRY_TICKS: u32 = 20;
/// How far inside the decision module's goal threshold a move against the
/// gear of travel keeps the body centre, metres.
pub const BACK_MARGIN_M: f64 = 0.3;
/// Distance from the plan within which a hand-back keeps it, metres.
pub const ON_PLAN_M: f64 = 0.15;
/// Heading error from the plan within which a hand-back keeps it, radians.
pub const ON_PLAN_RAD: f64 = 0.1;
/// Cross-track error beyond which the plan counts as lost and is made
/// again, metres.
pub const LOST_M: f64 = 0.5;

/// Distance from the last plan's start within which a new plan counts as
/// made again, metres.
pub const REPEAT_M: f64 = 0.3;
/// Most times the margin of the sensor prediction grows for plans made
/// again from the same place.
pub const MAX_REPEATS: u32 = 4;

/// What a plan was asked: the rear-axle pose, the goal threshold less
/// [`BACK_MARGIN_M`] (metres), the decision module's group thresholds
/// (metres), the repeats so far and the static bodies (indices in the
/// world).
#[derive(Debug, Clone, PartialEq)]
struct Question {
    pose: Pose,
    within: f64,
    thresholds: [f64; 3],
    repeats: u32,
    bodies: Vec<usize>,
}

/// The mode guard as the planner asks it, noting whether it ever refused.
struct Guarded<'a> {
    guard: &'a ModeGuard<'a>,
    refused: &'a std::cell::Cell<bool>,
}

impl Executable for Guarded<'_> {
    fn path_ok(&self, path: &Path) -> bool {
        let ok = self.guard.path_parks(path);
        self.refused.set(self.refused.get() || !ok);
        ok
    }

    fn segments_ok(&self, start: Pose, segments: &[Segment]) -> bool {
        let ok = self.guard.segments_park(start, segments);
        self.refused.set(self.refused.get() || !ok);
        ok
    }
}

/// The planning parking controller.
#[derive(Debug, Clone)]
pub struct ParkingController {
    /// The goal.
    pub goal: ParkingGoal,
    /// The manoeuvre planner of this car and slot.
    pub planner: ManeuverPlanner,
    /// The plan being tracked, if any.
    pub tracker: Option<PathTracker>,
    /// Plans asked for so far (successful or not).
    pub plans: u32,
    /// Pursuit distance of the bearing given to the avoidance controller,
    /// metres.
    pub lookahead_m: f64,
    vehicle: VehicleSpec,
    corrections: u32,
    stopped: bool,
    exposed: bool,
    goal_threshold_m: f64,
    wait: u32,
    stale: bool,
    static_bodies: usize,
    slot: ParkingSlot,
    center_offset: f64,
    half_size: [f64; 2],
    /// What the last plan that failed was asked (the same question has the
    /// same answer).
    failed: Option<Question>,
    sensors: SensorModel,
    thresholds: [f64; 3],
    last_start: Option<Pose>,
    repeats: u32,
    /// Drives while no plan is held.
    reactive: ReactiveParking,
}

impl ParkingController {
    /// The controller for `vehicle` in `scenario`; it plans at its first
    /// command.
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let goal = ParkingGoal::new(scenario, vehicle, reverse);
        ParkingController {
            goal,
            planner: ManeuverPlanner::new(goal, scenario.slot, vehicle, reverse),
            tracker: None,
            plans: 0,
            lookahead_m: LOOKAHEAD_FACTOR * vehicle.min_turn_radius_m(),
            vehicle: vehicle.clone(),
            corrections: 0,
            stopped: true,
            exposed: false,
            goal_threshold_m: f64::INFINITY,
            wait: 0,
            stale: true,
            static_bodies: usize::MAX,
            slot: scenario.slot,
            center_offset: vehicle.center_offset_m(),
            half_size: [0.5 * vehicle.length_m, 0.5 * vehicle.width_m],
            failed: None,
            sensors: SensorModel::new(&SensorConfig::default(), vehicle, reverse),
            thresholds: [0.0; 3],
            last_start: None,
            repeats: 0,
            reactive: ReactiveParking::new(scenario, vehicle, reverse),
        }
    }

    /// Plans with the episode's sensor model `config` (noise left out) to
    /// predict what the decision module will do along a candidate.
    pub fn set_sensor_model(&mut self, config: &SensorConfig) {
        self.sensors = SensorModel::new(config, &self.vehicle, self.planner.travel_gear < 0.0);
    }

    /// The avoidance controller handed back with the rear axle at `pose`:
    /// a new plan at the next command, unless the car is still on the plan
    /// (within [`ON_PLAN_M`] and [`ON_PLAN_RAD`] of it) in a move in the gear
    /// of travel.
    pub fn replan(&mut self, pose: Pose) {
        self.reactive.replan(pose);
        let travel = self.planner.travel_gear;
        let on_plan = self.tracker.as_ref().is_some_and(|t| {
            // A move against the gear of travel was just turned round by
            // avoidance: never keep it.
            t.current().is_some_and(|m| m.gear == travel)
                && t.remaining_samples().take(1).all(|s| {
                    (s.pose.x - pose.x).hypot(s.pose.y - pose.y) <= ON_PLAN_M
                        && wrap_angle(s.pose.heading - pose.heading).abs() <= ON_PLAN_RAD
                })
        });
        if self.stale || !on_plan {
            self.stale = true;
            self.wait = 0;
        }
    }

    fn plan(&mut self, pose: Pose, world: &World) {
        self.plans += 1;
        let within = self.goal_threshold_m - BACK_MARGIN_M;
        let bodies: Vec<usize> = world
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| b.active && !b.moving)
            .map(|(i, _)| i)
            .collect();
        self.static_bodies = bodies.len();
        let question = Question {
            pose,
            within,
            thresholds: self.thresholds,
            repeats: self.repeats,
            bodies,
        };
        // A car standing where a plan failed, among the same bodies and
        // asked the same: the same search would fail again.
        let clear = Clearance::new(world, &self.vehicle);
        let res = if self.failed.as_ref() == Some(&question) {
            None
        } else {
            let guard = ModeGuard {
                model: &self.sensors,
                world,
                goal: [self.goal.center_x, self.goal.center_y],
                goal_threshold_m: self.goal_threshold_m,
                thresholds: self.thresholds,
                // A plan made again from where the last one started was
                // turned round by avoidance: ask more of the sensors.
                margin_m: GUARD_MARGIN_M * f64::from(1 + 2 * self.repeats.min(MAX_REPEATS)),
            };
            // Whether the guard refused a collision-free candidate: if it
            // never did, the fallback's search (the same candidates, a
            // looser predicate) would fail as this one did.
            let refused = std::cell::Cell::new(false);
            let checked = Guarded {
                guard: &guard,
                refused: &refused,
            };
            let mut res = self.planner.plan(pose, &clear, &checked);
            if res.is_none() && self.repeats == 0 && refused.get() {
                // None that the decision module leaves alone: one that
                // avoidance may interrupt on the way in, but with every move
                // against the gear of travel kept inside the goal threshold
                // (avoidance would turn it round tick after tick).
                let (travel, goal) = (self.planner.travel_gear, guard.goal);
                let sensors = &self.sensors;
                res = self.planner.plan(pose, &clear, &|p: &Path| {
                    p.moves.iter().filter(|m| m.gear != travel).all(|m| {
                        m.samples.iter().all(|s| {
                            let c = sensors.center(s.pose);
                            (c[0] - goal[0]).hypot(c[1] - goal[1]) < within
                        })
                    })
                });
            }
            res
        };
        match res {
            Some(path) => {
                self.tracker = Some(PathTracker::new(path));
                self.stale = false;
                self.failed = None;
                let again = self.last_start.is_some_and(|p| {
                    (p.x - pose.x).hypot(p.y - pose.y) <= REPEAT_M
                        && wrap_angle(p.heading - pose.heading).abs() <= ON_PLAN_RAD
                });
                self.repeats = if again { self.repeats + 1 } else { 0 };
                self.last_start = Some(pose);
            }
            None => {
                self.stale = true;
                self.wait = RETRY_TICKS;
                self.failed = Some(question);
                // The plan kept is no use when the car has left it or a
                // body comes within the planner's margin of the rest of it
                // (measured, docs/planned-parking.md: tracking such plans on after a
                // detour drove the large cars into the kerb or the
                // obstacle; the reactive controller takes over instead).
                let lost = self.tracker.as_ref().is_some_and(|t| {
                    let off = t
                        .remaining_samples()
                        .map(|s| (s.pose.x - pose.x).hypot(s.pose.y - pose.y))
                        .fold(f64::INFINITY, f64::min);
                    off > ON_PLAN_M
                        || !clear.samples_clear(t.remaining_samples(), self.planner.margin_m())
                });
                if lost {
                    self.tracker = None;
                    self.reactive.replan(pose);
                }
            }
        }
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

    /// The command for a car whose rear axle is at `pose` with the wheels at
    /// `steer_rad` (radians) among the bodies of `world`, with the decision
    /// module's goal threshold `goal_threshold_m` (metres) and group
    /// thresholds `thresholds` ([left, front, right], metres): beyond the
    /// goal threshold avoidance takes over when the front or right group
    /// reads below its threshold, so a plan must keep them clear there as
    /// the sensors predict ([`ModeGuard`]; failing that, the plan may be
    /// interrupted on the way in but a first move against the gear of travel
    /// stays [`BACK_MARGIN_M`] inside the goal threshold, else avoidance
    /// would turn the car round tick after tick), and a failed plan is tried
    /// again as soon as the car comes inside.
    pub fn command(
        &mut self,
        pose: Pose,
        steer_rad: f64,
        world: &World,
        goal_threshold_m: f64,
        thresholds: [f64; 3],
    ) -> ParkingCommand {
        let (sn, cs) = pose.heading.sin_cos();
        let g = (pose.x + self.center_offset * cs - self.goal.center_x)
            .hypot(pose.y + self.center_offset * sn - self.goal.center_y);
        let exposed = g > goal_threshold_m - BACK_MARGIN_M;
        if self.exposed && !exposed && self.stale {
            self.wait = 0;
        }
        self.exposed = exposed;
        self.goal_threshold_m = goal_threshold_m;
        self.thresholds = thresholds;
        if self.stale {
            if self.wait == 0 {
                self.plan(pose, world);
            } else {
                self.wait -= 1;
            }
        } else {
            // A body that appeared (or went) since the plan: is the rest
            // of the plan still free?
            let n = world
                .bodies
                .iter()
                .filter(|b| b.active && !b.moving)
                .count();
            if n != self.static_bodies {
                let clear = Clearance::new(world, &self.vehicle);
                self.static_bodies = n;
                let margin = self.planner.margin_m();
                let free = self
                    .tracker
                    .as_ref()
                    .is_none_or(|t| clear.samples_clear(t.remaining_samples(), margin));
                if !free {
                    self.plan(pose, world);
                }
            }
        }
        let v = &self.vehicle;
        let cruise = v.cruise_speed_m_s;
        let Some(tracker) = self.tracker.as_mut() else {
            return self.reactive.command(pose);
        };
        if let Some(cmd) = tracker.command(pose, cruise, steer_rad, v, self.lookahead_m) {
            if cmd.remaining_m <= STOP_DISTANCE_M {
                tracker.next_move();
                self.stopped = true;
                // Stop here; the next tick starts the next move.
                let steer = tracker
                    .command(pose, 0.0, steer_rad, v, self.lookahead_m)
                    .map_or(steer_rad, |c| c.steer_rad);
                return ParkingCommand {
                    steer_rad: steer,
                    speed_m_s: 0.0,
                    target_bearing_rad: cmd.bearing_rad,
                    done: false,
                };
            }
            if cmd.cross_track_m > LOST_M && !self.stale {
                self.stale = true;
                self.wait = 0;
            }
            // After a stop the wheels turn for the next move first.
            let ready = !self.stopped || (cmd.steer_rad - steer_rad).abs() <= STEER_READY_RAD;
            if ready {
                self.stopped = false;
            }
            let speed = if ready || tracker.started() {
                (STOP_GAIN * cmd.remaining_m)
                    .min(cmd.speed_limit_m_s)
                    .clamp(CREEP_SPEED_M_S, cruise)
            } else {
                0.0
            };
            return ParkingCommand {
                steer_rad: cmd.steer_rad,
                speed_m_s: cmd.gear * speed,
                target_bearing_rad: self.reactive.bearing(pose),
                done: false,
            };
        }
        // The whole plan driven.
        if !self.aligned(pose) && self.corrections < MAX_CORRECTIONS {
            self.corrections += 1;
            self.plan(pose, world);
            if !self.stale {
                return ParkingCommand {
                    steer_rad,
                    speed_m_s: 0.0,
                    target_bearing_rad: 0.0,
                    done: false,
                };
            }
        }
        ParkingCommand {
            steer_rad,
            speed_m_s: 0.0,
            target_bearing_rad: 0.0,
            done: true,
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
            let c = ParkingController::new(&sc, &v, false);
            let at = |dy: f64, heading: f64| Pose {
                x: c.goal.axle_x,
                y: c.goal.center_y + dy,
                heading,
            };
            assert!(c.aligned(at(0.0, 0.0)), "{name} at the goal");
            // Shifted until the kerb-side edge is 0.01 m short of the margin.
            let room = c.goal.center_y - 0.5 * v.width_m - sc.slot.kerb_y_m;
            assert!(
                !c.aligned(at(-(room - ALIGN_MARGIN_M + 0.01), 0.0)),
                "{name}"
            );
            assert!(
                c.aligned(at(-(room - ALIGN_MARGIN_M - 0.01), 0.0)),
                "{name}"
            );
            // Turned: the corners swing out even on the goal line.
            assert!(!c.aligned(at(0.0, 2.0 * ALIGN_TOLERANCE_RAD)), "{name}");
        }
    }

    #[test]
    fn without_a_free_plan_the_reactive_controller_drives() {
        use crate::world::{Obstacle, ShapeSpec};
        use std::sync::Arc;
        // A block across the whole lane between the car and the slot: no
        // manoeuvre is free, so the command is the reactive controller's.
        let mut sc = crate::world::embedded("empty").unwrap();
        sc.obstacles.push(Obstacle {
            name: "block".into(),
            shape: ShapeSpec::Box {
                center: [8.0, 10.0],
                size: [0.4, 10.0],
                angle_rad: 0.0,
            },
            appear: Default::default(),
            motion: None,
        });
        let v = crate::vehicle::preset("i20").unwrap();
        let mut world = World::new(Arc::new(sc.clone()));
        world.update(0.0, 0.0);
        let start = Pose {
            x: sc.start.x_m,
            y: sc.start.y_m,
            heading: 0.0,
        };
        let mut c = ParkingController::new(&sc, &v, false);
        let mut reactive = ReactiveParking::new(&sc, &v, false);
        let cmd = c.command(start, 0.0, &world, 6.0, [1.0; 3]);
        assert!(c.tracker.is_none(), "no plan is free");
        assert_eq!(c.plans, 1);
        assert_eq!(cmd, reactive.command(start));
        assert!(cmd.speed_m_s > 0.0);
    }
}
