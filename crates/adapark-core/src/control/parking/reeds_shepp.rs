//! Reeds-Shepp paths: every word of arcs at one radius and straights that
//! joins two poses (Reeds & Shepp 1990, "Optimal paths for a car that goes
//! both forwards and backwards", Pacific J. Math. 145(2); the formula set of
//! their section 8 as it is usually restated, with the time-flip and
//! reflection symmetries).
//!
//! Unlike a shortest-path query, [`words`] returns every word that exists
//! between the two poses, so the caller can rank them by its own cost (gear
//! changes weigh more than metres for a driver) and check each against the
//! bodies in turn. Every word is verified by driving it: one whose end
//! misses the goal by more than [`END_TOLERANCE_M`] is dropped, so a word
//! can never lead the car somewhere else.

use std::cell::OnceCell;
use std::f64::consts::PI;

use super::moves::Segment;
use crate::vehicle::{drive, wrap_angle, Pose};

/// Largest miss of a word's end from the goal, metres (radians for the
/// heading) before the word is dropped.
pub const END_TOLERANCE_M: f64 = 1e-6;

const ZERO: f64 = 10.0 * f64::EPSILON;
const HALF_PI: f64 = 0.5 * PI;

/// One letter of a word: left arc, straight, right arc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Letter {
    L,
    S,
    R,
}

use Letter::{L, R, S};

/// The letters of the 18 families (the others follow by time-flip and
/// reflection).
const FAMILIES: [&[Letter]; 18] = [
    &[L, R, L],
    &[R, L, R],
    &[L, R, L, R],
    &[R, L, R, L],
    &[L, R, S, L],
    &[R, L, S, R],
    &[L, S, R, L],
    &[R, S, L, R],
    &[L, R, S, R],
    &[R, L, S, L],
    &[R, S, R, L],
    &[L, S, L, R],
    &[L, S, R],
    &[R, S, L],
    &[L, S, L],
    &[R, S, R],
    &[L, R, S, L, R],
    &[R, L, S, R, L],
];

#[inline]
fn mod2pi(a: f64) -> f64 {
    let v = a.rem_euclid(2.0 * PI);
    if v > PI {
        v - 2.0 * PI
    } else {
        v
    }
}

/// The goal of a base formula (x, y and heading in the start's frame, unit
/// radius): its heading and the two offsets the formulas measure, their
/// lengths and angles made once (most formulas share them) when first
/// asked.
struct Goal {
    phi: f64,
    /// `(x − sin φ, y − 1 + cos φ)`.
    a: (f64, f64),
    /// `(x + sin φ, y − 1 − cos φ)`.
    b: (f64, f64),
    a_len: OnceCell<f64>,
    a_angle: OnceCell<f64>,
    b_len: OnceCell<f64>,
    b_angle: OnceCell<f64>,
}

impl Goal {
    fn new(x: f64, y: f64, phi: f64, (sphi, cphi): (f64, f64)) -> Self {
        Goal {
            phi,
            a: (x - sphi, y - 1.0 + cphi),
            b: (x + sphi, y - 1.0 - cphi),
            a_len: OnceCell::new(),
            a_angle: OnceCell::new(),
            b_len: OnceCell::new(),
            b_angle: OnceCell::new(),
        }
    }

    fn a_len(&self) -> f64 {
        *self.a_len.get_or_init(|| self.a.0.hypot(self.a.1))
    }

    fn a_angle(&self) -> f64 {
        *self.a_angle.get_or_init(|| self.a.1.atan2(self.a.0))
    }

    fn b_len(&self) -> f64 {
        *self.b_len.get_or_init(|| self.b.0.hypot(self.b.1))
    }

    fn b_angle(&self) -> f64 {
        *self.b_angle.get_or_init(|| self.b.1.atan2(self.b.0))
    }
}

fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod2pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 {
        mod2pi(t1 + PI)
    } else {
        mod2pi(t1)
    };
    (tau, mod2pi(tau - u + v - phi))
}

// The base formulas, in the frame of the start with unit radius; each gives
// the signed lengths of its letters (negative: reverse).

fn lp_sp_lp(g: &Goal) -> Option<[f64; 3]> {
    let (u, t, phi) = (g.a_len(), g.a_angle(), g.phi);
    if t >= -ZERO {
        let v = mod2pi(phi - t);
        if v >= -ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

fn lp_sp_rp(g: &Goal) -> Option<[f64; 3]> {
    let phi = g.phi;
    let u1 = g.b_len();
    let u1 = u1 * u1;
    if u1 >= 4.0 {
        let t1 = g.b_angle();
        let u = (u1 - 4.0).sqrt();
        let theta = 2.0f64.atan2(u);
        let t = mod2pi(t1 + theta);
        let v = mod2pi(t - phi);
        if t >= -ZERO && v >= -ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

fn lp_rm_l(g: &Goal) -> Option<[f64; 3]> {
    let phi = g.phi;
    let u1 = g.a_len();
    if u1 <= 4.0 {
        let theta = g.a_angle();
        let u = -2.0 * (0.25 * u1).asin();
        let t = mod2pi(theta + 0.5 * u + PI);
        let v = mod2pi(phi - t + u);
        if t >= -ZERO && u <= ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

fn lp_rup_lum_rm(g: &Goal) -> Option<[f64; 3]> {
    let ((xi, eta), phi) = (g.b, g.phi);
    let rho = 0.25 * (2.0 + g.b_len());
    if rho <= 1.0 {
        let u = rho.acos();
        let (t, v) = tau_omega(u, -u, xi, eta, phi);
        if t >= -ZERO && v <= ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

fn lp_rum_lum_rp(g: &Goal) -> Option<[f64; 3]> {
    let ((xi, eta), phi) = (g.b, g.phi);
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if (0.0..=1.0).contains(&rho) {
        let u = -rho.acos();
        if u >= -HALF_PI {
            let (t, v) = tau_omega(u, u, xi, eta, phi);
            if t >= -ZERO && v >= -ZERO {
                return Some([t, u, v]);
            }
        }
    }
    None
}

fn lp_rm_sm_lm(g: &Goal) -> Option<[f64; 3]> {
    let phi = g.phi;
    let rho = g.a_len();
    if rho >= 2.0 {
        let theta = g.a_angle();
        let r = (rho * rho - 4.0).sqrt();
        let u = 2.0 - r;
        let t = mod2pi(theta + r.atan2(-2.0));
        let v = mod2pi(phi - HALF_PI - t);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

fn lp_rm_sm_rm(g: &Goal) -> Option<[f64; 3]> {
    let ((xi, eta), phi) = (g.b, g.phi);
    let rho = (-eta).hypot(xi);
    if rho >= 2.0 {
        let t = xi.atan2(-eta);
        let u = 2.0 - rho;
        let v = mod2pi(t + HALF_PI - phi);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some([t, u, v]);
        }
    }
    None
}

fn lp_rm_s_lm_rp(g: &Goal) -> Option<[f64; 3]> {
    let ((xi, eta), phi) = (g.b, g.phi);
    let rho = g.b_len();
    if rho >= 2.0 {
        let u = 4.0 - (rho * rho - 4.0).sqrt();
        if u <= ZERO {
            let t = mod2pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
            let v = mod2pi(t - phi);
            if t >= -ZERO && v >= -ZERO {
                return Some([t, u, v]);
            }
        }
    }
    None
}

/// A word in unit-radius lengths: the family (index into `FAMILIES`) and
/// the signed length of each letter.
#[derive(Debug, Clone, Copy)]
struct Word {
    family: usize,
    lengths: [f64; 5],
}

/// A base formula: the signed lengths of its letters to `goal`.
type Base = fn(&Goal) -> Option<[f64; 3]>;

/// Calls `base` for the four symmetric goals `goals`: as given,
/// time-flipped (lengths negated), reflected (left and right swapped) and
/// both.
fn symmetric(
    out: &mut Vec<Word>,
    goals: &[Goal; 4],
    base: Base,
    families: (usize, usize),
    lengths: impl Fn([f64; 3]) -> [f64; 5],
) {
    let neg = |l: [f64; 5]| l.map(|v| -v);
    for (k, goal) in goals.iter().enumerate() {
        if let Some(r) = base(goal) {
            let l = lengths(r);
            out.push(Word {
                family: if k < 2 { families.0 } else { families.1 },
                lengths: if k % 2 == 1 { neg(l) } else { l },
            });
        }
    }
}

/// The four symmetric goals of `(x, y, phi)` (see [`symmetric`]), `sc` the
/// sine and cosine of `phi`.
fn goals(x: f64, y: f64, phi: f64, (s, c): (f64, f64)) -> [Goal; 4] {
    [
        Goal::new(x, y, phi, (s, c)),
        Goal::new(-x, y, -phi, (-s, c)),
        Goal::new(x, -y, -phi, (-s, c)),
        Goal::new(-x, -y, phi, (s, c)),
    ]
}

fn all_words(x: f64, y: f64, phi: f64) -> Vec<Word> {
    let mut out = Vec::with_capacity(48);
    let (s, c) = phi.sin_cos();
    let g = &goals(x, y, phi, (s, c));
    // The goal seen backwards (for the families read from their end).
    let b = &goals(x * c + y * s, x * s - y * c, phi, (s, c));
    // CSC
    symmetric(&mut out, g, lp_sp_lp, (14, 15), |[t, u, v]| {
        [t, u, v, 0.0, 0.0]
    });
    symmetric(&mut out, g, lp_sp_rp, (12, 13), |[t, u, v]| {
        [t, u, v, 0.0, 0.0]
    });
    // CCC
    symmetric(&mut out, g, lp_rm_l, (0, 1), |[t, u, v]| {
        [t, u, v, 0.0, 0.0]
    });
    symmetric(&mut out, b, lp_rm_l, (0, 1), |[t, u, v]| {
        [v, u, t, 0.0, 0.0]
    });
    // CCCC
    symmetric(&mut out, g, lp_rup_lum_rm, (2, 3), |[t, u, v]| {
        [t, u, -u, v, 0.0]
    });
    symmetric(&mut out, g, lp_rum_lum_rp, (2, 3), |[t, u, v]| {
        [t, u, u, v, 0.0]
    });
    // CCSC
    symmetric(&mut out, g, lp_rm_sm_lm, (4, 5), |[t, u, v]| {
        [t, -HALF_PI, u, v, 0.0]
    });
    symmetric(&mut out, g, lp_rm_sm_rm, (8, 9), |[t, u, v]| {
        [t, -HALF_PI, u, v, 0.0]
    });
    symmetric(&mut out, b, lp_rm_sm_lm, (6, 7), |[t, u, v]| {
        [v, u, -HALF_PI, t, 0.0]
    });
    symmetric(&mut out, b, lp_rm_sm_rm, (10, 11), |[t, u, v]| {
        [v, u, -HALF_PI, t, 0.0]
    });
    // CCSCC
    symmetric(&mut out, g, lp_rm_s_lm_rp, (16, 17), |[t, u, v]| {
        [t, -HALF_PI, u, -HALF_PI, v]
    });
    out
}

/// A Reeds-Shepp path in metres: its segments and their total length.
#[derive(Debug, Clone, PartialEq)]
pub struct ReedsShepp {
    /// The path's arcs and straights in order (zero-length letters left
    /// out), arcs at curvature ±1/radius.
    pub segments: Vec<Segment>,
    /// Total length, metres.
    pub length_m: f64,
}

impl ReedsShepp {
    /// Direction changes along the path.
    pub fn gear_changes(&self) -> usize {
        self.segments
            .windows(2)
            .filter(|w| w[0].gear != w[1].gear)
            .count()
    }
}

/// Every Reeds-Shepp word from `start` to `goal` (rear-axle poses) with arcs
/// of `radius_m` metres, each verified to end at `goal`; in no particular
/// order, duplicates possible. Empty for a radius that is not positive and
/// finite.
pub fn words(start: Pose, goal: Pose, radius_m: f64) -> Vec<ReedsShepp> {
    ranked(start, goal, radius_m, usize::MAX, |_| 0.0)
        .into_iter()
        .map(|(_, w)| w)
        .collect()
}

/// The `k` cheapest of [`words`] by `cost` (given a word's segments), each
/// with its cost, cheapest first (ties in the order [`words`] gives them):
/// only the words kept are driven to verify them, so asking for a few is
/// much cheaper than making them all.
pub fn ranked(
    start: Pose,
    goal: Pose,
    radius_m: f64,
    k: usize,
    cost: impl Fn(&[Segment]) -> f64,
) -> Vec<(f64, ReedsShepp)> {
    if !(radius_m.is_finite() && radius_m > 0.0) || k == 0 {
        return Vec::new();
    }
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let (s, c) = start.heading.sin_cos();
    let x = (c * dx + s * dy) / radius_m;
    let y = (-s * dx + c * dy) / radius_m;
    let phi = wrap_angle(goal.heading - start.heading);
    let kappa = 1.0 / radius_m;
    // Every word's segments in a fixed array, with its cost; then the
    // cheapest first (ties in the order made), driven to verify them until
    // `k` are kept.
    let words = all_words(x, y, phi);
    let mut made: Vec<([Segment; 5], usize)> = Vec::with_capacity(words.len());
    let mut order: Vec<(f64, usize)> = Vec::with_capacity(words.len());
    for w in &words {
        let mut segments = [Segment {
            gear: 1.0,
            curvature: 0.0,
            length_m: 0.0,
        }; 5];
        let mut n = 0;
        for (letter, &l) in FAMILIES[w.family].iter().zip(&w.lengths) {
            if l.abs() * radius_m > 1e-9 {
                segments[n] = Segment {
                    gear: l.signum(),
                    curvature: match letter {
                        L => kappa,
                        S => 0.0,
                        R => -kappa,
                    },
                    length_m: l.abs() * radius_m,
                };
                n += 1;
            }
        }
        order.push((cost(&segments[..n]), made.len()));
        made.push((segments, n));
    }
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut out = Vec::with_capacity(k.min(order.len()));
    for (c, i) in order {
        if out.len() >= k {
            break;
        }
        let (segments, n) = &made[i];
        let segments = &segments[..*n];
        let end = segments.iter().fold(start, |p, seg| {
            drive(p, seg.gear * seg.length_m, seg.curvature)
        });
        let miss = (end.x - goal.x).hypot(end.y - goal.y);
        let turn = wrap_angle(end.heading - goal.heading).abs();
        if miss <= END_TOLERANCE_M * (1.0 + radius_m) && turn <= END_TOLERANCE_M {
            out.push((
                c,
                ReedsShepp {
                    length_m: segments.iter().map(|s| s.length_m).sum(),
                    segments: segments.to_vec(),
                },
            ));
        }
    }
    out
}

/// The shortest Reeds-Shepp path from `start` to `goal` with arcs of
/// `radius_m` metres (`None` only for a radius that is not positive and
/// finite).
pub fn shortest(start: Pose, goal: Pose, radius_m: f64) -> Option<ReedsShepp> {
    words(start, goal, radius_m)
        .into_iter()
        .min_by(|a, b| a.length_m.total_cmp(&b.length_m))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: f64, y: f64, heading: f64) -> Pose {
        Pose { x, y, heading }
    }

    #[test]
    fn a_straight_ahead_is_one_straight() {
        let p = shortest(pose(0.0, 0.0, 0.0), pose(5.0, 0.0, 0.0), 4.0).unwrap();
        assert!((p.length_m - 5.0).abs() < 1e-9, "{p:?}");
        assert_eq!(p.segments.len(), 1);
        let back = shortest(pose(0.0, 0.0, 0.0), pose(-3.0, 0.0, 0.0), 4.0).unwrap();
        assert!((back.length_m - 3.0).abs() < 1e-9);
        assert_eq!(back.segments[0].gear, -1.0);
    }

    #[test]
    fn a_quarter_turn_is_one_arc() {
        let r = 4.0;
        let p = shortest(pose(0.0, 0.0, 0.0), pose(r, r, HALF_PI), r).unwrap();
        assert!((p.length_m - HALF_PI * r).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn every_goal_around_has_a_word_and_the_shortest_is_no_longer_than_any_word() {
        let mut rnd = crate::testing::uniform(5);
        for _ in 0..3000 {
            let start = pose(rnd() * 10.0 - 5.0, rnd() * 10.0 - 5.0, (rnd() - 0.5) * 6.0);
            let goal = pose(rnd() * 10.0 - 5.0, rnd() * 10.0 - 5.0, (rnd() - 0.5) * 6.0);
            let r = 2.0 + rnd() * 4.0;
            let all = words(start, goal, r);
            assert!(!all.is_empty(), "{start:?} {goal:?} {r}");
            let best = shortest(start, goal, r).unwrap();
            // The straight-line distance bounds every path from below.
            let d = (goal.x - start.x).hypot(goal.y - start.y);
            assert!(best.length_m >= d - 1e-9);
            assert!(all.iter().all(|w| w.length_m >= best.length_m));
        }
    }

    #[test]
    fn the_path_back_is_as_long_as_the_path_there() {
        let mut rnd = crate::testing::uniform(9);
        for _ in 0..500 {
            let a = pose(rnd() * 8.0, rnd() * 8.0, (rnd() - 0.5) * 6.0);
            let b = pose(rnd() * 8.0, rnd() * 8.0, (rnd() - 0.5) * 6.0);
            let there = shortest(a, b, 3.0).unwrap().length_m;
            let back = shortest(b, a, 3.0).unwrap().length_m;
            assert!((there - back).abs() < 1e-6, "{there} {back}");
        }
    }
}
