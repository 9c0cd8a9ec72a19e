//! Seeded generator of randomised scenarios on the embedded road.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use super::{
    Appearance, Obstacle, ParkingSlot, PathMotion, Scenario, ScenarioError, ShapeSpec, StartPose,
};

/// y of the kerb's road face, metres (the road of the embedded presets).
pub const ROAD_KERB_Y_M: f64 = 5.0;
/// y of the upper wall's road face, metres.
pub const ROAD_WALL_Y_M: f64 = 12.0;
/// x of the slot's far end, metres.
pub const SLOT_END_X_M: f64 = 19.8;
/// Depth of the generated slot from the kerb, metres.
pub const SLOT_DEPTH_M: f64 = 2.5;
/// y of the lane centre, metres.
pub const LANE_Y_M: f64 = 8.6;
/// Speed of a moving generated obstacle, metres per second.
pub const MOVING_SPEED_M_S: f64 = 0.6;
/// Car length a bounded slot is sized for when the generator is not told
/// the car's ([`GeneratorConfig::generate`]), metres.
pub const REFERENCE_CAR_LENGTH_M: f64 = 4.5;
/// Room left between a bounded road's end wall and the parked car ahead,
/// metres.
pub const END_ROOM_M: f64 = 0.5;

/// Parameters of the randomised scenarios (all ranges inclusive, metres
/// unless named otherwise). The road is that of the embedded presets: a
/// kerb at y = 5 m, an upper wall at y = 12 m, the lane centre at 8.6 m, the
/// slot along the kerb at the far end of the road (x up to 19.8 m, 2.5 m
/// deep).
///
/// # Solvable by construction
///
/// Every generated scenario keeps these rules, so that a route exists in
/// principle for every preset (the widest, the Range Rover at 2.22 m, and
/// the longest, the van at 5.93 m, included); obstacles drawn against a rule
/// are moved (and, if they must, made shorter or thinner) until they keep it:
///
/// 1. **Corridor**: the band `y ∈ [c − w/2, c + w/2]` with `w` =
///    `corridor_width_m` (default 3.0 m: the widest preset, 2.22 m, plus
///    0.39 m on each side; 3.5 m would also keep the paper's side safe
///    distance d1s = d3s = 0.5 m free on each side) and `c` drawn from
///    `corridor_center_y_m` (default 8.6 to 9.4 m) is free of every
///    obstacle over the whole road, moving ones over their whole path. An obstacle whose drawn centre lies above `c` is put
///    above the band, else below it (the other side when its own has no
///    room for `obstacle_width_m[0]`), and thinned to the room there.
/// 2. **Start**: no obstacle begins less than `start_clearance_m` (default
///    4.0 m) ahead of the start's body centre along x, so the car has room to
///    steer into the corridor.
/// 3. **Slot and approach**: no obstacle comes within `slot_clearance_m`
///    (default 1.0 m) of the slot rectangle, before it along x or above it
///    along y: the slot is empty and the car can descend into it after the
///    last obstacle.
///
/// A moving obstacle shuttles across the road between the corridor's edge
/// and the kerb or wall on its side, so it never enters the corridor.
///
/// # Bounded slots
///
/// With probability `parked_cars_probability` (default 0: the slot runs to
/// the road's end wall with nothing behind it) the slot is bounded by two
/// parked cars, boxes seen by the sensors like any obstacle: one behind the
/// slot, where the unbounded slot would begin (so the obstacles and the
/// start are drawn and placed exactly as without it), and one ahead. The
/// gap between them, the slot, is drawn for the car that parks, of length
/// `L`: uniformly from `L + bounded_slot_tight_m` (tight) to
/// `bounded_slot_roomy_factor × L` (roomy; never less than the tight end).
/// The road grows past x = 20 m when the slot and the car ahead need it
/// (the kerb and the upper wall run on to the new end wall).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeneratorConfig {
    /// Fewest and most obstacles placed between the start and the slot.
    pub obstacle_count: [u32; 2],
    /// Range of an obstacle's extent along the route, metres.
    pub obstacle_length_m: [f64; 2],
    /// Range of an obstacle's extent across the route, metres.
    pub obstacle_width_m: [f64; 2],
    /// Range of the y of an obstacle's centre as drawn (before the corridor
    /// rule moves it), metres.
    pub obstacle_y_m: [f64; 2],
    /// Range of the x of an obstacle's centre as drawn (before the start and
    /// slot rules move it), metres.
    pub obstacle_x_m: [f64; 2],
    /// Range of the slot length, metres.
    pub slot_length_m: [f64; 2],
    /// Range of the start's body-centre x, metres.
    pub start_x_m: [f64; 2],
    /// Range of the start's offset from the lane centre, metres.
    pub start_y_offset_m: [f64; 2],
    /// Probability that an obstacle appears only when the car passes a point.
    pub appear_probability: f64,
    /// Probability that an obstacle moves (across its side of the road and
    /// back).
    pub moving_probability: f64,
    /// Width of the obstacle-free corridor along the road, metres (rule 1).
    pub corridor_width_m: f64,
    /// Range of the corridor's centre y, metres (rule 1).
    pub corridor_center_y_m: [f64; 2],
    /// Least distance along x from the start's body centre to any obstacle,
    /// metres (rule 2).
    pub start_clearance_m: f64,
    /// Least gap between any obstacle and the slot rectangle, before it and
    /// above it, metres (rule 3).
    pub slot_clearance_m: f64,
    /// Probability that the slot is bounded by parked cars ahead and behind
    /// (see "Bounded slots" above).
    pub parked_cars_probability: f64,
    /// Length of a tight bounded slot beyond the car's length L, metres.
    pub bounded_slot_tight_m: f64,
    /// Length of a roomy bounded slot as a multiple of the car's length L.
    pub bounded_slot_roomy_factor: f64,
    /// Range of a parked car's length, metres.
    pub parked_car_length_m: [f64; 2],
    /// Range of a parked car's width, metres.
    pub parked_car_width_m: [f64; 2],
    /// Range of a parked car's gap to the kerb, metres.
    pub parked_car_kerb_gap_m: [f64; 2],
}

fn default_corridor_width() -> f64 {
    3.0
}
fn default_corridor_center() -> [f64; 2] {
    [8.6, 9.4]
}
fn default_start_clearance() -> f64 {
    4.0
}
fn default_slot_clearance() -> f64 {
    1.0
}
fn default_parked_cars_probability() -> f64 {
    0.0
}
fn default_bounded_slot_tight() -> f64 {
    1.0
}
fn default_bounded_slot_roomy_factor() -> f64 {
    2.0
}
fn default_parked_car_length() -> [f64; 2] {
    [3.8, 5.0]
}
fn default_parked_car_width() -> [f64; 2] {
    [1.65, 1.9]
}
fn default_parked_car_kerb_gap() -> [f64; 2] {
    [0.1, 0.35]
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        GeneratorConfig {
            obstacle_count: [1, 2],
            obstacle_length_m: [0.4, 1.2],
            obstacle_width_m: [0.4, 1.8],
            obstacle_y_m: [6.6, 10.6],
            obstacle_x_m: [7.6, 9.4],
            slot_length_m: [9.0, 10.3],
            start_x_m: [3.1, 3.6],
            start_y_offset_m: [-0.2, 0.2],
            appear_probability: 0.3,
            moving_probability: 0.1,
            corridor_width_m: default_corridor_width(),
            corridor_center_y_m: default_corridor_center(),
            start_clearance_m: default_start_clearance(),
            slot_clearance_m: default_slot_clearance(),
            parked_cars_probability: default_parked_cars_probability(),
            bounded_slot_tight_m: default_bounded_slot_tight(),
            bounded_slot_roomy_factor: default_bounded_slot_roomy_factor(),
            parked_car_length_m: default_parked_car_length(),
            parked_car_width_m: default_parked_car_width(),
            parked_car_kerb_gap_m: default_parked_car_kerb_gap(),
        }
    }
}

/// Smallest extent of a generated obstacle, metres.
const MIN_OBSTACLE_M: f64 = 0.1;

impl GeneratorConfig {
    /// Checks that every range is ordered and inside the road and that the
    /// rules of the type's docs can always be kept; the error names the
    /// field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let err = |f: &str, r: String| Err(ScenarioError::field(format!("generator.{f}"), r));
        if self.obstacle_count[0] > self.obstacle_count[1] || self.obstacle_count[1] > 16 {
            return err(
                "obstacle_count",
                format!("needs min <= max <= 16, got {:?}", self.obstacle_count),
            );
        }
        let ranges = [
            (
                "obstacle_length_m",
                self.obstacle_length_m,
                MIN_OBSTACLE_M,
                5.0,
            ),
            (
                "obstacle_width_m",
                self.obstacle_width_m,
                MIN_OBSTACLE_M,
                5.0,
            ),
            (
                "obstacle_y_m",
                self.obstacle_y_m,
                ROAD_KERB_Y_M,
                ROAD_WALL_Y_M,
            ),
            ("obstacle_x_m", self.obstacle_x_m, 0.0, 20.0),
            ("slot_length_m", self.slot_length_m, 3.0, 11.0),
            ("start_x_m", self.start_x_m, 2.5, 6.0),
            ("start_y_offset_m", self.start_y_offset_m, -1.0, 1.0),
            (
                "corridor_center_y_m",
                self.corridor_center_y_m,
                ROAD_KERB_Y_M,
                ROAD_WALL_Y_M,
            ),
            ("parked_car_length_m", self.parked_car_length_m, 2.0, 8.0),
            (
                "parked_car_width_m",
                self.parked_car_width_m,
                1.0,
                SLOT_DEPTH_M,
            ),
            (
                "parked_car_kerb_gap_m",
                self.parked_car_kerb_gap_m,
                0.0,
                1.0,
            ),
        ];
        for (f, [lo, hi], min, max) in ranges {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
                return err(
                    f,
                    format!("needs {min} <= min <= max <= {max}, got [{lo}, {hi}]"),
                );
            }
        }
        for (f, p) in [
            ("appear_probability", self.appear_probability),
            ("moving_probability", self.moving_probability),
            ("parked_cars_probability", self.parked_cars_probability),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return err(f, format!("must be a probability in [0, 1], got {p}"));
            }
        }
        let road = ROAD_WALL_Y_M - ROAD_KERB_Y_M;
        let w = self.corridor_width_m;
        let most = road - 2.0 * self.obstacle_width_m[0];
        if !(w.is_finite() && (0.5..=most).contains(&w)) {
            return err(
                "corridor_width_m",
                format!(
                    "must be between 0.5 m and the road's {road} m less twice obstacle_width_m[0] \
                     ({most} m), so that an obstacle fits beside the corridor, got {w}"
                ),
            );
        }
        let [c0, c1] = self.corridor_center_y_m;
        if c0 - 0.5 * w < ROAD_KERB_Y_M || c1 + 0.5 * w > ROAD_WALL_Y_M {
            return err(
                "corridor_center_y_m",
                format!(
                    "must keep the {w} m corridor on the road (y {ROAD_KERB_Y_M} to \
                     {ROAD_WALL_Y_M} m), got [{c0}, {c1}]"
                ),
            );
        }
        for (f, v) in [
            ("start_clearance_m", self.start_clearance_m),
            ("slot_clearance_m", self.slot_clearance_m),
        ] {
            if !(v.is_finite() && (0.0..=10.0).contains(&v)) {
                return err(f, format!("must be between 0 and 10 m, got {v}"));
            }
        }
        if self.parked_car_width_m[1] + self.parked_car_kerb_gap_m[1] > SLOT_DEPTH_M {
            return err(
                "parked_car_width_m",
                format!(
                    "a parked car {} m wide {} m from the kerb would stick out of the {SLOT_DEPTH_M} m \
                     deep slot",
                    self.parked_car_width_m[1], self.parked_car_kerb_gap_m[1]
                ),
            );
        }
        let t = self.bounded_slot_tight_m;
        if !(t.is_finite() && (0.2..=5.0).contains(&t)) {
            return err(
                "bounded_slot_tight_m",
                format!("must be between 0.2 and 5 m, got {t}"),
            );
        }
        let f = self.bounded_slot_roomy_factor;
        if !(f.is_finite() && (1.0..=4.0).contains(&f)) {
            return err(
                "bounded_slot_roomy_factor",
                format!("must be between 1 and 4, got {f}"),
            );
        }
        // The tightest x window, for an obstacle beside the slot's approach.
        let window = SLOT_END_X_M
            - self.slot_length_m[1]
            - self.slot_clearance_m
            - (self.start_x_m[1] + self.start_clearance_m);
        if window < self.obstacle_length_m[0] {
            return err(
                "start_clearance_m",
                format!(
                    "leaves {window:.3} m between the latest start plus start_clearance_m and \
                     the longest slot less slot_clearance_m, less than obstacle_length_m[0] \
                     {} m",
                    self.obstacle_length_m[0]
                ),
            );
        }
        if self.start_x_m[1] + self.start_clearance_m + self.obstacle_length_m[0] > SLOT_END_X_M {
            return err(
                "start_clearance_m",
                format!("leaves no room for an obstacle before x {SLOT_END_X_M} m"),
            );
        }
        Ok(())
    }

    /// The corridor `[y_low, y_high]` (metres) kept free in the scenario of
    /// `seed` (rule 1 of the type's docs).
    pub fn corridor(&self, seed: u64) -> Result<[f64; 2], ScenarioError> {
        self.validate()?;
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0xC022_1D02_0000_0003);
        let c = draw(&mut rng, self.corridor_center_y_m);
        Ok([
            c - 0.5 * self.corridor_width_m,
            c + 0.5 * self.corridor_width_m,
        ])
    }

    /// The scenario of `seed`: the same seed gives the same scenario. A
    /// bounded slot is sized for a car [`REFERENCE_CAR_LENGTH_M`] long; use
    /// [`GeneratorConfig::generate_for`] to size it for the car that parks.
    pub fn generate(&self, seed: u64) -> Result<Scenario, ScenarioError> {
        self.generate_for(seed, REFERENCE_CAR_LENGTH_M)
    }

    /// The scenario of `seed` for a car `car_length_m` metres long (which
    /// only sizes a bounded slot: every other draw is the same for every
    /// car, and with `parked_cars_probability` 0 the scenario is that of
    /// [`GeneratorConfig::generate`]).
    pub fn generate_for(&self, seed: u64, car_length_m: f64) -> Result<Scenario, ScenarioError> {
        if !(car_length_m.is_finite() && (1.0..=20.0).contains(&car_length_m)) {
            return Err(ScenarioError::field(
                "car_length_m".into(),
                format!("must be between 1 and 20 m, got {car_length_m}"),
            ));
        }
        let corridor = self.corridor(seed)?;
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0x5CE7_A210_0000_0001);
        let slot_len = draw(&mut rng, self.slot_length_m);
        let slot = ParkingSlot {
            x_min_m: SLOT_END_X_M - slot_len,
            x_max_m: SLOT_END_X_M,
            kerb_y_m: ROAD_KERB_Y_M,
            depth_m: SLOT_DEPTH_M,
        };
        let start = StartPose {
            x_m: draw(&mut rng, self.start_x_m),
            y_m: LANE_Y_M + draw(&mut rng, self.start_y_offset_m),
            heading_rad: 0.0,
        };
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0x0B57_AC1E_0000_0002);
        let count = rng.random_range(self.obstacle_count[0]..=self.obstacle_count[1]);
        let mut obstacles = Vec::new();
        for i in 0..count {
            let center = [
                draw(&mut rng, self.obstacle_x_m),
                draw(&mut rng, self.obstacle_y_m),
            ];
            let size = [
                draw(&mut rng, self.obstacle_length_m),
                draw(&mut rng, self.obstacle_width_m),
            ];
            let appear_roll = draw(&mut rng, [0.0, 1.0]);
            let move_roll = draw(&mut rng, [0.0, 1.0]);
            let placed = self.place(center, size, corridor, &slot, &start);
            let appear = if appear_roll < self.appear_probability {
                Appearance::WhenCarPasses {
                    x_m: start.x_m + 0.3,
                }
            } else {
                Appearance::Always
            };
            let motion = (move_roll < self.moving_probability).then(|| PathMotion {
                waypoints: vec![
                    [placed.center[0], placed.band[0]],
                    [placed.center[0], placed.band[1]],
                ],
                speed_m_s: MOVING_SPEED_M_S,
                looped: true,
            });
            obstacles.push(Obstacle {
                name: format!("random obstacle {i}"),
                shape: ShapeSpec::Box {
                    center: placed.center,
                    size: placed.size,
                    angle_rad: 0.0,
                },
                appear,
                motion,
            });
        }
        let mut scenario = super::embedded("empty")?;
        scenario.name = format!("random-{seed}");
        scenario.description = format!(
            "Randomised by GeneratorConfig::generate; obstacle-free corridor y {:.3} to {:.3} m",
            corridor[0], corridor[1]
        );
        scenario.slot = slot;
        scenario.start = start;
        scenario.obstacles = obstacles;
        // Its own stream, so that the draws above are those of an unbounded
        // slot whatever this one does.
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0xBA2C_ED5A_0000_0004);
        if draw(&mut rng, [0.0, 1.0]) < self.parked_cars_probability {
            self.bound_slot(&mut rng, &mut scenario, car_length_m);
            scenario.description.push_str(&format!(
                "; slot {:.3} m long between parked cars",
                scenario.slot.length_m()
            ));
        }
        scenario.validate()?;
        Ok(scenario)
    }

    /// The largest world (width, height, metres) of any scenario this
    /// configuration makes for a car up to `car_length_m` metres long: the
    /// embedded road's 20 m × 20 m unless a bounded slot and the car ahead
    /// of it need a longer road.
    pub fn largest_world_m(&self, car_length_m: f64) -> [f64; 2] {
        let base = [20.0, 20.0];
        if self.parked_cars_probability <= 0.0 {
            return base;
        }
        let x0 = SLOT_END_X_M - self.slot_length_m[0];
        let slot = (self.bounded_slot_roomy_factor * car_length_m)
            .max(car_length_m + self.bounded_slot_tight_m);
        let end = x0 + 2.0 * self.parked_car_length_m[1] + slot + END_ROOM_M;
        [base[0].max(end), base[1]]
    }

    /// Puts a parked car where the unbounded slot begins and the slot, sized
    /// for a car `car_length_m` long, between it and a parked car ahead;
    /// lengthens the road (the world, the kerb and the upper wall) when the
    /// car ahead would not fit before x = 20 m.
    fn bound_slot(&self, rng: &mut Pcg64Mcg, scenario: &mut Scenario, car_length_m: f64) {
        let car = |rng: &mut Pcg64Mcg| {
            let length = draw(rng, self.parked_car_length_m);
            let width = draw(rng, self.parked_car_width_m);
            let gap = draw(rng, self.parked_car_kerb_gap_m);
            (length, width, gap)
        };
        let behind = car(rng);
        let ahead = car(rng);
        let tight = car_length_m + self.bounded_slot_tight_m;
        let roomy = (self.bounded_slot_roomy_factor * car_length_m).max(tight);
        let length = draw(rng, [tight, roomy]);
        let x0 = scenario.slot.x_min_m;
        let x_min = x0 + behind.0;
        let x_max = x_min + length;
        let end = x_max + ahead.0 + END_ROOM_M;
        let kerb = scenario.slot.kerb_y_m;
        let parked = |name: &str, x: f64, (l, w, gap): (f64, f64, f64)| Obstacle {
            name: name.to_string(),
            shape: ShapeSpec::Box {
                center: [x + 0.5 * l, kerb + gap + 0.5 * w],
                size: [l, w],
                angle_rad: 0.0,
            },
            appear: Appearance::Always,
            motion: None,
        };
        scenario
            .obstacles
            .push(parked("parked car behind", x0, behind));
        scenario
            .obstacles
            .push(parked("parked car ahead", x_max, ahead));
        scenario.slot.x_min_m = x_min;
        scenario.slot.x_max_m = x_max;
        if end > scenario.world.width_m {
            let old = scenario.world.width_m;
            scenario.world.width_m = end;
            for wall in &mut scenario.walls {
                for p in [&mut wall.from, &mut wall.to] {
                    if p[0] == old {
                        p[0] = end;
                    }
                }
            }
        }
    }

    /// Moves (and if needed shrinks) the box drawn at `center` with `size`
    /// (metres) until it keeps the rules of the type's docs.
    fn place(
        &self,
        center: [f64; 2],
        size: [f64; 2],
        corridor: [f64; 2],
        slot: &ParkingSlot,
        start: &StartPose,
    ) -> Placed {
        // Rule 1: the side of the corridor, and the room there.
        let below_room = corridor[0] - ROAD_KERB_Y_M;
        let above_room = ROAD_WALL_Y_M - corridor[1];
        let mid = 0.5 * (corridor[0] + corridor[1]);
        let min_w = self.obstacle_width_m[0];
        let above = if center[1] > mid {
            above_room >= min_w || below_room < min_w
        } else {
            below_room < min_w
        };
        let (lo, hi) = if above {
            (corridor[1], ROAD_WALL_Y_M)
        } else {
            (ROAD_KERB_Y_M, corridor[0])
        };
        let width = size[1].min(hi - lo).max(MIN_OBSTACLE_M);
        let y = center[1].clamp(lo + 0.5 * width, hi - 0.5 * width);
        // Rules 2 and 3: the x window, narrower when the box is beside the
        // slot's approach (below its top plus the clearance).
        let x_lo = start.x_m + self.start_clearance_m;
        let slot_top = slot.kerb_y_m + slot.depth_m + self.slot_clearance_m;
        let x_hi = if lo < slot_top {
            slot.x_min_m - self.slot_clearance_m
        } else {
            SLOT_END_X_M
        };
        let length = size[0].min(x_hi - x_lo).max(MIN_OBSTACLE_M);
        let x = center[0].clamp(
            x_lo + 0.5 * length,
            (x_hi - 0.5 * length).max(x_lo + 0.5 * length),
        );
        Placed {
            center: [x, y],
            size: [length, width],
            band: [lo + 0.5 * width, hi - 0.5 * width],
        }
    }
}

/// Where a generated box ends up.
struct Placed {
    /// Centre, metres.
    center: [f64; 2],
    /// Length along x and width along y, metres.
    size: [f64; 2],
    /// Lowest and highest centre y on its side of the corridor, metres.
    band: [f64; 2],
}

/// A uniform draw from the inclusive range `r` (its lower end when empty).
fn draw(rng: &mut Pcg64Mcg, r: [f64; 2]) -> f64 {
    if r[1] > r[0] {
        rng.random_range(r[0]..=r[1])
    } else {
        r[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_scenario() {
        let g = GeneratorConfig::default();
        assert_eq!(g.generate(7).unwrap(), g.generate(7).unwrap());
        assert_ne!(g.generate(7).unwrap(), g.generate(8).unwrap());
        assert_eq!(g.corridor(7).unwrap(), g.corridor(7).unwrap());
    }

    #[test]
    fn without_parked_cars_the_car_length_changes_nothing() {
        let g = GeneratorConfig::default();
        for seed in 0..20 {
            let s = g.generate(seed).unwrap();
            assert_eq!(s, g.generate_for(seed, 3.4).unwrap());
            assert_eq!(s, g.generate_for(seed, 6.2).unwrap());
            assert!(s.obstacles.iter().all(|o| !o.name.starts_with("parked")));
        }
    }

    #[test]
    fn a_bounded_slot_lies_between_two_parked_cars_and_fits_the_car() {
        let g = GeneratorConfig {
            parked_cars_probability: 1.0,
            ..Default::default()
        };
        let free = GeneratorConfig::default();
        let x_range = |o: &Obstacle| match o.shape {
            ShapeSpec::Box { center, size, .. } => {
                [center[0] - 0.5 * size[0], center[0] + 0.5 * size[0]]
            }
            _ => panic!("parked cars are boxes"),
        };
        for seed in 0..100 {
            for l in [3.4, 4.5, 6.2] {
                let s = g.generate_for(seed, l).unwrap();
                let unbounded = free.generate_for(seed, l).unwrap();
                // The start and the obstacles are those of the unbounded slot.
                assert_eq!(s.start, unbounded.start);
                assert_eq!(
                    s.obstacles[..unbounded.obstacles.len()],
                    unbounded.obstacles[..]
                );
                let [behind, ahead] = &s.obstacles[unbounded.obstacles.len()..] else {
                    panic!("two parked cars, got {:?}", s.obstacles);
                };
                assert_eq!(behind.name, "parked car behind");
                assert_eq!(ahead.name, "parked car ahead");
                let len = s.slot.length_m();
                assert!(
                    len >= l + 1.0 - 1e-9 && len <= 2.0 * l + 1e-9,
                    "{len} for L {l}"
                );
                assert!((x_range(behind)[0] - unbounded.slot.x_min_m).abs() < 1e-9);
                assert!((x_range(behind)[1] - s.slot.x_min_m).abs() < 1e-9);
                assert!((x_range(ahead)[0] - s.slot.x_max_m).abs() < 1e-9);
                let end = x_range(ahead)[1] + END_ROOM_M;
                assert!(s.world.width_m >= end - 1e-9 && s.world.width_m >= 20.0);
                for wall in &s.walls {
                    assert_eq!(wall.from[0].max(wall.to[0]), s.world.width_m, "{wall:?}");
                }
                assert!(s.description.contains("between parked cars"));
            }
        }
        // Some are not bounded at a lower probability, and the same seed is
        // the same scenario.
        let half = GeneratorConfig {
            parked_cars_probability: 0.5,
            ..Default::default()
        };
        let bounded = (0..100)
            .filter(|&seed| half.generate(seed).unwrap().description.contains("parked"))
            .count();
        assert!((25..=75).contains(&bounded), "{bounded}");
        assert_eq!(
            half.generate_for(3, 5.0).unwrap(),
            half.generate_for(3, 5.0).unwrap()
        );
        let widest = (0..100)
            .map(|seed| g.generate_for(seed, 6.2).unwrap().world.width_m)
            .fold(0.0, f64::max);
        assert!(
            widest > 20.0 && widest <= g.largest_world_m(6.2)[0],
            "{widest}"
        );
        assert_eq!(free.largest_world_m(20.0), [20.0, 20.0]);
    }

    #[test]
    fn bounded_slot_fields_are_checked_by_name() {
        let msg = |g: GeneratorConfig| g.validate().unwrap_err().to_string();
        for (g, field) in [
            (
                GeneratorConfig {
                    parked_cars_probability: 1.5,
                    ..Default::default()
                },
                "parked_cars_probability",
            ),
            (
                GeneratorConfig {
                    bounded_slot_tight_m: 0.0,
                    ..Default::default()
                },
                "bounded_slot_tight_m",
            ),
            (
                GeneratorConfig {
                    bounded_slot_roomy_factor: f64::NAN,
                    ..Default::default()
                },
                "bounded_slot_roomy_factor",
            ),
            (
                GeneratorConfig {
                    parked_car_length_m: [5.0, 4.0],
                    ..Default::default()
                },
                "parked_car_length_m",
            ),
            (
                GeneratorConfig {
                    parked_car_width_m: [2.3, 2.4],
                    parked_car_kerb_gap_m: [0.3, 0.3],
                    ..Default::default()
                },
                "parked_car_width_m",
            ),
        ] {
            let e = msg(g);
            assert!(e.contains(&format!("generator.{field}")), "{e}");
        }
        let e = GeneratorConfig::default()
            .generate_for(0, f64::INFINITY)
            .unwrap_err()
            .to_string();
        assert!(e.contains("car_length_m"), "{e}");
    }

    #[test]
    fn rejects_bad_ranges() {
        let g = GeneratorConfig {
            slot_length_m: [9.0, 2.0],
            ..Default::default()
        };
        assert!(g
            .validate()
            .unwrap_err()
            .to_string()
            .contains("slot_length_m"));
        let g = GeneratorConfig {
            moving_probability: 2.0,
            ..Default::default()
        };
        assert!(g.generate(1).is_err());
    }

    #[test]
    fn rejects_rules_that_cannot_be_kept() {
        let msg = |g: GeneratorConfig| g.validate().unwrap_err().to_string();
        let e = msg(GeneratorConfig {
            corridor_width_m: 6.5,
            ..Default::default()
        });
        assert!(e.contains("generator.corridor_width_m"), "{e}");
        let e = msg(GeneratorConfig {
            corridor_width_m: f64::NAN,
            ..Default::default()
        });
        assert!(e.contains("generator.corridor_width_m"), "{e}");
        let e = msg(GeneratorConfig {
            corridor_center_y_m: [6.0, 9.0],
            ..Default::default()
        });
        assert!(e.contains("generator.corridor_center_y_m"), "{e}");
        let e = msg(GeneratorConfig {
            start_clearance_m: 7.0,
            ..Default::default()
        });
        assert!(e.contains("generator.start_clearance_m"), "{e}");
        let e = msg(GeneratorConfig {
            slot_clearance_m: -1.0,
            ..Default::default()
        });
        assert!(e.contains("generator.slot_clearance_m"), "{e}");
    }

    #[test]
    fn new_fields_default_when_absent_and_unknown_fields_are_refused() {
        let g: GeneratorConfig = serde_json::from_str(r#"{"obstacle_count": [2, 2]}"#).unwrap();
        assert_eq!(g.corridor_width_m, 3.0);
        assert_eq!(g.corridor_center_y_m, [8.6, 9.4]);
        assert_eq!(g.start_clearance_m, 4.0);
        assert_eq!(g.slot_clearance_m, 1.0);
        let e = serde_json::from_str::<GeneratorConfig>(r#"{"corridor": 3}"#).unwrap_err();
        assert!(e.to_string().contains("corridor"), "{e}");
    }

    #[test]
    fn placement_keeps_the_corridor_start_and_slot_free() {
        let g = GeneratorConfig::default();
        let slot = ParkingSlot {
            x_min_m: 9.5,
            x_max_m: SLOT_END_X_M,
            kerb_y_m: ROAD_KERB_Y_M,
            depth_m: SLOT_DEPTH_M,
        };
        let start = StartPose {
            x_m: 3.6,
            y_m: LANE_Y_M,
            heading_rad: 0.0,
        };
        let corridor = [7.4, 10.9];
        // Drawn across the lane centre, just below the corridor's middle:
        // pushed below the corridor, thinned to the room, moved clear of
        // the start and of the slot's approach.
        let p = g.place([6.5, 8.8], [1.2, 3.0], corridor, &slot, &start);
        assert!((p.center[1] + 0.5 * p.size[1] - 7.4).abs() < 1e-12);
        assert!((p.size[1] - 2.4).abs() < 1e-12);
        assert!((p.center[0] - 0.5 * p.size[0] - 7.6).abs() < 1e-12);
        assert!(p.center[0] + 0.5 * p.size[0] <= 8.5 + 1e-12);
        // Drawn above the middle: above the corridor, anywhere along x.
        let p = g.place([12.0, 9.5], [1.0, 1.0], corridor, &slot, &start);
        assert!(p.center[1] - 0.5 * p.size[1] >= 10.9 - 1e-12);
        assert_eq!(p.center[0], 12.0);
        assert!(p.band[1] + 0.5 * p.size[1] <= ROAD_WALL_Y_M + 1e-12);
    }
}
