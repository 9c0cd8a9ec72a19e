//! The planner's search for the poses no join reaches: a hybrid A* (after
//! Dolgov, Thrun, Montemerlo & Diebel 2010) grown backwards from the roots
//! (parked poses and exits) towards the car.
//!
//! Each node is a rear-axle pose with a checked way into the slot. It grows
//! by arcs of [`STEP_M`] at the planning lock either way or straight, in
//! either gear, each checked against the known bodies; a cell of
//! [`CELL_M`] × [`CELL_M`] × [`CELL_RAD`] keeps the cheapest node that
//! reached it. The cost is the planner's (metres plus
//! [`CUSP_COST_M`](super::planner::CUSP_COST_M) a gear change), the
//! heuristic the straight-line distance to the car. A node nearer the car
//! than every node that tried before (by [`JOIN_STEP_M`]), and every
//! [`JOIN_EVERY`]-th node, tries the Reeds-Shepp words from the car to it;
//! the first free one ends the search. At most [`MAX_NODES`] nodes.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rustc_hash::FxHashMap;

use super::clearance::Clearance;
use super::moves::Segment;
use super::roots::{reversed, Root, CUSP_COST_M};
use crate::vehicle::{drive, wrap_angle, Pose};

/// Length of one expansion, metres.
pub const STEP_M: f64 = 0.6;
/// Cell side in x and y, metres.
pub const CELL_M: f64 = 0.3;
/// Cell side in heading, radians (7.5°).
pub const CELL_RAD: f64 = 7.5 * std::f64::consts::PI / 180.0;
/// Length of one expansion near the slot (see [`Space::near_slot`]),
/// metres.
pub const SLOT_STEP_M: f64 = 0.2;
/// Cell side in x and y near the slot, metres.
pub const SLOT_CELL_M: f64 = 0.08;
/// Cell side in heading near the slot, radians (2.5°).
pub const SLOT_CELL_RAD: f64 = 2.5 * std::f64::consts::PI / 180.0;
/// Most nodes expanded by a search of the manoeuvre.
pub const MAX_NODES: usize = 10000;
/// Most nodes expanded by a search at the hand-over, while the approach
/// could still go on and try again.
pub const HANDOVER_NODES: usize = 2500;
/// Nodes between two join attempts that are not nearer the car.
pub const JOIN_EVERY: usize = 25;
/// How much nearer the car than every join before a node must be for a
/// join at it, metres.
pub const JOIN_STEP_M: f64 = 0.1;
/// Joins checked against the bodies at a node.
pub const JOIN_CHECKS: usize = 3;
/// Weight of the heuristic (above 1: greedier, faster, not optimal).
pub const HEURISTIC_WEIGHT: f64 = 3.0;

#[derive(Debug, Clone)]
struct Node {
    pose: Pose,
    cost: f64,
    /// Gear of the plan's segment from this pose on (0: none, a root
    /// with no tail).
    gear: f64,
    parent: Option<usize>,
    /// The segment from the parent to this node as the search drove it
    /// (the plan drives it backwards).
    step: Option<Segment>,
    root: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    index: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // The least f first (BinaryHeap is a max-heap); ties by the older.
        other
            .f
            .total_cmp(&self.f)
            .then(other.index.cmp(&self.index))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The cell of `p`, the fine one near the slot (the fourth index tells
/// the two grids apart).
fn cell(p: Pose, near: bool) -> (i32, i32, i32, bool) {
    let (m, r) = if near {
        (SLOT_CELL_M, SLOT_CELL_RAD)
    } else {
        (CELL_M, CELL_RAD)
    };
    (
        (p.x / m).floor() as i32,
        (p.y / m).floor() as i32,
        (wrap_angle(p.heading) / r).floor() as i32,
        near,
    )
}

/// The plan's segments from a node to its root's parked pose.
fn way_in(nodes: &[Node], roots: &[Root], mut i: usize) -> Vec<Segment> {
    let mut out = Vec::new();
    while let Some(step) = nodes[i].step {
        out.extend(reversed(&[step]));
        match nodes[i].parent {
            Some(p) => i = p,
            None => break,
        }
    }
    out.extend(roots[nodes[i].root].tail.iter().copied());
    out
}

/// What the search asks of the planner.
pub trait Space {
    /// Radius of the arcs, metres.
    fn radius_m(&self) -> f64;
    /// True where the search takes short steps on the fine grid.
    fn near_slot(&self, pose: Pose) -> bool;
    /// The cheapest free join from `start` to one of `roots`, checking at
    /// most `checks` words: its segments and cost (metres).
    fn join(
        &self,
        start: Pose,
        roots: &[Root],
        clear: &Clearance,
        margin_m: f64,
        checks: usize,
    ) -> Option<(Vec<Segment>, f64)>;
}

/// A plan from `start` into one of `roots` through the search, with its
/// cost (`None` when none is found within `max_nodes` nodes), and the
/// nodes it expanded.
pub fn search(
    planner: &impl Space,
    start: Pose,
    roots: &[Root],
    clear: &Clearance,
    margin_m: f64,
    max_nodes: usize,
) -> (Option<(Vec<Segment>, f64)>, usize) {
    let kappa = 1.0 / planner.radius_m();
    let h = |p: Pose| HEURISTIC_WEIGHT * (p.x - start.x).hypot(p.y - start.y);
    let mut nodes: Vec<Node> = Vec::new();
    let mut open = BinaryHeap::new();
    let mut best: FxHashMap<(i32, i32, i32, bool), f64> = FxHashMap::default();
    for (i, r) in roots.iter().enumerate() {
        nodes.push(Node {
            pose: r.pose,
            cost: r.cost,
            gear: r.next_gear,
            parent: None,
            step: None,
            root: i,
        });
        open.push(Open {
            f: r.cost + h(r.pose),
            index: nodes.len() - 1,
        });
    }
    let mut expanded = 0;
    let mut nearest = f64::INFINITY;
    // Per root: its tail (an escape made of runs checked every
    // RUN_STEP_M) passes the check the whole plan passes; asked the first
    // time a join would end the search through it.
    let mut tail_ok: Vec<Option<bool>> = vec![None; roots.len()];
    while let Some(Open { index, .. }) = open.pop() {
        let node = nodes[index].clone();
        if tail_ok[node.root] == Some(false) {
            continue;
        }
        let near = planner.near_slot(node.pose);
        let key = cell(node.pose, near);
        if best.get(&key).is_some_and(|&c| c < node.cost - 1e-12) {
            continue;
        }
        if expanded >= max_nodes {
            return (None, expanded);
        }
        expanded += 1;
        // A join where the search has come nearer the car than at any join
        // before (by JOIN_STEP_M), else every JOIN_EVERY-th node.
        let d = (node.pose.x - start.x).hypot(node.pose.y - start.y);
        let nearer = d < nearest - JOIN_STEP_M;
        if node.parent.is_some() && (nearer || expanded % JOIN_EVERY == 0) {
            nearest = nearest.min(d);
            let here = Root {
                pose: node.pose,
                cost: node.cost,
                tail: Vec::new(),
                next_gear: node.gear,
            };
            let joined = planner.join(
                start,
                std::slice::from_ref(&here),
                clear,
                margin_m,
                JOIN_CHECKS,
            );
            if let Some((mut segs, cost)) = joined {
                let root = &roots[node.root];
                let ok =
                    *tail_ok[node.root].get_or_insert_with(|| root.tail_clear(clear, margin_m));
                if ok {
                    segs.extend(way_in(&nodes, roots, index));
                    return (Some((segs, cost)), expanded);
                }
                continue;
            }
        }
        let step_m = if near { SLOT_STEP_M } else { STEP_M };
        for gear in [1.0, -1.0] {
            for curvature in [kappa, 0.0, -kappa] {
                let step = Segment {
                    gear,
                    curvature,
                    length_m: step_m,
                };
                // The plan drives this step backwards, in the other gear.
                let plan_gear = -gear;
                let cost = node.cost
                    + step_m
                    + if node.gear != 0.0 && node.gear != plan_gear {
                        CUSP_COST_M
                    } else {
                        0.0
                    };
                // A cell already reached as cheaply needs no check of the
                // step against the bodies.
                let end = drive(node.pose, gear * step_m, curvature);
                if best
                    .get(&cell(end, planner.near_slot(end)))
                    .is_some_and(|&c| c <= cost)
                {
                    continue;
                }
                let Some(Some(pose)) = clear.segments_clear(node.pose, &[step], margin_m) else {
                    continue;
                };
                let key = cell(pose, planner.near_slot(pose));
                if best.get(&key).is_some_and(|&c| c <= cost) {
                    continue;
                }
                best.insert(key, cost);
                nodes.push(Node {
                    pose,
                    cost,
                    gear: plan_gear,
                    parent: Some(index),
                    step: Some(step),
                    root: node.root,
                });
                open.push(Open {
                    f: cost + h(pose),
                    index: nodes.len() - 1,
                });
            }
        }
    }
    (None, expanded)
}
