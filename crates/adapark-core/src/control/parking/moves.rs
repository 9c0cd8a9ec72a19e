//! A planned manoeuvre for the rear axle: moves made of arcs and straights,
//! sampled densely for tracking and collision checks.
//!
//! A [`Path`] is a list of [`Move`]s; within a move the gear is fixed, and
//! between two moves the car stops and changes gear (a gear change in the
//! episode's metrics). Each move holds the rear-axle poses every
//! [`SAMPLE_STEP_M`] along it with the curvature driven there, so that the
//! tracker and the collision check read the same poses.

use crate::vehicle::{drive_with, Pose};

/// Spacing of the samples of a move along the rear axle's path, metres.
pub const SAMPLE_STEP_M: f64 = 0.05;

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

/// A run in one gear, from one standstill to the next.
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
        for seg in segments.iter().filter(|s| s.length_m > 1e-3) {
            let same_gear = moves.last().is_some_and(|m| m.gear == seg.gear);
            if !same_gear {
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
            // The segments of this move: the same gear.
            let gear = segs[first].gear;
            let last = first + segs[first..].iter().take_while(|s| s.gear == gear).count();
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

    /// Direction changes along the path (moves less one).
    pub fn gear_changes(&self) -> usize {
        self.moves.len().saturating_sub(1)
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
        ];
        let path = Path::from_segments(start, &segs);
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
}
