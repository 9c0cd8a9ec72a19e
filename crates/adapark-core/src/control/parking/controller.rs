//! The parking controller (φ1) in its two phases.
//!
//! - **Approach**: lane pursuit towards the slot ([`Approach`]); the
//!   decision module of Algorithm 1 hands the car to the avoidance
//!   controller whenever a body comes inside the memberships.
//! - **Manoeuvre**: from the first tick at which the goal is within the
//!   decision module's goal threshold (where Algorithm 1 leaves the car to
//!   the parking controller alone) the plan owns the car. The planner
//!   ([`ManeuverPlanner`]) plans the whole manoeuvre among the bodies the
//!   car knows ([`Supervisor`]) and the tracker drives it move by move,
//!   stopping at the end of each. At every stop the rest of the plan is
//!   checked from where the car really stands: kept when the car is on it,
//!   else driven from there when that clears the bodies, else planned again.
//!   The supervisor stops the car for bodies the plan did not know and for
//!   moving ones. When no plan exists the controller ends the episode with
//!   that cause ([`ManoeuvreFailure`]), never driving blind.

use super::approach::Approach;
use super::clearance::pose_clear_in;
use super::goal::{aligned_in_slot, ManoeuvreFailure, ParkingCommand, ParkingGoal};
use super::moves::{by_move, refit, Path, Segment};
use super::planner::{ManeuverPlanner, Plan, Root};
use super::search::{Tree, FIRST_HANDOVER_NODES, HANDOVER_NODES, MAX_NODES};
use super::supervisor::{Supervisor, REPLAN_WAIT_TICKS};
pub use super::tracker::{move_speed, CREEP_SPEED_M_S, STOP_GAIN};
use super::tracker::{PathTracker, STEER_READY_RAD};
use crate::vehicle::{drive, wrap_angle, Pose, VehicleSpec};
use crate::world::{ParkingSlot, Scenario, World};

/// Distance to a move's end below which the car stops, metres (the last
/// tick of a move is driven at the speed that ends it there).
pub const STOP_DISTANCE_M: f64 = 0.002;
/// Distance to the end of the last move within which the car stops once
/// it is parked, metres.
pub const FINAL_STOP_M: f64 = 0.03;
/// Pursuit distance of the bearing given to the avoidance controller, as a
/// multiple of the smallest turning radius.
pub const LOOKAHEAD_FACTOR: f64 = 0.3;
/// Share of the planning margin the rest of a plan must keep when it is
/// driven from where the car stopped.
pub const REANCHOR_MARGIN_SHARE: f64 = 0.5;
/// Shortest arc left after the heading error at a stop is taken up,
/// metres.
pub const MIN_ARC_M: f64 = 0.02;
/// How near the end of the plan a rest refitted at a stop comes before
/// [`refit`] stops its steps (the heading error counted at the turning
/// radius), metres.
pub const REFIT_TOLERANCE_M: f64 = 0.005;
/// Most plans made again after the whole plan was driven and the car is not
/// parked.
pub const MAX_CORRECTIONS: u32 = 4;
/// Most plans in one episode.
pub const MAX_PLANS: u32 = 12;
/// Search nodes all the plans of one episode may expand together.
pub const EPISODE_NODES: usize = 20000;
/// Search budget of a plan around where moving bodies travel, nodes.
pub const TRAVEL_NODES: usize = 1000;
/// Plans tried at the hand-over, one every [`HANDOVER_RETRY_TICKS`] while
/// the approach goes on, before the episode ends with no plan.
pub const HANDOVER_TRIES: u32 = 5;
/// Ticks between two tries at the hand-over.
pub const HANDOVER_RETRY_TICKS: u32 = 10;
/// Least clearance from a known body that the car's pose a moment ahead
/// may come to before the car stops (and, in the manoeuvre, plans again
/// from where it stands), metres. In the manoeuvre the guard looks one
/// tick ahead, exactly as the episode will move the car; before a plan
/// exists, [`GUARD_TIME_S`] ahead.
pub const GUARD_MARGIN_M: f64 = 0.01;
/// How far ahead the approach's guard looks, seconds of driving at the
/// speed asked (at least [`GUARD_MIN_M`]).
pub const GUARD_TIME_S: f64 = 0.15;
/// Shortest look ahead of the approach's guard, metres.
pub const GUARD_MIN_M: f64 = 0.05;

/// Which phase of the episode the parking controller is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// Driving to the slot; Algorithm 1 may hand the car to avoidance.
    #[default]
    Approach,
    /// The plan owns the car.
    Manoeuvre,
}

impl Phase {
    /// The name used in JSON and tables.
    pub fn as_str(&self) -> &'static str {
        match self {
            Phase::Approach => "approach",
            Phase::Manoeuvre => "manoeuvre",
        }
    }
}

/// The parking controller of one episode.
#[derive(Debug, Clone)]
pub struct ParkingController {
    /// The goal.
    pub goal: ParkingGoal,
    /// The manoeuvre planner of this car and slot.
    pub planner: ManeuverPlanner,
    /// The lane pursuit of the approach.
    pub approach: Approach,
    /// What the plan knows, and the supervision.
    pub supervisor: Supervisor,
    /// The plan being driven, if any.
    pub tracker: Option<PathTracker>,
    /// The phase.
    pub phase: Phase,
    /// Plans made so far (found or not).
    pub plans: u32,
    /// Why the manoeuvre ended unparked, once it has.
    pub failure: Option<ManoeuvreFailure>,
    /// Segments of each move of the plan driven, in order.
    moves: Vec<Vec<Segment>>,
    vehicle: VehicleSpec,
    slot: ParkingSlot,
    corrections: u32,
    stopped: bool,
    lookahead_m: f64,
    /// Ticks to the next try at the hand-over.
    wait: u32,
    /// The roots of the planner among the bodies known then.
    roots: Option<(Knowledge, Vec<Root>)>,
    /// The search tree grown from those roots (see [`Tree`]).
    tree: Tree,
    /// A plan has been found since the hand-over.
    handed_over: bool,
    /// Search nodes left to the episode's plans.
    nodes_left: usize,
    /// Where the last plan since the hand-over was made.
    last_plan_pose: Option<Pose>,
    /// The episode's tick, seconds: the manoeuvre's guard predicts the
    /// car's next tick exactly (the episode sets it from its `dt_s`).
    pub tick_s: f64,
}

/// What the plan knows: per body of the world whether it is known, and
/// how many travels of moving bodies (see [`Supervisor::travels`]).
type Knowledge = (Vec<bool>, usize);

/// [`aligned_in_slot`] for `vehicle` with its rear axle at `pose`, heading
/// as `goal` does in `slot` ([`ParkingController::aligned`], taking the
/// fields it reads, so that it can be asked while the tracker is borrowed).
fn parked_at(vehicle: &VehicleSpec, goal: &ParkingGoal, slot: &ParkingSlot, pose: Pose) -> bool {
    aligned_in_slot(
        pose,
        goal.heading,
        slot,
        vehicle.center_offset_m(),
        [0.5 * vehicle.length_m, 0.5 * vehicle.width_m],
    )
}

impl ParkingController {
    /// The controller for `vehicle` in `scenario`, in reverse when
    /// `reverse`; it starts in the approach.
    pub fn new(scenario: &Scenario, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let goal = ParkingGoal::new(scenario, vehicle, reverse);
        ParkingController {
            goal,
            planner: ManeuverPlanner::new(goal, scenario.slot, vehicle, scenario.lane_y_m),
            approach: Approach::new(scenario, vehicle, reverse),
            supervisor: Supervisor::default(),
            tracker: None,
            phase: Phase::Approach,
            plans: 0,
            failure: None,
            moves: Vec::new(),
            vehicle: vehicle.clone(),
            slot: scenario.slot,
            corrections: 0,
            stopped: true,
            lookahead_m: LOOKAHEAD_FACTOR * vehicle.min_turn_radius_m(),
            wait: 0,
            roots: None,
            tree: Tree::default(),
            handed_over: false,
            nodes_left: EPISODE_NODES,
            last_plan_pose: None,
            tick_s: 0.05,
        }
    }

    /// True when the car whose rear axle is at `pose` is parked as far as
    /// the controller can tell (see [`aligned_in_slot`]).
    pub fn aligned(&self, pose: Pose) -> bool {
        parked_at(&self.vehicle, &self.goal, &self.slot, pose)
    }

    /// What the plan knows: the bodies, and how many travels of moving
    /// ones.
    fn knowledge(&self) -> Knowledge {
        (self.supervisor.known.clone(), self.supervisor.travels.len())
    }

    fn follow(&mut self, start: Pose, segments: &[Segment]) {
        self.moves = by_move(segments);
        self.tracker = Some(PathTracker::new(Path::from_segments(start, segments)));
    }

    /// Plans from `pose` among the bodies the plan knows; a failure ends
    /// the manoeuvre.
    fn plan(&mut self, pose: Pose, world: &World) {
        self.plan_within(pose, world, usize::MAX);
    }

    /// [`plan`](Self::plan) with a search of at most `max_nodes` nodes.
    fn plan_within(&mut self, pose: Pose, world: &World, max_nodes: usize) {
        // From where the last plan was made, among the same bodies, the
        // planner gives that plan again: the car would go round in a loop.
        if self.handed_over
            && self.last_plan_pose == Some(pose)
            && self
                .roots
                .as_ref()
                .is_some_and(|(k, _)| *k == self.knowledge())
        {
            self.tracker = None;
            self.failure = Some(ManoeuvreFailure::Stalled);
            return;
        }
        self.plans += 1;
        let plan = if self.plans > MAX_PLANS {
            None
        } else {
            let knowledge = self.knowledge();
            let clear = self.supervisor.clearance(world, &self.vehicle);
            if self.roots.as_ref().is_none_or(|(k, _)| *k != knowledge) {
                let margin = self.planner.margin_m();
                self.roots = Some((knowledge, self.planner.all_roots(&clear, margin)));
                self.tree = Tree::default();
            }
            let roots = self.roots.as_ref().map_or(&[][..], |(_, r)| r.as_slice());
            // Before the hand-over, short searches that go on growing one
            // tree while the bodies known stay the same, the first the
            // shortest.
            let nodes = if self.handed_over {
                MAX_NODES
            } else if self.plans == 1 {
                FIRST_HANDOVER_NODES
            } else {
                HANDOVER_NODES
            };
            let (plan, used) = self.planner.plan_from(
                pose,
                &clear,
                roots,
                &mut self.tree,
                nodes.min(max_nodes).min(self.nodes_left),
            );
            self.nodes_left = self.nodes_left.saturating_sub(used);
            plan
        };
        match plan {
            Some(Plan { segments, .. }) => {
                self.handed_over = true;
                self.last_plan_pose = Some(pose);
                self.follow(pose, &segments);
                self.stopped = true;
            }
            None => {
                self.tracker = None;
                self.failure = Some(ManoeuvreFailure::NoPlan);
            }
        }
    }

    /// A plan from `pose` that keeps clear of where the moving bodies
    /// travel (a search of at most [`TRAVEL_NODES`]); the plan driven so
    /// far stays when there is none.
    fn plan_around_travels(&mut self, pose: Pose, world: &World) {
        let before = self.supervisor.travels.len();
        if !self.supervisor.avoid_travels(world) {
            return;
        }
        let (tracker, moves) = (self.tracker.clone(), self.moves.clone());
        self.plan_within(pose, world, TRAVEL_NODES);
        if self.failure.is_some() {
            self.supervisor.travels.truncate(before);
            self.failure = None;
            self.tracker = tracker;
            self.moves = moves;
        }
    }

    /// At a stop with the rear axle at `pose` and moves `next..` left: the
    /// same moves driven from where the car stands, the last arc's length
    /// changed to take up the heading error, or else all their lengths
    /// refitted to end where the plan ends ([`refit`]), when they clear the
    /// known bodies and end parked; else a new plan.
    fn at_stop(&mut self, pose: Pose, world: &World) {
        let Some(t) = self.tracker.as_ref() else {
            return;
        };
        let next = t.move_index;
        let Some(end) = next
            .checked_sub(1)
            .and_then(|i| t.path.moves.get(i))
            .and_then(|m| m.end())
        else {
            return;
        };
        let planned: Vec<Segment> = self.moves.iter().skip(next).flatten().copied().collect();
        let Some(goal) = t.path.end() else {
            return;
        };
        if planned.is_empty() {
            return;
        }
        let mut rest = planned.clone();
        let error = wrap_angle(end.heading - pose.heading);
        if let Some(arc) = rest.iter_mut().rev().find(|s| s.curvature != 0.0) {
            let longer = error / (arc.gear * arc.curvature);
            if arc.length_m + longer > MIN_ARC_M {
                arc.length_m += longer;
            }
        }
        let clear = self.supervisor.clearance(world, &self.vehicle);
        // Driven from where the car stands, the rest only needs room for
        // the tracking error still to come.
        let margin =
            (REANCHOR_MARGIN_SHARE * self.planner.margin_m()).min(clear.distance(pose) - 0.005);
        let fits = |segments: &[Segment]| {
            let path = Path::from_segments(pose, segments);
            (margin > 0.0
                && clear.path_clear(&path, margin)
                && path.end().is_some_and(|e| self.aligned(e)))
            .then_some(path)
        };
        // The rest with the heading error taken up by its last arc, else
        // with all its lengths refitted to end where the plan ends.
        let mut found = fits(&rest).map(|path| (rest, path));
        if found.is_none() {
            found = refit(
                pose,
                &planned,
                goal,
                self.planner.radius_m,
                REFIT_TOLERANCE_M,
            )
            .and_then(|r| fits(&r).map(|path| (r, path)));
        }
        if let Some((segments, path)) = found {
            self.moves = by_move(&segments);
            self.tracker = Some(PathTracker::new(path));
            return;
        }
        self.plan(pose, world);
    }

    /// The hand-over: the slot as measured becomes known, and the first
    /// plan is made.
    fn hand_over(&mut self, pose: Pose, world: &World, seen: &[bool]) {
        self.phase = Phase::Manoeuvre;
        self.supervisor.measure_slot(world, &self.slot);
        self.supervisor.learn(world, seen);
        self.plan(pose, world);
    }

    /// The approach's command inside the goal threshold before a plan
    /// exists (Algorithm 1 leaves the car to the parking controller there):
    /// a stop, and the end of the episode with no plan, when the car would
    /// come within [`GUARD_MARGIN_M`] of a body it knows.
    fn approach_guarded(&mut self, pose: Pose, world: &World, steer_rad: f64) -> ParkingCommand {
        let cmd = self.approach.command(pose);
        let v = &self.vehicle;
        let ahead = (cmd.speed_m_s.abs() * GUARD_TIME_S).max(GUARD_MIN_M);
        let next = drive(
            pose,
            self.approach.gear * ahead,
            steer_rad.tan() / v.wheelbase_m,
        );
        let known = &self.supervisor.known;
        if pose_clear_in(
            world,
            v,
            |i, b| !b.moving && known.get(i).copied().unwrap_or(false),
            next,
            GUARD_MARGIN_M,
        ) {
            cmd
        } else {
            self.failure = Some(ManoeuvreFailure::NoPlan);
            self.phase = Phase::Manoeuvre;
            self.stop(steer_rad, cmd.target_bearing_rad)
        }
    }

    fn stop(&self, steer_rad: f64, bearing: f64) -> ParkingCommand {
        ParkingCommand {
            steer_rad,
            speed_m_s: 0.0,
            target_bearing_rad: bearing,
            done: self.failure.is_some(),
            failure: self.failure,
        }
    }

    /// The command for a car whose rear axle is at `pose` with the wheels at
    /// `steer_rad` (radians) among the bodies of `world`, the sensors having
    /// returned from the bodies `seen` flags (per body, since the start),
    /// with the goal `goal_distance_m` away (body centre, metres) and the
    /// decision module's goal threshold `goal_threshold_m` (metres).
    pub fn command(
        &mut self,
        pose: Pose,
        steer_rad: f64,
        world: &World,
        seen: &[bool],
        goal_distance_m: f64,
        goal_threshold_m: f64,
    ) -> ParkingCommand {
        if self.phase == Phase::Approach {
            if goal_distance_m > goal_threshold_m {
                return self.approach.command(pose);
            }
            // The slot is offered once a plan into it exists: until then
            // the approach goes on, trying again every HANDOVER_RETRY_TICKS.
            if self.wait > 0 {
                self.wait -= 1;
                return self.approach_guarded(pose, world, steer_rad);
            }
            self.hand_over(pose, world, seen);
            if self.failure == Some(ManoeuvreFailure::NoPlan) && self.plans < HANDOVER_TRIES {
                self.failure = None;
                self.phase = Phase::Approach;
                self.wait = HANDOVER_RETRY_TICKS;
                return self.approach_guarded(pose, world, steer_rad);
            }
        } else if self.failure.is_none() && self.supervisor.learn(world, seen) {
            // A body the plan did not know: does the rest still clear it?
            let clear = self.supervisor.clearance(world, &self.vehicle);
            let margin = self.planner.margin_m().min(clear.distance(pose) - 0.005);
            let free = self
                .tracker
                .as_ref()
                .is_none_or(|t| margin > 0.0 && clear.samples_clear(t.remaining_samples(), margin));
            if !free {
                self.plan(pose, world);
            }
        }
        self.supervisor.track(world, seen, self.tick_s);
        if self.failure.is_some() {
            return self.stop(steer_rad, 0.0);
        }
        let v = self.vehicle.clone();
        let cruise = v.cruise_speed_m_s;
        let Some(tracker) = self.tracker.as_mut() else {
            return self.stop(steer_rad, 0.0);
        };
        if self
            .supervisor
            .moving_in_the_way(world, &v, pose, tracker, cruise)
        {
            self.supervisor.waited += 1;
            if self.supervisor.waited > super::supervisor::MAX_WAIT_TICKS {
                self.failure = Some(ManoeuvreFailure::Blocked);
            } else if self.supervisor.waited % REPLAN_WAIT_TICKS == 0 {
                self.plan_around_travels(pose, world);
            }
            self.stopped = true;
            return self.stop(steer_rad, 0.0);
        }
        if let Some(cmd) = tracker.command(pose, cruise, steer_rad, &v, self.lookahead_m) {
            let last = tracker.move_index + 1 >= tracker.path.moves.len();
            if cmd.remaining_m <= STOP_DISTANCE_M
                || (last
                    && cmd.remaining_m <= FINAL_STOP_M
                    && parked_at(&v, &self.goal, &self.slot, pose))
            {
                tracker.next_move();
                self.stopped = true;
                self.at_stop(pose, world);
                let steer = self
                    .tracker
                    .as_mut()
                    .and_then(|t| t.command(pose, 0.0, steer_rad, &v, self.lookahead_m))
                    .map_or(steer_rad, |c| c.steer_rad);
                return ParkingCommand {
                    steer_rad: steer,
                    speed_m_s: 0.0,
                    target_bearing_rad: cmd.bearing_rad,
                    done: self.failure.is_some(),
                    failure: self.failure,
                };
            }
            // After a stop the wheels turn for the move first.
            let ready = !self.stopped || (cmd.steer_rad - steer_rad).abs() <= STEER_READY_RAD;
            if ready {
                self.stopped = false;
            }
            let speed = if ready || tracker.started() {
                move_speed(cmd.remaining_m, cruise)
                    .min(cmd.speed_limit_m_s.max(CREEP_SPEED_M_S))
                    .min(cmd.remaining_m / self.tick_s)
            } else {
                0.0
            };
            // Tracking error must not carry the car into a body: where the
            // car will be halfway through and at the end of this tick (the
            // wheels turning towards the command at their rate limit, then
            // held, as the episode moves the car).
            if speed > 0.0 {
                let turn = v.max_steer_rate_rad_s * self.tick_s;
                let steer = steer_rad + (cmd.steer_rad - steer_rad).clamp(-turn, turn);
                let (step, curvature) =
                    (cmd.gear * speed * self.tick_s, steer.tan() / v.wheelbase_m);
                let known = &self.supervisor.known;
                let clear = |at: Pose, margin: f64| {
                    pose_clear_in(
                        world,
                        &v,
                        |i, b| !b.moving && known.get(i).copied().unwrap_or(false),
                        at,
                        margin,
                    )
                };
                // Halfway through the tick no point of the footprint is
                // farther than half its travel from where it ends: an end
                // clear by that much more needs no second check.
                let half_travel = 0.5 * step.abs() * (1.0 + curvature.abs() * v.corner_radius_m());
                let end = drive(pose, step, curvature);
                let safe = clear(end, GUARD_MARGIN_M + half_travel)
                    || (clear(end, GUARD_MARGIN_M)
                        && clear(drive(pose, 0.5 * step, curvature), GUARD_MARGIN_M));
                if !safe {
                    self.plan(pose, world);
                    return self.stop(steer_rad, cmd.bearing_rad);
                }
            }
            return ParkingCommand {
                steer_rad: cmd.steer_rad,
                speed_m_s: cmd.gear * speed,
                target_bearing_rad: cmd.bearing_rad,
                done: false,
                failure: None,
            };
        }
        // The whole plan driven.
        if self.aligned(pose) {
            return ParkingCommand {
                steer_rad,
                speed_m_s: 0.0,
                target_bearing_rad: 0.0,
                done: true,
                failure: None,
            };
        }
        if self.corrections < MAX_CORRECTIONS {
            self.corrections += 1;
            self.plan(pose, world);
            return self.stop(steer_rad, 0.0);
        }
        self.failure = Some(ManoeuvreFailure::Stalled);
        self.stop(steer_rad, 0.0)
    }
}
