//! The world during an episode: which obstacles are present and where.

use std::ops::Range;
use std::sync::Arc;

use parry2d_f64::math::Pose;
use parry2d_f64::shape::SharedShape;

use super::{Appearance, ConvexShape, ParkingSlot, Scenario, Wall};

/// Thickness of the boundary walls that close the world, metres.
pub const BOUNDARY_THICKNESS_M: f64 = 0.5;

/// One convex body as simulated: a wall, a convex obstacle, or one convex
/// part of a non-convex polygon obstacle (see [`World::parts_of`]).
#[derive(Debug, Clone)]
pub struct Body {
    /// Geometry at the current time, world coordinates.
    pub shape: ConvexShape,
    /// parry2d shape at its initial place.
    pub parry: SharedShape,
    /// Pose of `parry` at its initial place.
    pub parry_pose: Pose,
    /// Displacement since the initial place, metres.
    pub offset: [f64; 2],
    /// Present now.
    pub active: bool,
    /// Index in the scenario's obstacle list, or `None` for walls; the
    /// same for all the parts of one obstacle.
    pub obstacle: Option<usize>,
    /// Moves at some time.
    pub moving: bool,
    /// A kerb ([`is_kerb`]): low, so only the car's wheels meet it and the
    /// body overhangs it (see [`Footprint`](super::Footprint)).
    pub low: bool,
    appear_time_s: f64,
}

/// True when a wall with bounding box `bbox` (x min, y min, x max, y max,
/// metres) is the slot's kerb: it lies on the far side of the kerb line
/// from the lane and reaches to within 0.3 m of the line (from at most 0.5
/// m short of it).
pub fn is_kerb(slot: &ParkingSlot, lane_y_m: f64, bbox: [f64; 4]) -> bool {
    let [_, y0, _, y1] = bbox;
    let k = slot.kerb_y_m;
    if lane_y_m >= k {
        y0 <= k + 1e-6 && y1 >= k - 0.5 && y1 <= k + 0.3
    } else {
        y1 >= k - 1e-6 && y0 <= k + 0.5 && y0 >= k - 0.3
    }
}

impl Body {
    fn new(shape: ConvexShape, obstacle: Option<usize>, active: bool, moving: bool) -> Body {
        let (parry, parry_pose) = shape.to_parry();
        Body {
            shape,
            parry,
            parry_pose,
            offset: [0.0, 0.0],
            active,
            obstacle,
            moving,
            low: false,
            appear_time_s: 0.0,
        }
    }

    /// A static, active body of `shape` that belongs to no obstacle of the
    /// scenario (a stand-in the parking supervisor plans around: where a
    /// moving body travels).
    pub fn fixed(shape: ConvexShape) -> Body {
        Body::new(shape, None, true, false)
    }

    /// Current pose of the parry shape.
    #[inline]
    pub fn pose(&self) -> Pose {
        let mut p = self.parry_pose;
        p.translation.x += self.offset[0];
        p.translation.y += self.offset[1];
        p
    }
}

/// The bodies of a scenario and the clock that moves them.
#[derive(Debug, Clone)]
pub struct World {
    /// The scenario being simulated.
    pub scenario: Arc<Scenario>,
    /// Walls first (boundary, then the scenario's), then obstacles in
    /// order, the convex parts of one obstacle next to each other.
    pub bodies: Vec<Body>,
    /// Largest distance any obstacle moved in the last update, metres.
    pub last_max_displacement_m: f64,
    /// Updates so far in which a body appeared or moved.
    changes: u64,
    first_obstacle: usize,
    /// Per scenario obstacle, its bodies: `bodies[start..end]`.
    obstacle_bodies: Vec<[u32; 2]>,
}

impl World {
    /// What body `i` is, for tables of failures: `"moving_obstacle"`,
    /// `"parked_car"` (obstacles named so, as the generator names them),
    /// `"obstacle"`, `"kerb"` (a wall along the slot's kerb line) or
    /// `"wall"`.
    pub fn body_kind(&self, i: usize) -> &'static str {
        let body = &self.bodies[i];
        match body.obstacle {
            Some(_) if body.moving => "moving_obstacle",
            Some(k) if self.scenario.obstacles[k].name.starts_with("parked car") => "parked_car",
            Some(_) => "obstacle",
            None if body.low => "kerb",
            None => "wall",
        }
    }

    /// The bodies that make up the same obstacle as body `i`, as a range
    /// of indices into [`bodies`](Self::bodies): all the convex parts of a
    /// non-convex polygon obstacle, else `i..i + 1` (a wall, a convex
    /// obstacle); empty when there is no body `i`. The sensors' "seen"
    /// record uses it: a reading from one part makes the whole obstacle
    /// known. Constant time: it is asked for every reading.
    #[inline]
    pub fn parts_of(&self, i: usize) -> Range<usize> {
        match self.bodies.get(i).map(|b| b.obstacle) {
            None => i..i,
            Some(None) => i..i + 1,
            Some(Some(k)) => match self.obstacle_bodies.get(k) {
                Some(&[start, end]) => start as usize..end as usize,
                None => i..i + 1,
            },
        }
    }

    /// Builds the world of a validated scenario: one body per wall and per
    /// convex obstacle, one per convex part of a non-convex polygon
    /// obstacle (all its parts appearing and moving together).
    pub fn new(scenario: Arc<Scenario>) -> World {
        let (w, h, t) = (
            scenario.world.width_m,
            scenario.world.height_m,
            BOUNDARY_THICKNESS_M,
        );
        let boundary = [
            Wall {
                from: [0.0, 0.0],
                to: [w, 0.0],
                thickness_m: t,
            },
            Wall {
                from: [w, 0.0],
                to: [w, h],
                thickness_m: t,
            },
            Wall {
                from: [w, h],
                to: [0.0, h],
                thickness_m: t,
            },
            Wall {
                from: [0.0, h],
                to: [0.0, 0.0],
                thickness_m: t,
            },
        ];
        // Boundary walls are thickened outwards: reverse them so the left
        // side (where thickness goes) is outside.
        let mut bodies: Vec<Body> = boundary
            .iter()
            .map(|wall| Wall {
                from: wall.to,
                to: wall.from,
                thickness_m: wall.thickness_m,
            })
            .chain(scenario.walls.iter().copied())
            .filter_map(|wall| ConvexShape::from_spec(&wall.to_shape()))
            .map(|shape| {
                let mut body = Body::new(shape, None, true, false);
                body.low = is_kerb(&scenario.slot, scenario.lane_y_m, body.shape.bounding_box());
                body
            })
            .collect();
        let first_obstacle = bodies.len();
        let mut obstacle_bodies = Vec::with_capacity(scenario.obstacles.len());
        for (i, ob) in scenario.obstacles.iter().enumerate() {
            let active = matches!(ob.appear, Appearance::Always);
            let start = bodies.len() as u32;
            for shape in ob.shape.convex_parts() {
                bodies.push(Body::new(shape, Some(i), active, ob.motion.is_some()));
            }
            obstacle_bodies.push([start, bodies.len() as u32]);
        }
        World {
            scenario,
            bodies,
            last_max_displacement_m: 0.0,
            changes: 0,
            first_obstacle,
            obstacle_bodies,
        }
    }

    /// Moves obstacles and lets them appear for time `time_s` (seconds since
    /// the start) with the car's body centre at `car_x_m`. The parts of one
    /// obstacle appear at the same tick and take the same displacement (that
    /// of the obstacle's anchor), so they move as one.
    pub fn update(&mut self, time_s: f64, car_x_m: f64) {
        self.last_max_displacement_m = 0.0;
        let mut changed = false;
        let obstacles = &self.scenario.obstacles;
        for body in &mut self.bodies[self.first_obstacle..] {
            let Some(i) = body.obstacle else { continue };
            let ob = &obstacles[i];
            if !body.active {
                body.active = match ob.appear {
                    Appearance::Always => true,
                    Appearance::AtTime { time_s: t } => time_s >= t,
                    Appearance::WhenCarPasses { x_m } => car_x_m >= x_m,
                };
                if body.active {
                    body.appeared_at(time_s);
                    changed = true;
                }
            }
            if !(body.active && body.moving) {
                continue;
            }
            if let Some(motion) = &ob.motion {
                let anchor = ob.shape.anchor();
                let since = (time_s - body.appear_time()).max(0.0);
                let target = position_on_path(
                    anchor,
                    &motion.waypoints,
                    motion.speed_m_s * since,
                    motion.looped,
                );
                let delta = [
                    target[0] - anchor[0] - body.offset[0],
                    target[1] - anchor[1] - body.offset[1],
                ];
                body.shape.translate(delta);
                body.offset = [target[0] - anchor[0], target[1] - anchor[1]];
                let moved = (delta[0] * delta[0] + delta[1] * delta[1]).sqrt();
                self.last_max_displacement_m = self.last_max_displacement_m.max(moved);
                changed |= delta != [0.0, 0.0];
            }
        }
        self.changes += u64::from(changed);
    }

    /// How many updates so far a body appeared or moved in: while it stays
    /// the same, so do the bodies.
    pub fn changes(&self) -> u64 {
        self.changes
    }

    /// The active bodies.
    #[inline]
    pub fn active(&self) -> impl Iterator<Item = &Body> {
        self.bodies.iter().filter(|b| b.active)
    }
}

impl Body {
    fn appeared_at(&mut self, time_s: f64) {
        self.appear_time_s = time_s;
    }
    fn appear_time(&self) -> f64 {
        self.appear_time_s
    }
}

/// The point at arc length `s` (metres) along the polyline `start`,
/// `waypoints...` (closed back to `start` when `looped`).
pub fn position_on_path(
    start: [f64; 2],
    waypoints: &[[f64; 2]],
    mut s: f64,
    looped: bool,
) -> [f64; 2] {
    // The path's points without collecting them: start, the waypoints,
    // then start again when looped.
    let end = if looped { Some(start) } else { None };
    let points = || {
        std::iter::once(start)
            .chain(waypoints.iter().copied())
            .chain(end)
    };
    let segments = || points().zip(points().skip(1));
    let seg_len = |a: [f64; 2], b: [f64; 2]| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let total: f64 = segments().map(|(a, b)| seg_len(a, b)).sum();
    if total <= 0.0 {
        return start;
    }
    if looped {
        s %= total;
    }
    for (a, b) in segments() {
        let l = seg_len(a, b);
        if s <= l {
            let f = if l > 0.0 { s / l } else { 0.0 };
            return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        }
        s -= l;
    }
    points().last().unwrap_or(start)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_positions() {
        let p = position_on_path([0.0, 0.0], &[[2.0, 0.0], [2.0, 2.0]], 3.0, false);
        assert_eq!(p, [2.0, 1.0]);
        let p = position_on_path([0.0, 0.0], &[[2.0, 0.0], [2.0, 2.0]], 30.0, false);
        assert_eq!(p, [2.0, 2.0]);
        let p = position_on_path([0.0, 0.0], &[[1.0, 0.0]], 2.5, true);
        assert!((p[0] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn obstacles_appear_and_move() {
        let sc = Arc::new(crate::world::embedded("valet-oncoming").unwrap());
        let mut w = World::new(sc);
        let n = w.bodies.len();
        assert!(w.bodies[n - 1].active);
        w.update(1.0, 0.0);
        assert!(w.last_max_displacement_m > 1.0);
        let sc = Arc::new(crate::world::embedded("paper-static").unwrap());
        let mut w = World::new(sc);
        let n = w.bodies.len();
        assert!(!w.bodies[n - 1].active);
        w.update(0.1, 3.3);
        assert!(w.bodies[n - 1].active);
    }
}
