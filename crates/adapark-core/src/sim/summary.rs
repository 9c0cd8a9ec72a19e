//! What the bindings, the CLI and plots show of an episode: its state now
//! and its per-tick trace as columns, built once here.

use serde::Serialize;

use super::{Episode, Outcome};
use crate::control::{k_bounds, Mode};
use crate::vehicle::VehicleSpec;
use crate::world::ConvexShape;

/// An episode's state now.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EpisodeSummary {
    /// Outcome so far.
    pub outcome: Outcome,
    /// Ticks done.
    pub ticks: u32,
    /// Time since the start, seconds.
    pub time_s: f64,
    /// Name of the scenario.
    pub scenario: String,
    /// World width and height, metres.
    pub world_size_m: (f64, f64),
    /// The car.
    pub vehicle: VehicleSpec,
    /// K1..K3 now.
    pub k: [f64; 3],
    /// Bounds of each Ki of eq. (8), `(W/(2L), L/W)`.
    pub k_bounds: (f64, f64),
    /// Body centre, metres.
    pub center: [f64; 2],
    /// Heading, radians.
    pub heading_rad: f64,
    /// Footprint corners, metres (0 and 3 are the front ones).
    pub corners: [[f64; 2]; 4],
    /// Goal centre x, y (m) and heading (rad).
    pub goal: (f64, f64, f64),
}

/// The per-tick trace as columns, one entry per tick.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TraceColumns {
    /// Time, seconds.
    pub time_s: Vec<f64>,
    /// Rear-axle x, metres.
    pub x_m: Vec<f64>,
    /// Rear-axle y, metres.
    pub y_m: Vec<f64>,
    /// Heading, radians.
    pub heading_rad: Vec<f64>,
    /// Steering angle, radians.
    pub steer_rad: Vec<f64>,
    /// Signed speed, metres per second.
    pub speed_m_s: Vec<f64>,
    /// K1..K3.
    pub k: Vec<[f64; 3]>,
    /// Group distances d1..d3, metres.
    pub groups_m: Vec<[f64; 3]>,
    /// The obstacle-avoidance controller drove.
    pub avoiding: Vec<bool>,
}

/// The outline of a body, for plotting.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BodyOutline {
    /// A convex polygon.
    Polygon {
        /// Vertices, counter-clockwise, metres.
        points: Vec<[f64; 2]>,
    },
    /// A disc.
    Circle {
        /// Centre, metres.
        center: [f64; 2],
        /// Radius, metres.
        radius: f64,
    },
}

/// A body of the world now (wall or obstacle), for plotting.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodySummary {
    /// Its outline (`kind` and the fields of that kind).
    #[serde(flatten)]
    pub outline: BodyOutline,
    /// An obstacle of the scenario (else a wall).
    pub obstacle: bool,
    /// The obstacle's name, or `"wall"`.
    pub name: String,
    /// Present now (an obstacle may appear later).
    pub active: bool,
    /// It moves.
    pub moving: bool,
}

impl Episode {
    /// The bodies of the world now, in the world's order.
    pub fn body_summaries(&self) -> Vec<BodySummary> {
        self.world
            .bodies
            .iter()
            .map(|body| BodySummary {
                outline: match &body.shape {
                    ConvexShape::Polygon { vertices, .. } => BodyOutline::Polygon {
                        points: vertices.clone(),
                    },
                    ConvexShape::Circle { center, radius } => BodyOutline::Circle {
                        center: *center,
                        radius: *radius,
                    },
                },
                obstacle: body.obstacle.is_some(),
                name: body
                    .obstacle
                    .map(|i| self.world.scenario.obstacles[i].name.clone())
                    .unwrap_or_else(|| "wall".into()),
                active: body.active,
                moving: body.moving,
            })
            .collect()
    }

    /// The episode's state now.
    pub fn summary(&self) -> EpisodeSummary {
        let goal = self.planner.parking.goal;
        let world = &self.world.scenario.world;
        EpisodeSummary {
            outcome: self.outcome,
            ticks: self.ticks,
            time_s: self.time_s,
            scenario: self.world.scenario.name.clone(),
            world_size_m: (world.width_m, world.height_m),
            vehicle: self.vehicle.clone(),
            k: self.planner.factors.k,
            k_bounds: k_bounds(self.vehicle.length_m, self.vehicle.width_m),
            center: self.center(),
            heading_rad: self.pose.heading,
            corners: self.corners(),
            goal: (goal.center_x, goal.center_y, goal.heading),
        }
    }

    /// The recorded trace (`config.record_trace`) as columns.
    pub fn trace_columns(&self) -> TraceColumns {
        let t = &self.trace;
        TraceColumns {
            time_s: t.iter().map(|r| r.time_s).collect(),
            x_m: t.iter().map(|r| r.x_m).collect(),
            y_m: t.iter().map(|r| r.y_m).collect(),
            heading_rad: t.iter().map(|r| r.heading_rad).collect(),
            steer_rad: t.iter().map(|r| r.steer_rad).collect(),
            speed_m_s: t.iter().map(|r| r.speed_m_s).collect(),
            k: t.iter().map(|r| r.k).collect(),
            groups_m: t.iter().map(|r| r.groups_m).collect(),
            avoiding: t.iter().map(|r| r.mode == Mode::Avoiding).collect(),
        }
    }

    /// Runs the episode to its end under its planner (configured η): the
    /// one run-to-end loop. Stops at the first tick that fails.
    pub fn run_to_end(&mut self) -> Result<(), super::SimError> {
        while self.outcome == Outcome::Running {
            self.tick(super::Control::Planner(Default::default()))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::EpisodeConfig;

    #[test]
    fn a_run_to_the_end_leaves_a_summary_and_a_trace_of_every_tick() {
        let config = EpisodeConfig {
            record_trace: true,
            ..Default::default()
        };
        let mut ep = Episode::new(
            std::sync::Arc::new(crate::world::load("paper-static").unwrap()),
            crate::vehicle::preset("i20").unwrap(),
            config,
            3,
        )
        .unwrap();
        ep.run_to_end().unwrap();
        let s = ep.summary();
        assert_ne!(s.outcome, Outcome::Running);
        assert_eq!(s.ticks, ep.ticks);
        let t = ep.trace_columns();
        assert_eq!(t.x_m.len(), ep.trace.len());
        assert_eq!(t.k.len(), t.avoiding.len());
        assert!(ep.run_to_end().is_ok());
        let bodies = ep.body_summaries();
        assert_eq!(bodies.len(), ep.world.bodies.len());
        let json = serde_json::to_value(&bodies[0]).unwrap();
        assert!(
            json.get("kind").is_some() && json.get("name").is_some(),
            "{json}"
        );
    }
}
