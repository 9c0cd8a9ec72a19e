//! The scenario file: world, road, parking slot, walls and obstacles.
//!
//! Conventions: the world spans `[0, width_m] × [0, height_m]` and is closed
//! by boundary walls. The route runs along +x; the parking slot lies on the
//! right-hand side of the route (below the travel lane) with its kerb at
//! `kerb_y_m`. In reverse mode the car starts at the same place turned round
//! (heading + π) and drives the same route backwards, its rear sensors
//! leading. The goal is the far end of the slot in the direction of travel.

use serde::{Deserialize, Serialize};

use super::{ScenarioError, ShapeSpec, MAX_COORDINATE_M, MIN_THICKNESS_M};

/// The scenario format version this build reads and writes.
pub const SCENARIO_VERSION: u32 = 1;
/// Most walls or obstacles accepted in one scenario.
pub const MAX_ITEMS: usize = 256;
/// Most waypoints accepted on one obstacle path.
pub const MAX_WAYPOINTS: usize = 256;
/// Fastest moving obstacle accepted, metres per second.
pub const MAX_OBSTACLE_SPEED_M_S: f64 = 20.0;
/// Largest scenario file read, bytes (16 MiB).
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// A complete scenario, as stored in JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Format version; must equal [`SCENARIO_VERSION`].
    pub version: u32,
    /// Short name.
    pub name: String,
    /// One-line description.
    #[serde(default)]
    pub description: String,
    /// Size of the closed world.
    pub world: WorldBounds,
    /// y of the travel lane's centre line, metres; the route runs along +x.
    pub lane_y_m: f64,
    /// Where the car's body centre starts (heading 0: facing +x).
    pub start: StartPose,
    /// The parallel parking slot.
    pub slot: ParkingSlot,
    /// Walls (kerbs, road edges), as thick segments.
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// Static, appearing and moving obstacles (parked cars included).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
}

/// Extent of the world, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldBounds {
    /// Width (x extent), metres.
    pub width_m: f64,
    /// Height (y extent), metres.
    pub height_m: f64,
}

/// Starting position of the body centre, metres; heading in radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPose {
    /// x of the body centre, metres.
    pub x_m: f64,
    /// y of the body centre, metres.
    pub y_m: f64,
    /// Heading for forward parking, radians (reverse adds π).
    #[serde(default)]
    pub heading_rad: f64,
}

/// A parallel slot: the rectangle `[x_min_m, x_max_m] × [kerb_y_m,
/// kerb_y_m + depth_m]` that the whole footprint must end inside.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParkingSlot {
    /// Start of the slot along the route, metres.
    pub x_min_m: f64,
    /// End of the slot along the route, metres.
    pub x_max_m: f64,
    /// y of the kerb (the slot's outer edge), metres.
    pub kerb_y_m: f64,
    /// Depth of the slot from the kerb towards the lane, metres.
    pub depth_m: f64,
}

impl ParkingSlot {
    /// Length along the route, metres.
    pub fn length_m(&self) -> f64 {
        self.x_max_m - self.x_min_m
    }
}

/// A wall: the segment `from`–`to` thickened by `thickness_m` to its left
/// (looking from `from` to `to`), metres; always convex (a building's
/// outline is an obstacle with a polygon shape).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// First end, metres.
    pub from: [f64; 2],
    /// Second end, metres.
    pub to: [f64; 2],
    /// Thickness, metres (at least [`MIN_THICKNESS_M`]).
    #[serde(default = "default_wall_thickness")]
    pub thickness_m: f64,
}

fn default_wall_thickness() -> f64 {
    0.2
}

impl Wall {
    /// The wall as a convex polygon spec.
    pub fn to_shape(&self) -> ShapeSpec {
        let (dx, dy) = (self.to[0] - self.from[0], self.to[1] - self.from[1]);
        let len = (dx * dx + dy * dy).sqrt().max(1e-12);
        let (nx, ny) = (-dy / len * self.thickness_m, dx / len * self.thickness_m);
        ShapeSpec::Polygon {
            points: vec![
                self.from,
                self.to,
                [self.to[0] + nx, self.to[1] + ny],
                [self.from[0] + nx, self.from[1] + ny],
            ],
        }
    }
}

/// When an obstacle becomes present (the paper's obstacle that "appears
/// during run time").
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Appearance {
    /// Present from the start.
    #[default]
    Always,
    /// Appears `time_s` seconds after the start.
    AtTime {
        /// Seconds after the start.
        time_s: f64,
    },
    /// Appears when the car's body centre first passes `x_m` along the route.
    WhenCarPasses {
        /// x position, metres.
        x_m: f64,
    },
}

/// Motion of an obstacle along a polyline at constant speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathMotion {
    /// Positions, metres, that the shape's anchor (centre or first vertex)
    /// visits after its starting position, in order.
    pub waypoints: Vec<[f64; 2]>,
    /// Speed along the path, metres per second.
    pub speed_m_s: f64,
    /// Start over from the first position after the last waypoint (else stop
    /// there).
    #[serde(default)]
    pub looped: bool,
}

/// An obstacle: a shape, when it appears and how it moves. A non-convex
/// polygon becomes several convex bodies of the world
/// ([`ShapeSpec::convex_parts`]) that appear together, move together and
/// are sensed as one obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Free-form label, e.g. `"parked car"`.
    #[serde(default)]
    pub name: String,
    /// Shape and initial position.
    pub shape: ShapeSpec,
    /// When it appears; movement starts then.
    #[serde(default)]
    pub appear: Appearance,
    /// Motion, if it moves.
    #[serde(default)]
    pub motion: Option<PathMotion>,
}

impl Scenario {
    /// Parses JSON text; errors name `source` (a path or preset name) and,
    /// for a bad value, the field.
    pub fn from_json(text: &str, source: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario = serde_json::from_str(text).map_err(|e| ScenarioError::Parse {
            source_name: source.into(),
            reason: format!("not a valid scenario: {e}"),
        })?;
        scenario.validate().map_err(|e| e.in_source(source))?;
        Ok(scenario)
    }

    /// Reads and parses a JSON file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ScenarioError> {
        let source = path.display().to_string();
        let meta = std::fs::metadata(path).map_err(|e| ScenarioError::Parse {
            source_name: source.clone(),
            reason: format!("cannot read: {e}"),
        })?;
        // A device or a pipe (/dev/zero, a FIFO) would block or never end.
        if !meta.is_file() {
            return Err(ScenarioError::Parse {
                source_name: source,
                reason: "is not a regular file".into(),
            });
        }
        let too_big = |bytes: u64| {
            ScenarioError::Parse {
            source_name: source.clone(),
            reason: format!(
                "file is {bytes} bytes or more; scenario files are limited to {MAX_FILE_BYTES} bytes (16 MiB)"
            ),
        }
        };
        if meta.len() > MAX_FILE_BYTES {
            return Err(too_big(meta.len()));
        }
        // Read at most one byte past the limit: the file may grow after the
        // metadata was taken.
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| {
                std::io::Read::read_to_end(
                    &mut std::io::Read::take(f, MAX_FILE_BYTES + 1),
                    &mut bytes,
                )
            })
            .map_err(|e| ScenarioError::Parse {
                source_name: source.clone(),
                reason: format!("cannot read: {e}"),
            })?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(too_big(bytes.len() as u64));
        }
        let text = String::from_utf8(bytes).map_err(|e| ScenarioError::Parse {
            source_name: source.clone(),
            reason: format!("is not UTF-8 text: {e}"),
        })?;
        Self::from_json(&text, &source)
    }

    /// Pretty JSON of the scenario.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every field; the error names the field and why.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let err = |field: &str, reason: String| Err(ScenarioError::field(field.into(), reason));
        if self.version != SCENARIO_VERSION {
            return err(
                "version",
                format!(
                    "is {}, but this build reads version {SCENARIO_VERSION}",
                    self.version
                ),
            );
        }
        let (w, h) = (self.world.width_m, self.world.height_m);
        for (f, v) in [("world.width_m", w), ("world.height_m", h)] {
            if !v.is_finite() || !(5.0..=MAX_COORDINATE_M).contains(&v) {
                return err(
                    f,
                    format!("must be between 5 and {MAX_COORDINATE_M} m, got {v}"),
                );
            }
        }
        let inside =
            |x: f64, y: f64| x.is_finite() && y.is_finite() && x > 0.0 && x < w && y > 0.0 && y < h;
        if !inside(w * 0.5, self.lane_y_m) {
            return err(
                "lane_y_m",
                format!("must lie inside the world (0, {h}), got {}", self.lane_y_m),
            );
        }
        if !inside(self.start.x_m, self.start.y_m) || !self.start.heading_rad.is_finite() {
            return err(
                "start",
                format!(
                    "must be a finite pose inside the {w} × {h} m world, got {:?}",
                    self.start
                ),
            );
        }
        let s = &self.slot;
        // The kerb may lie on the world's lower edge (y = 0).
        let kerb_ok = s.kerb_y_m.is_finite() && s.kerb_y_m >= 0.0 && s.kerb_y_m < h;
        if !(inside(s.x_min_m, 0.5 * h) && kerb_ok && inside(s.x_max_m, s.kerb_y_m + s.depth_m)) {
            return err("slot", format!("must lie inside the world, got {s:?}"));
        }
        if s.length_m() < 1.0 || !(0.5..=10.0).contains(&s.depth_m) {
            return err(
                "slot",
                format!(
                    "needs length >= 1 m and depth in [0.5, 10] m, got length {} and depth {}",
                    s.length_m(),
                    s.depth_m
                ),
            );
        }
        if s.kerb_y_m + s.depth_m > self.lane_y_m {
            return err(
                "slot.depth_m",
                format!(
                    "the slot's inner edge {} m must lie below the lane centre lane_y_m {} m",
                    s.kerb_y_m + s.depth_m,
                    self.lane_y_m
                ),
            );
        }
        if self.walls.len() > MAX_ITEMS || self.obstacles.len() > MAX_ITEMS {
            return err(
                if self.walls.len() > MAX_ITEMS {
                    "walls"
                } else {
                    "obstacles"
                },
                format!("at most {MAX_ITEMS} entries are accepted"),
            );
        }
        for (i, wall) in self.walls.iter().enumerate() {
            let f = format!("walls[{i}]");
            if !wall.thickness_m.is_finite()
                || !(MIN_THICKNESS_M..=MAX_COORDINATE_M).contains(&wall.thickness_m)
            {
                return err(
                    &format!("{f}.thickness_m"),
                    format!(
                        "must be between {MIN_THICKNESS_M} and {MAX_COORDINATE_M} m, got {}",
                        wall.thickness_m
                    ),
                );
            }
            let len =
                ((wall.to[0] - wall.from[0]).powi(2) + (wall.to[1] - wall.from[1]).powi(2)).sqrt();
            if !len.is_finite() || len < MIN_THICKNESS_M {
                return err(
                    &f,
                    format!("from and to must be finite and at least {MIN_THICKNESS_M} m apart"),
                );
            }
            wall.to_shape().validate(&f)?;
        }
        for (i, ob) in self.obstacles.iter().enumerate() {
            let f = format!("obstacles[{i}]");
            ob.shape.validate(&format!("{f}.shape"))?;
            match ob.appear {
                Appearance::Always => {}
                Appearance::AtTime { time_s } if time_s.is_finite() && time_s >= 0.0 => {}
                Appearance::WhenCarPasses { x_m }
                    if x_m.is_finite() && x_m.abs() <= MAX_COORDINATE_M => {}
                other => {
                    return err(
                        &format!("{f}.appear"),
                        format!("needs a finite, non-negative value, got {other:?}"),
                    )
                }
            }
            if let Some(m) = &ob.motion {
                if m.waypoints.is_empty() || m.waypoints.len() > MAX_WAYPOINTS {
                    return err(
                        &format!("{f}.motion.waypoints"),
                        format!(
                            "needs 1 to {MAX_WAYPOINTS} waypoints, got {}",
                            m.waypoints.len()
                        ),
                    );
                }
                if m.waypoints.iter().any(|p| {
                    !p[0].is_finite()
                        || !p[1].is_finite()
                        || p[0].abs() > MAX_COORDINATE_M
                        || p[1].abs() > MAX_COORDINATE_M
                }) {
                    return err(
                        &format!("{f}.motion.waypoints"),
                        format!("must be finite and within ±{MAX_COORDINATE_M} m"),
                    );
                }
                if !m.speed_m_s.is_finite()
                    || !(0.0..=MAX_OBSTACLE_SPEED_M_S).contains(&m.speed_m_s)
                {
                    return err(
                        &format!("{f}.motion.speed_m_s"),
                        format!(
                            "must be between 0 and {MAX_OBSTACLE_SPEED_M_S} m/s, got {}",
                            m.speed_m_s
                        ),
                    );
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> Scenario {
        crate::world::embedded("empty").unwrap()
    }

    #[test]
    fn round_trips_through_json() {
        for name in crate::world::embedded_names() {
            let s = crate::world::embedded(name).unwrap();
            let back = Scenario::from_json(&s.to_json(), name).unwrap();
            assert_eq!(s, back);
        }
    }

    #[test]
    fn bad_files_name_the_field() {
        let mut s = base();
        s.version = 7;
        let e = Scenario::from_json(&s.to_json(), "x.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.json") && e.contains("version"), "{e}");
        let mut s = base();
        s.slot.x_max_m = 1e9;
        assert!(s.validate().unwrap_err().to_string().contains("slot"));
        let e = Scenario::from_json("{\"version\": 1,", "t.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.json") && e.contains("line"), "{e}");
        let e = Scenario::from_json("{\"version\": 1, \"bogus\": 2}", "u.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bogus"), "{e}");
        let deep = "[".repeat(100_000);
        assert!(Scenario::from_json(&deep, "deep.json").is_err());
    }
}
