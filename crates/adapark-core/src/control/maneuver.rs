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
use super::path::{Path, PathSample, Segment};
use crate::vehicle::{wrap_angle, Pose, VehicleSpec};
use crate::world::{Body, ParkingSlot, World};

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

/// The static bodies of the world that a planned footprint must keep clear
/// of, with the footprint.
#[derive(Debug, Clone)]
pub struct Clearance<'a> {
    bodies: Vec<&'a Body>,
    footprint: Cuboid,
    half: [f64; 2],
    center_offset: f64,
}

impl<'a> Clearance<'a> {
    /// The active, non-moving bodies of `world` against the footprint of
    /// `vehicle`.
    pub fn new(world: &'a World, vehicle: &VehicleSpec) -> Self {
        let half = [0.5 * vehicle.length_m, 0.5 * vehicle.width_m];
        Clearance {
            bodies: world
                .bodies
                .iter()
                .filter(|b| b.active && !b.moving)
                .collect(),
            footprint: Cuboid::new(Vector::new(half[0], half[1])),
            half,
            center_offset: vehicle.center_offset_m(),
        }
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

/// Offsets of an arc of radius `r` from travel heading `a` to `b`
/// (radians): (curvature, length, dx, dy).
fn arc(r: f64, a: f64, b: f64) -> (f64, f64, f64, f64) {
    let turn = b - a;
    if turn.abs() < 1e-12 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let c = turn.signum() / r;
    (
        c,
        r * turn.abs(),
        (b.sin() - a.sin()) / c,
        (a.cos() - b.cos()) / c,
    )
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
    let mut out = Vec::new();
    let phi0 = wrap_angle(phi0);
    let (r1, r2) = r;
    if phi0.abs() > 1.2 || !(r1.is_finite() && r1 > 0.0 && r2.is_finite() && r2 > 0.0) {
        return out;
    }
    let dy = target_y - y0;
    let f_min = if end_x.is_some() {
        FINAL_STRAIGHT_M
    } else {
        FINISH_STRAIGHT_M
    };
    let push = |out: &mut Vec<SCurve>, p: f64, mu: f64, m: f64, f: f64| {
        let (c1, l1, _, _) = arc(r1, phi0, mu);
        let (c2, l2, _, _) = arc(r2, mu, 0.0);
        let turn = r1 * (mu - phi0).abs() + r2 * mu.abs();
        out.push(SCurve {
            pieces: [(0.0, p), (c1, l1), (0.0, m), (c2, l2), (0.0, f)],
            cost: p + l1 + 2.0 * m + l2 + f + 0.5 * turn + (f - f_min).max(0.0),
        });
    };
    if dy.abs() < 0.005 && phi0.abs() < 0.005 {
        if let Some(xe) = end_x {
            if xe >= x0 {
                push(&mut out, xe - x0, 0.0, 0.0, 0.0);
            }
        }
        return out;
    }
    let sign = if dy.abs() >= 0.005 {
        dy.signum()
    } else {
        -phi0.signum()
    };
    let steps = (MU_MAX_RAD / MU_STEP_RAD) as usize;
    let mus: Vec<f64> = (1..=steps).map(|k| sign * k as f64 * MU_STEP_RAD).collect();
    let offsets = |mu: f64| {
        let (_, _, dx1, dy1) = arc(r1, phi0, mu);
        let (_, _, dx2, dy2) = arc(r2, mu, 0.0);
        (dx1 + dx2, dy1 + dy2)
    };
    let (s0, c0) = phi0.sin_cos();
    let (m0, f0) = match end_x {
        Some(_) => (MIDDLE_STRAIGHT_M, FINAL_STRAIGHT_M),
        None => (MIDDLE_STRAIGHT_M, FINISH_STRAIGHT_M),
    };
    // The y left over by an S with the shortest middle straight whose first
    // straight makes up the x (when the end is given).
    let residual = |mu: f64| {
        let (xa, ya) = offsets(mu);
        let (sm, cm) = mu.sin_cos();
        match end_x {
            Some(xe) => {
                let p = (xe - x0 - xa - m0 * cm - f0) / c0;
                p * s0 + ya + m0 * sm - dy
            }
            None => ya + m0 * sm - dy,
        }
    };
    // With a longer middle straight.
    for &mu in &mus {
        let (xa, ya) = offsets(mu);
        let (sm, cm) = mu.sin_cos();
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
                    push(&mut out, p, mu, m, f0);
                }
            }
            None => {
                if sm.abs() < 1e-6 {
                    continue;
                }
                let m = (dy - ya) / sm;
                if m > m0 {
                    push(&mut out, 0.0, mu, m, f0);
                }
            }
        }
    }
    // With the shortest: where the residual changes sign between grid
    // headings.
    for mu in sign_changes(&mus, residual) {
        let (xa, _) = offsets(mu);
        match end_x {
            Some(xe) => {
                let p = (xe - x0 - xa - m0 * mu.cos() - f0) / c0;
                if p >= 0.0 {
                    push(&mut out, p, mu, m0, f0);
                }
            }
            None => push(&mut out, 0.0, mu, m0, f0),
        }
    }
    // With the end given: also the S at once, then straight on to the end.
    if let Some(xe) = end_x {
        let early = |mu: f64| offsets(mu).1 + m0 * mu.sin() - dy;
        for mu in sign_changes(&mus, early) {
            let f = xe - x0 - offsets(mu).0 - m0 * mu.cos();
            if f >= f0 {
                push(&mut out, 0.0, mu, m0, f);
            }
        }
    }
    out.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    out
}

/// The roots of `f` between consecutive points of `grid` where its sign
/// changes, to about 1e-12 of the grid step (bisection).
fn sign_changes(grid: &[f64], f: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut roots = Vec::new();
    for w in grid.windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        let (mut fa, fb) = (f(a), f(b));
        if fa.signum() == fb.signum() {
            continue;
        }
        for _ in 0..40 {
            let mid = 0.5 * (a + b);
            let fm = f(mid);
            if fm.signum() == fa.signum() {
                a = mid;
                fa = fm;
            } else {
                b = mid;
            }
        }
        roots.push(0.5 * (a + b));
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
        executable: &impl Fn(&Path) -> bool,
    ) -> Option<Path> {
        if let Some(p) = self.entry(start, clear, executable) {
            return Some(p);
        }
        // Alongside the slot or past its start: into it against the gear of
        // travel (the classic reverse-in, going forward).
        if let Some(p) = self.finish(start, clear) {
            if self.parks(&p) && executable(&p) {
                return Some(p);
            }
        }
        for back in BACKUP_M {
            let backup = Path::from_segments(
                start,
                &[Segment {
                    gear: -self.travel_gear,
                    curvature: 0.0,
                    length_m: back,
                }],
            );
            if !clear.path_clear(&backup, self.margin_m()) || !executable(&backup) {
                break;
            }
            let Some(from) = backup.end() else { continue };
            if let Some(p) = self.entry(from, clear, executable) {
                return Some(backup.chain(p));
            }
        }
        None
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
    fn entry(
        &self,
        start: Pose,
        clear: &Clearance,
        executable: &impl Fn(&Path) -> bool,
    ) -> Option<Path> {
        let g = self.travel_gear;
        let phi0 = Self::travel(start.heading, g);
        // A finish is costly to look for: at most FINISH_TRIES per entry.
        let mut finishes = 0;
        for (f1, f2) in RADIUS_FACTORS {
            let r = (f1 * self.r_min_m, f2 * self.r_min_m);
            let line = self.landing_y(r.1, start.y);
            let candidates = s_curves(start.x, start.y, phi0, line, Some(self.goal.axle_x), r);
            for s in candidates.iter().take(CHECKS_PER_RADIUS) {
                let path = Path::from_segments(start, &Self::segments(s, g));
                if !clear.path_clear(&path, self.margin_m()) || !executable(&path) {
                    continue;
                }
                if (line - self.goal.center_y).abs() < 1e-9 {
                    return Some(path);
                }
                let end = path.end()?;
                if finishes >= FINISH_TRIES {
                    return None;
                }
                finishes += 1;
                if let Some(finish) = self.finish(end, clear) {
                    if executable(&finish) {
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
        let s = s_curves(-end.x, -end.y, phi0, -target_y, None, r)
            .into_iter()
            .next()?;
        let back = Path::from_segments(end, &Self::segments(&s, g));
        let b = back.end()?;
        let on = self.goal.axle_x - b.x;
        let path = if on > 0.01 {
            back.chain(Path::from_segments(
                b,
                &[Segment {
                    gear: self.travel_gear,
                    curvature: 0.0,
                    length_m: on,
                }],
            ))
        } else {
            back
        };
        clear.path_clear(&path, self.margin_m()).then_some(path)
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
