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
//! the first free one ends the search. At most [`MAX_NODES`] nodes a
//! search; a [`Tree`] kept between the searches of one episode among the
//! same bodies lets a later search go on where an earlier one stopped.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rustc_hash::FxHashMap;

use super::clearance::{Clearance, StartCheck};
use super::moves::Segment;
use super::roots::{reversed, Root, CUSP_COST_M};
use crate::vehicle::{drive_with, wrap_angle, Pose};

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
/// Most nodes expanded by each search at the hand-over after the first,
/// while the approach could still go on and try again.
pub const HANDOVER_NODES: usize = 2500;
/// Most nodes expanded by the first search at the hand-over: the car is
/// often still where a plan is hard to join (beside the slot's start, at
/// cruise speed), and the next try, a little farther on, goes on growing
/// the same tree (measured: parked shares within half a point on every
/// table of docs/parking.md, 7 % fewer instructions on `episode_cost`).
pub const FIRST_HANDOVER_NODES: usize = 500;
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
    /// True where the search takes short steps on the fine grid (given the
    /// sine and cosine of `pose.heading`).
    fn near_slot(&self, pose: Pose, sin_cos: (f64, f64)) -> bool;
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

/// Expanded nodes nearest a new start that try the Reeds-Shepp words from
/// it when a search goes on in a kept [`Tree`].
pub const RESUME_JOINS: usize = 4;

/// The tree a search grows backwards from the roots, kept for the next
/// search among the same roots and bodies at the same margin: the tree
/// does not depend on the car's pose (only the order of its growth does),
/// so a search from where the car has moved since goes on growing it
/// instead of starting again.
#[derive(Debug, Clone, Default)]
pub struct Tree {
    nodes: Vec<Node>,
    open: BinaryHeap<Open>,
    best: FxHashMap<(i32, i32, i32, bool), f64>,
    /// Per root: its tail (an escape made of runs checked every
    /// RUN_STEP_M) passes the check the whole plan passes; asked the first
    /// time a join would end the search through it.
    tail_ok: Vec<Option<bool>>,
    /// The margin it was grown with, metres, and the number of roots.
    grown_for: Option<(f64, usize)>,
}

impl Tree {
    /// A tree to be grown from `roots` at `margin_m`, ordered for `start`:
    /// this one when it was grown for them (its open nodes reordered),
    /// else a new one. True when it was kept.
    fn prepare(&mut self, roots: &[Root], margin_m: f64, h: impl Fn(Pose) -> f64) -> bool {
        if self.grown_for == Some((margin_m, roots.len())) && !self.nodes.is_empty() {
            let open = std::mem::take(&mut self.open).into_vec();
            self.open = open
                .into_iter()
                .map(|o| Open {
                    f: self.nodes[o.index].cost + h(self.nodes[o.index].pose),
                    index: o.index,
                })
                .collect();
            return true;
        }
        *self = Tree {
            grown_for: Some((margin_m, roots.len())),
            tail_ok: vec![None; roots.len()],
            ..Tree::default()
        };
        for (i, r) in roots.iter().enumerate() {
            self.nodes.push(Node {
                pose: r.pose,
                cost: r.cost,
                gear: r.next_gear,
                parent: None,
                step: None,
                root: i,
            });
            self.open.push(Open {
                f: r.cost + h(r.pose),
                index: self.nodes.len() - 1,
            });
        }
        false
    }
}

/// A join from `start` to node `index` of the tree: `None` when no word
/// reaches it, `Some(None)` when one does but the root's tail fails the
/// check the whole plan passes, else the plan through it (its segments and
/// cost).
#[allow(clippy::too_many_arguments)]
fn join_at(
    planner: &impl Space,
    start: Pose,
    nodes: &[Node],
    roots: &[Root],
    tail_ok: &mut [Option<bool>],
    index: usize,
    clear: &Clearance,
    margin_m: f64,
) -> Option<Option<(Vec<Segment>, f64)>> {
    let node = &nodes[index];
    let here = Root {
        pose: node.pose,
        cost: node.cost,
        tail: Vec::new(),
        next_gear: node.gear,
    };
    let (mut segs, cost) = planner.join(
        start,
        std::slice::from_ref(&here),
        clear,
        margin_m,
        JOIN_CHECKS,
    )?;
    let root = &roots[node.root];
    let ok = *tail_ok[node.root].get_or_insert_with(|| root.tail_clear(clear, margin_m));
    Some(ok.then(|| {
        segs.extend(way_in(nodes, roots, index));
        (segs, cost)
    }))
}

/// A plan from `start` into one of `roots` through the search, with its
/// cost (`None` when none is found within `max_nodes` nodes expanded by
/// this search), and the nodes it expanded; the search grows `tree` on
/// (see [`Tree`]). `clear` must know the same bodies as when `tree` was
/// grown (the caller starts a new tree when they change).
pub fn search_in(
    tree: &mut Tree,
    planner: &impl Space,
    start: Pose,
    roots: &[Root],
    clear: &Clearance,
    margin_m: f64,
    max_nodes: usize,
) -> (Option<(Vec<Segment>, f64)>, usize) {
    let kappa = 1.0 / planner.radius_m();
    let h = |p: Pose| HEURISTIC_WEIGHT * (p.x - start.x).hypot(p.y - start.y);
    let kept = tree.prepare(roots, margin_m, h);
    let Tree {
        nodes,
        open,
        best,
        tail_ok,
        ..
    } = tree;
    let mut expanded = 0;
    let mut nearest = f64::INFINITY;
    // In a kept tree, the nodes nearest the new start try to join it first
    // (they tried only the old start when they were expanded).
    if kept {
        let mut near: Vec<(f64, usize)> = nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| n.parent.is_some())
            .map(|(i, n)| ((n.pose.x - start.x).hypot(n.pose.y - start.y), i))
            .collect();
        let k = RESUME_JOINS.min(near.len());
        if k > 0 {
            near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
            near.truncate(k);
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for &(d, index) in &near {
            nearest = nearest.min(d);
            if tail_ok[nodes[index].root] == Some(false) {
                continue;
            }
            if let Some(Some(plan)) = join_at(
                planner, start, nodes, roots, tail_ok, index, clear, margin_m,
            ) {
                return (Some(plan), expanded);
            }
        }
    }
    while let Some(top) = open.pop() {
        let index = top.index;
        let node = nodes[index].clone();
        if tail_ok[node.root] == Some(false) {
            continue;
        }
        let node_sc = node.pose.heading.sin_cos();
        let near = planner.near_slot(node.pose, node_sc);
        let key = cell(node.pose, near);
        if best.get(&key).is_some_and(|&c| c < node.cost - 1e-12) {
            continue;
        }
        if expanded >= max_nodes {
            // Left for the next search in this tree.
            open.push(top);
            return (None, expanded);
        }
        expanded += 1;
        // A join where the search has come nearer the car than at any join
        // before (by JOIN_STEP_M), else every JOIN_EVERY-th node.
        let d = (node.pose.x - start.x).hypot(node.pose.y - start.y);
        let nearer = d < nearest - JOIN_STEP_M;
        if node.parent.is_some() && (nearer || expanded % JOIN_EVERY == 0) {
            nearest = nearest.min(d);
            match join_at(
                planner, start, nodes, roots, tail_ok, index, clear, margin_m,
            ) {
                Some(Some(plan)) => return (Some(plan), expanded),
                // A join that the root's tail refuses: no growth from here.
                Some(None) => continue,
                None => {}
            }
        }
        let step_m = if near { SLOT_STEP_M } else { STEP_M };
        let mut start_check = StartCheck::default();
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
                // (The check below ends the step at this same pose, bit
                // for bit.)
                let (end, end_sc) = drive_with(node.pose, node_sc, gear * step_m, curvature);
                let key = cell(end, planner.near_slot(end, end_sc));
                if best.get(&key).is_some_and(|&c| c <= cost) {
                    continue;
                }
                let Some(Some(pose)) =
                    clear.segments_clear_from(node.pose, &[step], margin_m, &mut start_check)
                else {
                    continue;
                };
                debug_assert_eq!(pose, end);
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
