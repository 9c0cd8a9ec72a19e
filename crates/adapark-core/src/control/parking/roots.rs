//! Roots of the plan: poses from which a way into the slot is known and
//! checked, and the arithmetic of plans (their cost, driving them
//! backwards).

use super::clearance::Clearance;
use super::moves::Segment;
use crate::vehicle::Pose;

/// Cost of a gear change in a plan, metres of driving.
pub const CUSP_COST_M: f64 = 3.0;

/// A pose from which a plan's tail, already checked, leads into the slot.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    /// Rear-axle pose.
    pub pose: Pose,
    /// Cost of the tail, metres.
    pub cost: f64,
    /// The tail, in driving order from `pose`.
    pub tail: Vec<Segment>,
    /// Gear the plan drives on in from `pose` (0: none, the car is parked
    /// there), for the cost of a gear change at the join.
    pub next_gear: f64,
}

impl Root {
    /// True when the tail clears the bodies by `margin_m` (metres) under the
    /// check every plan passes: an escape's runs were made with a coarser
    /// one, so a join through this root asks this before it is kept.
    pub fn tail_clear(&self, clear: &Clearance, margin_m: f64) -> bool {
        self.tail.is_empty()
            || clear
                .segments_clear(self.pose, &self.tail, margin_m)
                .is_some()
    }
}

/// Cost of `segments` with a gear change before them from `gear_before`
/// (0: none) and after them into `gear_after` (0: none), metres.
pub fn segments_cost(segments: &[Segment], gear_before: f64, gear_after: f64) -> f64 {
    let mut cost = 0.0;
    let mut gear = gear_before;
    for s in segments.iter().filter(|s| s.length_m > 1e-9) {
        if gear != 0.0 && s.gear != gear {
            cost += CUSP_COST_M;
        }
        gear = s.gear;
        cost += s.length_m;
    }
    if gear != 0.0 && gear_after != 0.0 && gear != gear_after {
        cost += CUSP_COST_M;
    }
    cost
}

/// Length of the shortest move (a run of segments in one gear, metres) of
/// a join's `segments` driven from a standstill; the last run is not
/// counted when it goes on in `gear_after` (0: none) into what follows.
/// Infinite for no segments.
pub fn shortest_move(segments: &[Segment], gear_after: f64) -> f64 {
    let mut shortest = f64::INFINITY;
    let (mut gear, mut run) = (0.0, 0.0);
    for s in segments.iter().filter(|s| s.length_m > 1e-9) {
        if gear != 0.0 && s.gear != gear {
            shortest = shortest.min(run);
            run = 0.0;
        }
        gear = s.gear;
        run += s.length_m;
    }
    if gear != 0.0 && gear != gear_after {
        shortest = shortest.min(run);
    }
    shortest
}

/// `segments` driven backwards: in reverse order, each in the other gear
/// (the same arcs, so from the end of `segments` they lead to its start).
pub fn reversed(segments: &[Segment]) -> Vec<Segment> {
    segments
        .iter()
        .rev()
        .map(|s| Segment {
            gear: -s.gear,
            ..*s
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(gear: f64, length_m: f64) -> Segment {
        Segment {
            gear,
            curvature: 0.0,
            length_m,
        }
    }

    #[test]
    fn shortest_move_counts_runs_in_one_gear() {
        let s = [
            seg(1.0, 0.02),
            seg(-1.0, 0.5),
            seg(-1.0, 0.3),
            seg(1.0, 0.04),
        ];
        assert_eq!(shortest_move(&s, 0.0), 0.02);
        // The last run goes on into a forward tail: only the first counts.
        assert_eq!(shortest_move(&s[1..], 1.0), 0.8);
        assert_eq!(shortest_move(&s[1..], -1.0), 0.04);
        assert_eq!(shortest_move(&[seg(1.0, 0.0)], 0.0), f64::INFINITY);
        assert_eq!(shortest_move(&[], 1.0), f64::INFINITY);
    }
}
