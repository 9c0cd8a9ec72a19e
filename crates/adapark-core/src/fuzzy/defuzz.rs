//! Defuzzification of the Mamdani aggregate `μ(y) = max_j min(s_j, μ_j(y))`.
//!
//! `s_j` is the firing strength of output term `j` (the largest strength among the rules that
//! conclude `j`) and `μ_j` its membership function. Everything is computed over the output
//! universe only; a result is always inside it.

use serde::{Deserialize, Serialize};

use crate::fuzzy::variable::clamp_to;
use crate::fuzzy::{FuzzyError, LinguisticVariable, MembershipFunction, Term};

/// Samples used by [`Defuzzifier::CentroidExact`] when a fired output term is not piecewise
/// linear (Gaussian, bell or sigmoid): it then falls back to
/// [`Defuzzifier::CentroidDiscrete`] with this resolution.
pub const EXACT_FALLBACK_RESOLUTION: usize = 10_001;

/// How the aggregated output fuzzy set is turned into a crisp value.
///
/// Serialised with an internal `kind` tag, e.g. `{"kind": "centroid_discrete", "resolution": 2001}`.
/// A `resolution` is the number of evenly spaced samples over the output universe, both ends
/// included (`numpy.linspace(lo, hi, resolution)`), at least 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Defuzzifier {
    /// Centre of gravity `∫y·μ / ∫μ`, exact (up to rounding) when every fired output term is a
    /// triangle or a trapezoid: the aggregate is then piecewise linear, with corners at the term
    /// vertices, the clip-level corners and the crossings of clipped terms, and is integrated in
    /// closed form without sampling. Other shapes fall back to [`Self::CentroidDiscrete`] with
    /// [`EXACT_FALLBACK_RESOLUTION`] samples.
    #[default]
    CentroidExact,
    /// Centre of gravity of the polyline through `resolution` samples of the aggregate,
    /// integrated exactly per segment, like scikit-fuzzy's `defuzz(x, mf, 'centroid')`.
    CentroidDiscrete {
        /// Number of samples, `>= 2`.
        resolution: usize,
    },
    /// Point splitting the area of the sampled polyline in two halves, like scikit-fuzzy's
    /// `defuzz(x, mf, 'bisector')`.
    Bisector {
        /// Number of samples, `>= 2`.
        resolution: usize,
    },
    /// Mean of the sample positions where the sampled aggregate is maximal, like scikit-fuzzy's
    /// `defuzz(x, mf, 'mom')`.
    MeanOfMaximum {
        /// Number of samples, `>= 2`.
        resolution: usize,
    },
}

impl Defuzzifier {
    /// Checks that a sampling resolution is at least 2.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        match *self {
            Self::CentroidExact => Ok(()),
            Self::CentroidDiscrete { resolution }
            | Self::Bisector { resolution }
            | Self::MeanOfMaximum { resolution } => {
                if resolution >= 2 {
                    Ok(())
                } else {
                    Err(FuzzyError::InvalidDefuzzifier {
                        reason: format!("resolution must be at least 2, got {resolution}"),
                    })
                }
            }
        }
    }

    /// Crisp value of the aggregate of `output`'s terms clipped at `strengths` (one per term, in
    /// term order; missing or NaN entries count as 0, values above 1 as 1), in the output's unit.
    ///
    /// `None` when the aggregate has no area inside the output universe (nothing fired). This
    /// allocates small buffers; [`MamdaniSystem::evaluate_scaled`] reuses them instead.
    ///
    /// [`MamdaniSystem::evaluate_scaled`]: crate::fuzzy::MamdaniSystem::evaluate_scaled
    pub fn defuzzify(&self, output: &LinguisticVariable, strengths: &[f64]) -> Option<f64> {
        self.defuzzify_with(output, strengths, &mut DefuzzScratch::default())
    }

    pub(crate) fn defuzzify_with(
        &self,
        output: &LinguisticVariable,
        strengths: &[f64],
        scratch: &mut DefuzzScratch,
    ) -> Option<f64> {
        let (lo, hi) = output.universe;
        if let Self::CentroidExact = self {
            if let Some(y) = centroid_exact(lo, hi, &output.terms, strengths, scratch) {
                return y.map(|y| clamp_to(y, lo, hi));
            }
        }
        scratch.active.clear();
        for (term, &s) in output.terms.iter().zip(strengths) {
            if s > 0.0 {
                scratch.active.push((term.mf, s.min(1.0)));
            }
        }
        if scratch.active.is_empty() {
            return None;
        }
        let y = match *self {
            Self::CentroidExact => {
                centroid_sampled(lo, hi, EXACT_FALLBACK_RESOLUTION, &scratch.active)
            }
            Self::CentroidDiscrete { resolution } => {
                centroid_sampled(lo, hi, resolution, &scratch.active)
            }
            Self::Bisector { resolution } => bisector_sampled(lo, hi, resolution, &scratch.active),
            Self::MeanOfMaximum { resolution } => {
                mean_of_maximum_sampled(lo, hi, resolution, &scratch.active)
            }
        }?;
        Some(clamp_to(y, lo, hi))
    }
}

/// Reusable buffers for defuzzification.
#[derive(Debug, Clone, Default)]
pub(crate) struct DefuzzScratch {
    /// Fired output terms with their clip level in `(0, 1]`.
    active: Vec<(MembershipFunction, f64)>,
    /// The fired terms as clipped trapezoids (exact centroid only).
    clipped: Vec<Clipped>,
    /// Sorted corners of the clipped terms (exact centroid only).
    points: Vec<f64>,
    /// Lines `(value at interval start, slope)` of the terms covering one interval.
    lines: Vec<(f64, f64)>,
}

impl DefuzzScratch {
    /// Empties the buffers so that they never grow during an evaluation with `terms` output terms.
    pub(crate) fn reserve(&mut self, terms: usize) {
        self.active.clear();
        self.active.reserve(terms);
        self.clipped.clear();
        self.clipped.reserve(terms);
        self.points.clear();
        self.points.reserve(2 + 4 * terms);
        self.lines.clear();
        self.lines.reserve(terms);
    }
}

/// `min(s, trap(a, b0, c0, d))` written as the trapezoid with corners `a, b, c, d` and height `s`,
/// where `b = a + s (b0 - a)` and `c = d - s (d - c0)`.
#[derive(Debug, Clone, Copy)]
struct Clipped {
    s: f64,
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    /// Slope of the rising edge, `+inf` when vertical.
    rise: f64,
    /// Minus the slope of the falling edge, `+inf` when vertical.
    fall: f64,
}

impl Clipped {
    fn new([a, b0, c0, d]: [f64; 4], s: f64) -> Self {
        Self {
            s,
            a,
            b: a + s * (b0 - a),
            c: d - s * (d - c0),
            d,
            rise: 1.0 / (b0 - a),
            fall: 1.0 / (d - c0),
        }
    }

    /// Value at `y`; at a vertical edge the NaN product is dropped by `f64::min`.
    #[inline(always)]
    fn value(&self, y: f64) -> f64 {
        ((y - self.a) * self.rise)
            .min((self.d - y) * self.fall)
            .min(self.s)
            .max(0.0)
    }

    /// One-sided limits at `p` and `q` on an interval without corners of this term, where it is
    /// linear. They are read off two interior points, so a vertical edge at `p` or `q` does not
    /// matter and no branch is needed.
    #[inline(always)]
    fn ends_on(&self, p: f64, q: f64) -> (f64, f64) {
        let quarter = 0.25 * (q - p);
        let (f1, f3) = (self.value(p + quarter), self.value(q - quarter));
        let half = 0.5 * (f3 - f1);
        (f1 - half, f3 + half)
    }
}

/// Adds twice the area and six times the first moment of the linear function from `(x0, f0)` to
/// `(x1, f1)`.
#[inline(always)]
fn add_trapezoid(acc: &mut (f64, f64), x0: f64, x1: f64, f0: f64, f1: f64) {
    let w = x1 - x0;
    acc.0 += w * (f0 + f1);
    acc.1 += w * (f0 * (2.0 * x0 + x1) + f1 * (x0 + 2.0 * x1));
}

/// Integrates `pick` (`f64::max` or `f64::min`) of two lines over `[p, q]`, given as their
/// values at both ends.
#[inline]
fn add_two_lines(
    acc: &mut (f64, f64),
    p: f64,
    q: f64,
    (f0, f1): (f64, f64),
    (g0, g1): (f64, f64),
    pick: fn(f64, f64) -> f64,
) {
    let (h0, h1) = (f0 - g0, f1 - g1);
    let (start, stop) = (pick(f0, g0), pick(f1, g1));
    // Split at the crossing if the lines swap order, else at q (an empty second piece).
    let (x, v) = if h0 * h1 < 0.0 {
        let t = h0 / (h0 - h1);
        (p + t * (q - p), f0 + t * (f1 - f0))
    } else {
        (q, stop)
    };
    add_trapezoid(acc, p, x, start, v);
    add_trapezoid(acc, x, q, v, stop);
}

/// Adds the linear function from `(x0, f0)` to `(x1, f1)` restricted to `[lo, hi]`; nothing for
/// an empty or vertical piece.
#[inline]
fn add_piece(acc: &mut (f64, f64), (lo, hi): (f64, f64), x0: f64, x1: f64, f0: f64, f1: f64) {
    if x1 <= x0 {
        return;
    }
    if lo <= x0 && x1 <= hi {
        add_trapezoid(acc, x0, x1, f0, f1);
        return;
    }
    let (l, r) = (x0.max(lo), x1.min(hi));
    if r <= l {
        return;
    }
    let slope = (f1 - f0) / (x1 - x0);
    add_trapezoid(acc, l, r, f0 + slope * (l - x0), f0 + slope * (r - x0));
}

/// Integrates the upper envelope of `lines` (value at `p`, slope) over `[p, q]`: the highest line
/// at `p` (the steepest among equals) holds until the earliest crossing by a steeper line.
fn add_envelope(acc: &mut (f64, f64), p: f64, q: f64, lines: &[(f64, f64)]) {
    let Some(&first) = lines.first() else {
        return;
    };
    let (mut v, mut m) = lines.iter().fold(first, |best, &l| {
        if l.0 > best.0 || (l.0 == best.0 && l.1 > best.1) {
            l
        } else {
            best
        }
    });
    let mut x = p;
    loop {
        // Earliest crossing at or after x by a steeper line (the steepest among equals).
        let mut next: Option<(f64, f64, f64)> = None;
        for &(vj, mj) in lines {
            if mj > m {
                let xc = p + (v - vj) / (mj - m);
                let better = match next {
                    None => true,
                    Some((xn, _, mn)) => xc < xn || (xc == xn && mj > mn),
                };
                if xc >= x && xc < q && better {
                    next = Some((xc, vj, mj));
                }
            }
        }
        let end = next.map_or(q, |n| n.0);
        add_trapezoid(acc, x, end, v + m * (x - p), v + m * (end - p));
        match next {
            Some((xc, vj, mj)) => (x, v, m) = (xc, vj, mj),
            None => break,
        }
    }
}

/// Exact centroid of the piecewise-linear aggregate; `None` (the outer `Option`) when a fired
/// term is not piecewise linear, `Some(None)` when nothing has area inside the universe.
fn centroid_exact(
    lo: f64,
    hi: f64,
    terms: &[Term],
    strengths: &[f64],
    scratch: &mut DefuzzScratch,
) -> Option<Option<f64>> {
    let DefuzzScratch {
        clipped,
        points,
        lines,
        ..
    } = scratch;
    clipped.clear();
    for (term, &s) in terms.iter().zip(strengths) {
        if s > 0.0 {
            let v = term.mf.trapezoid_vertices()?;
            // Terms touching the universe in at most one point add no area.
            if v[3] > lo && v[0] < hi {
                clipped.push(Clipped::new(v, if s < 1.0 { s } else { 1.0 }));
            }
        }
    }
    if clipped.is_empty() {
        return Some(None);
    }
    clipped.sort_unstable_by(|x, y| x.a.total_cmp(&y.a));
    // Sorted by left foot, no point lies in three supports iff each term ends before the next
    // but one starts: the usual fuzzy partition. Feet meaning to coincide may differ by rounding;
    // an overlap of width `slack` changes the integral by at most `slack · s`, a 1e-12 fraction.
    let slack = 1e-12 * (hi - lo);
    let (area, moment) = if clipped.windows(3).all(|w| w[0].d <= w[2].a + slack) {
        chain_integral((lo, hi), clipped)
    } else {
        sweep_integral((lo, hi), clipped, points, lines)
    };
    Some((area > 0.0).then(|| moment / (3.0 * area)))
}

/// Integral of the aggregate when only neighbours (in left-foot order) overlap: pointwise
/// `max(f, g) = f + g - min(f, g)`, so it is `Σ ∫T_i - Σ ∫min(T_i, T_i+1)`, each in closed form.
fn chain_integral(universe: (f64, f64), clipped: &[Clipped]) -> (f64, f64) {
    let mut plus = (0.0, 0.0);
    for t in clipped {
        if universe.0 <= t.a && t.d <= universe.1 {
            // The three pieces of `add_trapezoid` summed by hand: no branch, no division.
            let (a, b, c, d) = (t.a, t.b, t.c, t.d);
            plus.0 += t.s * (d + c - b - a);
            plus.1 +=
                t.s * ((b - a) * (a + 2.0 * b) + 3.0 * (c - b) * (b + c) + (d - c) * (2.0 * c + d));
        } else {
            add_piece(&mut plus, universe, t.a, t.b, 0.0, t.s);
            add_piece(&mut plus, universe, t.b, t.c, t.s, t.s);
            add_piece(&mut plus, universe, t.c, t.d, t.s, 0.0);
        }
    }
    let mut minus = (0.0, 0.0);
    for w in clipped.windows(2) {
        let (t, u) = (&w[0], &w[1]);
        if u.a >= t.d {
            continue;
        }
        if t.b <= u.a && u.c >= t.d {
            // The usual overlap: t only falls and u only rises on it.
            add_min_of_crossing(&mut minus, universe, t, u);
        } else {
            add_min_of_pair(&mut minus, universe, t, u);
        }
    }
    (plus.0 - minus.0, plus.1 - minus.1)
}

/// Adds `∫min(t, u)` over their overlap `[u.a, t.d]` (within the universe) when `t` is
/// non-increasing and `u` non-decreasing there: at most three stretches, each with known pieces.
fn add_min_of_crossing(acc: &mut (f64, f64), (lo, hi): (f64, f64), t: &Clipped, u: &Clipped) {
    let (l, r) = (u.a.max(lo), t.d.min(hi));
    if r <= l {
        return;
    }
    let (ub, tc) = (clamp_to(u.b, l, r), clamp_to(t.c, l, r));
    // Only evaluated on stretches of positive width, where neither edge is vertical.
    let rise = |x: f64| (x - u.a) * u.rise;
    let fall = |x: f64| (t.d - x) * t.fall;
    let (m1, m2) = (ub.min(tc), ub.max(tc));
    // [l, m1]: u rising, t on its plateau.
    if m1 > l {
        add_two_lines(acc, l, m1, (rise(l), rise(m1)), (t.s, t.s), f64::min);
    }
    // [m1, m2]: both on their plateaus, or u rising while t falls.
    if m2 > m1 {
        if ub <= tc {
            let v = t.s.min(u.s);
            add_trapezoid(acc, m1, m2, v, v);
        } else {
            let (f, g) = ((rise(m1), rise(m2)), (fall(m1), fall(m2)));
            add_two_lines(acc, m1, m2, f, g, f64::min);
        }
    }
    // [m2, r]: u on its plateau, t falling.
    if r > m2 {
        add_two_lines(acc, m2, r, (u.s, u.s), (fall(m2), fall(r)), f64::min);
    }
}

/// Adds `∫min(t, u)` over their common support within the universe, interval by interval
/// between the corners of both.
fn add_min_of_pair(acc: &mut (f64, f64), (lo, hi): (f64, f64), t: &Clipped, u: &Clipped) {
    let (l, r) = (t.a.max(u.a).max(lo), t.d.min(u.d).min(hi));
    if r <= l {
        return;
    }
    let mut xs = [l, r, t.a, t.b, t.c, t.d, u.a, u.b, u.c, u.d];
    for x in &mut xs[2..] {
        *x = clamp_to(*x, l, r);
    }
    xs.sort_unstable_by(f64::total_cmp);
    for w in xs.windows(2) {
        let (p, q) = (w[0], w[1]);
        if q > p {
            add_two_lines(acc, p, q, t.ends_on(p, q), u.ends_on(p, q), f64::min);
        }
    }
}

/// Integral of the aggregate for any overlap pattern: between consecutive corners every term is
/// linear, so the aggregate is the upper envelope of the lines of the terms covering that
/// interval, found by sweeping a window over the terms sorted by left foot.
fn sweep_integral(
    (lo, hi): (f64, f64),
    clipped: &[Clipped],
    points: &mut Vec<f64>,
    lines: &mut Vec<(f64, f64)>,
) -> (f64, f64) {
    points.clear();
    points.extend([lo, hi]);
    for t in clipped {
        points.extend(
            [t.a, t.b, t.c, t.d]
                .into_iter()
                .filter(|&x| lo < x && x < hi),
        );
    }
    points.sort_unstable_by(f64::total_cmp);

    let mut acc = (0.0, 0.0);
    // Terms clipped[first..end] may cover the current interval: every term left of `first` has
    // ended, none right of `end` has started.
    let (mut first, mut end) = (0, 0);
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        if q <= p {
            continue;
        }
        while clipped.get(end).is_some_and(|t| t.a < q) {
            end += 1;
        }
        while first < end && clipped.get(first).is_some_and(|t| t.d <= p) {
            first += 1;
        }
        match clipped.get(first..end).unwrap_or_default() {
            [] => {}
            [t] => {
                let (f0, f1) = t.ends_on(p, q);
                add_trapezoid(&mut acc, p, q, f0, f1);
            }
            [t, u] => add_two_lines(&mut acc, p, q, t.ends_on(p, q), u.ends_on(p, q), f64::max),
            window => {
                lines.clear();
                lines.extend(window.iter().map(|t| {
                    let (f0, f1) = t.ends_on(p, q);
                    (f0, (f1 - f0) / (q - p))
                }));
                add_envelope(&mut acc, p, q, lines);
            }
        }
    }
    acc
}

/// `resolution` evenly spaced points over `[lo, hi]`, computed as `numpy.linspace` does.
fn samples(lo: f64, hi: f64, resolution: usize) -> impl Iterator<Item = f64> {
    let step = (hi - lo) / resolution.saturating_sub(1) as f64;
    (0..resolution).map(move |i| {
        if i + 1 == resolution {
            hi
        } else {
            lo + i as f64 * step
        }
    })
}

#[inline]
fn aggregate(y: f64, active: &[(MembershipFunction, f64)]) -> f64 {
    active
        .iter()
        .fold(0.0_f64, |m, (mf, s)| m.max(s.min(mf.degree(y))))
}

/// The sampled aggregate as polyline segments `(x0, x1, μ0, μ1)`.
fn segments(
    lo: f64,
    hi: f64,
    resolution: usize,
    active: &[(MembershipFunction, f64)],
) -> impl Iterator<Item = (f64, f64, f64, f64)> + '_ {
    let mut prev: Option<(f64, f64)> = None;
    samples(lo, hi, resolution).filter_map(move |x| {
        let m = aggregate(x, active);
        let seg = prev.map(|(x0, m0)| (x0, x, m0, m));
        prev = Some((x, m));
        seg
    })
}

fn centroid_sampled(
    lo: f64,
    hi: f64,
    resolution: usize,
    active: &[(MembershipFunction, f64)],
) -> Option<f64> {
    let mut acc = (0.0, 0.0);
    for (x0, x1, m0, m1) in segments(lo, hi, resolution, active) {
        add_trapezoid(&mut acc, x0, x1, m0, m1);
    }
    let (area, moment) = acc;
    (area > 0.0).then(|| moment / (3.0 * area))
}

fn bisector_sampled(
    lo: f64,
    hi: f64,
    resolution: usize,
    active: &[(MembershipFunction, f64)],
) -> Option<f64> {
    let total: f64 = segments(lo, hi, resolution, active)
        .map(|(x0, x1, m0, m1)| 0.5 * (x1 - x0) * (m0 + m1))
        .sum();
    if total <= 0.0 {
        return None;
    }
    let half = 0.5 * total;
    let mut acc = 0.0;
    for (x0, x1, m0, m1) in segments(lo, hi, resolution, active) {
        let w = x1 - x0;
        let seg = 0.5 * w * (m0 + m1);
        if acc + seg >= half {
            // Solve m0·t + slope·t²/2 = rest for t in [0, w], in the cancellation-free form.
            let rest = half - acc;
            if rest <= 0.0 {
                return Some(x0);
            }
            let slope = (m1 - m0) / w;
            let t = 2.0 * rest / (m0 + (m0 * m0 + 2.0 * slope * rest).max(0.0).sqrt());
            return Some(x0 + if t.is_finite() { t.min(w) } else { 0.0 });
        }
        acc += seg;
    }
    Some(hi)
}

fn mean_of_maximum_sampled(
    lo: f64,
    hi: f64,
    resolution: usize,
    active: &[(MembershipFunction, f64)],
) -> Option<f64> {
    let (mut best, mut sum, mut count) = (0.0_f64, 0.0, 0_usize);
    for x in samples(lo, hi, resolution) {
        let m = aggregate(x, active);
        if m > best {
            (best, sum, count) = (m, x, 1);
        } else if m == best && best > 0.0 {
            sum += x;
            count += 1;
        }
    }
    (count > 0).then(|| sum / count as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::Term;

    fn tri(a: f64, b: f64, c: f64) -> MembershipFunction {
        MembershipFunction::Triangle { a, b, c }
    }

    fn trap(a: f64, b: f64, c: f64, d: f64) -> MembershipFunction {
        MembershipFunction::Trapezoid { a, b, c, d }
    }

    fn output(universe: (f64, f64), mfs: &[MembershipFunction]) -> LinguisticVariable {
        LinguisticVariable::new(
            "y",
            universe,
            mfs.iter()
                .enumerate()
                .map(|(i, &mf)| Term::new(format!("t{i}"), mf))
                .collect(),
        )
    }

    const EXACT: Defuzzifier = Defuzzifier::CentroidExact;
    const FINE: Defuzzifier = Defuzzifier::CentroidDiscrete { resolution: 10_001 };

    #[test]
    fn symmetric_shapes_have_central_centroid() {
        let out = output((0.0, 10.0), &[tri(2.0, 5.0, 8.0), trap(1.0, 2.0, 3.0, 4.0)]);
        for s in [0.1, 0.5, 1.0] {
            let y = EXACT.defuzzify(&out, &[s, 0.0]).unwrap();
            assert!((y - 5.0).abs() < 1e-12, "{y}");
            let y = EXACT.defuzzify(&out, &[0.0, s]).unwrap();
            assert!((y - 2.5).abs() < 1e-12, "{y}");
        }
    }

    #[test]
    fn exact_matches_hand_computation() {
        // Right triangle from 0 (degree 1) to 3 (degree 0), vertical left edge: centroid 1.
        let out = output((0.0, 3.0), &[tri(0.0, 0.0, 3.0)]);
        assert!((EXACT.defuzzify(&out, &[1.0]).unwrap() - 1.0).abs() < 1e-12);
        // Two unit squares of heights 1 and 0.5 side by side: (0.5·1 + 1.5·0.5) / 1.5.
        let out = output(
            (0.0, 2.0),
            &[trap(0.0, 0.0, 1.0, 1.0), trap(1.0, 1.0, 2.0, 2.0)],
        );
        let y = EXACT.defuzzify(&out, &[1.0, 0.5]).unwrap();
        assert!((y - 1.25 / 1.5).abs() < 1e-12, "{y}");
        // Only the part inside the universe counts: left half of a symmetric triangle.
        let out = output((0.0, 1.0), &[tri(-1.0, 0.0, 1.0)]);
        let y = EXACT.defuzzify(&out, &[1.0]).unwrap();
        assert!((y - 1.0 / 3.0).abs() < 1e-12, "{y}");
    }

    #[test]
    fn exact_and_fine_discrete_converge() {
        let out = output(
            (-1.0, 1.0),
            &[
                trap(-2.0, -1.0, -0.6, -0.3),
                tri(-0.6, -0.3, 0.0),
                tri(-0.25, 0.05, 0.3),
                tri(0.0, 0.3, 0.6),
                trap(0.3, 0.55, 1.0, 2.0),
            ],
        );
        let cases: [&[f64]; 6] = [
            &[0.3, 0.7, 0.0, 0.0, 0.0],
            &[0.0, 0.2, 0.9, 0.4, 0.0],
            &[0.05, 0.0, 0.0, 0.0, 1.0],
            &[0.8, 0.3, 0.55, 0.3, 0.61],
            &[1.0, 1.0, 1.0, 1.0, 1.0],
            &[0.0, 0.0, 0.123, 0.0, 0.0],
        ];
        for strengths in cases {
            let exact = EXACT.defuzzify(&out, strengths).unwrap();
            let fine = FINE.defuzzify(&out, strengths).unwrap();
            assert!(
                (exact - fine).abs() < 1e-6,
                "{strengths:?}: {exact} vs {fine}"
            );
        }
    }

    #[test]
    fn smooth_terms_fall_back_to_sampling() {
        let out = output(
            (0.0, 4.0),
            &[
                MembershipFunction::Gaussian {
                    mean: 1.0,
                    sigma: 0.5,
                },
                tri(1.0, 3.0, 4.0),
            ],
        );
        let strengths = [0.7, 0.4];
        let exact = EXACT.defuzzify(&out, &strengths).unwrap();
        let fallback = Defuzzifier::CentroidDiscrete {
            resolution: EXACT_FALLBACK_RESOLUTION,
        }
        .defuzzify(&out, &strengths)
        .unwrap();
        assert_eq!(exact, fallback);
    }

    #[test]
    fn nothing_fired_gives_none() {
        let out = output((0.0, 1.0), &[tri(0.0, 0.5, 1.0), tri(2.0, 3.0, 4.0)]);
        for d in [
            EXACT,
            FINE,
            Defuzzifier::Bisector { resolution: 101 },
            Defuzzifier::MeanOfMaximum { resolution: 101 },
        ] {
            assert_eq!(d.defuzzify(&out, &[0.0, 0.0]), None);
            assert_eq!(d.defuzzify(&out, &[]), None);
            // Fired, but entirely outside the universe.
            assert_eq!(d.defuzzify(&out, &[0.0, 1.0]), None);
        }
    }

    #[test]
    fn discrete_centroid_on_grid_aligned_shapes_is_exact() {
        let out = output(
            (0.0, 10.0),
            &[tri(0.0, 2.0, 6.0), trap(6.0, 7.0, 8.0, 10.0)],
        );
        for strengths in [[1.0, 0.0], [0.5, 0.5], [0.25, 1.0]] {
            let exact = EXACT.defuzzify(&out, &strengths).unwrap();
            // Clip crossings at multiples of 0.5 and 0.25 lie on a 0.05 grid.
            let coarse = Defuzzifier::CentroidDiscrete { resolution: 201 }
                .defuzzify(&out, &strengths)
                .unwrap();
            assert!((exact - coarse).abs() < 1e-12, "{exact} vs {coarse}");
        }
    }

    #[test]
    fn bisector_and_mean_of_maximum() {
        let out = output((0.0, 4.0), &[trap(0.0, 1.0, 2.0, 3.0), tri(2.0, 3.0, 4.0)]);
        let bis = Defuzzifier::Bisector { resolution: 401 };
        let mom = Defuzzifier::MeanOfMaximum { resolution: 401 };
        // Symmetric trapezoid: both at its centre.
        assert!((bis.defuzzify(&out, &[1.0, 0.0]).unwrap() - 1.5).abs() < 1e-12);
        assert!((mom.defuzzify(&out, &[1.0, 0.0]).unwrap() - 1.5).abs() < 1e-12);
        // Right triangle area 1/2 from 0 to 1 (vertical right edge): half area at 1/√2.
        let out = output((0.0, 1.0), &[tri(0.0, 1.0, 1.0)]);
        let b = Defuzzifier::Bisector { resolution: 2 };
        assert!((b.defuzzify(&out, &[1.0]).unwrap() - 0.5_f64.sqrt()).abs() < 1e-12);
        let m = Defuzzifier::MeanOfMaximum { resolution: 11 };
        assert_eq!(m.defuzzify(&out, &[1.0]), Some(1.0));
        // Clipped at 0.5: plateau [0.5, 1] sampled at 0.5, 0.6, ..., 1.0.
        assert!((m.defuzzify(&out, &[0.5]).unwrap() - 0.75).abs() < 1e-12);
    }

    /// Deterministic xorshift numbers in `[lo, hi)`.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// Random clipped terms on the universe `[0, 10]`: a fuzzy partition (`nested == false`,
    /// neighbours overlap) or arbitrary overlapping shapes; some edges vertical.
    fn random_clipped(rng: &mut Rng, nested: bool) -> Vec<Clipped> {
        let n = 1 + (rng.next(0.0, 5.0) as usize);
        let step = 10.0 / n as f64;
        let mut terms: Vec<Clipped> = (0..n)
            .map(|i| {
                let centre = if nested {
                    rng.next(-1.0, 11.0)
                } else {
                    step * (i as f64 + rng.next(0.2, 0.8))
                };
                let reach = if nested { 6.0 } else { step };
                let mut v = [
                    centre - rng.next(0.1, 1.0) * reach,
                    centre - rng.next(0.0, 0.3) * step,
                    centre + rng.next(0.0, 0.3) * step,
                    centre + rng.next(0.1, 1.0) * reach,
                ];
                v.sort_unstable_by(f64::total_cmp);
                if rng.next(0.0, 1.0) < 0.2 {
                    v[0] = v[1];
                }
                if rng.next(0.0, 1.0) < 0.2 {
                    v[3] = v[2];
                }
                Clipped::new(v, rng.next(0.01, 1.0).min(1.0))
            })
            .collect();
        terms.sort_unstable_by(|x, y| x.a.total_cmp(&y.a));
        terms
    }

    fn close(x: (f64, f64), y: (f64, f64)) -> bool {
        (x.0 - y.0).abs() <= 1e-11 * x.0.abs().max(1.0)
            && (x.1 - y.1).abs() <= 1e-10 * x.1.abs().max(1.0)
    }

    #[test]
    fn closed_form_paths_agree_with_the_sweep() {
        let universe = (0.0, 10.0);
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut chains, mut crossings) = (0, 0);
        for case in 0..3000 {
            let terms = random_clipped(&mut rng, case % 3 == 0);
            let sweep = sweep_integral(universe, &terms, &mut Vec::new(), &mut Vec::new());
            if terms.windows(3).all(|w| w[0].d <= w[2].a) {
                chains += 1;
                let chain = chain_integral(universe, &terms);
                assert!(close(chain, sweep), "case {case}: {chain:?} vs {sweep:?}");
            }
            for w in terms.windows(2) {
                let (t, u) = (&w[0], &w[1]);
                if u.a < t.d && t.b <= u.a && u.c >= t.d {
                    crossings += 1;
                    let (mut fast, mut general) = ((0.0, 0.0), (0.0, 0.0));
                    add_min_of_crossing(&mut fast, universe, t, u);
                    add_min_of_pair(&mut general, universe, t, u);
                    assert!(close(fast, general), "case {case}: {fast:?} vs {general:?}");
                }
            }
        }
        // Both shortcuts were exercised.
        assert!(chains > 1000 && crossings > 500, "{chains} {crossings}");
    }

    #[test]
    fn exact_matches_fine_sampling_on_random_shapes() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for case in 0..200 {
            let clipped = random_clipped(&mut rng, case % 2 == 0);
            let out = output(
                (0.0, 10.0),
                &clipped
                    .iter()
                    .map(|t| trap(t.a, t.a + 1.0 / t.rise, t.d - 1.0 / t.fall, t.d))
                    .collect::<Vec<_>>(),
            );
            let strengths: Vec<f64> = clipped.iter().map(|t| t.s).collect();
            let (Some(exact), Some(fine)) = (
                EXACT.defuzzify(&out, &strengths),
                Defuzzifier::CentroidDiscrete { resolution: 20_001 }.defuzzify(&out, &strengths),
            ) else {
                continue;
            };
            // Vertical edges make sampling O(h) accurate, h = 5e-4.
            assert!(
                (exact - fine).abs() < 2e-3,
                "case {case}: {exact} vs {fine}"
            );
        }
    }

    #[test]
    fn validation_and_serde() {
        assert!(Defuzzifier::CentroidDiscrete { resolution: 1 }
            .validate()
            .is_err());
        assert!(Defuzzifier::Bisector { resolution: 0 }.validate().is_err());
        Defuzzifier::MeanOfMaximum { resolution: 2 }
            .validate()
            .unwrap();
        EXACT.validate().unwrap();
        assert_eq!(
            serde_json::to_string(&Defuzzifier::CentroidDiscrete { resolution: 2001 }).unwrap(),
            r#"{"kind":"centroid_discrete","resolution":2001}"#
        );
        let d: Defuzzifier = serde_json::from_str(r#"{"kind":"centroid_exact"}"#).unwrap();
        assert_eq!(d, EXACT);
    }
}
