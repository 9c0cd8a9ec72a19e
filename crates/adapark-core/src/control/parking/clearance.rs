//! Clearance of a planned footprint from the bodies the plan knows: the
//! check every candidate move passes before the car may drive it.

use super::moves::{Path, PathSample, Segment, SAMPLE_STEP_M};
use crate::vehicle::{drive_with, Pose, VehicleSpec};
use crate::world::{parry_pose, Body, Footprint, World};

/// The static bodies of the world that a planned footprint must keep clear
/// of, with the footprint.
#[derive(Debug, Clone)]
pub struct Clearance<'a> {
    bodies: Vec<&'a Body>,
    /// Bounding boxes of the bodies: x min, y min, x max, y max, metres.
    boxes: Vec<[f64; 4]>,
    footprint: Footprint,
    /// Farthest point of the footprint from the rear axle, metres.
    axle_reach: f64,
}

/// True when the footprint of `vehicle` with its rear axle at `pose` keeps
/// `margin_m` metres from every active body of `world` that `keep` accepts
/// (given the index and the body): [`Clearance::pose_clear`] without
/// gathering the bodies first, for one pose.
pub fn pose_clear_in(
    world: &World,
    vehicle: &VehicleSpec,
    keep: impl Fn(usize, &Body) -> bool,
    pose: Pose,
    margin_m: f64,
) -> bool {
    let footprint = Footprint::of(vehicle);
    let (s, c) = pose.heading.sin_cos();
    let center = footprint.center(pose.x, pose.y, (s, c));
    let at = || parry_pose(center, [c, s]);
    world.bodies.iter().enumerate().all(|(i, body)| {
        !body.active || !keep(i, body) || footprint.keeps(body, center, [c, s], at, margin_m)
    })
}

/// The bounding box of `body` now: x min, y min, x max, y max, metres.
pub fn body_box(body: &Body) -> [f64; 4] {
    body.shape.bounding_box()
}

/// The check of a start pose that [`Clearance::segments_clear_from`] keeps
/// between calls from that pose: per body, the odometer (metres) up to
/// which its clearance there vouches for it, and the least of them; `None`
/// inside when a body is nearer than the margin; empty until asked.
#[derive(Debug, Clone, Default)]
pub struct StartCheck(Option<Option<(Vec<f64>, f64)>>);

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
        Self::among(world, vehicle, |_, b| !b.moving)
    }

    /// The active bodies of `world` that `keep` accepts (given the index
    /// and the body), against the footprint of `vehicle`.
    pub fn among(
        world: &'a World,
        vehicle: &VehicleSpec,
        keep: impl Fn(usize, &Body) -> bool,
    ) -> Self {
        let footprint = Footprint::of(vehicle);
        let [hl, hw] = footprint.half;
        let bodies: Vec<&Body> = world
            .bodies
            .iter()
            .enumerate()
            .filter(|(i, b)| b.active && keep(*i, b))
            .map(|(_, b)| b)
            .collect();
        let boxes = bodies.iter().map(|b| body_box(b)).collect();
        Clearance {
            bodies,
            boxes,
            axle_reach: (vehicle.center_offset_m().abs() + hl).hypot(hw),
            footprint,
        }
    }

    /// These bodies and `extra` too.
    pub fn and(mut self, extra: &'a [Body]) -> Self {
        self.bodies.extend(extra.iter());
        self.boxes.extend(extra.iter().map(body_box));
        self
    }

    /// A lower bound of the distance between the footprint centred at
    /// `center` with axis `axis` and the body of bounding box `b`: the gap
    /// between their bounding boxes, metres.
    fn box_gap(&self, center: [f64; 2], axis: [f64; 2], b: &[f64; 4]) -> f64 {
        let [c, s] = axis;
        let [hl, hw] = self.footprint.half;
        let ex = hl * c.abs() + hw * s.abs();
        let ey = hl * s.abs() + hw * c.abs();
        let gx = (b[0] - center[0] - ex).max(center[0] - ex - b[2]).max(0.0);
        let gy = (b[1] - center[1] - ey).max(center[1] - ey - b[3]).max(0.0);
        (gx * gx + gy * gy).sqrt()
    }

    /// The bodies checked, each with its bounding box.
    fn with_boxes(&self) -> impl Iterator<Item = (&'a Body, &[f64; 4])> {
        self.bodies.iter().copied().zip(&self.boxes)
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
        self.pose_clear_with(pose, pose.heading.sin_cos(), margin_m)
    }

    /// [`pose_clear`](Self::pose_clear) given the sine and cosine of the
    /// pose's heading, `sin_cos`.
    pub fn pose_clear_with(&self, pose: Pose, sin_cos: (f64, f64), margin_m: f64) -> bool {
        self.quick_clear(pose, sin_cos, margin_m)
    }

    /// Distance from the footprint of the car whose rear axle is at `pose`
    /// to the nearest body, metres (infinite with no body).
    pub fn distance(&self, pose: Pose) -> f64 {
        let (s, c) = pose.heading.sin_cos();
        let center = self.footprint.center(pose.x, pose.y, (s, c));
        let fp = parry_pose(center, [c, s]);
        self.bodies
            .iter()
            .map(|body| self.footprint.distance(&fp, body).unwrap_or(0.0))
            .fold(f64::INFINITY, f64::min)
    }

    /// A lower bound of the clearance of the footprint centred at `center`
    /// and axis `axis` (its heading's cosine and sine) from `body`,
    /// metres, when it keeps `margin_m` (the test of
    /// [`pose_clear`](Self::pose_clear)); `None` when it does not. A body
    /// more than [`FAR_M`] beyond the margin by its bounding box is bounded
    /// by that box alone.
    fn body_clearance(
        &self,
        (body, aabb): (&Body, &[f64; 4]),
        center: [f64; 2],
        axis: [f64; 2],
        margin_m: f64,
    ) -> Option<f64> {
        let gap = self.box_gap(center, axis, aabb);
        if gap >= margin_m + FAR_M {
            return Some(gap);
        }
        let bound = self.footprint.lower_bound(body, center, axis);
        if bound >= margin_m {
            return Some(bound.max(gap));
        }
        let fp = parry_pose(center, axis);
        let d = self.footprint.distance(&fp, body).unwrap_or(0.0);
        (d >= margin_m).then_some(d)
    }

    /// [`pose_clear`](Self::pose_clear), the bounding boxes first; `sc` the
    /// sine and cosine of `pose.heading`.
    fn quick_clear(&self, pose: Pose, sc: (f64, f64), margin_m: f64) -> bool {
        self.quick_clear_among(self.with_boxes(), pose, sc, margin_m)
    }

    /// [`quick_clear`](Self::quick_clear) against `bodies` (each with its
    /// bounding box) only: a body whose box is at least `margin_m` from the
    /// footprint's needs no finer test.
    fn quick_clear_among<'b>(
        &self,
        mut bodies: impl Iterator<Item = (&'b Body, &'b [f64; 4])>,
        pose: Pose,
        sc: (f64, f64),
        margin_m: f64,
    ) -> bool {
        let (s, c) = sc;
        let center = self.footprint.center(pose.x, pose.y, (s, c));
        bodies.all(|(body, aabb)| {
            self.box_gap(center, [c, s], aabb) >= margin_m
                || self
                    .body_clearance((body, aabb), center, [c, s], margin_m)
                    .is_some()
        })
    }

    /// At the rear-axle pose `pose`, where the footprint has moved at most
    /// `odometer` metres (any point of it) since the check began: checks
    /// again every body of `bodies` (each with its bounding box) whose entry
    /// of `until` (the odometer up to which its last clearance vouches for
    /// it) is below `wanted`, and returns the least entry, or `None` when a
    /// body is nearer than `margin_m`. `sc` is the sine and cosine of
    /// `pose.heading`.
    #[allow(clippy::too_many_arguments)]
    fn refresh<'b>(
        &self,
        bodies: impl Iterator<Item = (&'b Body, &'b [f64; 4])>,
        pose: Pose,
        sc: (f64, f64),
        margin_m: f64,
        odometer: f64,
        wanted: f64,
        until: &mut [f64],
    ) -> Option<f64> {
        let (s, c) = sc;
        let center = self.footprint.center(pose.x, pose.y, (s, c));
        let mut least = f64::INFINITY;
        for ((body, aabb), u) in bodies.zip(until.iter_mut()) {
            if *u < wanted {
                let d = self.body_clearance((body, aabb), center, [c, s], margin_m)?;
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
        self.segments_clear_from(start, segments, margin_m, &mut StartCheck::default())
    }

    /// [`segments_clear`](Self::segments_clear) keeping the check of the
    /// start pose in `start_check` for the next call from the same `start`
    /// with the same `margin_m` (the search grows several steps from each
    /// node): the same answer, the start's bodies checked once.
    pub fn segments_clear_from(
        &self,
        start: Pose,
        segments: &[Segment],
        margin_m: f64,
        start_check: &mut StartCheck,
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
        let start_sc = start.heading.sin_cos();
        let first = start_check.0.get_or_insert_with(|| {
            let mut until = vec![f64::NEG_INFINITY; self.bodies.len()];
            self.refresh(
                self.with_boxes(),
                start,
                start_sc,
                margin_m,
                0.0,
                0.0,
                &mut until,
            )
            .map(|horizon| (until, horizon))
        });
        let (until0, horizon0) = first.as_ref()?;
        let mut until = until0.clone();
        let mut horizon = *horizon0;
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
                horizon = self.refresh(
                    self.with_boxes(),
                    p,
                    psc,
                    margin_m,
                    at,
                    at + SAMPLE_STEP_M * rate,
                    &mut until,
                )?;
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
        let [hl, hw] = self.footprint.half;
        let reach = self.footprint.center_offset.abs() + hl.hypot(hw) + margin_m;
        let near: Vec<(&Body, &[f64; 4])> = self
            .bodies
            .iter()
            .copied()
            .zip(&self.boxes)
            .filter(|(b, _)| {
                let (c, r) = b.shape.bounding_circle();
                let dx = (lo[0] - c[0]).max(c[0] - hi[0]).max(0.0);
                let dy = (lo[1] - c[1]).max(c[1] - hi[1]).max(0.0);
                dx.hypot(dy) <= r + reach
            })
            .collect();
        if near.is_empty() {
            return true;
        }
        // As in segments_clear: a body's clearance beyond the margin vouches
        // for it until no point of the footprint can have moved that far
        // (the odometer, each sample's distance on from the one before times
        // `1 + |curvature| axle_reach`); a sample that starts a move again
        // (its distance less than the one before) is checked against every
        // body.
        let mut until = vec![f64::NEG_INFINITY; near.len()];
        let mut odometer = 0.0;
        let mut before: Option<&PathSample> = None;
        for sample in samples {
            match before {
                Some(b) if sample.s_m >= b.s_m => {
                    odometer += (sample.s_m - b.s_m) * (1.0 + b.curvature.abs() * self.axle_reach);
                }
                Some(_) => until.fill(f64::NEG_INFINITY),
                None => {}
            }
            before = Some(sample);
            let (pose, sc) = (sample.pose, sample.sin_cos);
            let checked = self.refresh(
                near.iter().copied(),
                pose,
                sc,
                margin_m,
                odometer,
                odometer,
                &mut until,
            );
            if checked.is_none() {
                return false;
            }
        }
        true
    }

    /// True when the whole path keeps `margin_m` metres from every body.
    pub fn path_clear(&self, path: &Path, margin_m: f64) -> bool {
        self.samples_clear(path.samples(), margin_m)
    }
}
