//! A planned manoeuvre for the rear axle: moves made of arcs and straights,
//! sampled densely for tracking and collision checks.
//!
//! A [`Path`] is a list of [`Move`]s; within a move the gear is fixed, and
//! between two moves the car stops: to change gear (a gear change in the
//! episode's metrics) or, in the same gear, to turn the wheels from one
//! lock to the other (see [`one_move`]). Each move holds the rear-axle poses every
//! [`SAMPLE_STEP_M`] along it with the curvature driven there, so that the
//! tracker and the collision check read the same poses.

use crate::vehicle::{drive, drive_with, wrap_angle, Pose};

/// Spacing of the samples of a move along the rear axle's path, metres.
pub const SAMPLE_STEP_M: f64 = 0.05;

/// True when `next` follows `segment` without a stop: in the same gear,
/// and not turning the other way straight after it, both arcs at least
/// [`INFLECTION_STOP_MIN_M`] long (the wheels cannot swing from lock to
/// lock at a point while the car rolls, so the car stops at such an
/// inflection and turns them standing).
pub fn one_move(segment: &Segment, next: &Segment) -> bool {
    segment.gear == next.gear
        && (segment.curvature * next.curvature >= 0.0
            || segment.length_m.min(next.length_m) < INFLECTION_STOP_MIN_M)
}

/// `segments` grouped into the moves [`Path::from_segments`] makes of them
/// (split where [`one_move`] is false), leaving out those shorter than a
/// millimetre as it does.
pub fn by_move(segments: &[Segment]) -> Vec<Vec<Segment>> {
    let mut out: Vec<Vec<Segment>> = Vec::new();
    for s in segments.iter().filter(|s| s.length_m > 1e-3) {
        match out.last_mut() {
            Some(m) if m.last().is_some_and(|l| one_move(l, s)) => m.push(*s),
            _ => out.push(vec![*s]),
        }
    }
    out
}

/// Shortest arcs on either side of an inflection at which the car stops to
/// turn the wheels, metres (over a shorter arc the swing costs little).
pub const INFLECTION_STOP_MIN_M: f64 = 0.1;

/// One piece of a manoeuvre: a straight (curvature 0) or an arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// +1 in forward gear, −1 in reverse.
    pub gear: f64,
    /// Signed curvature of the rear axle's path, 1/metres (positive: the
    /// steering wheel turned left, `tan(δ) / wheelbase`).
    pub curvature: f64,
    /// Distance driven by the rear axle, metres (≥ 0).
    pub length_m: f64,
}

/// A rear-axle pose of a move with the curvature driven there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// Rear-axle pose.
    pub pose: Pose,
    /// Curvature driven from this sample on, 1/metres (positive left).
    pub curvature: f64,
    /// Distance from the move's start, metres.
    pub s_m: f64,
    /// Sine and cosine of the pose's heading, bit for bit as `sin_cos`
    /// gives them (kept for the clearance checks of the path).
    pub sin_cos: (f64, f64),
}

/// A run in one gear from one standstill to the next (see [`one_move`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    /// +1 in forward gear, −1 in reverse.
    pub gear: f64,
    /// Samples from the move's start to its end, [`SAMPLE_STEP_M`] apart
    /// (the last one closer).
    pub samples: Vec<PathSample>,
}

impl Move {
    /// Length of the move, metres.
    pub fn length_m(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.s_m)
    }

    /// The pose where the move ends.
    pub fn end(&self) -> Option<Pose> {
        self.samples.last().map(|s| s.pose)
    }
}

/// A manoeuvre: moves separated by stops and gear changes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Path {
    /// The moves in order.
    pub moves: Vec<Move>,
}

impl Path {
    /// The path driven from `start` through `segments`; consecutive
    /// segments in the same gear form one move, segments shorter than a
    /// millimetre are left out.
    pub fn from_segments(start: Pose, segments: &[Segment]) -> Path {
        let mut moves: Vec<Move> = Vec::new();
        let mut pose = start;
        let mut sc = start.heading.sin_cos();
        let mut previous: Option<&Segment> = None;
        for seg in segments.iter().filter(|s| s.length_m > 1e-3) {
            let same_move = previous.is_some_and(|p| one_move(p, seg));
            previous = Some(seg);
            if !same_move {
                moves.push(Move {
                    gear: seg.gear,
                    samples: vec![PathSample {
                        pose,
                        curvature: seg.curvature,
                        s_m: 0.0,
                        sin_cos: sc,
                    }],
                });
            }
            let Some(mv) = moves.last_mut() else { break };
            let base = mv.samples.last().map_or(0.0, |s| s.s_m);
            if let Some(last) = mv.samples.last_mut() {
                last.curvature = seg.curvature;
            }
            let steps = (seg.length_m / SAMPLE_STEP_M).ceil().max(1.0) as usize;
            mv.samples.reserve(steps);
            let (from, from_sc) = (pose, sc);
            for k in 1..=steps {
                let d = (k as f64 * SAMPLE_STEP_M).min(seg.length_m);
                (pose, sc) = drive_with(from, from_sc, seg.gear * d, seg.curvature);
                mv.samples.push(PathSample {
                    pose,
                    curvature: seg.curvature,
                    s_m: base + d,
                    sin_cos: sc,
                });
            }
        }
        Path { moves }
    }

    /// Visits the poses of the samples that [`from_segments`] makes from
    /// `start` through `segments`, move by move and in order, bit for bit
    /// the same, without making the path: those whose index `i` in a move
    /// of `n` samples `wanted(i, n)` keeps. Stops, returning false, at the
    /// first pose `visit` returns false for; true when none.
    ///
    /// [`from_segments`]: Self::from_segments
    pub fn visit_samples(
        start: Pose,
        segments: &[Segment],
        wanted: impl Fn(usize, usize) -> bool,
        mut visit: impl FnMut(Pose) -> bool,
    ) -> bool {
        let steps = |seg: &Segment| (seg.length_m / SAMPLE_STEP_M).ceil().max(1.0) as usize;
        let segs: Vec<&Segment> = segments.iter().filter(|s| s.length_m > 1e-3).collect();
        let mut pose = start;
        let mut first = 0;
        while first < segs.len() {
            // The segments of this move (see `one_move`).
            let last = first
                + 1
                + segs[first..]
                    .windows(2)
                    .take_while(|w| one_move(w[0], w[1]))
                    .count();
            let n = 1 + segs[first..last].iter().map(|s| steps(s)).sum::<usize>();
            if wanted(0, n) && !visit(pose) {
                return false;
            }
            let mut i = 0;
            for seg in &segs[first..last] {
                let count = steps(seg);
                let (from, sc) = (pose, pose.heading.sin_cos());
                for k in 1..=count {
                    i += 1;
                    let want = wanted(i, n);
                    if !want && k < count {
                        continue;
                    }
                    let d = (k as f64 * SAMPLE_STEP_M).min(seg.length_m);
                    let p = drive_with(from, sc, seg.gear * d, seg.curvature).0;
                    if k == count {
                        pose = p;
                    }
                    if want && !visit(p) {
                        return false;
                    }
                }
            }
            first = last;
        }
        true
    }

    /// The path of these moves one after the other.
    pub fn chain(mut self, next: Path) -> Path {
        for mv in next.moves {
            match self.moves.last_mut() {
                Some(last) if last.gear == mv.gear => {
                    let base = last.length_m();
                    last.samples
                        .extend(mv.samples.into_iter().skip(1).map(|s| PathSample {
                            s_m: base + s.s_m,
                            ..s
                        }));
                }
                _ => self.moves.push(mv),
            }
        }
        self
    }

    /// Where the path ends.
    pub fn end(&self) -> Option<Pose> {
        self.moves.last().and_then(Move::end)
    }

    /// Direction changes along the path.
    pub fn gear_changes(&self) -> usize {
        self.moves
            .windows(2)
            .filter(|w| w[0].gear != w[1].gear)
            .count()
    }

    /// Total length, metres.
    pub fn length_m(&self) -> f64 {
        self.moves.iter().map(Move::length_m).sum()
    }

    /// Every sample of every move, in order.
    pub fn samples(&self) -> impl Iterator<Item = &PathSample> + Clone {
        self.moves.iter().flat_map(|m| m.samples.iter())
    }
}
/// Gauss-Newton steps [`refit`] takes at most.
const REFIT_STEPS: usize = 6;
/// Largest change of a length at which [`refit`] takes its lengths as
/// settled, metres.
const REFIT_SETTLED_M: f64 = 1e-4;
/// Weight [`refit`] gives an error along the end pose's heading against
/// one across it: the slot has room along, little across.
const ALONG_WEIGHT: f64 = 0.1;

/// The segments driven from `start` one after the other, with the pose at
/// the end of each.
fn ends(start: Pose, segments: &[Segment]) -> Vec<Pose> {
    let mut pose = start;
    segments
        .iter()
        .map(|s| {
            pose = drive(pose, s.gear * s.length_m, s.curvature);
            pose
        })
        .collect()
}

/// `segments` (gears and curvatures kept) with their lengths changed as
/// little as possible, in the least-squares sense, so that driven from
/// `start` they end at `end`: across its heading and in heading (counted
/// as its error times `radius_m`) to within `tolerance_m` (metres), or as
/// near as their lengths can bring it once the steps settle; an error
/// along `end`'s heading counts a tenth (the slot has room there). `None`
/// when a length would turn negative or the steps do not settle. This is
/// how a plan's rest is re-anchored where the car really stopped: the
/// error of the move just driven is shared out over the moves to come.
pub fn refit(
    start: Pose,
    segments: &[Segment],
    end: Pose,
    radius_m: f64,
    tolerance_m: f64,
) -> Option<Vec<Segment>> {
    let mut out = segments.to_vec();
    let (sin_end, cos_end) = end.heading.sin_cos();
    for _ in 0..REFIT_STEPS {
        let poses = ends(start, &out);
        let last = *poses.last()?;
        // In the frame of the end pose: along (weighted down), across,
        // heading.
        let (dx, dy) = (last.x - end.x, last.y - end.y);
        let r = [
            ALONG_WEIGHT * (dx * cos_end + dy * sin_end),
            dy * cos_end - dx * sin_end,
            radius_m * wrap_angle(last.heading - end.heading),
        ];
        if r[1].hypot(r[2]) <= tolerance_m {
            return Some(out);
        }
        // d(end)/d(length of segment i): the pose after segment i moves
        // along its heading, and the rest turns with it about that point.
        let jac: Vec<[f64; 3]> = out
            .iter()
            .zip(&poses)
            .map(|(s, p)| {
                let (sin, cos) = p.heading.sin_cos();
                let jx = s.gear * (cos - s.curvature * (last.y - p.y));
                let jy = s.gear * (sin + s.curvature * (last.x - p.x));
                [
                    ALONG_WEIGHT * (jx * cos_end + jy * sin_end),
                    jy * cos_end - jx * sin_end,
                    s.gear * s.curvature * radius_m,
                ]
            })
            .collect();
        // The least change of lengths: Δ = −Jᵀ (J Jᵀ)⁻¹ r.
        let mut a = [[1e-6, 0.0, 0.0], [0.0, 1e-6, 0.0], [0.0, 0.0, 1e-6]];
        for j in &jac {
            for (row, ja) in a.iter_mut().zip(j) {
                for (cell, jb) in row.iter_mut().zip(j) {
                    *cell += ja * jb;
                }
            }
        }
        let w = solve3(a, r)?;
        let mut step = 0.0_f64;
        for (s, j) in out.iter_mut().zip(&jac) {
            let change = j[0] * w[0] + j[1] * w[1] + j[2] * w[2];
            s.length_m -= change;
            step = step.max(change.abs());
            if s.length_m < 0.0 {
                return None;
            }
        }
        // As near as the lengths can bring it.
        if step < REFIT_SETTLED_M {
            return Some(out);
        }
    }
    None
}

/// The solution of `a x = b` for a 3×3 `a` (Cramer's rule); `None` when
/// `a` is singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    if d.abs() < 1e-15 {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for (row, bi) in m.iter_mut().zip(b) {
            row[k] = bi;
        }
        *xk = det(&m) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::advance;
    use crate::vehicle::wrap_angle;

    #[test]
    fn samples_follow_the_segments_and_moves_split_at_gear_changes() {
        let start = Pose {
            x: 1.0,
            y: 2.0,
            heading: 0.3,
        };
        let segs = [
            Segment {
                gear: 1.0,
                curvature: 0.0,
                length_m: 1.0,
            },
            Segment {
                gear: 1.0,
                curvature: -0.25,
                length_m: 2.0,
            },
            Segment {
                gear: -1.0,
                curvature: 0.2,
                length_m: 1.5,
            },
        ];
        let path = Path::from_segments(start, &segs);
        assert_eq!(path.moves.len(), 2);
        assert_eq!(path.gear_changes(), 1);
        assert!((path.length_m() - 4.5).abs() < 1e-9);
        // The end agrees with the vehicle model driving the same arcs.
        let wb = 2.5;
        let mut p = start;
        for s in segs {
            p = advance(p, s.gear, (s.curvature * wb).atan(), wb, s.length_m);
        }
        let end = path.end().unwrap();
        assert!((end.x - p.x).abs() < 1e-9 && (end.y - p.y).abs() < 1e-9);
        assert!(wrap_angle(end.heading - p.heading).abs() < 1e-9);
        let m = &path.moves[0];
        for w in m.samples.windows(2) {
            assert!(w[1].s_m - w[0].s_m <= SAMPLE_STEP_M + 1e-12);
        }
    }

    #[test]
    fn visited_samples_are_those_of_the_path() {
        let start = Pose {
            x: -2.0,
            y: 1.0,
            heading: 3.0,
        };
        let seg = |gear, curvature, length_m| Segment {
            gear,
            curvature,
            length_m,
        };
        let segs = [
            seg(1.0, 0.0, 0.73),
            seg(1.0, 0.3, 1.31),
            seg(1.0, 0.0, 0.0),
            seg(-1.0, -0.2, 0.96),
            seg(-1.0, 0.0, 0.4),
            seg(1.0, 0.25, 0.52),
            // An inflection: a stop, the same gear.
            seg(1.0, -0.25, 0.61),
            // Too short an arc to stop for.
            seg(1.0, 0.25, 0.05),
        ];
        let path = Path::from_segments(start, &segs);
        assert_eq!(path.moves.len(), 4);
        assert_eq!(path.gear_changes(), 2);
        let mut all = vec![];
        assert!(Path::visit_samples(
            start,
            &segs,
            |_, _| true,
            |p| {
                all.push(p);
                true
            }
        ));
        let want: Vec<Pose> = path.samples().map(|s| s.pose).collect();
        assert_eq!(all, want);
        // Every third and the last of each move, and a stop.
        let mut some = vec![];
        Path::visit_samples(
            start,
            &segs,
            |i, n| i % 3 == 0 || i + 1 == n,
            |p| {
                some.push(p);
                true
            },
        );
        let want: Vec<Pose> = path
            .moves
            .iter()
            .flat_map(|m| {
                let n = m.samples.len();
                m.samples
                    .iter()
                    .enumerate()
                    .filter(move |(i, _)| i % 3 == 0 || i + 1 == n)
                    .map(|(_, s)| s.pose)
            })
            .collect();
        assert_eq!(some, want);
        let mut count = 0;
        assert!(!Path::visit_samples(
            start,
            &segs,
            |_, _| true,
            |_| {
                count += 1;
                count < 5
            }
        ));
        assert_eq!(count, 5);
    }

    fn seg(gear: f64, curvature: f64, length_m: f64) -> Segment {
        Segment {
            gear,
            curvature,
            length_m,
        }
    }

    #[test]
    fn the_car_stops_at_an_inflection_between_two_arcs_long_enough() {
        let long = INFLECTION_STOP_MIN_M + 0.05;
        let short = INFLECTION_STOP_MIN_M - 0.05;
        assert!(!one_move(&seg(1.0, 0.2, long), &seg(1.0, -0.2, long)));
        assert!(one_move(&seg(1.0, 0.2, short), &seg(1.0, -0.2, long)));
        assert!(one_move(&seg(1.0, 0.2, long), &seg(1.0, 0.0, long)));
        assert!(one_move(&seg(-1.0, 0.0, long), &seg(-1.0, -0.2, long)));
        assert!(!one_move(&seg(1.0, 0.2, long), &seg(-1.0, 0.2, long)));
    }

    #[test]
    fn a_refitted_rest_ends_where_the_plan_ends() {
        let planned = [
            seg(-1.0, -0.2, 2.1),
            seg(-1.0, 0.0, 0.6),
            seg(-1.0, 0.2, 1.7),
            seg(1.0, -0.2, 0.8),
            seg(-1.0, 0.2, 0.3),
        ];
        let start = Pose {
            x: 3.0,
            y: 4.0,
            heading: 0.1,
        };
        let end = Path::from_segments(start, &planned).end().unwrap();
        // The car stopped 4 cm across and 2° off where the rest starts.
        let off = Pose {
            x: start.x + 0.01,
            y: start.y - 0.04,
            heading: start.heading + 2f64.to_radians(),
        };
        let fitted = refit(off, &planned, end, 5.0, 1e-4).unwrap();
        let got = Path::from_segments(off, &fitted).end().unwrap();
        let (sin, cos) = end.heading.sin_cos();
        let across = (got.y - end.y) * cos - (got.x - end.x) * sin;
        assert!(across.abs() < 1e-4, "{across}");
        assert!(wrap_angle(got.heading - end.heading).abs() < 1e-4 / 5.0);
        // Gears and curvatures kept, lengths changed by centimetres.
        for (f, p) in fitted.iter().zip(&planned) {
            assert_eq!((f.gear, f.curvature), (p.gear, p.curvature));
            assert!((f.length_m - p.length_m).abs() < 0.3, "{fitted:?}");
        }
        // From where the rest starts nothing changes.
        let same = refit(start, &planned, end, 5.0, 1e-4).unwrap();
        assert_eq!(same, planned);
        // Two arcs cannot take up three errors: the nearest they come.
        let two = &planned[3..];
        let two_end = Path::from_segments(start, two).end().unwrap();
        let near = refit(off, two, two_end, 5.0, 1e-6);
        assert!(near.is_some_and(|r| r.iter().all(|s| s.length_m >= 0.0)));
    }
}
