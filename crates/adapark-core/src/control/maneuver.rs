//! The geometric parallel-parking planner: arc-and-line manoeuvres into
//! the slot for this car, checked against the world's bodies for the whole
//! footprint.
//!
//! Both parking directions travel along +x and enter the slot on their
//! right. The entry is two tangent arcs of opposite curvature, with
//! straights before, between and after ([`s_curves`]), that end parallel to
//! the kerb at the goal's station. The body's leading end swings towards
//! the kerb on the entry's last arc, by about `a² / (2 (R + W/2))` for a
//! lead `a` ahead of the rear axle (the front bumper, wheelbase plus front
//! overhang, going forward; the rear overhang reversing). Reversing, that
//! dip is a few centimetres and the entry lands on the goal line in one
//! move. Going forward it is a metre or more, more than any kerb gap, so
//! the entry lands on a line above the goal line, and the car finishes as
//! a driver does: an S in reverse down onto the goal line (the rear
//! leading, so the dip is small again), then straight forward to the goal.
//!
//! Radii from [`RADIUS_FACTORS`] × the smallest turning radius are tried in
//! turn, and for each the candidates in order of cost; the first whose
//! every sample keeps the margin ([`PLAN_MARGIN_M`], less for a wide car in
//! a shallow slot) from every body wins. When none
//! does from where the car is (after a detour it may be too close to the
//! goal or too steep), the car first backs up along its heading
//! ([`BACKUP_M`]) and plans from there.
//!
//! When nothing else is free, the manoeuvre of tiny spots
//! ([`ManeuverPlanner::tight`], after Vorobieva et al. 2013): against the
//! gear of travel at full lock ([`TIGHT_RADIUS_FACTOR`]) to a switch
//! heading, a straight sized to land on the goal line, the counter-steer as
//! far as is free; then moves at full lock either way in the slot, each as
//! long as is free and capped where the car is parallel; then straight
//! towards the goal's station. It may end parallel off the goal line, inside
//! the slot.
//!
//! Every candidate must also be executable: the caller's predicate (the
//! parking controller's [`ModeGuard`](super::sensing::ModeGuard): the
//! decision module leaves it in charge along the whole path).
//!
//! Moving obstacles are left out of the check: they are the avoidance
//! controller's (the decision module hands over when one comes near).

use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Cuboid;

use super::parking::ParkingGoal;
use super::path::{Path, PathSample, Segment, SAMPLE_STEP_M};
use crate::vehicle::{drive, drive_with, wrap_angle, Pose, VehicleSpec};
use crate::world::{Body, ConvexShape, ParkingSlot, World};

/// Least clearance between the planned footprint and any body, metres
/// (less for a car with little room at the kerb: see
/// [`ManeuverPlanner::margin_m`]).
pub const PLAN_MARGIN_M: f64 = 0.08;
/// Smallest planning margin, metres.
pub const MIN_PLAN_MARGIN_M: f64 = 0.015;
/// Radii tried for the first and the second arc of an S, as multiples of
/// the smallest turning radius, in order of preference (a little above the
/// smallest leaves the tracker steering in hand; a wide last arc makes the
/// leading end's dip smaller).
pub const RADIUS_FACTORS: [(f64, f64); 7] = [
    (1.15, 1.15),
    (1.0, 1.0),
    (1.4, 1.4),
    (1.8, 1.8),
    (1.0, 2.0),
    (1.0, 3.0),
    (1.0, 4.0),
];
/// Straight runs back tried when no entry is found from the current pose,
/// metres.
pub const BACKUP_M: [f64; 4] = [1.5, 3.0, 5.0, 7.5];
/// Straight runs on in the gear of travel tried before a finish back into
/// the slot when no entry fits, metres.
pub const PULL_FORWARD_M: [f64; 6] = [1.0, 2.0, 3.0, 4.5, 6.0, 8.0];
/// Slot length, in car lengths, from which the tight-slot manoeuvre is not
/// searched (the S-moves fit there, and a failed search of the tight one
/// cost most of a tick's instructions on `paper-static`, docs/planned-parking.md).
pub const TIGHT_SLOT_LENGTHS: f64 = 1.6;
/// Radius of the arcs of the tight-slot manoeuvre, as a multiple of the
/// smallest turning radius (a little above it leaves the tracker some
/// steering in hand).
pub const TIGHT_RADIUS_FACTOR: f64 = 1.15;
/// Length given up at the end of a tight-slot move that a body cuts
/// short, metres (the tracker stops a little late or off the plan).
pub const TIGHT_SLACK_M: f64 = 0.1;
/// Headings from the slot's at which the first move of the tight-slot
/// manoeuvre counter-steers, degrees: from 6° in steps of 3°.
const TIGHT_SWITCH_DEG: (f64, f64, usize) = (6.0, 3.0, 19);
/// Most moves of the tight-slot manoeuvre after the first (the shuffles at
/// full lock in the slot).
pub const MAX_TIGHT_MOVES: usize = 8;
/// Shortest shuffle of the tight-slot manoeuvre, metres: a car that can
/// move less either way is stuck.
const MIN_TIGHT_MOVE_M: f64 = 0.05;
/// Margin inside the slot's kerb-side and road-side edges that the end of
/// a tight-slot manoeuvre keeps, metres (the controller's own alignment
/// test asks 0.02 m; the rest is for tracking).
const TIGHT_SIDE_MARGIN_M: f64 = 0.05;
/// Straight run at the end of an entry, metres (the tracker settles on it).
pub const FINAL_STRAIGHT_M: f64 = 0.6;
/// Straight run at the end of an S with no station given, metres.
pub const FINISH_STRAIGHT_M: f64 = 0.3;
/// Shortest straight between the two arcs of an S, metres: the wheels turn
/// from lock to lock on it.
pub const MIDDLE_STRAIGHT_M: f64 = 0.5;
/// Most S-moves of the finish (see [`ManeuverPlanner`]).
pub const MAX_SHUFFLES: usize = 4;
/// Shares of the lateral distance left that a finishing S tries to take,
/// largest first.
const SHUFFLE_SHARES: [f64; 4] = [1.0, 0.6, 0.4, 0.25];
/// Finishes looked for per entry (each tries up to [`MAX_SHUFFLES`] S-moves
/// of several sizes and radii).
const FINISH_TRIES: usize = 2;
/// Radii tried per finishing S (the first of [`RADIUS_FACTORS`]).
const SHUFFLE_RADII: usize = 3;
/// Candidates checked for collision per radius.
const CHECKS_PER_RADIUS: usize = 8;
/// Steps of the middle heading of an S, radians (2°).
const MU_STEP_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// Steepest middle heading of an S, radians (80°).
const MU_MAX_RAD: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// What a candidate must pass besides keeping clear of the bodies (see
/// [`ManeuverPlanner::plan`]); any `Fn(&Path) -> bool` is one.
pub trait Executable {
    /// True when the car may drive `path`.
    fn path_ok(&self, path: &Path) -> bool;

    /// True when the car may drive the path from `start` through
    /// `segments` (as [`Path::from_segments`] makes it): by default that
    /// path made and asked.
    fn segments_ok(&self, start: Pose, segments: &[Segment]) -> bool {
        self.path_ok(&Path::from_segments(start, segments))
    }
}

impl<F: Fn(&Path) -> bool> Executable for F {
    fn path_ok(&self, path: &Path) -> bool {
        self(path)
    }
}

/// The static bodies of the world that a planned footprint must keep clear
/// of, with the footprint.
#[derive(Debug, Clone)]
pub struct Clearance<'a> {
    bodies: Vec<&'a Body>,
    /// Bounding boxes of the bodies: x min, y min, x max, y max, metres.
    boxes: Vec<[f64; 4]>,
    footprint: Cuboid,
    half: [f64; 2],
    center_offset: f64,
    /// Farthest point of the footprint from the rear axle, metres.
    axle_reach: f64,
}

/// Slack kept when a clearance bound lets samples go unchecked, metres
/// (rounding).
const SKIP_SLACK_M: f64 = 1e-9;
/// Clearance beyond the margin past which a body's bounding box alone
/// bounds it in [`Clearance::segments_clear`], metres.
const FAR_M: f64 = 1.0;
/// Samples between those [`Clearance::segments_clear`] checks before the
/// rest.
const COARSE_SAMPLES: usize = 10;

impl<'a> Clearance<'a> {
    /// The active, non-moving bodies of `world` against the footprint of
    /// `vehicle`.
    pub fn new(world: &'a World, vehicle: &VehicleSpec) -> Self {
        let half = [0.5 * vehicle.length_m, 0.5 * vehicle.width_m];
        let bodies: Vec<&Body> = world
            .bodies
            .iter()
            .filter(|b| b.active && !b.moving)
            .collect();
        let boxes = bodies
            .iter()
            .map(|b| match &b.shape {
                ConvexShape::Polygon { vertices, .. } => vertices.iter().fold(
                    [
                        f64::INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::NEG_INFINITY,
                    ],
                    |a, v| {
                        [
                            a[0].min(v[0]),
                            a[1].min(v[1]),
                            a[2].max(v[0]),
                            a[3].max(v[1]),
                        ]
                    },
                ),
                ConvexShape::Circle { center, radius } => [
                    center[0] - radius,
                    center[1] - radius,
                    center[0] + radius,
                    center[1] + radius,
                ],
            })
            .collect();
        Clearance {
            bodies,
            boxes,
            footprint: Cuboid::new(Vector::new(half[0], half[1])),
            half,
            center_offset: vehicle.center_offset_m(),
            axle_reach: (vehicle.center_offset_m().abs() + half[0]).hypot(half[1]),
        }
    }

    /// A lower bound of the distance between the footprint centred at
    /// `center` with axis `axis` and the body of bounding box `b`: the gap
    /// between their bounding boxes, metres.
    fn box_gap(&self, center: [f64; 2], axis: [f64; 2], b: &[f64; 4]) -> f64 {
        let [c, s] = axis;
        let [hl, hw] = self.half;
        let ex = hl * c.abs() + hw * s.abs();
        let ey = hl * s.abs() + hw * c.abs();
        let gx = (b[0] - center[0] - ex).max(center[0] - ex - b[2]).max(0.0);
        let gy = (b[1] - center[1] - ey).max(center[1] - ey - b[3]).max(0.0);
        (gx * gx + gy * gy).sqrt()
    }

    /// Number of bodies checked.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// True when no body is checked.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// True when the footprint of the car whose rear axle is at `pose` keeps
    /// at least `margin_m` metres from every body (parry's distance, asked
    /// only where the separating-axis bound does not already decide).
    pub fn pose_clear(&self, pose: Pose, margin_m: f64) -> bool {
        self.pose_clear_among(&self.bodies, pose, margin_m)
    }

    fn pose_clear_among(&self, bodies: &[&Body], pose: Pose, margin_m: f64) -> bool {
        let (s, c) = pose.heading.sin_cos();
        let center = [
            pose.x + self.center_offset * c,
            pose.y + self.center_offset * s,
        ];
        let mut fp: Option<PPose> = None;
        for body in bodies {
            if body
                .shape
                .box_distance_lower_bound(center, [c, s], self.half)
                >= margin_m
            {
                continue;
            }
            let fp = *fp
                .get_or_insert_with(|| PPose::new(Vector::new(center[0], center[1]), pose.heading));
            let d = query::distance(&fp, &self.footprint, &body.pose(), body.parry.as_ref())
                .map(|d| d.distance)
                .unwrap_or(0.0);
            if d < margin_m {
                return false;
            }
        }
        true
    }

    /// A lower bound of the clearance of the footprint centred at `center`
    /// with heading `heading` (`axis` its cosine and sine) from `body`,
    /// metres, when it keeps `margin_m` (the test of
    /// [`pose_clear`](Self::pose_clear)); `None` when it does not. A body
    /// more than [`FAR_M`] beyond the margin by its bounding box is bounded
    /// by that box alone.
    fn body_clearance(
        &self,
        (body, aabb): (&Body, &[f64; 4]),
        center: [f64; 2],
        heading: f64,
        axis: [f64; 2],
        margin_m: f64,
    ) -> Option<f64> {
        let gap = self.box_gap(center, axis, aabb);
        if gap >= margin_m + FAR_M {
            return Some(gap);
        }
        let bound = body.shape.box_distance_lower_bound(center, axis, self.half);
        if bound >= margin_m {
            return Some(bound.max(gap));
        }
        let fp = PPose::new(Vector::new(center[0], center[1]), heading);
        let d = query::distance(&fp, &self.footprint, &body.pose(), body.parry.as_ref())
            .map(|d| d.distance)
            .unwrap_or(0.0);
        (d >= margin_m).then_some(d)
    }

    /// [`pose_clear`](Self::pose_clear), the bounding boxes first; `sc` the
    /// sine and cosine of `pose.heading`.
    fn quick_clear(&self, pose: Pose, sc: (f64, f64), margin_m: f64) -> bool {
        let (s, c) = sc;
        let center = [
            pose.x + self.center_offset * c,
            pose.y + self.center_offset * s,
        ];
        self.bodies.iter().zip(&self.boxes).all(|(body, aabb)| {
            self.box_gap(center, [c, s], aabb) >= margin_m
                || self
                    .body_clearance((body, aabb), center, pose.heading, [c, s], margin_m)
                    .is_some()
        })
    }

    /// At the rear-axle pose `pose`, where the footprint has moved at most
    /// `odometer` metres (any point of it) since the check began: checks
    /// again every body whose entry of `until` (the odometer up to which
    /// its last clearance vouches for it) is below `wanted`, and returns
    /// the least entry, or `None` when a body is nearer than `margin_m`.
    /// `sc` is the sine and cosine of `pose.heading`.
    fn refresh(
        &self,
        pose: Pose,
        sc: (f64, f64),
        margin_m: f64,
        odometer: f64,
        wanted: f64,
        until: &mut [f64],
    ) -> Option<f64> {
        let (s, c) = sc;
        let center = [
            pose.x + self.center_offset * c,
            pose.y + self.center_offset * s,
        ];
        let mut least = f64::INFINITY;
        for ((body, aabb), u) in self.bodies.iter().zip(&self.boxes).zip(until.iter_mut()) {
            if *u < wanted {
                let d =
                    self.body_clearance((body, aabb), center, pose.heading, [c, s], margin_m)?;
                *u = odometer + d - margin_m - SKIP_SLACK_M;
            }
            least = least.min(*u);
        }
        Some(least)
    }

    /// The end of the path driven from `start` through `segments` (as
    /// [`Path::from_segments`] makes it) when every one of its samples keeps
    /// `margin_m` metres from every body, else `None`; the same answer as
    /// [`path_clear`](Self::path_clear) on that path, without making it.
    ///
    /// Samples are checked in order and the first that fails ends the
    /// check. A body's clearance beyond the margin, `c`, vouches for it
    /// until no point of the footprint can have moved `c` (on an arc of
    /// curvature κ a point ρ from the rear axle moves at most `(1 + |κ| ρ)`
    /// times the axle's distance): samples every body vouches for go
    /// unchecked, and at a sample checked only the bodies that would not
    /// vouch for the next one are looked at again.
    pub fn segments_clear(
        &self,
        start: Pose,
        segments: &[Segment],
        margin_m: f64,
    ) -> Option<Option<Pose>> {
        // A path of no move has no sample.
        if !segments.iter().any(|s| s.length_m > 1e-3) {
            return Some(None);
        }
        // A path that fails mostly goes on into the body it meets: the end
        // of each segment and every COARSE_SAMPLES-th sample first.
        let mut pose = start;
        let mut sc = start.heading.sin_cos();
        for seg in segments.iter().filter(|s| s.length_m > 1e-3) {
            let len = seg.length_m;
            let steps = (len / SAMPLE_STEP_M).ceil().max(1.0) as usize;
            let (end, end_sc) = drive_with(pose, sc, seg.gear * len, seg.curvature);
            if !self.quick_clear(end, end_sc, margin_m) {
                return None;
            }
            for j in (COARSE_SAMPLES..steps).step_by(COARSE_SAMPLES) {
                let d = (j as f64 * SAMPLE_STEP_M).min(len);
                let (p, psc) = drive_with(pose, sc, seg.gear * d, seg.curvature);
                if !self.quick_clear(p, psc, margin_m) {
                    return None;
                }
            }
            pose = end;
            sc = end_sc;
        }
        let mut until = vec![f64::NEG_INFINITY; self.bodies.len()];
        let start_sc = start.heading.sin_cos();
        let mut horizon = self.refresh(start, start_sc, margin_m, 0.0, 0.0, &mut until)?;
        let mut odometer = 0.0;
        let mut pose = start;
        let mut sc = start_sc;
        for seg in segments.iter().filter(|s| s.length_m > 1e-3) {
            let len = seg.length_m;
            let rate = 1.0 + seg.curvature.abs() * self.axle_reach;
            let steps = (len / SAMPLE_STEP_M).ceil().max(1.0) as usize;
            let (from, from_sc) = (pose, sc);
            // Index of the last sample checked in this segment (0: its
            // start).
            let mut k = 0usize;
            let mut end = None;
            while k < steps {
                // Distance along the segment the bodies vouch for.
                let covered = (horizon - odometer) / rate;
                if covered >= len {
                    break;
                }
                // The first sample beyond it.
                let j = (((covered / SAMPLE_STEP_M).floor() as usize) + 1).clamp(k + 1, steps);
                let d = (j as f64 * SAMPLE_STEP_M).min(len);
                let (p, psc) = drive_with(from, from_sc, seg.gear * d, seg.curvature);
                let at = odometer + d * rate;
                horizon =
                    self.refresh(p, psc, margin_m, at, at + SAMPLE_STEP_M * rate, &mut until)?;
                k = j;
                if j == steps {
                    end = Some((p, psc));
                }
            }
            odometer += len * rate;
            (pose, sc) =
                end.unwrap_or_else(|| drive_with(from, from_sc, seg.gear * len, seg.curvature));
        }
        Some(Some(pose))
    }

    /// True when every sample keeps `margin_m` metres from every body.
    pub fn samples_clear<'s>(
        &self,
        samples: impl Iterator<Item = &'s PathSample> + Clone,
        margin_m: f64,
    ) -> bool {
        // Only bodies near the samples' bounding box can matter.
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for s in samples.clone() {
            lo = [lo[0].min(s.pose.x), lo[1].min(s.pose.y)];
            hi = [hi[0].max(s.pose.x), hi[1].max(s.pose.y)];
        }
        let reach = self.center_offset.abs() + self.half[0].hypot(self.half[1]) + margin_m;
        let near: Vec<&Body> = self
            .bodies
            .iter()
            .copied()
            .filter(|b| {
                let (c, r) = b.shape.bounding_circle();
                let dx = (lo[0] - c[0]).max(c[0] - hi[0]).max(0.0);
                let dy = (lo[1] - c[1]).max(c[1] - hi[1]).max(0.0);
                dx.hypot(dy) <= r + reach
            })
            .collect();
        if near.is_empty() {
            return true;
        }
        samples
            .into_iter()
            .all(|s| self.pose_clear_among(&near, s.pose, margin_m))
    }

    /// True when the whole path keeps `margin_m` metres from every body.
    pub fn path_clear(&self, path: &Path, margin_m: f64) -> bool {
        self.samples_clear(path.samples(), margin_m)
    }
}

/// An S in the frame of its travel: segments of signed curvature (positive:
/// turning left in the direction of travel, 1/metres) and length (metres).
#[derive(Debug, Clone, PartialEq)]
pub struct SCurve {
    /// (curvature, length) pairs: straight, arc, straight, arc, straight.
    pub pieces: [(f64, f64); 5],
    /// Length, plus the middle straight again, half the turning times the
    /// radius and the final straight beyond its least, for ranking (a clean
    /// S just before the slot first: the car keeps off the kerb, where the
    /// decision module would hand over to avoidance), metres.
    pub cost: f64,
}

/// Curvature and length of an arc of radius `r` from travel heading `a` to
/// `b` (radians).
fn arc(r: f64, a: f64, b: f64) -> (f64, f64) {
    let turn = b - a;
    if turn.abs() < 1e-12 {
        return (0.0, 0.0);
    }
    (turn.signum() / r, r * turn.abs())
}

/// Offsets (dx, dy) of that arc, given the sines and cosines of `a` and
/// `b`.
fn arc_offsets(r: f64, a: f64, b: f64, (sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> (f64, f64) {
    let turn = b - a;
    if turn.abs() < 1e-12 {
        return (0.0, 0.0);
    }
    let c = turn.signum() / r;
    ((sb - sa) / c, (ca - cb) / c)
}

/// A middle-heading grid with the bits of (φ0, r1, r2, side) it was made
/// for.
type KeyedGrid = ([u64; 4], std::rc::Rc<[Middle]>);

/// Middle-heading grids kept per thread by [`s_curves`].
const GRID_CACHE: usize = 16;

thread_local! {
    /// The last [`GRID_CACHE`] middle-heading grids of [`s_curves`], keyed
    /// by the bits of (φ0, r1, r2, side): the same inputs give the same
    /// grid, so results are bit for bit those computed afresh.
    static GRIDS: std::cell::RefCell<Vec<KeyedGrid>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// A middle heading μ of an S with what the search reads of it.
#[derive(Clone, Copy)]
struct Middle {
    mu: f64,
    /// sin μ, cos μ.
    sc: (f64, f64),
    /// Offsets of the two arcs together, metres.
    offsets: (f64, f64),
}

/// The S-curves, in the frame of travel (travel along +x, the target line
/// `y = target_y`, the end heading 0), from `(x0, y0)` at travel heading
/// `phi0` (radians, |φ0| < 1.2): a straight, an arc of radius `r.0` to a
/// middle heading μ, a straight at μ (at least [`MIDDLE_STRAIGHT_M`]), an
/// arc of radius `r.1` back to heading 0 and a final straight. With `end_x` given the end
/// lies there, after a final straight of [`FINAL_STRAIGHT_M`] or, for an S
/// that turns at once, of whatever is left; else there is no first
/// straight and the final one is [`FINISH_STRAIGHT_M`]. Sorted by cost.
pub fn s_curves(
    x0: f64,
    y0: f64,
    phi0: f64,
    target_y: f64,
    end_x: Option<f64>,
    r: (f64, f64),
) -> Vec<SCurve> {
    let mut sink = Sink::All(Vec::new());
    s_curves_into(x0, y0, phi0, target_y, end_x, r, &mut sink);
    match sink {
        Sink::All(mut out) => {
            out.sort_by(|a, b| a.cost.total_cmp(&b.cost));
            out
        }
        Sink::Best(best) => best.into_iter().collect(),
    }
}

/// The first of [`s_curves`] with no end station (`end_x` `None`), without
/// making the rest: the same S bit for bit. The S-curves with the shortest
/// middle straight between two grid headings are solved for only when
/// their cost can still beat the best so far.
pub fn best_s_curve(x0: f64, y0: f64, phi0: f64, target_y: f64, r: (f64, f64)) -> Option<SCurve> {
    let mut sink = Sink::Best(None);
    s_curves_into(x0, y0, phi0, target_y, None, r, &mut sink);
    match sink {
        Sink::All(out) => out.into_iter().min_by(|a, b| a.cost.total_cmp(&b.cost)),
        Sink::Best(best) => best,
    }
}

/// Rounding allowed for in the cost bound of [`Sink::wants`], metres.
const COST_SLACK_M: f64 = 1e-9;

/// Where [`s_curves_into`] puts the S-curves it finds.
enum Sink {
    /// Every one, unsorted.
    All(Vec<SCurve>),
    /// The first of least cost (what a stable sort by cost puts first).
    Best(Option<SCurve>),
}

impl Sink {
    fn push(&mut self, c: SCurve) {
        match self {
            Sink::All(out) => out.push(c),
            Sink::Best(best) => {
                if best
                    .as_ref()
                    .is_none_or(|b| c.cost.total_cmp(&b.cost) == std::cmp::Ordering::Less)
                {
                    *best = Some(c);
                }
            }
        }
    }

    /// False when an S of cost at least `bound_m` (metres) cannot change
    /// the answer.
    fn wants(&self, bound_m: f64) -> bool {
        match self {
            Sink::All(_) => true,
            Sink::Best(best) => best.as_ref().is_none_or(|b| {
                bound_m.partial_cmp(&(b.cost + COST_SLACK_M)) != Some(std::cmp::Ordering::Greater)
            }),
        }
    }
}

/// [`s_curves`] into `out`, unsorted.
fn s_curves_into(
    x0: f64,
    y0: f64,
    phi0: f64,
    target_y: f64,
    end_x: Option<f64>,
    r: (f64, f64),
    out: &mut Sink,
) {
    let phi0 = wrap_angle(phi0);
    let (r1, r2) = r;
    if phi0.abs() > 1.2 || !(r1.is_finite() && r1 > 0.0 && r2.is_finite() && r2 > 0.0) {
        return;
    }
    let dy = target_y - y0;
    let f_min = if end_x.is_some() {
        FINAL_STRAIGHT_M
    } else {
        FINISH_STRAIGHT_M
    };
    let push = |out: &mut Sink, p: f64, mu: f64, m: f64, f: f64| {
        let (c1, l1) = arc(r1, phi0, mu);
        let (c2, l2) = arc(r2, mu, 0.0);
        let turn = r1 * (mu - phi0).abs() + r2 * mu.abs();
        out.push(SCurve {
            pieces: [(0.0, p), (c1, l1), (0.0, m), (c2, l2), (0.0, f)],
            cost: p + l1 + 2.0 * m + l2 + f + 0.5 * turn + (f - f_min).max(0.0),
        });
    };
    if dy.abs() < 0.005 && phi0.abs() < 0.005 {
        if let Some(xe) = end_x {
            if xe >= x0 {
                push(out, xe - x0, 0.0, 0.0, 0.0);
            }
        }
        return;
    }
    let sign = if dy.abs() >= 0.005 {
        dy.signum()
    } else {
        -phi0.signum()
    };
    let (s0, c0) = phi0.sin_cos();
    // Each heading's sine and cosine once (the search reads them several
    // times).
    let middle = |mu: f64| {
        let sc = mu.sin_cos();
        let (dx1, dy1) = arc_offsets(r1, phi0, mu, (s0, c0), sc);
        let (dx2, dy2) = arc_offsets(r2, mu, 0.0, sc, (0.0, 1.0));
        Middle {
            mu,
            sc,
            offsets: (dx1 + dx2, dy1 + dy2),
        }
    };
    // The grid depends only on the heading, the radii and the side: a
    // plan asks it again for every start along a straight (pull-forwards,
    // back-ups) and every retry, so the last few are kept per thread.
    let key = [phi0.to_bits(), r1.to_bits(), r2.to_bits(), sign.to_bits()];
    let grid: std::rc::Rc<[Middle]> = GRIDS.with(|cell| {
        let mut grids = cell.borrow_mut();
        if let Some(i) = grids.iter().position(|(k, _)| *k == key) {
            return grids[i].1.clone();
        }
        let steps = (MU_MAX_RAD / MU_STEP_RAD) as usize;
        let grid: std::rc::Rc<[Middle]> = (1..=steps)
            .map(|k| middle(sign * k as f64 * MU_STEP_RAD))
            .collect();
        if grids.len() >= GRID_CACHE {
            grids.remove(0);
        }
        grids.push((key, grid.clone()));
        grid
    });
    let (m0, f0) = match end_x {
        Some(_) => (MIDDLE_STRAIGHT_M, FINAL_STRAIGHT_M),
        None => (MIDDLE_STRAIGHT_M, FINISH_STRAIGHT_M),
    };
    // The y left over by an S with the shortest middle straight whose first
    // straight makes up the x (when the end is given).
    let residual = |h: &Middle| {
        let (xa, ya) = h.offsets;
        let (sm, cm) = h.sc;
        match end_x {
            Some(xe) => {
                let p = (xe - x0 - xa - m0 * cm - f0) / c0;
                p * s0 + ya + m0 * sm - dy
            }
            None => ya + m0 * sm - dy,
        }
    };
    // With a longer middle straight.
    for h in grid.iter() {
        let mu = h.mu;
        let (xa, ya) = h.offsets;
        let (sm, cm) = h.sc;
        match end_x {
            Some(xe) => {
                let x = xe - x0 - xa - f0;
                let y = dy - ya;
                let det = c0 * sm - cm * s0;
                if det.abs() < 1e-6 {
                    continue;
                }
                let p = (x * sm - y * cm) / det;
                let m = (c0 * y - s0 * x) / det;
                if p >= 0.0 && m > m0 {
                    push(out, p, mu, m, f0);
                }
            }
            None => {
                if sm.abs() < 1e-6 {
                    continue;
                }
                let m = (dy - ya) / sm;
                if m > m0 {
                    push(out, 0.0, mu, m, f0);
                }
            }
        }
    }
    // The least cost of an S with the shortest middle straight and the
    // middle heading between `a` and `b` (the arcs' part is convex in it).
    let arcs = |mu: f64| r1 * (mu - phi0).abs() + r2 * mu.abs();
    let least = |a: f64, b: f64| {
        let (lo, hi) = (a.min(b), a.max(b));
        let mut g = arcs(a).min(arcs(b));
        for k in [phi0, 0.0] {
            if k > lo && k < hi {
                g = g.min(arcs(k));
            }
        }
        1.5 * g + 2.0 * m0 + f0 - COST_SLACK_M
    };
    // With the shortest: where the residual changes sign between grid
    // headings (with no end given the cost is the arcs' and the two
    // straights' alone: a pair of headings whose every S costs more than
    // the best so far is not solved for).
    let worth = |a: f64, b: f64| end_x.is_some() || out.wants(least(a, b));
    let roots = sign_changes(&grid, middle, residual, worth);
    for h in roots {
        let (xa, _) = h.offsets;
        match end_x {
            Some(xe) => {
                let p = (xe - x0 - xa - m0 * h.sc.1 - f0) / c0;
                if p >= 0.0 {
                    push(out, p, h.mu, m0, f0);
                }
            }
            None => push(out, 0.0, h.mu, m0, f0),
        }
    }
    // With the end given: also the S at once, then straight on to the end.
    if let Some(xe) = end_x {
        let early = |h: &Middle| h.offsets.1 + m0 * h.sc.0 - dy;
        for h in sign_changes(&grid, middle, early, |_, _| true) {
            let f = xe - x0 - h.offsets.0 - m0 * h.sc.1;
            if f >= f0 {
                push(out, 0.0, h.mu, m0, f);
            }
        }
    }
}

/// Where the path driven from `start` through `segments` ends (as
/// [`Path::from_segments`] makes it), `None` for a path of no move.
fn end_of(start: Pose, segments: &[Segment]) -> Option<Pose> {
    let mut end = None;
    for seg in segments.iter().filter(|s| s.length_m > 1e-3) {
        let from = end.unwrap_or(start);
        end = Some(drive(from, seg.gear * seg.length_m, seg.curvature));
    }
    end
}

/// Halvings of a grid step in [`sign_changes`]: 2° / 2^20, below 3.4e-8
/// radians (under a micrometre at the ends of an S).
const BISECTIONS: usize = 20;

/// The roots of `f` between consecutive headings of `grid` where its sign
/// changes, to 2^-[`BISECTIONS`] of the grid step (bisection; `at` makes a
/// heading between), for the pairs of headings (radians) that `worth`
/// keeps.
fn sign_changes(
    grid: &[Middle],
    at: impl Fn(f64) -> Middle,
    f: impl Fn(&Middle) -> f64,
    worth: impl Fn(f64, f64) -> bool,
) -> Vec<Middle> {
    let mut roots = Vec::new();
    let values: Vec<f64> = grid.iter().map(&f).collect();
    for (w, v) in grid.windows(2).zip(values.windows(2)) {
        let (mut a, mut b) = (w[0].mu, w[1].mu);
        let (mut fa, fb) = (v[0], v[1]);
        if fa.signum() == fb.signum() || !worth(a, b) {
            continue;
        }
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (a + b);
            let fm = f(&at(mid));
            if fm.signum() == fa.signum() {
                a = mid;
                fa = fm;
            } else {
                b = mid;
            }
        }
        roots.push(at(0.5 * (a + b)));
    }
    roots
}

/// The planner of one car's manoeuvres into one slot.
#[derive(Debug, Clone, PartialEq)]
pub struct ManeuverPlanner {
    /// The goal.
    pub goal: ParkingGoal,
    /// The slot.
    pub slot: ParkingSlot,
    /// Gear of travel along the route: +1 forward parking, −1 reverse.
    pub travel_gear: f64,
    /// Smallest turning radius of the rear axle, metres.
    pub r_min_m: f64,
    /// Reach of the body ahead of the rear axle in the gear of travel
    /// (front bumper forward, rear bumper reversing), metres.
    pub lead_m: f64,
    /// Reach of the body behind the rear axle in the gear of travel,
    /// metres.
    pub trail_m: f64,
    /// Half the body's width, metres.
    pub half_width_m: f64,
}

impl ManeuverPlanner {
    /// The planner for `vehicle` parking at `goal` in `slot`, reversing when
    /// `reverse`.
    pub fn new(goal: ParkingGoal, slot: ParkingSlot, vehicle: &VehicleSpec, reverse: bool) -> Self {
        let front = vehicle.length_m - vehicle.rear_overhang_m;
        let (lead_m, trail_m) = if reverse {
            (vehicle.rear_overhang_m, front)
        } else {
            (front, vehicle.rear_overhang_m)
        };
        ManeuverPlanner {
            goal,
            slot,
            travel_gear: if reverse { -1.0 } else { 1.0 },
            r_min_m: vehicle.min_turn_radius_m(),
            lead_m,
            trail_m,
            half_width_m: 0.5 * vehicle.width_m,
        }
    }

    /// Travel heading of a vehicle heading in gear `gear`, radians.
    fn travel(heading: f64, gear: f64) -> f64 {
        if gear > 0.0 {
            heading
        } else {
            wrap_angle(heading + std::f64::consts::PI)
        }
    }

    /// Segments of an S given in the frame of travel, for a move in `gear`.
    /// (Turning the frame by π keeps the sense of turning, so a move
    /// towards −x reads the same way.)
    fn segments(s: &SCurve, gear: f64) -> Vec<Segment> {
        s.pieces
            .iter()
            .map(|&(c, l)| Segment {
                gear,
                curvature: gear * c,
                length_m: l,
            })
            .collect()
    }

    /// Gap between the parked car and the kerb, metres.
    pub fn kerb_gap_m(&self) -> f64 {
        (self.goal.center_y - self.slot.kerb_y_m).abs() - self.half_width_m
    }

    /// Least clearance a plan keeps from every body, metres:
    /// [`PLAN_MARGIN_M`], or 40 % of the kerb gap when that is less (not
    /// below [`MIN_PLAN_MARGIN_M`]).
    pub fn margin_m(&self) -> f64 {
        (0.4 * self.kerb_gap_m()).clamp(MIN_PLAN_MARGIN_M, PLAN_MARGIN_M)
    }

    /// The line an entry from `from_y` lands on for arcs of radius `r`: the
    /// goal line, or above it by what the leading end's dip takes beyond
    /// the kerb gap, metres (y of the rear axle). The dip is that of the
    /// last arc turning back from the S's middle heading, estimated from
    /// the whole descent (an overestimate).
    pub fn landing_y(&self, r: f64, from_y: f64) -> f64 {
        let up = (self.goal.center_y - self.slot.kerb_y_m).signum();
        let reach = r + self.half_width_m;
        let drop = (from_y - self.goal.center_y).abs();
        let mu = (1.0 - (drop / (2.0 * r)).min(1.0)).acos();
        let h = mu.min(self.lead_m / reach);
        let dip = self.lead_m * h - 0.5 * reach * h * h;
        let room = self.kerb_gap_m() - self.margin_m();
        self.goal.center_y + up * (dip - room).max(0.0)
    }

    /// A collision-free manoeuvre from the rear-axle pose `start` to the
    /// goal, or `None` when none of the candidates is free. Every candidate
    /// must also pass `executable` (the parking controller asks that the
    /// decision module leave it in charge along the whole path: beyond the
    /// goal threshold avoidance would take over and turn it round).
    pub fn plan(
        &self,
        start: Pose,
        clear: &Clearance,
        executable: &impl Executable,
    ) -> Option<Path> {
        if let Some(p) = self.entry(start, clear, executable) {
            return Some(p);
        }
        // Alongside the slot or past its start: into it against the gear of
        // travel (the classic reverse-in, going forward).
        if let Some(p) = self.finish(start, clear) {
            if self.parks(&p) && executable.path_ok(&p) {
                return Some(p);
            }
        }
        // Past the slot's start with no room to descend: on in the gear of
        // travel, alongside what bounds the slot ahead, then the finish back
        // into it (the classic reverse-in between parked cars).
        for ahead in PULL_FORWARD_M {
            let pull_segment = [Segment {
                gear: self.travel_gear,
                curvature: 0.0,
                length_m: ahead,
            }];
            let pull = Path::from_segments(start, &pull_segment);
            if clear
                .segments_clear(start, &pull_segment, self.margin_m())
                .is_none()
            {
                break;
            }
            let Some(from) = pull.end() else { continue };
            if let Some(p) = self.finish(from, clear) {
                let p = pull.chain(p);
                if self.parks(&p) && executable.path_ok(&p) {
                    return Some(p);
                }
            }
        }
        for back in BACKUP_M {
            let backup_segment = [Segment {
                gear: -self.travel_gear,
                curvature: 0.0,
                length_m: back,
            }];
            // The same answer as `path_clear` on the path, cheaper.
            if clear
                .segments_clear(start, &backup_segment, self.margin_m())
                .is_none()
            {
                break;
            }
            let backup = Path::from_segments(start, &backup_segment);
            if !executable.path_ok(&backup) {
                break;
            }
            let Some(from) = backup.end() else { continue };
            if let Some(p) = self.entry(from, clear, executable) {
                return Some(backup.chain(p));
            }
        }
        // A slot too short for S-moves: the multi-move manoeuvre of tight
        // spots, from here or after a pull forward.
        let car = self.lead_m + self.trail_m;
        if self.slot.x_max_m - self.slot.x_min_m >= TIGHT_SLOT_LENGTHS * car {
            return None;
        }
        self.tight_from(start, clear, executable)
    }

    /// The tight-slot manoeuvre ([`tight`](Self::tight)) from `start` or
    /// after a straight run on in the gear of travel ([`PULL_FORWARD_M`]),
    /// with the fewest gear changes (then the shortest); its moves against
    /// the gear of travel must pass `ok`.
    fn tight_from(&self, start: Pose, clear: &Clearance, ok: &dyn Executable) -> Option<Path> {
        let mut best: Option<Path> = None;
        let mut consider = |p: Path| {
            if ok.path_ok(&p)
                && best.as_ref().is_none_or(|b| {
                    (p.gear_changes(), p.length_m()) < (b.gear_changes(), b.length_m())
                })
            {
                best = Some(p);
            }
        };
        if let Some(p) = self.tight(start, clear) {
            consider(p);
        }
        for ahead in PULL_FORWARD_M {
            let pull = [Segment {
                gear: self.travel_gear,
                curvature: 0.0,
                length_m: ahead,
            }];
            let Some(Some(from)) = clear.segments_clear(start, &pull, self.margin_m()) else {
                break;
            };
            if let Some(p) = self.tight(from, clear) {
                consider(Path::from_segments(start, &pull).chain(p));
            }
        }
        best
    }

    /// The longest run from `start` in `gear` at `curvature`, at most
    /// `cap_m` metres, whose samples (as [`Path::from_segments`] makes
    /// them) all keep `margin_m` from every body, metres.
    fn free_run(
        clear: &Clearance,
        start: Pose,
        gear: f64,
        curvature: f64,
        cap_m: f64,
        margin_m: f64,
    ) -> f64 {
        let steps = (cap_m / SAMPLE_STEP_M).ceil().max(0.0) as usize;
        let mut free = 0.0;
        let sc = start.heading.sin_cos();
        for k in 1..=steps {
            let d = (k as f64 * SAMPLE_STEP_M).min(cap_m);
            let (p, psc) = drive_with(start, sc, gear * d, curvature);
            if !clear.quick_clear(p, psc, margin_m) {
                break;
            }
            free = d;
        }
        free
    }

    /// From `pose`, moves at full lock ([`TIGHT_RADIUS_FACTOR`]) that turn
    /// the car parallel to the slot, the first in `gear`, then alternating,
    /// each as long as is free and ending where the heading is the goal's,
    /// at most [`MAX_TIGHT_MOVES`]; the segments to append and the end.
    fn settle(&self, pose: Pose, gear: f64, clear: &Clearance) -> Option<(Vec<Segment>, Pose)> {
        let k = 1.0 / (TIGHT_RADIUS_FACTOR * self.r_min_m);
        let margin = self.margin_m();
        let mut segments = Vec::new();
        let mut pose = pose;
        let mut gear = gear;
        let mut stuck = 0;
        for _ in 0..MAX_TIGHT_MOVES {
            let e = wrap_angle(pose.heading - self.goal.heading);
            if e.abs() < 1e-9 {
                return Some((segments, pose));
            }
            // dθ = gear κ ds: turn the heading error away.
            let curvature = -e.signum() * k * gear;
            let cap = e.abs() / k;
            let free = Self::free_run(clear, pose, gear, curvature, cap, margin);
            let run = if free >= cap {
                cap
            } else {
                (free - TIGHT_SLACK_M).max(0.0)
            };
            if run < MIN_TIGHT_MOVE_M {
                stuck += 1;
                if stuck == 2 {
                    return None;
                }
            } else {
                stuck = 0;
                let seg = Segment {
                    gear,
                    curvature,
                    length_m: run,
                };
                pose = drive(pose, gear * run, curvature);
                if run >= cap {
                    pose.heading = self.goal.heading;
                }
                segments.push(seg);
            }
            gear = -gear;
        }
        (wrap_angle(pose.heading - self.goal.heading).abs() < 1e-9).then_some((segments, pose))
    }

    /// True when the car parallel to the slot with its rear axle at `pose`
    /// is inside the slot, [`TIGHT_SIDE_MARGIN_M`] from its sides.
    fn inside(&self, pose: Pose) -> bool {
        let dir = self.goal.heading.cos();
        let (front, back) = (pose.x + dir * self.front_m(), pose.x - dir * self.back_m());
        let (lo, hi) = (front.min(back), front.max(back));
        let (kerb, top) = (self.slot.kerb_y_m, self.slot.kerb_y_m + self.slot.depth_m);
        let (ylo, yhi) = (kerb.min(top), kerb.max(top));
        let m = TIGHT_SIDE_MARGIN_M;
        lo >= self.slot.x_min_m + m
            && hi <= self.slot.x_max_m - m
            && pose.y - self.half_width_m >= ylo + m
            && pose.y + self.half_width_m <= yhi - m
    }

    /// The multi-move manoeuvre of a tight slot from the parallel pose
    /// `start` beside it: against the gear of travel at full lock with the
    /// leading end towards the kerb, to a switch heading, straight on and
    /// counter-steered at full lock as far as is free; then short moves at
    /// full lock either way in the slot until parallel ([`settle`]); then
    /// straight towards the goal's station as far as is free. Of the switch
    /// headings and straights tried, the end nearest the goal line with
    /// the fewest gear changes. From a pose already in the slot (a
    /// correction) the settling alone.
    ///
    /// [`settle`]: Self::settle
    fn tight(&self, start: Pose, clear: &Clearance) -> Option<Path> {
        let k = 1.0 / (TIGHT_RADIUS_FACTOR * self.r_min_m);
        let margin = self.margin_m();
        let g1 = -self.travel_gear;
        let up = (self.goal.center_y - self.slot.kerb_y_m).signum();
        let e0 = wrap_angle(start.heading - self.goal.heading);
        // Moving towards −x, turning left (the heading growing) takes the
        // car towards −y: towards the kerb when the kerb is below.
        let kappa1 = up * k * g1;
        let mut best: Option<(usize, f64, Vec<Segment>)> = None;
        let mut finish = |mut segments: Vec<Segment>, end: Pose| {
            // Straight on towards the goal's station.
            let dx = self.goal.axle_x - end.x;
            let gear = (dx * self.goal.heading.cos()).signum();
            let run = Self::free_run(clear, end, gear, 0.0, dx.abs(), margin);
            let end = if run > 1e-3 {
                segments.push(Segment {
                    gear,
                    curvature: 0.0,
                    length_m: run,
                });
                drive(end, gear * run, 0.0)
            } else {
                end
            };
            if !self.inside(end) {
                return;
            }
            let changes = segments
                .windows(2)
                .filter(|w| w[0].gear != w[1].gear && w[1].length_m > 1e-3)
                .count();
            let miss = (end.y - self.goal.center_y).abs() + 0.1 * (end.x - self.goal.axle_x).abs();
            if best.as_ref().is_none_or(|b| (changes, miss) < (b.0, b.1)) {
                best = Some((changes, miss, segments));
            }
        };
        // Already in the slot: the settling alone.
        if self.in_slot(start) {
            for gear in [g1, -g1] {
                if let Some((segments, end)) = self.settle(start, gear, clear) {
                    finish(segments, end);
                }
            }
        }
        let (deg0, step, n) = TIGHT_SWITCH_DEG;
        for i in 0..n {
            let theta = (deg0 + step * i as f64).to_radians();
            let l1 = (theta - up * e0) / k;
            if l1 <= SAMPLE_STEP_M {
                continue;
            }
            if Self::free_run(clear, start, g1, kappa1, l1, margin) < l1 {
                continue;
            }
            let p1 = drive(start, g1 * l1, kappa1);
            // The straight after which the counter-steer, unhindered,
            // lands on the goal line; or as much of it as is free.
            let r = 1.0 / k;
            let (sn, cs) = theta.sin_cos();
            let want = (up * (p1.y - self.goal.center_y) - r * (1.0 - cs)) / sn;
            let want = want.clamp(MIDDLE_STRAIGHT_M, 2.0 * self.r_min_m);
            let free = Self::free_run(clear, p1, g1, 0.0, want, margin);
            let mut straights = vec![];
            if free >= want {
                straights.push(want);
            } else if free - TIGHT_SLACK_M >= MIDDLE_STRAIGHT_M {
                straights.push(free - TIGHT_SLACK_M);
            }
            for straight in straights {
                let p2 = drive(p1, g1 * straight, 0.0);
                let Some((rest, end)) = self.settle(p2, g1, clear) else {
                    continue;
                };
                let mut segments = vec![
                    Segment {
                        gear: g1,
                        curvature: kappa1,
                        length_m: l1,
                    },
                    Segment {
                        gear: g1,
                        curvature: 0.0,
                        length_m: straight,
                    },
                ];
                segments.extend(rest);
                finish(segments, end);
            }
        }
        let (_, _, segments) = best?;
        // The whole plan once more, as the tracker will read it.
        clear.segments_clear(start, &segments, margin)?;
        let path = Path::from_segments(start, &segments);
        self.parks(&path).then_some(path)
    }

    /// True when the body centre of the car at `pose` lies in the slot.
    fn in_slot(&self, pose: Pose) -> bool {
        let off = 0.5 * (self.front_m() - self.back_m());
        let (s, c) = pose.heading.sin_cos();
        let (x, y) = (pose.x + off * c, pose.y + off * s);
        let (kerb, top) = (self.slot.kerb_y_m, self.slot.kerb_y_m + self.slot.depth_m);
        x >= self.slot.x_min_m && x <= self.slot.x_max_m && y >= kerb.min(top) && y <= kerb.max(top)
    }

    /// True when the path ends parked: heading along the slot and the
    /// footprint inside it.
    fn parks(&self, path: &Path) -> bool {
        let Some(end) = path.end() else { return false };
        let e = wrap_angle(end.heading - self.goal.heading).abs();
        if e > 1e-3 {
            return false;
        }
        let dir = self.goal.heading.cos();
        let (front, back) = (end.x + dir * self.front_m(), end.x - dir * self.back_m());
        let (lo, hi) = (front.min(back), front.max(back));
        lo >= self.slot.x_min_m && hi <= self.slot.x_max_m
    }

    /// Reach of the body ahead of the rear axle along the vehicle's
    /// heading, metres.
    fn front_m(&self) -> f64 {
        if self.travel_gear > 0.0 {
            self.lead_m
        } else {
            self.trail_m
        }
    }

    /// Reach of the body behind the rear axle along the vehicle's heading,
    /// metres.
    fn back_m(&self) -> f64 {
        if self.travel_gear > 0.0 {
            self.trail_m
        } else {
            self.lead_m
        }
    }

    /// The entry from `start` in the gear of travel, and its finish.
    fn entry(&self, start: Pose, clear: &Clearance, executable: &impl Executable) -> Option<Path> {
        let g = self.travel_gear;
        let phi0 = Self::travel(start.heading, g);
        // A finish is costly to look for: at most FINISH_TRIES per entry.
        let mut finishes = 0;
        for (f1, f2) in RADIUS_FACTORS {
            let r = (f1 * self.r_min_m, f2 * self.r_min_m);
            let line = self.landing_y(r.1, start.y);
            let candidates = s_curves(start.x, start.y, phi0, line, Some(self.goal.axle_x), r);
            for s in candidates.iter().take(CHECKS_PER_RADIUS) {
                let segments = Self::segments(s, g);
                let Some(end) = clear.segments_clear(start, &segments, self.margin_m()) else {
                    continue;
                };
                // Asked of the segments: most candidates are refused, and
                // their samples need not all be made.
                if !executable.segments_ok(start, &segments) {
                    continue;
                };
                let path = Path::from_segments(start, &segments);
                if (line - self.goal.center_y).abs() < 1e-9 {
                    return Some(path);
                }
                let end = end?;
                if finishes >= FINISH_TRIES {
                    return None;
                }
                finishes += 1;
                if let Some(finish) = self.finish(end, clear) {
                    if executable.path_ok(&finish) {
                        return Some(path.chain(finish));
                    }
                }
                // Another S of this radius ends in the same place.
                break;
            }
        }
        None
    }

    /// From a parallel pose above the goal line: S-moves against the gear of
    /// travel down towards the goal line, each as large as is free (the
    /// whole way first), each followed by a straight on to the goal's
    /// station: the in-slot back-and-forth of a tight slot, at most
    /// [`MAX_SHUFFLES`] times.
    fn finish(&self, end: Pose, clear: &Clearance) -> Option<Path> {
        let mut path = Path::default();
        let mut pose = end;
        for _ in 0..MAX_SHUFFLES {
            let left = self.goal.center_y - pose.y;
            let mut next = None;
            'shift: for share in SHUFFLE_SHARES {
                let target = pose.y + share * left;
                for &(f1, f2) in RADIUS_FACTORS.iter().take(SHUFFLE_RADII) {
                    let r = (f1 * self.r_min_m, f2 * self.r_min_m);
                    if let Some(p) = self.shuffle(pose, target, r, clear) {
                        next = Some(p);
                        break 'shift;
                    }
                }
            }
            let step = next?;
            pose = step.end()?;
            path = path.chain(step);
            if (pose.y - self.goal.center_y).abs() < 1e-6 {
                return Some(path);
            }
        }
        None
    }

    /// One S against the gear of travel from `end` onto the line
    /// `target_y` with radii `r` (metres), then straight on to the goal's
    /// station, if free.
    fn shuffle(&self, end: Pose, target_y: f64, r: (f64, f64), clear: &Clearance) -> Option<Path> {
        let g = -self.travel_gear;
        // The frame of a move towards −x: the world turned by π.
        let phi0 = wrap_angle(Self::travel(end.heading, g) - std::f64::consts::PI);
        let s = best_s_curve(-end.x, -end.y, phi0, -target_y, r)?;
        let mut segments = Self::segments(&s, g);
        let b = end_of(end, &segments)?;
        let moves_back = segments.len();
        let on = self.goal.axle_x - b.x;
        let straight_on = Segment {
            gear: self.travel_gear,
            curvature: 0.0,
            length_m: on,
        };
        if on > 0.01 {
            segments.push(straight_on);
        }
        clear.segments_clear(end, &segments, self.margin_m())?;
        let back = Path::from_segments(end, &segments[..moves_back]);
        Some(if on > 0.01 {
            back.chain(Path::from_segments(b, &[straight_on]))
        } else {
            back
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end_of(x0: f64, y0: f64, phi0: f64, s: &SCurve) -> Pose {
        let segs: Vec<Segment> = s
            .pieces
            .iter()
            .map(|&(c, l)| Segment {
                gear: 1.0,
                curvature: c,
                length_m: l,
            })
            .collect();
        Path::from_segments(
            Pose {
                x: x0,
                y: y0,
                heading: phi0,
            },
            &segs,
        )
        .end()
        .unwrap()
    }

    #[test]
    fn every_s_curve_ends_on_the_line_at_the_station_parallel() {
        for (phi0, dy) in [
            (0.0, -2.4),
            (0.2, -1.0),
            (-0.3, -2.0),
            (0.0, 0.5),
            (0.1, 0.0),
        ] {
            let list = s_curves(1.0, 3.0, phi0, 3.0 + dy, Some(12.0), (4.0, 5.0));
            assert!(!list.is_empty(), "{phi0} {dy}");
            for s in &list {
                let e = end_of(1.0, 3.0, phi0, s);
                assert!((e.y - (3.0 + dy)).abs() < 1e-3, "{phi0} {dy} {s:?} {e:?}");
                assert!((e.x - 12.0).abs() < 1e-3, "{e:?}");
                assert!(e.heading.abs() < 1e-6);
                assert!(s.pieces.iter().all(|p| p.1 >= 0.0));
            }
            assert!(list.windows(2).all(|w| w[0].cost <= w[1].cost));
        }
        // Without a station: the shortest S onto the line.
        let list = s_curves(0.0, 0.0, 0.0, -0.8, None, (4.0, 4.0));
        let e = end_of(0.0, 0.0, 0.0, &list[0]);
        assert!((e.y + 0.8).abs() < 1e-3 && e.heading.abs() < 1e-6);
        // 2R(1 − cos μ) + m sin μ = 0.8 with x = 2R sin μ + m cos μ + f.
        let (mut lo, mut hi) = (0.0f64, 1.5f64);
        for _ in 0..60 {
            let mu = 0.5 * (lo + hi);
            if 8.0 * (1.0 - mu.cos()) + MIDDLE_STRAIGHT_M * mu.sin() < 0.8 {
                lo = mu;
            } else {
                hi = mu;
            }
        }
        let x = 8.0 * lo.sin() + MIDDLE_STRAIGHT_M * lo.cos() + FINISH_STRAIGHT_M;
        assert!((e.x - x).abs() < 1e-3, "{e:?} {x}");
    }

    #[test]
    fn the_best_s_curve_is_the_first_of_them_all() {
        for (phi0, dy, r) in [
            (0.0, -0.8, (4.0, 4.0)),
            (0.05, -0.3, (4.6, 4.6)),
            (-0.04, -1.2, (4.0, 8.0)),
            (0.0, 0.6, (5.6, 5.6)),
            (0.01, 0.001, (4.0, 4.0)),
        ] {
            let all = s_curves(-3.0, 1.0, phi0, 1.0 + dy, None, r);
            assert_eq!(
                best_s_curve(-3.0, 1.0, phi0, 1.0 + dy, r),
                all.first().cloned()
            );
        }
    }

    #[test]
    fn no_s_curve_for_a_station_behind_or_a_car_across_the_road() {
        assert!(s_curves(5.0, 0.0, 0.0, -2.0, Some(4.0), (4.0, 4.0)).is_empty());
        assert!(s_curves(0.0, 0.0, 1.5, -2.0, Some(20.0), (4.0, 4.0)).is_empty());
    }

    #[test]
    fn forward_entries_land_above_the_goal_line_and_reverse_ones_on_it() {
        let sc = crate::world::embedded("empty").unwrap();
        for name in crate::vehicle::preset_names() {
            let v = crate::vehicle::preset(name).unwrap();
            let fwd = ManeuverPlanner::new(ParkingGoal::new(&sc, &v, false), sc.slot, &v, false);
            let r = fwd.r_min_m;
            let lane = sc.lane_y_m;
            assert!(fwd.landing_y(r, lane) > fwd.goal.center_y + 0.3, "{name}");
            // A smaller S turns less, so its leading end dips less.
            let small = fwd.landing_y(r, fwd.goal.center_y + 0.05);
            assert!(small < fwd.landing_y(r, lane), "{name}: {small}");
            let rev = ManeuverPlanner::new(ParkingGoal::new(&sc, &v, true), sc.slot, &v, true);
            assert!(
                rev.landing_y(1.8 * r, lane) - rev.goal.center_y < 1e-9,
                "{name}"
            );
        }
    }
}
