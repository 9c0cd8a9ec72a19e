//! One episode: sensing, decision, control, adaptation, motion, collision,
//! parking success and metrics, tick by tick.

use std::sync::Arc;

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use super::{EpisodeConfig, Metrics, RewardTerms, SimError, TraceRow};
use crate::control::{Adaptation, Mode, Planner};
use crate::sensors::{group_distances, ReadingOrder, UltrasonicArray, SENSOR_COUNT};
use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::{Footprint, Scenario, World};

mod footprint;

/// Largest distance any point of the car or an obstacle moves between two
/// collision tests, metres. Half the thinnest obstacle allowed
/// ([`crate::world::MIN_THICKNESS_M`]), so nothing can be passed through.
pub const MAX_SUBSTEP_M: f64 = 0.05;

/// A body whose separating-axis lower bound of its distance to the
/// footprint exceeds this (metres) is not tested with parry: parry's GJK
/// resolves contact to about 1e-15 m, so such a body can neither intersect
/// the footprint nor be nearer than a clearance already known to within it.
const BOUND_MARGIN_M: f64 = 1e-6;

/// Bodies whose per-tick distance bounds are kept in fixed-size arrays (the
/// point bounds [`Episode::sense`] hands on, the clearance's and the
/// collision sweep's); those of further bodies are computed where needed.
const BOUNDED_BODIES: usize = 32;

/// `point_distance_lower_bound(center)` of the first bodies (infinite for
/// inactive ones), with the centre it was computed for.
struct PointBounds {
    center: [f64; 2],
    bounds: [f64; BOUNDED_BODIES],
}

/// `sin_cos` of a heading, kept with the heading it was computed for.
#[derive(Debug, Clone, Copy)]
struct HeadingTrig {
    heading_bits: u64,
    sin: f64,
    cos: f64,
}

impl HeadingTrig {
    fn of(heading: f64) -> Self {
        let (sin, cos) = heading.sin_cos();
        HeadingTrig {
            heading_bits: heading.to_bits(),
            sin,
            cos,
        }
    }
}

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Still going.
    Running,
    /// The footprint is inside the slot, aligned within tolerance, stopped.
    Parked,
    /// The footprint touched a wall or an obstacle.
    Collision,
    /// Out of ticks, or the planner stopped short of a valid parking pose.
    Timeout,
}

impl Outcome {
    /// The name used in JSON and tables.
    pub fn as_str(&self) -> &'static str {
        match self {
            Outcome::Running => "running",
            Outcome::Parked => "parked",
            Outcome::Collision => "collision",
            Outcome::Timeout => "timeout",
        }
    }
}

/// Who drives this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// The planner, with this adaptation input.
    Planner(Adaptation),
    /// Direct control: steering as a fraction of full lock (positive left)
    /// and speed as a fraction of the cruise speed (negative reverses),
    /// both in [−1, 1].
    Direct {
        /// Steering fraction.
        steer: f64,
        /// Speed fraction.
        speed: f64,
    },
}

/// One simulated parking episode.
#[derive(Debug, Clone)]
pub struct Episode {
    /// Episode settings.
    pub config: EpisodeConfig,
    /// The car.
    pub vehicle: VehicleSpec,
    /// Obstacles and walls at the current time.
    pub world: World,
    /// The planner.
    pub planner: Planner,
    sensors: UltrasonicArray,
    rng: Pcg64Mcg,
    /// Rear-axle pose.
    pub pose: Pose,
    /// Current steering angle, radians.
    pub steer_rad: f64,
    /// Current signed speed, metres per second.
    pub speed_m_s: f64,
    /// Time since the start, seconds.
    pub time_s: f64,
    /// Ticks done.
    pub ticks: u32,
    /// Latest readings S1..S12, metres.
    pub readings: [f64; SENSOR_COUNT],
    /// Latest group distances [d1, d2, d3] in the frame of travel, metres.
    pub groups: [f64; 3],
    /// Controller of the latest tick.
    pub mode: Mode,
    /// Outcome so far.
    pub outcome: Outcome,
    /// Metrics so far.
    pub metrics: Metrics,
    /// Per-tick trace when `config.record_trace`.
    pub trace: Vec<TraceRow>,
    footprint: Footprint,
    max_obstacle_speed: f64,
    corner_radius: f64,
    trig: HeadingTrig,
    reading_order: ReadingOrder,
    /// Sign of the last non-zero speed (0 before the car first moves).
    gear: f64,
    /// Per body of the world: some reading has returned from it or its obstacle.
    seen: Vec<bool>,
    /// The pose (bits of x, y, heading) and [`World::changes`] of the last
    /// readings when the sensors are noise-free: the same pose among the
    /// same bodies reads the same.
    sensed_at: Option<([u64; 3], u64)>,
}

/// The bits of a pose, to tell an unchanged pose exactly.
fn pose_bits(p: Pose) -> [u64; 3] {
    [p.x.to_bits(), p.y.to_bits(), p.heading.to_bits()]
}

impl Episode {
    /// A new episode of `vehicle` in `scenario`, seeded by `seed` (sensor
    /// noise and dropout). Errors name what is wrong: an invalid vehicle or
    /// configuration, or a start pose that overlaps an obstacle.
    pub fn new(
        scenario: Arc<Scenario>,
        vehicle: VehicleSpec,
        config: EpisodeConfig,
        seed: u64,
    ) -> Result<Episode, SimError> {
        vehicle.validate()?;
        config.validate().map_err(SimError::Config)?;
        scenario.validate()?;
        let heading = scenario.start.heading_rad
            + if config.reverse {
                std::f64::consts::PI
            } else {
                0.0
            };
        let heading = wrap_angle(heading);
        let off = vehicle.center_offset_m();
        let pose = Pose {
            x: scenario.start.x_m - off * heading.cos(),
            y: scenario.start.y_m - off * heading.sin(),
            heading,
        };
        let mut planner = Planner::new(config.planner.clone(), &scenario, &vehicle, config.reverse);
        planner.parking.tick_s = config.dt_s;
        let sensors = UltrasonicArray::new(config.sensors.clone(), &vehicle);
        let footprint = Footprint::of(&vehicle);
        let max_obstacle_speed = scenario
            .obstacles
            .iter()
            .filter_map(|o| o.motion.as_ref().map(|m| m.speed_m_s))
            .fold(0.0, f64::max);
        let corner_radius = vehicle.corner_radius_m();
        let mut world = World::new(Arc::clone(&scenario));
        world.update(0.0, scenario.start.x_m);
        let mut ep = Episode {
            vehicle,
            world,
            planner,
            sensors,
            rng: Pcg64Mcg::seed_from_u64(seed),
            pose,
            steer_rad: 0.0,
            speed_m_s: 0.0,
            time_s: 0.0,
            ticks: 0,
            readings: [0.0; SENSOR_COUNT],
            groups: [0.0; 3],
            mode: Mode::Parking,
            outcome: Outcome::Running,
            metrics: Metrics::default(),
            trace: Vec::new(),
            footprint,
            max_obstacle_speed,
            corner_radius,
            trig: HeadingTrig::of(pose.heading),
            reading_order: ReadingOrder::default(),
            gear: 0.0,
            seen: Vec::new(),
            sensed_at: None,
            config,
        };
        ep.seen = vec![false; ep.world.bodies.len()];
        if let Some(i) = ep.colliding_body() {
            return Err(SimError::StartBlocked {
                what: ep.body_name(i),
            });
        }
        ep.sense();
        ep.metrics.min_clearance_m = ep.clearance();
        ep.metrics.final_k = ep.planner.factors.k;
        ep.record();
        Ok(ep)
    }

    /// The episode [`Episode::new`] gives for this episode's scenario,
    /// vehicle and configuration with `seed`, bit for bit, built by copying
    /// this one (a small fraction of the cost of `new`): only the generator
    /// and what it drew at the start (noisy first readings) are redone.
    /// `None` unless this episode is as `new` left it: not ticked yet (a
    /// template kept aside for restarts); its public fields must not have
    /// been edited.
    pub fn reseeded(&self, seed: u64) -> Option<Episode> {
        if self.ticks != 0 || self.outcome != Outcome::Running {
            return None;
        }
        let mut ep = self.clone();
        ep.rng = Pcg64Mcg::seed_from_u64(seed);
        let sensors = &ep.config.sensors;
        if sensors.noise_std_m > 0.0 || sensors.dropout_probability > 0.0 {
            // As `new`: the first readings, then the first trace row.
            ep.sense();
            ep.trace.clear();
            ep.record();
        }
        Some(ep)
    }

    /// `self.pose.heading.sin_cos()`, from the cache when it is current
    /// (the pose is public, so the cache is checked, not trusted).
    #[inline]
    fn heading_sin_cos(&self) -> (f64, f64) {
        if self.trig.heading_bits == self.pose.heading.to_bits() {
            (self.trig.sin, self.trig.cos)
        } else {
            self.pose.heading.sin_cos()
        }
    }

    /// Body-centre position for the heading's sine `s` and cosine `c`.
    #[inline]
    fn center_with(&self, s: f64, c: f64) -> [f64; 2] {
        let off = self.vehicle.center_offset_m();
        [self.pose.x + off * c, self.pose.y + off * s]
    }

    /// Per body of the world (`world.bodies`): some reading has returned
    /// from it or another part of its obstacle since the start.
    pub fn seen(&self) -> &[bool] {
        &self.seen
    }

    /// The car's ultrasonic sensor array (its mounts and model).
    pub fn sensors(&self) -> &UltrasonicArray {
        &self.sensors
    }

    /// Body-centre position, metres.
    #[inline]
    pub fn center(&self) -> [f64; 2] {
        let (s, c) = self.heading_sin_cos();
        self.center_with(s, c)
    }

    /// True while driving backwards is the direction of travel.
    #[inline]
    pub fn reverse(&self) -> bool {
        self.config.reverse
    }

    /// Distance from the body centre to the goal, metres.
    #[inline]
    pub fn goal_distance(&self) -> f64 {
        let c = self.center();
        let g = self.planner.parking.goal;
        (c[0] - g.center_x).hypot(c[1] - g.center_y)
    }

    /// Heading error to the goal heading, radians in (−π, π].
    #[inline]
    pub fn heading_error(&self) -> f64 {
        wrap_angle(self.pose.heading - self.planner.parking.goal.heading)
    }

    /// The four corners of the footprint, metres.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (s, co) = self.heading_sin_cos();
        let c = self.center_with(s, co);
        let (hl, hw) = (0.5 * self.vehicle.length_m, 0.5 * self.vehicle.width_m);
        [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]
            .map(|(x, y)| [c[0] + co * x - s * y, c[1] + s * x + co * y])
    }

    /// Takes the readings and group distances at the current pose, and
    /// returns what it computed on the way that [`clearance_below`]
    /// (Self::clearance_below) needs too: `point_distance_lower_bound` of
    /// the body centre for each active body among the first
    /// [`BOUNDED_BODIES`] (infinite for the rest).
    fn sense(&mut self) -> PointBounds {
        let (s, co) = self.heading_sin_cos();
        let c = self.center_with(s, co);
        let mut bounds = [f64::INFINITY; BOUNDED_BODIES];
        // The normal of the edge line giving each polygon's bound.
        let mut normals = [[0.0; 2]; BOUNDED_BODIES];
        let n = self.world.bodies.len().min(BOUNDED_BODIES);
        for ((b, nrm), body) in bounds.iter_mut().zip(&mut normals).zip(&self.world.bodies) {
            if body.active {
                match body.shape.nearest_edge_line(c) {
                    Some(line) => (*b, *nrm) = line,
                    None => *b = body.shape.point_distance_lower_bound(c),
                }
            }
        }
        self.sensors.read_bounded(
            &self.world,
            c,
            self.pose.heading,
            (s, co),
            &bounds[..n],
            &normals[..n],
            &mut self.reading_order,
            &mut self.rng,
            &mut self.readings,
        );
        self.groups = group_distances(&self.readings, self.config.reverse);
        let max = self.config.sensors.max_range_m;
        for (r, &body) in self.readings.iter().zip(self.reading_order.bodies()) {
            if *r < max {
                if let Some(s) = self.seen.get_mut(self.world.parts_of(body as usize)) {
                    s.fill(true);
                }
            }
        }
        let sensed = PointBounds { center: c, bounds };
        let cfg = &self.sensors.config;
        self.sensed_at = (cfg.noise_std_m == 0.0 && cfg.dropout_probability == 0.0)
            .then(|| (pose_bits(self.pose), self.world.changes()));
        sensed
    }

    /// Moves the rear axle along the arc of signed `curvature`
    /// (`steer.tan() / wheelbase`) at `speed_m_s` for `dt_s`: exactly
    /// [`crate::vehicle::advance`], reusing the cached sine and cosine of the heading and
    /// caching those of the new heading.
    #[inline]
    fn advance_pose(&mut self, speed_m_s: f64, curvature: f64, dt_s: f64) {
        let distance = speed_m_s * dt_s;
        let (s0, c0) = self.heading_sin_cos();
        let pose = self.pose;
        if curvature.abs() < 1e-9 {
            self.pose = Pose {
                x: pose.x + distance * c0,
                y: pose.y + distance * s0,
                heading: pose.heading,
            };
            return;
        }
        let turn = distance * curvature;
        let heading = pose.heading + turn;
        let (s1, c1) = heading.sin_cos();
        let wrapped = wrap_angle(heading);
        self.pose = Pose {
            x: pose.x + (s1 - s0) / curvature,
            y: pose.y + (c0 - c1) / curvature,
            heading: wrapped,
        };
        self.trig = if wrapped.to_bits() == heading.to_bits() {
            HeadingTrig {
                heading_bits: heading.to_bits(),
                sin: s1,
                cos: c1,
            }
        } else {
            HeadingTrig::of(wrapped)
        };
    }

    fn body_name(&self, i: usize) -> String {
        match self.world.bodies[i].obstacle {
            Some(k) => {
                let name = &self.world.scenario.obstacles[k].name;
                if name.is_empty() {
                    format!("obstacles[{k}]")
                } else {
                    format!("obstacles[{k}] ({name})")
                }
            }
            None => "a wall".into(),
        }
    }

    fn inside_slot(&self) -> bool {
        let s = &self.world.scenario.slot;
        self.corners().iter().all(|p| {
            p[0] >= s.x_min_m
                && p[0] <= s.x_max_m
                && p[1] >= s.kerb_y_m
                && p[1] <= s.kerb_y_m + s.depth_m
        })
    }

    fn parked_pose(&self) -> bool {
        // Aligned with the slot either way round.
        let e = self.heading_error().abs();
        e.min(std::f64::consts::PI - e) <= self.config.heading_tolerance_rad && self.inside_slot()
    }

    fn record(&mut self) {
        if self.config.record_trace {
            let c = self.center();
            self.trace.push(TraceRow {
                time_s: self.time_s,
                x_m: c[0],
                y_m: c[1],
                heading_rad: self.pose.heading,
                steer_rad: self.steer_rad,
                speed_m_s: self.speed_m_s,
                k: self.planner.factors.k,
                groups_m: self.groups,
                mode: self.mode,
            });
        }
    }

    /// Advances one control tick and returns the reward terms of the tick.
    /// After the episode has ended this is an error.
    pub fn tick(&mut self, control: Control) -> Result<RewardTerms, SimError> {
        if self.outcome != Outcome::Running {
            return Err(SimError::Finished {
                outcome: self.outcome,
            });
        }
        let dt = self.config.dt_s;
        let before = self.goal_distance();
        let (steer_cmd, speed, done, failure) = match control {
            Control::Planner(adaptation) => {
                if let Adaptation::Eta(v) | Adaptation::DeltaK(v) = adaptation {
                    if !v.iter().all(|x| x.is_finite()) {
                        return Err(SimError::BadAction(format!(
                            "η and ΔK must be finite, got {v:?}"
                        )));
                    }
                }
                let out = self.planner.tick(
                    self.pose,
                    self.steer_rad,
                    &self.world,
                    &self.seen,
                    self.groups,
                    before,
                    adaptation,
                );
                self.mode = out.mode;
                if self.metrics.handover_s.is_none()
                    && self.planner.parking.phase == crate::control::Phase::Manoeuvre
                {
                    self.metrics.handover_s = Some(self.time_s);
                }
                self.metrics.plans = self.planner.parking.plans;
                (out.steer_rad, out.speed_m_s, out.done, out.failure)
            }
            Control::Direct { steer, speed } => {
                if !(steer.is_finite() && speed.is_finite()) {
                    return Err(SimError::BadAction(format!(
                        "steer and speed must be finite, got ({steer}, {speed})"
                    )));
                }
                self.mode = Mode::Parking;
                (
                    steer.clamp(-1.0, 1.0) * self.vehicle.max_steer_rad,
                    speed.clamp(-1.0, 1.0) * self.vehicle.cruise_speed_m_s,
                    false,
                    None,
                )
            }
        };
        // Steering follows the command at the rate limit, then holds for the
        // tick so that the arc is exact.
        let max_change = self.vehicle.max_steer_rate_rad_s * dt;
        let new_steer =
            self.steer_rad + (steer_cmd - self.steer_rad).clamp(-max_change, max_change);
        self.metrics.steering_effort_rad += (new_steer - self.steer_rad).abs();
        self.steer_rad = new_steer;
        if speed != 0.0 {
            let sign = speed.signum();
            if self.gear != 0.0 && sign != self.gear {
                self.metrics.gear_changes += 1;
            }
            self.gear = sign;
        }
        self.speed_m_s = speed;

        // Signed, as `advance` computes it.
        let signed_curvature = self.steer_rad.tan() / self.vehicle.wheelbase_m;
        let curvature = signed_curvature.abs();
        let sweep = speed.abs() * dt * (1.0 + curvature * self.corner_radius)
            + self.max_obstacle_speed * dt;
        let substeps = ((sweep / MAX_SUBSTEP_M).ceil() as u32).clamp(1, 1000);
        let sub_dt = dt / substeps as f64;
        // No point of the footprint moves farther than `sweep` during the
        // tick, nor any obstacle farther than its share of it: a body whose
        // distance bound now exceeds it cannot be touched at any sub-step.
        let mut cleared = [false; BOUNDED_BODIES];
        {
            let (_, c, axis) = self.footprint_frame();
            let reach = sweep + BOUND_MARGIN_M;
            for (flag, body) in cleared.iter_mut().zip(&self.world.bodies) {
                *flag = body.active && self.lower_bound(body, c, axis, reach) > reach;
            }
        }
        let mut collided = None;
        for k in 0..substeps {
            let prev = self.pose;
            self.advance_pose(speed, signed_curvature, sub_dt);
            self.metrics.path_length_m += (self.pose.x - prev.x).hypot(self.pose.y - prev.y);
            let cx = self.center()[0];
            self.world.update(self.time_s + sub_dt * (k + 1) as f64, cx);
            if let Some(i) = self.colliding_body_except(&cleared) {
                collided = Some(i);
                break;
            }
        }
        self.time_s += dt;
        self.ticks += 1;
        self.metrics.steps = self.ticks;
        if self.mode == Mode::Avoiding {
            self.metrics.avoiding_ticks += 1;
        }
        // A car standing among bodies that stayed where they were reads
        // what it read, at the clearance it had.
        let unchanged = self.sensed_at == Some((pose_bits(self.pose), self.world.changes()));
        if collided.is_some() {
            self.sense();
            self.metrics.min_clearance_m = self.metrics.min_clearance_m.min(0.0);
        } else if !unchanged {
            let sensed = self.sense();
            self.metrics.min_clearance_m =
                self.clearance_below_from(self.metrics.min_clearance_m, Some(&sensed));
        }

        let w = &self.config.reward;
        let after = self.goal_distance();
        let safe = self.planner.config.safe_distance_m;
        let intrusion: f64 = (0..3)
            .map(|i| ((safe[i] - self.groups[i]) / safe[i]).max(0.0))
            .sum();
        let mut terms = RewardTerms {
            progress: w.progress * (before - after),
            clearance: -w.clearance * intrusion,
            time: -w.time,
            ..Default::default()
        };
        let mut cause = None;
        if let Some(i) = collided {
            self.outcome = Outcome::Collision;
            self.metrics.collided_with = Some(self.body_name(i));
            cause = Some(self.world.body_kind(i));
            terms.collision = -w.collision;
        } else {
            let stopped = match control {
                Control::Planner(_) => done,
                Control::Direct { .. } => self.speed_m_s.abs() <= 0.1,
            };
            if stopped && self.parked_pose() {
                self.outcome = Outcome::Parked;
                self.metrics.time_to_park_s = Some(self.time_s);
                terms.success = w.success;
            } else if done {
                // The manoeuvre has nothing more to try.
                self.outcome = Outcome::Timeout;
                let failure = failure.unwrap_or(crate::control::ManoeuvreFailure::Stalled);
                self.metrics.stalled = failure == crate::control::ManoeuvreFailure::Stalled;
                cause = Some(failure.as_str());
            } else if self.ticks >= self.config.max_ticks {
                self.outcome = Outcome::Timeout;
                cause = Some("timeout");
            }
        }
        if let Some(cause) = cause {
            self.metrics.failure_cause = Some(cause.to_string());
            let phase = match control {
                Control::Planner(_) => self.planner.parking.phase,
                // A steering agent drives the whole episode itself.
                Control::Direct { .. } => crate::control::Phase::Approach,
            };
            self.metrics.failure_phase = Some(phase.as_str().to_string());
        }
        self.metrics.final_k = self.planner.factors.k;
        if self.outcome != Outcome::Running {
            let c = self.center();
            let g = self.planner.parking.goal;
            self.metrics.final_position_error_m = (c[0] - g.center_x).hypot(c[1] - g.center_y);
            self.metrics.final_heading_error_rad = self.heading_error().abs();
        }
        self.record();
        Ok(terms)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::RewardConfig;
    use crate::vehicle::{advance, preset};
    use parry2d_f64::math::{Pose as PPose, Vector};
    use parry2d_f64::query;

    fn episode() -> Episode {
        let s = Arc::new(crate::world::embedded("paper-static").unwrap());
        Episode::new(s, preset("i20").unwrap(), EpisodeConfig::default(), 0).unwrap()
    }

    #[test]
    fn a_standing_car_reads_what_sensing_again_would() {
        for (name, moving) in [("paper-static", false), ("valet-oncoming", true)] {
            let s = Arc::new(crate::world::embedded(name).unwrap());
            let config = EpisodeConfig::default();
            let mut ep = Episode::new(s, preset("i20").unwrap(), config, 0).unwrap();
            let changes = ep.world.changes();
            for k in 0..40 {
                let steer = if k < 20 { 0.5 } else { -0.5 };
                ep.tick(Control::Direct { steer, speed: 0.0 }).unwrap();
                let mut fresh = ep.clone();
                fresh.sensed_at = None;
                fresh.sense();
                assert_eq!(fresh.readings, ep.readings, "{name} tick {k}");
                assert_eq!(fresh.groups, ep.groups, "{name} tick {k}");
                assert_eq!(fresh.seen, ep.seen, "{name} tick {k}");
            }
            assert_eq!(ep.world.changes() > changes, moving, "{name}");
        }
    }

    #[test]
    fn fused_advance_is_advance_bit_for_bit() {
        let mut ep = episode();
        let wheelbase = ep.vehicle.wheelbase_m;
        let mut rnd = crate::testing::uniform(7);
        for i in 0..20_000 {
            let steer = match i % 4 {
                0 => 0.0,
                1 => 1e-12,
                _ => (rnd() - 0.5) * 1.2,
            };
            let speed = (rnd() - 0.5) * 4.0;
            let dt = 0.001 + rnd() * 0.05;
            if i % 50 == 0 {
                // An outside edit of the pose must not leave a stale cache.
                ep.pose.heading = (rnd() - 0.5) * 2.0 * std::f64::consts::PI;
            }
            let expected = advance(ep.pose, speed, steer, wheelbase, dt);
            ep.advance_pose(speed, steer.tan() / wheelbase, dt);
            assert_eq!(ep.pose.x.to_bits(), expected.x.to_bits());
            assert_eq!(ep.pose.y.to_bits(), expected.y.to_bits());
            assert_eq!(ep.pose.heading.to_bits(), expected.heading.to_bits());
            let (s, c) = ep.pose.heading.sin_cos();
            assert_eq!(ep.heading_sin_cos(), (s, c));
            let center = ep.center();
            let off = ep.vehicle.center_offset_m();
            assert_eq!(center, [ep.pose.x + off * c, ep.pose.y + off * s]);
        }
    }

    #[test]
    fn reseeded_copies_are_new_episodes_bit_for_bit() {
        let scenario = Arc::new(crate::world::embedded("paper-static").unwrap());
        for noisy in [false, true] {
            let mut config = EpisodeConfig {
                record_trace: true,
                ..Default::default()
            };
            if noisy {
                config.sensors.noise_std_m = 0.05;
                config.sensors.dropout_probability = 0.05;
            }
            let vehicle = preset("golf").unwrap();
            let template =
                Episode::new(Arc::clone(&scenario), vehicle.clone(), config.clone(), 0).unwrap();
            let mut traces = Vec::new();
            for seed in [1u64, 7, 12345] {
                let mut a =
                    Episode::new(Arc::clone(&scenario), vehicle.clone(), config.clone(), seed)
                        .unwrap();
                let mut b = template.reseeded(seed).unwrap();
                assert_eq!(a.readings, b.readings);
                while a.outcome == Outcome::Running {
                    let ta = a.tick(Control::Planner(Adaptation::default())).unwrap();
                    let tb = b.tick(Control::Planner(Adaptation::default())).unwrap();
                    assert_eq!(ta, tb);
                }
                assert_eq!(a.trace, b.trace);
                assert_eq!(a.metrics, b.metrics);
                assert_eq!(a.outcome, b.outcome);
                assert!(
                    b.reseeded(seed).is_none(),
                    "a ticked episode is no template"
                );
                traces.push(a.trace);
            }
            // With noise the seed matters, so the copies did take it.
            assert_eq!(traces[0] != traces[1], noisy);
        }
    }

    #[test]
    fn pruned_clearance_and_collision_match_parry() {
        let mut ep = episode();
        let mut rnd = crate::testing::uniform(11);
        let mut hits = 0;
        for _ in 0..5_000 {
            ep.pose = Pose {
                x: rnd() * 20.0,
                y: rnd() * 20.0,
                heading: (rnd() - 0.5) * 6.0,
            };
            let fp = ep.footprint_pose_reference();
            // Against the kerb only the wheels' rectangle counts.
            let ([wl, ww], shift) = ep.footprint.wheels();
            let wheels = parry2d_f64::shape::Cuboid::new(Vector::new(wl, ww));
            let (s, c) = ep.pose.heading.sin_cos();
            let wheels_at = PPose::new(
                parry2d_f64::math::Vector::new(
                    fp.translation.x + shift * c,
                    fp.translation.y + shift * s,
                ),
                ep.pose.heading,
            );
            let mut all = f64::INFINITY;
            let mut hit = None;
            for (i, body) in ep.world.bodies.iter().enumerate().filter(|(_, b)| b.active) {
                let (at, shape) = if body.low {
                    (&wheels_at, &wheels)
                } else {
                    (&fp, &ep.footprint.shape)
                };
                let d = query::distance(at, shape, &body.pose(), body.parry.as_ref())
                    .unwrap()
                    .distance;
                all = all.min(d);
                let touching =
                    query::intersection_test(at, shape, &body.pose(), body.parry.as_ref())
                        .unwrap()
                        .intersecting;
                if touching && hit.is_none() {
                    hit = Some(i);
                }
            }
            assert_eq!(ep.clearance().to_bits(), all.to_bits());
            let known = rnd() * 3.0;
            assert_eq!(
                ep.clearance_below(known).to_bits(),
                known.min(all).to_bits()
            );
            assert_eq!(ep.colliding_body(), hit);
            hits += usize::from(hit.is_some());
        }
        assert!(hits > 100, "{hits}");
    }

    #[test]
    fn the_success_reward_returns_the_parked_indicator_and_leaves_the_episode_alone() {
        let mut outcomes = Vec::new();
        for (name, car, reverse) in [
            ("paper-static", "i20", false),
            ("paper-static", "range-rover", false),
            ("paper-static", "range-rover", true),
            ("u-shape", "i20", false),
        ] {
            let s = Arc::new(crate::world::embedded(name).unwrap());
            let run = |reward: RewardConfig| {
                let config = EpisodeConfig {
                    reverse,
                    reward,
                    ..EpisodeConfig::default()
                };
                let mut ep = Episode::new(s.clone(), preset(car).unwrap(), config, 3).unwrap();
                let mut total = 0.0;
                while ep.outcome == Outcome::Running {
                    total += ep
                        .tick(Control::Planner(Default::default()))
                        .unwrap()
                        .total();
                }
                (ep.outcome, ep.metrics.clone(), total)
            };
            let (shaped_outcome, shaped_metrics, _) = run(RewardConfig::shaped());
            let (outcome, metrics, total) = run(RewardConfig::success_only());
            assert_eq!(outcome, shaped_outcome, "{name} {car}");
            assert_eq!(metrics, shaped_metrics, "{name} {car}");
            let parked = f64::from(u8::from(outcome == Outcome::Parked));
            assert_eq!(total.to_bits(), parked.to_bits(), "{name} {car}: {total}");
            outcomes.push(outcome);
        }
        assert!(outcomes.contains(&Outcome::Parked), "{outcomes:?}");
        assert!(
            outcomes.iter().any(|o| *o != Outcome::Parked),
            "{outcomes:?}"
        );
    }

    impl Episode {
        /// The footprint pose as parry builds it from the heading.
        fn footprint_pose_reference(&self) -> PPose {
            let c = self.center();
            PPose::new(Vector::new(c[0], c[1]), self.pose.heading)
        }
    }
}
