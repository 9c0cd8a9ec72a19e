//! The manoeuvre planner: from wherever the approach left the car, a plan
//! into the slot for this car's footprint, among the bodies the car knows.
//!
//! The plan is searched backwards from the slot, where the room is tight,
//! and joined to the car with Reeds-Shepp words, where the room is open:
//!
//! 1. **Parked poses** ([`ManeuverPlanner::roots`]): the goal at the far end
//!    of the slot and poses up to [`MAX_ROOTS`] − 1 steps of
//!    [`ROOT_STEP_M`] nearer its other end, each costing the distance from
//!    the goal.
//! 2. **Escapes** (after Vorobieva et al. 2015, "Automatic parallel parking
//!    in tiny spots"): from each parked pose the car drives out of the slot
//!    at the planning lock, turning its travel towards the lane; in a tight
//!    slot the moves alternate gear, each as long as the known bodies allow,
//!    until one move can turn the car [`EXIT_TURN_RAD`] out. Poses along
//!    that last arc are exits: driven backwards, the escape from an exit is
//!    the way in.
//! 3. **Joins**: every Reeds-Shepp word from the car to a parked pose or to
//!    an exit, ranked by length plus [`CUSP_COST_M`] a gear change; the
//!    first that clears the known bodies by the margin wins.
//! 4. **Search** ([`super::search`]): when no join is free (a body between
//!    the car and the slot, a pose after a detour), a hybrid A* grows from
//!    the parked poses and exits towards the car, trying a join at its
//!    nodes, until one is free.
//!
//! Arcs are planned at [`PLAN_LOCK`] of the steering limit, so that the
//! tracker keeps some steering to correct with.

use std::collections::BinaryHeap;

use super::clearance::{Clearance, StartCheck};
use super::goal::ParkingGoal;
use super::moves::{Path, Segment};
use super::reeds_shepp;
pub use super::roots::{reversed, segments_cost, shortest_move, Root, CUSP_COST_M};
use super::search;
use crate::vehicle::{drive, Pose, VehicleSpec};
use crate::world::ParkingSlot;

/// Fraction of the steering limit's curvature that plans use.
pub const PLAN_LOCK: f64 = 0.9;
/// Least clearance between a planned footprint and a known body, metres
/// (less for a car with little room at the kerb, or one that starts
/// nearer a body).
pub const PLAN_MARGIN_M: f64 = 0.1;
/// Smallest margin a plan is made with, metres.
pub const MIN_PLAN_MARGIN_M: f64 = 0.01;
/// Spacing of the parked poses along the slot, metres.
pub const ROOT_STEP_M: f64 = 0.35;
/// Parked poses [`ROOT_STEP_M`] apart from the goal; the rest of the slot
/// has them [`FAR_ROOT_STEP_M`] apart.
pub const MAX_ROOTS: usize = 5;
/// Distance of the second row of parked poses from the first, away from
/// the kerb, metres (less in a shallow slot).
pub const SECOND_ROW_M: f64 = 0.25;
/// Least gap between the body and the slot's outer side in the second row,
/// metres.
pub const SLOT_TOP_GAP_M: f64 = 0.08;
/// Cost of each metre of the second row from the first, metres of driving.
const ROW_COST: f64 = 2.0;
/// Spacing of the parked poses beyond the first [`MAX_ROOTS`], metres.
pub const FAR_ROOT_STEP_M: f64 = 1.0;
/// Turns of the lifts from a parked pose: an S towards the lane in the
/// gear out of the slot, ending parallel (radians: 8° to 24°).
pub const LIFT_TURNS_RAD: [f64; 3] = [
    8.0 * std::f64::consts::PI / 180.0,
    16.0 * std::f64::consts::PI / 180.0,
    24.0 * std::f64::consts::PI / 180.0,
];
/// Most moves of an escape from a parked pose.
pub const MAX_ESCAPE_MOVES: usize = 10;
/// Turn out of the slot at which an escape's last arc is out, radians
/// (45°).
pub const EXIT_TURN_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// Turns of the exits along an escape's last arc, radians (15° to 45°).
pub const EXIT_TURNS_RAD: [f64; 5] = [
    15.0 * std::f64::consts::PI / 180.0,
    22.5 * std::f64::consts::PI / 180.0,
    30.0 * std::f64::consts::PI / 180.0,
    37.5 * std::f64::consts::PI / 180.0,
    45.0 * std::f64::consts::PI / 180.0,
];
/// Straights between an exit and the counter-arc that turns the car back
/// parallel to the lane, metres.
pub const OUT_STRAIGHTS_M: [f64; 3] = [0.0, 1.0, 2.5];
/// Shortest move of an escape or a join, metres: a shorter one costs a
/// stop and a turn of the wheels for next to no travel.
pub const MIN_MOVE_M: f64 = 0.05;
/// Joins checked against the bodies before the search starts.
pub const DIRECT_CHECKS: usize = 250;
/// Cheapest Reeds-Shepp words of each root that are candidates.
pub const WORDS_PER_ROOT: usize = 3;
/// Step of the free-run check along an arc, metres.
const RUN_STEP_M: f64 = 0.1;

/// A join waiting to be checked: its cost, the order it was made in (ties),
/// its root and its segments.
#[derive(Debug)]
struct Candidate {
    cost: f64,
    serial: usize,
    root: usize,
    segments: Vec<Segment>,
}

impl PartialEq for Candidate {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}

impl Eq for Candidate {}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // The cheapest first from BinaryHeap, a max-heap; ties by the older.
        other
            .cost
            .total_cmp(&self.cost)
            .then(other.serial.cmp(&self.serial))
    }
}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// A plan: its segments from the start and the path they make.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Rear-axle pose the plan starts from.
    pub start: Pose,
    /// Segments in driving order.
    pub segments: Vec<Segment>,
    /// Cost, metres (length plus [`CUSP_COST_M`] a gear change plus the
    /// parked pose's distance from the goal).
    pub cost: f64,
    /// The sampled path.
    pub path: Path,
}

/// The manoeuvre planner of one car and slot.
#[derive(Debug, Clone)]
pub struct ManeuverPlanner {
    /// The goal.
    pub goal: ParkingGoal,
    /// The slot.
    pub slot: ParkingSlot,
    /// Radius of the planned arcs, metres.
    pub radius_m: f64,
    /// +1 when the lane lies towards +y of the slot, −1 towards −y.
    pub lane_side: f64,
    length_m: f64,
    width_m: f64,
    kerb_gap_m: f64,
}

impl ManeuverPlanner {
    /// The planner for `vehicle` parking at `goal` in `slot`, the lane
    /// at `lane_y_m` (metres).
    pub fn new(goal: ParkingGoal, slot: ParkingSlot, vehicle: &VehicleSpec, lane_y_m: f64) -> Self {
        let kerb_gap_m = goal.center_y - 0.5 * vehicle.width_m - slot.kerb_y_m;
        ManeuverPlanner {
            goal,
            slot,
            radius_m: vehicle.min_turn_radius_m() / PLAN_LOCK,
            lane_side: if lane_y_m >= slot.kerb_y_m { 1.0 } else { -1.0 },
            length_m: vehicle.length_m,
            width_m: vehicle.width_m,
            kerb_gap_m,
        }
    }

    /// The margin plans keep from the bodies, metres: [`PLAN_MARGIN_M`], less
    /// for a car with little room at the kerb (at most 0.4 of its kerb gap:
    /// the rear corner on the kerb side dips towards it by a few centimetres
    /// as the car turns out).
    pub fn margin_m(&self) -> f64 {
        PLAN_MARGIN_M
            .min(0.2 * self.kerb_gap_m)
            .max(MIN_PLAN_MARGIN_M)
    }

    /// True when the body centre of a car whose rear axle is at `pose` is
    /// inside the slot: where the search takes short steps on a fine grid.
    pub fn near_slot(&self, pose: Pose) -> bool {
        self.near_slot_with(pose, pose.heading.sin_cos())
    }

    /// [`near_slot`](Self::near_slot) given the sine and cosine of
    /// `pose.heading`.
    pub fn near_slot_with(&self, pose: Pose, (s, c): (f64, f64)) -> bool {
        let off = self.goal.center_x - self.goal.axle_x;
        let off = off.abs();
        let (x, y) = (pose.x + off * c, pose.y + off * s);
        let top = self.slot.kerb_y_m + self.slot.depth_m;
        let (y0, y1) = if self.lane_side > 0.0 {
            (self.slot.kerb_y_m, top)
        } else {
            (self.slot.kerb_y_m - self.slot.depth_m, self.slot.kerb_y_m)
        };
        x >= self.slot.x_min_m && x <= self.slot.x_max_m && y >= y0 && y <= y1
    }

    /// The parked poses: the goal, then poses [`ROOT_STEP_M`] apart towards
    /// the slot's other end (after [`MAX_ROOTS`] of them, [`FAR_ROOT_STEP_M`]
    /// apart) while the body stays inside it, each that clears the bodies by
    /// `margin_m`.
    pub fn roots(&self, clear: &Clearance, margin_m: f64) -> Vec<Root> {
        let g = self.goal;
        let spare = (self.slot.x_max_m - self.slot.x_min_m - self.length_m).max(0.0);
        let end = super::goal::END_GAP_M.min(0.5 * spare);
        let nearest = self.slot.x_min_m + end + 0.5 * self.length_m;
        let room = (g.center_x - nearest).max(0.0);
        let near = (0..MAX_ROOTS).map(|k| k as f64 * ROOT_STEP_M);
        let far = (1..).map(|k| (MAX_ROOTS - 1) as f64 * ROOT_STEP_M + k as f64 * FAR_ROOT_STEP_M);
        let stations: Vec<f64> = near
            .chain(far)
            .take_while(|d| *d <= room + 1e-9 || *d == 0.0)
            .collect();
        // A second row farther from the kerb, where the slot is deep enough:
        // turning out of the slot swings the rear corner towards the kerb.
        let top = self.slot.depth_m - (g.center_y - self.slot.kerb_y_m) - 0.5 * self.width_m;
        let mut rows = vec![0.0];
        let lift = (top - SLOT_TOP_GAP_M).min(SECOND_ROW_M);
        if lift > 0.02 {
            rows.push(lift * self.lane_side);
        }
        rows.iter()
            .flat_map(|&dy| {
                stations.iter().map(move |&d| Root {
                    pose: Pose {
                        x: g.axle_x - d,
                        y: g.center_y + dy,
                        heading: g.heading,
                    },
                    cost: d + ROW_COST * dy.abs(),
                    tail: Vec::new(),
                    next_gear: 0.0,
                })
            })
            .filter(|r| clear.pose_clear(r.pose, margin_m))
            .collect()
    }

    /// How far (metres, at most `max_m`) the car can drive from `pose` in
    /// `gear` on an arc of `curvature` keeping `margin_m` from the bodies,
    /// checked every [`RUN_STEP_M`] and then to a centimetre at the end.
    fn free_run(
        &self,
        pose: Pose,
        gear: f64,
        curvature: f64,
        max_m: f64,
        clear: &Clearance,
        margin_m: f64,
    ) -> f64 {
        let ok = |d: f64| clear.pose_clear(drive(pose, gear * d, curvature), margin_m);
        let mut free = 0.0;
        while free < max_m {
            let next = (free + RUN_STEP_M).min(max_m);
            if !ok(next) {
                // The last free centimetre before it.
                let mut d = free;
                while d + 0.01 < next && ok(d + 0.01) {
                    d += 0.01;
                }
                return d;
            }
            free = next;
        }
        max_m
    }

    /// The exits of the escape from `root` whose first move outwards is in
    /// `gear`: roots whose tail is the escape driven backwards.
    pub fn escape(&self, root: &Root, gear: f64, clear: &Clearance, margin_m: f64) -> Vec<Root> {
        let kappa = 1.0 / self.radius_m;
        let out = self.lane_side * root.pose.heading.cos().signum() * kappa;
        let mut exits = Vec::new();
        let mut segments: Vec<Segment> = Vec::new();
        let mut pose = root.pose;
        let mut turned = 0.0;
        let mut g = gear;
        for i in 0..MAX_ESCAPE_MOVES {
            let curvature = if g == gear { out } else { -out };
            let max_m = (EXIT_TURN_RAD - turned).max(0.0) / kappa;
            if max_m < MIN_MOVE_M {
                break;
            }
            let free = self.free_run(pose, g, curvature, max_m, clear, margin_m);
            if g == gear {
                // Exits along this arc, each a root, and from each the
                // way on out to parallel with the lane: a straight and the
                // counter-arc (driven backwards: the classic reverse entry).
                for &t in EXIT_TURNS_RAD.iter() {
                    let d = (t - turned) / kappa;
                    if d < MIN_MOVE_M || d > free {
                        continue;
                    }
                    let mut escape = segments.clone();
                    escape.push(Segment {
                        gear: g,
                        curvature,
                        length_m: d,
                    });
                    let exit = drive(pose, g * d, curvature);
                    exits.push(self.root_from(root, exit, &escape));
                    let mut start_check = StartCheck::default();
                    for &straight in OUT_STRAIGHTS_M.iter() {
                        let out_way = [
                            Segment {
                                gear: g,
                                curvature: 0.0,
                                length_m: straight,
                            },
                            Segment {
                                gear: g,
                                curvature: -curvature,
                                length_m: t / kappa,
                            },
                        ];
                        if let Some(Some(end)) =
                            clear.segments_clear_from(exit, &out_way, margin_m, &mut start_check)
                        {
                            let mut all = escape.clone();
                            all.extend(out_way);
                            exits.push(self.root_from(root, end, &all));
                        }
                    }
                }
                if free >= max_m - 1e-9 {
                    break;
                }
            }
            if free < MIN_MOVE_M {
                if i == 0 {
                    // No room this way first: start the other way.
                    g = -g;
                    continue;
                }
                break;
            }
            segments.push(Segment {
                gear: g,
                curvature,
                length_m: free,
            });
            pose = drive(pose, g * free, curvature);
            turned += free * kappa;
            g = -g;
        }
        exits
    }

    /// The root at `pose` reached from `root` by `escape` (driven outwards):
    /// its tail is the escape driven backwards, then `root`'s.
    fn root_from(&self, root: &Root, pose: Pose, escape: &[Segment]) -> Root {
        let tail = reversed(escape);
        Root {
            pose,
            cost: root.cost + segments_cost(&tail, 0.0, root.next_gear),
            next_gear: tail[0].gear,
            tail: tail.into_iter().chain(root.tail.iter().copied()).collect(),
        }
    }

    /// The lifts from `root` in `gear`: an S towards the lane (an arc
    /// turning the travel out by each of [`LIFT_TURNS_RAD`], the opposite arc
    /// back to parallel), each a root whose tail is the S driven backwards.
    pub fn lifts(&self, root: &Root, gear: f64, clear: &Clearance, margin_m: f64) -> Vec<Root> {
        let kappa = 1.0 / self.radius_m;
        let out = self.lane_side * root.pose.heading.cos().signum() * kappa;
        let mut start_check = StartCheck::default();
        LIFT_TURNS_RAD
            .iter()
            .filter_map(|&t| {
                let d = t / kappa;
                let escape = [
                    Segment {
                        gear,
                        curvature: out,
                        length_m: d,
                    },
                    Segment {
                        gear,
                        curvature: -out,
                        length_m: d,
                    },
                ];
                let end =
                    clear.segments_clear_from(root.pose, &escape, margin_m, &mut start_check)??;
                let tail = reversed(&escape);
                Some(Root {
                    pose: end,
                    cost: root.cost + segments_cost(&tail, 0.0, root.next_gear),
                    next_gear: tail[0].gear,
                    tail: tail.into_iter().chain(root.tail.iter().copied()).collect(),
                })
            })
            .collect()
    }

    /// Roots of every kind: the parked poses and the exits of their escapes
    /// (outwards in the gear of the plan's last move first: forward out of
    /// the slot is reversing into it).
    pub fn all_roots(&self, clear: &Clearance, margin_m: f64) -> Vec<Root> {
        let parked = self.roots(clear, margin_m);
        let mut all = parked.clone();
        let mut exits = 0;
        for gear in [1.0, -1.0] {
            for r in &parked {
                // Out of the slot the other way (in forward: nose first)
                // only when no escape the first way exists.
                if gear > 0.0 || exits == 0 {
                    let e = self.escape(r, gear, clear, margin_m);
                    if gear > 0.0 {
                        exits += e.len();
                    }
                    all.extend(e);
                }
                all.extend(self.lifts(r, gear, clear, margin_m));
            }
        }
        all
    }

    /// The cheapest free join among the Reeds-Shepp words from `start` to
    /// each of `roots`, checking at most `checks` of them (cheapest first):
    /// the joined plan's segments and cost.
    pub fn join(
        &self,
        start: Pose,
        roots: &[Root],
        clear: &Clearance,
        margin_m: f64,
        checks: usize,
    ) -> Option<(Vec<Segment>, f64)> {
        // Roots in order of a bound of any join's cost (the root's cost
        // plus the straight-line distance: no path is shorter); a root's
        // words are made only once no candidate waiting is cheaper than
        // its bound, so most roots' words are never made.
        let mut order: Vec<(f64, usize)> = roots
            .iter()
            .enumerate()
            .map(|(i, r)| (r.cost + (start.x - r.pose.x).hypot(start.y - r.pose.y), i))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut waiting: BinaryHeap<Candidate> = BinaryHeap::new();
        // Roots whose tail failed the check.
        let mut refused = vec![false; roots.len()];
        let mut next = 0;
        let mut serial = 0;
        let mut checked = 0;
        while checked < checks {
            while next < order.len() && waiting.peek().is_none_or(|c| order[next].0 <= c.cost) {
                let i = order[next].1;
                let root = &roots[i];
                // The cheapest few of each root, so that no one root's words
                // crowd out the others.
                let mut words: Vec<(f64, Vec<Segment>)> = reeds_shepp::ranked(
                    start,
                    root.pose,
                    self.radius_m,
                    WORDS_PER_ROOT,
                    |segments| segments_cost(segments, 0.0, root.next_gear) + root.cost,
                )
                .into_iter()
                .map(|(cost, w)| (cost, w.segments))
                .collect();
                if (start.x - root.pose.x).hypot(start.y - root.pose.y) < 1e-9
                    && (start.heading - root.pose.heading).abs() < 1e-9
                {
                    words.push((root.cost, Vec::new()));
                    words.sort_by(|a, b| a.0.total_cmp(&b.0));
                }
                for (cost, segments) in words.into_iter().take(WORDS_PER_ROOT) {
                    serial += 1;
                    waiting.push(Candidate {
                        cost,
                        serial,
                        root: i,
                        segments,
                    });
                }
                next += 1;
            }
            let c = waiting.pop()?;
            if refused[c.root] {
                continue;
            }
            checked += 1;
            let gear_after = roots[c.root].next_gear;
            if c.segments.is_empty()
                || (shortest_move(&c.segments, gear_after) >= MIN_MOVE_M
                    && clear.segments_clear(start, &c.segments, margin_m).is_some())
            {
                let root = &roots[c.root];
                if root.tail_clear(clear, margin_m) {
                    let mut all = c.segments;
                    all.extend(root.tail.iter().copied());
                    return Some((all, c.cost));
                }
                refused[c.root] = true;
            }
        }
        None
    }

    /// A plan from the rear-axle pose `start` among the bodies of `clear`,
    /// or `None` when neither a join nor the search finds one.
    pub fn plan(&self, start: Pose, clear: &Clearance) -> Option<Plan> {
        let roots = self.all_roots(clear, self.margin_m());
        self.plan_from(
            start,
            clear,
            &roots,
            &mut search::Tree::default(),
            search::MAX_NODES,
        )
        .0
    }

    /// [`plan`](Self::plan) with the roots [`all_roots`](Self::all_roots)
    /// gave for the same bodies and [`margin_m`](Self::margin_m) (kept
    /// between plans while the bodies known are the same), the search
    /// growing `tree` (kept with the roots: see [`search::Tree`]) by at
    /// most `max_nodes` nodes; with the nodes it expanded.
    pub fn plan_from(
        &self,
        start: Pose,
        clear: &Clearance,
        roots: &[Root],
        tree: &mut search::Tree,
        max_nodes: usize,
    ) -> (Option<Plan>, usize) {
        // A car already nearer a body than the margin plans with what it has.
        let margin = self
            .margin_m()
            .min(clear.distance(start) - 0.005)
            .max(MIN_PLAN_MARGIN_M);
        if roots.is_empty() {
            return (None, 0);
        }
        // The whole plan once more, as it will be driven.
        let checked = |found: Option<(Vec<Segment>, f64)>| {
            found.and_then(|(segments, cost)| {
                let path = Path::from_segments(start, &segments);
                clear.path_clear(&path, margin - 1e-6).then_some(Plan {
                    start,
                    segments,
                    cost,
                    path,
                })
            })
        };
        let mut nodes = 0;
        let mut plan = checked(self.join(start, roots, clear, margin, DIRECT_CHECKS));
        if plan.is_none() {
            let (found, n) = search::search_in(tree, self, start, roots, clear, margin, max_nodes);
            nodes = n;
            plan = checked(found);
        }
        (plan, nodes)
    }
}

impl search::Space for ManeuverPlanner {
    fn radius_m(&self) -> f64 {
        self.radius_m
    }

    fn near_slot(&self, pose: Pose, sin_cos: (f64, f64)) -> bool {
        ManeuverPlanner::near_slot_with(self, pose, sin_cos)
    }

    fn join(
        &self,
        start: Pose,
        roots: &[Root],
        clear: &Clearance,
        margin_m: f64,
        checks: usize,
    ) -> Option<(Vec<Segment>, f64)> {
        ManeuverPlanner::join(self, start, roots, clear, margin_m, checks)
    }
}
