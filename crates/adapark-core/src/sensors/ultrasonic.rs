//! The 12 ultrasonic sensors on the vehicle perimeter (paper Fig. 3).

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

#[cfg(any(doc, test))]
use super::cone::Beam;
use super::cone::{least, SensorBeam, CHEAP_ANGLE_LIMIT, CULL_MARGIN_M};
use crate::vehicle::VehicleSpec;
use crate::world::{ConvexShape, World};

/// Number of sensors on the perimeter.
pub const SENSOR_COUNT: usize = 12;

/// Where a sensor sits and where it points, in the body frame: x forward
/// from the body centre and y to the left, as fractions of L/2 and W/2; the
/// direction in radians from the heading (positive to the left).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorMount {
    /// x position as a fraction of L/2 (1 = front bumper).
    pub x_frac: f64,
    /// y position as a fraction of W/2 (1 = left side).
    pub y_frac: f64,
    /// Axis direction relative to the heading, radians.
    pub angle_rad: f64,
}

/// The layout of paper Fig. 3 as we read it, counter-clockwise numbering
/// S1..S12 from the left side: S1 mid-left (90°), S2 left near the front
/// (60°), S3 front-left corner (30°), S4 front (0°), S5 front-right corner
/// (−30°), S6 right near the front (−60°), S7 mid-right (−90°), S8 right near
/// the rear (−120°), S9 rear-right corner (−150°), S10 rear (180°), S11
/// rear-left corner (150°), S12 left near the rear (120°). The mid-side
/// sensors S1 and S7 belong to both the front and the rear half.
pub const DEFAULT_LAYOUT: [SensorMount; SENSOR_COUNT] = {
    const D: f64 = std::f64::consts::PI / 180.0;
    [
        SensorMount {
            x_frac: 0.0,
            y_frac: 1.0,
            angle_rad: 90.0 * D,
        },
        SensorMount {
            x_frac: 0.85,
            y_frac: 1.0,
            angle_rad: 60.0 * D,
        },
        SensorMount {
            x_frac: 1.0,
            y_frac: 0.8,
            angle_rad: 30.0 * D,
        },
        SensorMount {
            x_frac: 1.0,
            y_frac: 0.0,
            angle_rad: 0.0,
        },
        SensorMount {
            x_frac: 1.0,
            y_frac: -0.8,
            angle_rad: -30.0 * D,
        },
        SensorMount {
            x_frac: 0.85,
            y_frac: -1.0,
            angle_rad: -60.0 * D,
        },
        SensorMount {
            x_frac: 0.0,
            y_frac: -1.0,
            angle_rad: -90.0 * D,
        },
        SensorMount {
            x_frac: -0.85,
            y_frac: -1.0,
            angle_rad: -120.0 * D,
        },
        SensorMount {
            x_frac: -1.0,
            y_frac: -0.8,
            angle_rad: -150.0 * D,
        },
        SensorMount {
            x_frac: -1.0,
            y_frac: 0.0,
            angle_rad: 180.0 * D,
        },
        SensorMount {
            x_frac: -1.0,
            y_frac: 0.8,
            angle_rad: 150.0 * D,
        },
        SensorMount {
            x_frac: -0.85,
            y_frac: 1.0,
            angle_rad: 120.0 * D,
        },
    ]
};

/// Sensor model. The paper gives no range, beam or noise; these defaults
/// follow common automotive parking sensors (about 0.15 m to 2.5-5 m, a
/// beam of a few tens of degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// Shortest distance reported, metres (closer echoes read this).
    pub min_range_m: f64,
    /// Longest distance reported, metres (no echo reads this).
    pub max_range_m: f64,
    /// Half of the beam's opening angle, radians.
    pub half_angle_rad: f64,
    /// Standard deviation of the Gaussian range noise, metres (0: none).
    pub noise_std_m: f64,
    /// Probability that a reading is lost and reads `max_range_m`.
    pub dropout_probability: f64,
    /// Mounts of S1..S12.
    pub layout: [SensorMount; SENSOR_COUNT],
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            min_range_m: 0.15,
            max_range_m: 5.0,
            half_angle_rad: 15f64.to_radians(),
            noise_std_m: 0.0,
            dropout_probability: 0.0,
            layout: DEFAULT_LAYOUT,
        }
    }
}

impl SensorConfig {
    /// Checks the ranges; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.min_range_m.is_finite() && self.min_range_m >= 0.0) {
            return Err(format!(
                "sensors.min_range_m must be finite and >= 0, got {}",
                self.min_range_m
            ));
        }
        if !(self.max_range_m.is_finite()
            && self.max_range_m > self.min_range_m
            && self.max_range_m <= 50.0)
        {
            return Err(format!(
                "sensors.max_range_m must be above min_range_m and at most 50 m, got {}",
                self.max_range_m
            ));
        }
        if !(self.half_angle_rad > 0.0 && self.half_angle_rad < 1.4) {
            return Err(format!(
                "sensors.half_angle_rad must be in (0, 1.4) rad, got {}",
                self.half_angle_rad
            ));
        }
        if !(self.noise_std_m.is_finite() && (0.0..=5.0).contains(&self.noise_std_m)) {
            return Err(format!(
                "sensors.noise_std_m must be in [0, 5] m, got {}",
                self.noise_std_m
            ));
        }
        if !(0.0..=1.0).contains(&self.dropout_probability) {
            return Err(format!(
                "sensors.dropout_probability must be in [0, 1], got {}",
                self.dropout_probability
            ));
        }
        if self
            .layout
            .iter()
            .any(|m| !(m.x_frac.is_finite() && m.y_frac.is_finite() && m.angle_rad.is_finite()))
        {
            return Err("sensors.layout must hold finite numbers".into());
        }
        Ok(())
    }
}

/// Unit vectors of a mount's beam in the body frame (the wedge's right and
/// left edges, then the axis), kept with the angles they were computed for.
/// Rotated by the heading they are within a few 1e-15 of the exact
/// directions of [`Beam`], close enough for [`SensorBeam`] to take every
/// decision with them that they cannot change.
#[derive(Debug, Clone, Copy)]
struct MountDirections {
    angle_bits: u64,
    half_angle_bits: u64,
    right: [f64; 2],
    left: [f64; 2],
    axis: [f64; 2],
}

impl MountDirections {
    fn new(angle_rad: f64, half_angle_rad: f64) -> Self {
        let (sr, cr) = (angle_rad - half_angle_rad).sin_cos();
        let (sl, cl) = (angle_rad + half_angle_rad).sin_cos();
        let (sa, ca) = angle_rad.sin_cos();
        MountDirections {
            angle_bits: angle_rad.to_bits(),
            half_angle_bits: half_angle_rad.to_bits(),
            right: [cr, sr],
            left: [cl, sl],
            axis: [ca, sa],
        }
    }
}

#[inline]
fn rotate(v: [f64; 2], s: f64, c: f64) -> [f64; 2] {
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// No body, in a [`ReadingOrder`].
const NO_BODY: u32 = u32::MAX;

/// For each sensor, the index of the body that bounded its reading last
/// time ([`NO_BODY`] when none did), measured first next time. A reading is
/// the least distance over the candidate bodies, whatever the order they
/// are measured in, so this changes only the work: it is a hint, right or
/// stale, never a cause of a different reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ReadingOrder {
    first: [u32; SENSOR_COUNT],
}

impl ReadingOrder {
    /// Per sensor, the index of the body its last reading came from (a
    /// value beyond the world's bodies when none).
    pub(crate) fn bodies(&self) -> &[u32; SENSOR_COUNT] {
        &self.first
    }
}

impl Default for ReadingOrder {
    fn default() -> Self {
        ReadingOrder {
            first: [NO_BODY; SENSOR_COUNT],
        }
    }
}

/// A body near enough to be seen, as a reading takes it.
#[derive(Debug, Clone, Copy, Default)]
struct NearBody {
    /// Lower bound of its distance from the body centre, metres.
    bound: f64,
    /// For a polygon, the signed distance of the centre beyond the edge
    /// line that gives its point bound (metres), and that line's outward
    /// unit normal; minus infinity for a disc.
    line: f64,
    normal: [f64; 2],
    /// Index in the world's bodies.
    index: usize,
}

/// Bodies near enough to be seen that a reading sorts by distance; beyond
/// that many, every active body is considered in index order.
const NEAR_CAPACITY: usize = 32;

/// The 12 sensors of one vehicle.
#[derive(Debug, Clone)]
pub struct UltrasonicArray {
    /// Sensor model.
    pub config: SensorConfig,
    /// Mount positions in the body frame, metres from the body centre.
    offsets: [[f64; 2]; SENSOR_COUNT],
    /// Largest distance of a mount from the body centre, metres.
    max_offset: f64,
    /// Distance of each mount from the body centre plus a margin far above
    /// rounding, metres.
    reaches: [f64; SENSOR_COUNT],
    /// Beam directions of the mounts in the body frame.
    directions: [MountDirections; SENSOR_COUNT],
}

impl UltrasonicArray {
    /// The array of `config` on `vehicle`.
    pub fn new(config: SensorConfig, vehicle: &VehicleSpec) -> Self {
        let (hl, hw) = (0.5 * vehicle.length_m, 0.5 * vehicle.width_m);
        let offsets = config.layout.map(|m| [m.x_frac * hl, m.y_frac * hw]);
        let max_offset = offsets
            .iter()
            .map(|o| (o[0] * o[0] + o[1] * o[1]).sqrt())
            .fold(0.0, f64::max);
        let reaches = offsets.map(|o| o[0].hypot(o[1]) + 1e-6);
        let directions = config
            .layout
            .map(|m| MountDirections::new(m.angle_rad, config.half_angle_rad));
        UltrasonicArray {
            config,
            offsets,
            max_offset,
            reaches,
            directions,
        }
    }

    /// Where each sensor sits in the world (metres) for a body centred at
    /// `center` (metres) whose heading has sine and cosine `sin_cos`.
    pub fn mount_origins(&self, center: [f64; 2], sin_cos: (f64, f64)) -> [[f64; 2]; SENSOR_COUNT] {
        let (s, c) = sin_cos;
        self.offsets.map(|off| {
            [
                center[0] + c * off[0] - s * off[1],
                center[1] + s * off[0] + c * off[1],
            ]
        })
    }

    /// Reads all sensors for a body centred at `center` (metres) with
    /// `heading` (radians), writing metres into `out`.
    pub fn read<R: Rng>(
        &self,
        world: &World,
        center: [f64; 2],
        heading: f64,
        rng: &mut R,
        out: &mut [f64; SENSOR_COUNT],
    ) {
        self.read_oriented(world, center, heading, heading.sin_cos(), rng, out);
    }

    /// [`read`](Self::read) with `sin_cos` = `heading.sin_cos()` supplied by
    /// a caller that has it already.
    pub fn read_oriented<R: Rng>(
        &self,
        world: &World,
        center: [f64; 2],
        heading: f64,
        sin_cos: (f64, f64),
        rng: &mut R,
        out: &mut [f64; SENSOR_COUNT],
    ) {
        let mut order = ReadingOrder::default();
        self.read_bounded(
            world,
            center,
            heading,
            sin_cos,
            &[],
            &[],
            &mut order,
            rng,
            out,
        );
    }

    /// [`read_oriented`](Self::read_oriented) given `point_bounds[i]` =
    /// `world.bodies[i].shape.point_distance_lower_bound(center)` and, for
    /// polygons, `bound_normals[i]` the normal `nearest_edge_line` gives
    /// with it, for the active bodies both slices cover (the rest are
    /// computed here), taking first for each sensor the body `order` names
    /// and updating it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn read_bounded<R: Rng>(
        &self,
        world: &World,
        center: [f64; 2],
        heading: f64,
        sin_cos: (f64, f64),
        point_bounds: &[f64],
        bound_normals: &[[f64; 2]],
        order: &mut ReadingOrder,
        rng: &mut R,
        out: &mut [f64; SENSOR_COUNT],
    ) {
        let cfg = &self.config;
        let (s, c) = sin_cos;
        // Candidate bodies: those whose bounding circle comes within range
        // of the vehicle's sensor envelope and, for polygons, whose edge
        // lines do too (every mount is within `max_offset` of the centre).
        let reach = cfg.max_range_m + self.max_offset;
        // With a lower bound of their distance from the centre, nearest
        // first: a body whose bound, less the mount's distance from the
        // centre, exceeds the reading so far cannot lower it, nor can any
        // after it.
        let mut near = [NearBody::default(); NEAR_CAPACITY];
        let mut count = 0;
        let mut overflow = false;
        for (i, body) in world.bodies.iter().enumerate() {
            if !body.active {
                continue;
            }
            let (bc, br) = body.shape.bounding_circle();
            let d = ((bc[0] - center[0]).powi(2) + (bc[1] - center[1]).powi(2)).sqrt();
            let mut bound = d - br;
            if bound > reach {
                continue;
            }
            // No line for a disc: its bound above is the sensors' test.
            let (mut line, mut normal) = (f64::NEG_INFINITY, [0.0; 2]);
            if matches!(body.shape, ConvexShape::Polygon { .. }) {
                let edges = match (point_bounds.get(i), bound_normals.get(i)) {
                    (Some(&b), Some(&n)) => (b, n),
                    _ => body
                        .shape
                        .nearest_edge_line(center)
                        .unwrap_or((f64::NEG_INFINITY, [0.0; 2])),
                };
                if edges.0 > reach + CULL_MARGIN_M {
                    continue;
                }
                (line, normal) = edges;
                bound = bound.max(line);
            }
            let entry = NearBody {
                bound,
                line,
                normal,
                index: i,
            };
            if count < near.len() {
                let mut j = count;
                while j > 0 && near[j - 1].bound > bound {
                    near[j] = near[j - 1];
                    j -= 1;
                }
                near[j] = entry;
                count += 1;
            } else {
                overflow = true;
            }
        }
        // One beam for all mounts (`reset` for each), so that its storage
        // of pending edges is set up once.
        let mut beam = SensorBeam::new(center, heading, cfg.half_angle_rad, None);
        for (k, (((mount, off), dirs), reach_k)) in cfg
            .layout
            .iter()
            .zip(&self.offsets)
            .zip(&self.directions)
            .zip(&self.reaches)
            .enumerate()
        {
            let origin = [
                center[0] + c * off[0] - s * off[1],
                center[1] + s * off[0] + c * off[1],
            ];
            // The body-frame directions hold for this mount unless the
            // configuration was edited since, and are close to the exact
            // ones for angles of a sane size.
            let cheap = (dirs.angle_bits == mount.angle_rad.to_bits()
                && dirs.half_angle_bits == cfg.half_angle_rad.to_bits()
                && heading.abs() <= CHEAP_ANGLE_LIMIT
                && mount.angle_rad.abs() <= CHEAP_ANGLE_LIMIT)
                .then(|| {
                    [
                        rotate(dirs.right, s, c),
                        rotate(dirs.left, s, c),
                        rotate(dirs.axis, s, c),
                    ]
                });
            // Every point is within the mount's distance from the centre of
            // its distance from the sensor (plus rounding, far below 1e-6 m).
            let reach_k = *reach_k;
            beam.reset(origin, heading + mount.angle_rad, cfg.half_angle_rad, cheap);
            // `best`: the least exact distance so far; `limit`: a bound of
            // the reading, the least of the range, of `best` and of the
            // bounds of the edges the beam keeps pending (see
            // `SensorBeam::finish`).
            let mut best = f64::INFINITY;
            let mut limit = cfg.max_range_m;
            // The body that last lowered `limit`.
            let mut setter = NO_BODY;
            let mut consider = |best: &mut f64, limit: &mut f64, i: usize| {
                let body = &world.bodies[i];
                let (bc, br) = body.shape.bounding_circle();
                let d = ((bc[0] - origin[0]).powi(2) + (bc[1] - origin[1]).powi(2)).sqrt();
                // A polygon inside a disc wholly beside the wedge reads
                // nothing (`distance_to` would give infinity).
                if d - br < *limit {
                    *best = least(*best, beam.distance_to(&body.shape, *limit));
                    let lowered = least(least(*limit, *best), beam.pending_upper());
                    if lowered < *limit {
                        *limit = lowered;
                        setter = i as u32;
                    }
                }
            };
            if overflow {
                for (i, body) in world.bodies.iter().enumerate() {
                    if body.active {
                        consider(&mut best, &mut limit, i);
                    }
                }
            } else {
                // The body that bounded this sensor's reading last time
                // first: most often it bounds it again, and the others are
                // then culled by their first, cheapest tests.
                let first = order.first[k] as usize;
                if world.bodies.get(first).is_some_and(|b| b.active) {
                    consider(&mut best, &mut limit, first);
                }
                // The mount's offset from the centre.
                let w = [origin[0] - center[0], origin[1] - center[1]];
                for body in &near[..count] {
                    if body.bound - reach_k > limit + CULL_MARGIN_M {
                        break;
                    }
                    // Beyond the line that bounds the centre's distance, by
                    // more than the limit (rounding, a few 1e-13 m at
                    // most, is far inside the margin).
                    let n = body.normal;
                    if body.line + (n[0] * w[0] + n[1] * w[1]) > limit + CULL_MARGIN_M {
                        continue;
                    }
                    if body.index != first {
                        consider(&mut best, &mut limit, body.index);
                    }
                }
            }
            order.first[k] = setter;
            let best = beam.finish(best, cfg.max_range_m);
            let mut reading = best.clamp(cfg.min_range_m, cfg.max_range_m);
            if cfg.noise_std_m > 0.0 && reading < cfg.max_range_m {
                reading = (reading + cfg.noise_std_m * standard_normal(rng))
                    .clamp(cfg.min_range_m, cfg.max_range_m);
            }
            if cfg.dropout_probability > 0.0 && rng.random::<f64>() < cfg.dropout_probability {
                reading = cfg.max_range_m;
            }
            out[k] = reading;
        }
    }
}

/// A standard normal deviate by the Box-Muller transform (fixed algorithm,
/// so results do not change with a rand release).
pub fn standard_normal<R: Rng>(rng: &mut R) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use rand::SeedableRng;

    use super::*;
    use crate::vehicle::preset;
    use crate::world::embedded;

    #[test]
    fn readings_do_not_depend_on_the_reading_order_nor_the_bounds_given() {
        let mut world = World::new(Arc::new(embedded("paper-static").unwrap()));
        // Bring in the road works (the world's only obstacle) half the time.
        let obstacle = world.bodies.len() - 1;
        let array = UltrasonicArray::new(SensorConfig::default(), &preset("range-rover").unwrap());
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let mut rnd = crate::testing::uniform(99);
        let mut learned = ReadingOrder::default();
        let mut hinted = 0;
        for case in 0..3000 {
            world.bodies[obstacle].active = case % 2 == 0;
            let center = [1.0 + rnd() * 18.0, 5.5 + rnd() * 6.0];
            let heading = (rnd() - 0.5) * 2.0 * std::f64::consts::PI;
            let sin_cos = heading.sin_cos();
            // The bounds and normals the episode hands on.
            let lines: Vec<_> = world
                .bodies
                .iter()
                .map(|b| match b.shape.nearest_edge_line(center) {
                    Some(line) => line,
                    None => (b.shape.point_distance_lower_bound(center), [0.0; 2]),
                })
                .collect();
            let bounds: Vec<f64> = lines.iter().map(|l| l.0).collect();
            let normals: Vec<[f64; 2]> = lines.iter().map(|l| l.1).collect();
            let read = |given: bool, order: &mut ReadingOrder, rng: &mut rand_pcg::Pcg64Mcg| {
                let (b, n) = if given {
                    (&bounds[..], &normals[..])
                } else {
                    (&[][..], &[][..])
                };
                let mut out = [0.0; SENSOR_COUNT];
                array.read_bounded(&world, center, heading, sin_cos, b, n, order, rng, &mut out);
                out.map(f64::to_bits)
            };
            let want = read(false, &mut ReadingOrder::default(), &mut rng);
            // The exact beam of each sensor over every active body, no cull.
            let cfg = &array.config;
            let (s, c) = sin_cos;
            for (k, (mount, off)) in cfg.layout.iter().zip(&array.offsets).enumerate() {
                let origin = [
                    center[0] + c * off[0] - s * off[1],
                    center[1] + s * off[0] + c * off[1],
                ];
                let beam = Beam::new(origin, heading + mount.angle_rad, cfg.half_angle_rad);
                let exact = world
                    .active()
                    .map(|b| beam.distance_to(&b.shape))
                    .fold(f64::INFINITY, f64::min);
                let reading = exact.clamp(cfg.min_range_m, cfg.max_range_m);
                assert_eq!(want[k], reading.to_bits(), "case {case} S{}", k + 1);
            }
            // Whatever body comes first (one from a nearby pose, any index,
            // an inactive body, no body), the readings are the same.
            let mut arbitrary = ReadingOrder {
                first: [0; SENSOR_COUNT].map(|_| (rnd() * (world.bodies.len() + 2) as f64) as u32),
            };
            arbitrary.first[0] = NO_BODY;
            arbitrary.first[1] = obstacle as u32;
            assert_eq!(read(true, &mut learned, &mut rng), want, "case {case}");
            assert_eq!(read(false, &mut arbitrary, &mut rng), want, "case {case}");
            // What the array learned names active bodies only.
            for &i in &learned.first {
                if i != NO_BODY {
                    assert!(world.bodies[i as usize].active);
                    hinted += 1;
                }
            }
        }
        assert!(hinted > 10_000, "{hinted}");
    }
}
