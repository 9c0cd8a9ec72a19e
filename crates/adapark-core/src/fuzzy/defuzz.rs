//! Defuzzification of the Mamdani aggregate `μ(y) = max_j min(s_j, μ_j(y))`.
//!
//! `s_j` is the firing strength of output term `j` (the largest strength among the rules that
//! conclude `j`) and `μ_j` its membership function. Everything is computed over the output
//! universe only; a result is always inside it.

use serde::{Deserialize, Serialize};

use crate::fuzzy::variable::clamp_to;
use crate::fuzzy::{FuzzyError, LinguisticVariable, MembershipFunction};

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
    /// Centre of gravity `∫y·μ / ∫μ`, exact when every fired output term is a triangle or a
    /// trapezoid: the aggregate is then piecewise linear between the term vertices, the
    /// clip-level corners and the crossings of the clipped terms, and is integrated piece by
    /// piece in closed form. Other shapes fall back to sampling with
    /// [`EXACT_FALLBACK_RESOLUTION`] points.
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
    /// term order; missing entries count as 0, values above 1 as 1), in the output's unit.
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
            Self::CentroidExact => centroid_exact(lo, hi, scratch),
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
    /// Breakpoints of the aggregate (exact centroid only).
    points: Vec<f64>,
}

impl DefuzzScratch {
    /// Empties the buffers so that they never grow during an evaluation with `terms` output terms.
    pub(crate) fn reserve(&mut self, terms: usize) {
        self.active.clear();
        self.active.reserve(terms);
        self.clipped.clear();
        self.clipped.reserve(terms);
        self.points.clear();
        // Both universe ends, four corners per term, at most 3 × 3 piece crossings per pair.
        self.points
            .reserve(2 + 4 * terms + 9 * terms * terms.saturating_sub(1) / 2);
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

    /// Value at `y`; a NaN product at a vertical edge is dropped by `f64::min`.
    #[inline(always)]
    fn value(&self, y: f64) -> f64 {
        ((y - self.a) * self.rise)
            .min((self.d - y) * self.fall)
            .min(self.s)
            .max(0.0)
    }

    /// The three linear pieces `(x0, x1, value at x0, slope)`; vertical ones have `x0 == x1`.
    fn pieces(&self) -> [(f64, f64, f64, f64); 3] {
        [
            (self.a, self.b, 0.0, self.rise),
            (self.b, self.c, self.s, 0.0),
            (self.c, self.d, self.s, -self.fall),
        ]
    }
}

/// Exact centroid of the piecewise-linear aggregate.
fn centroid_exact(lo: f64, hi: f64, scratch: &mut DefuzzScratch) -> Option<f64> {
    let DefuzzScratch {
        active,
        clipped,
        points,
    } = scratch;
    clipped.clear();
    for &(mf, s) in active.iter() {
        let Some(v) = mf.trapezoid_vertices() else {
            return centroid_sampled(lo, hi, EXACT_FALLBACK_RESOLUTION, active);
        };
        // Terms touching the universe in at most one point add no area.
        if v[3] > lo && v[0] < hi {
            clipped.push(Clipped::new(v, s));
        }
    }
    if clipped.is_empty() {
        return None;
    }

    points.clear();
    points.extend([lo, hi]);
    for (i, p) in clipped.iter().enumerate() {
        points.extend([p.a, p.b, p.c, p.d].map(|x| clamp_to(x, lo, hi)));
        for q in &clipped[i + 1..] {
            if p.d <= q.a || q.d <= p.a {
                continue;
            }
            for (px0, px1, py0, pm) in p.pieces() {
                for (qx0, qx1, qy0, qm) in q.pieces() {
                    let (l, r) = (px0.max(qx0), px1.min(qx1));
                    if l >= r || pm == qm {
                        continue;
                    }
                    let gap = (qy0 + qm * (l - qx0)) - (py0 + pm * (l - px0));
                    let x = l + gap / (pm - qm);
                    if l < x && x < r {
                        points.push(clamp_to(x, lo, hi));
                    }
                }
            }
        }
    }
    points.sort_unstable_by(f64::total_cmp);

    // Between consecutive breakpoints the aggregate is linear, so two-point Gauss-Legendre
    // quadrature (exact up to cubics) integrates both μ and y·μ exactly. Sampling inside the
    // interval also sidesteps the jumps at vertical edges.
    const G: f64 = 0.288_675_134_594_812_9; // 1 / (2 √3)
    let envelope = |y: f64| clipped.iter().fold(0.0_f64, |m, t| m.max(t.value(y)));
    let (mut area, mut moment) = (0.0, 0.0);
    for w in points.windows(2) {
        let len = w[1] - w[0];
        if len > 0.0 {
            let mid = 0.5 * (w[0] + w[1]);
            let (y1, y2) = (mid - G * len, mid + G * len);
            let (f1, f2) = (envelope(y1), envelope(y2));
            area += len * (f1 + f2);
            moment += len * (y1 * f1 + y2 * f2);
        }
    }
    (area > 0.0).then(|| moment / area)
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
    let (mut area, mut moment) = (0.0, 0.0);
    for (x0, x1, m0, m1) in segments(lo, hi, resolution, active) {
        let w = x1 - x0;
        // Twice the trapezoid area and six times its first moment.
        area += w * (m0 + m1);
        moment += w * (m0 * (2.0 * x0 + x1) + m1 * (x0 + 2.0 * x1));
    }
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
