//! One episode: sensing, decision, control, adaptation, motion, collision,
//! parking success and metrics, tick by tick.

use std::sync::Arc;

use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Cuboid;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use super::{EpisodeConfig, Metrics, RewardTerms, SimError, TraceRow};
use crate::control::{Adaptation, Mode, Planner};
use crate::sensors::{group_distances, UltrasonicArray, SENSOR_COUNT};
use crate::vehicle::{advance, wrap_angle, Pose, VehicleSpec};
use crate::world::{Scenario, World};

/// Largest distance any point of the car or an obstacle moves between two
/// collision tests, metres. Half the thinnest obstacle allowed
/// ([`crate::world::MIN_THICKNESS_M`]), so nothing can be passed through.
pub const MAX_SUBSTEP_M: f64 = 0.05;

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
    footprint: Cuboid,
    max_obstacle_speed: f64,
    corner_radius: f64,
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
        let planner = Planner::new(config.planner.clone(), &scenario, &vehicle, config.reverse);
        let sensors = UltrasonicArray::new(config.sensors.clone(), &vehicle);
        let footprint = Cuboid::new(Vector::new(0.5 * vehicle.length_m, 0.5 * vehicle.width_m));
        let max_obstacle_speed = scenario
            .obstacles
            .iter()
            .filter_map(|o| o.motion.as_ref().map(|m| m.speed_m_s))
            .fold(0.0, f64::max);
        let far_x = vehicle.length_m - vehicle.rear_overhang_m;
        let corner_radius = far_x
            .max(vehicle.rear_overhang_m)
            .hypot(0.5 * vehicle.width_m);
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
            config,
        };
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

    /// Body-centre position, metres.
    #[inline]
    pub fn center(&self) -> [f64; 2] {
        let off = self.vehicle.center_offset_m();
        let (s, c) = self.pose.heading.sin_cos();
        [self.pose.x + off * c, self.pose.y + off * s]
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
        let g = &self.planner.parking.goal;
        (c[0] - g.center_x).hypot(c[1] - g.center_y)
    }

    /// Heading error to the goal heading, radians in (−π, π].
    #[inline]
    pub fn heading_error(&self) -> f64 {
        wrap_angle(self.pose.heading - self.planner.parking.goal.heading)
    }

    /// The four corners of the footprint, metres.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let c = self.center();
        let (s, co) = self.pose.heading.sin_cos();
        let (hl, hw) = (0.5 * self.vehicle.length_m, 0.5 * self.vehicle.width_m);
        [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]
            .map(|(x, y)| [c[0] + co * x - s * y, c[1] + s * x + co * y])
    }

    fn sense(&mut self) {
        let c = self.center();
        self.sensors.read(
            &self.world,
            c,
            self.pose.heading,
            &mut self.rng,
            &mut self.readings,
        );
        self.groups = group_distances(&self.readings, self.config.reverse);
    }

    fn footprint_pose(&self) -> PPose {
        let c = self.center();
        PPose::new(Vector::new(c[0], c[1]), self.pose.heading)
    }

    fn colliding_body(&self) -> Option<usize> {
        let c = self.center();
        let r = 0.5 * self.vehicle.length_m.hypot(self.vehicle.width_m);
        let fp = self.footprint_pose();
        for (i, body) in self.world.bodies.iter().enumerate() {
            if !body.active {
                continue;
            }
            let (bc, br) = body.shape.bounding_circle();
            if (bc[0] - c[0]).hypot(bc[1] - c[1]) > r + br {
                continue;
            }
            if query::intersection_test(&fp, &self.footprint, &body.pose(), body.parry.as_ref())
                .map(|r| r.intersecting)
                .unwrap_or(false)
            {
                return Some(i);
            }
        }
        None
    }

    /// Smallest distance from the footprint to any wall or obstacle, metres.
    pub fn clearance(&self) -> f64 {
        let c = self.center();
        let r = 0.5 * self.vehicle.length_m.hypot(self.vehicle.width_m);
        let fp = self.footprint_pose();
        let mut best = f64::INFINITY;
        for body in self.world.active() {
            let (bc, br) = body.shape.bounding_circle();
            let lower = (bc[0] - c[0]).hypot(bc[1] - c[1]) - r - br;
            if lower >= best {
                continue;
            }
            if let Ok(d) = query::distance(&fp, &self.footprint, &body.pose(), body.parry.as_ref())
            {
                best = best.min(d.distance);
            }
        }
        best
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
        let (steer_cmd, speed, done) = match control {
            Control::Planner(adaptation) => {
                let out = self
                    .planner
                    .tick(self.pose, self.groups, before, adaptation);
                self.mode = out.mode;
                (out.steer_rad, out.speed_m_s, out.done)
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
        self.speed_m_s = speed;

        let curvature = (self.steer_rad.tan() / self.vehicle.wheelbase_m).abs();
        let sweep = speed.abs() * dt * (1.0 + curvature * self.corner_radius)
            + self.max_obstacle_speed * dt;
        let substeps = ((sweep / MAX_SUBSTEP_M).ceil() as u32).clamp(1, 1000);
        let sub_dt = dt / substeps as f64;
        let mut collided = None;
        for k in 0..substeps {
            let prev = self.pose;
            self.pose = advance(
                self.pose,
                speed,
                self.steer_rad,
                self.vehicle.wheelbase_m,
                sub_dt,
            );
            self.metrics.path_length_m += (self.pose.x - prev.x).hypot(self.pose.y - prev.y);
            let cx = self.center()[0];
            self.world.update(self.time_s + sub_dt * (k + 1) as f64, cx);
            if let Some(i) = self.colliding_body() {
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
        self.sense();
        let clearance = if collided.is_some() {
            0.0
        } else {
            self.clearance()
        };
        self.metrics.min_clearance_m = self.metrics.min_clearance_m.min(clearance);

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
        if let Some(i) = collided {
            self.outcome = Outcome::Collision;
            self.metrics.collided_with = Some(self.body_name(i));
            terms.collision = -w.collision;
        } else {
            let stopped = match control {
                Control::Planner(_) => done,
                Control::Direct { .. } => self.speed_m_s.abs() <= 0.1,
            };
            if stopped && self.parked_pose() {
                self.outcome = Outcome::Parked;
                terms.success = w.success;
            } else if done {
                // The planner stopped at the goal's station but not in a
                // valid pose: it has nothing more to try.
                self.outcome = Outcome::Timeout;
                self.metrics.stalled = true;
            } else if self.ticks >= self.config.max_ticks {
                self.outcome = Outcome::Timeout;
            }
        }
        self.metrics.final_k = self.planner.factors.k;
        if self.outcome != Outcome::Running {
            let c = self.center();
            let g = &self.planner.parking.goal;
            self.metrics.final_position_error_m = (c[0] - g.center_x).hypot(c[1] - g.center_y);
            self.metrics.final_heading_error_rad = self.heading_error().abs();
        }
        self.record();
        Ok(terms)
    }
}
