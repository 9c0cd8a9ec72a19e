//! Vehicle-adapted membership radii R1 and R2 (under eqs. (2)-(7)), factor
//! bounds (eq. (8)) and the potential-field update of the factors (eq. (12)).

use serde::{Deserialize, Serialize};

/// How R2, the radius of the front group's memberships, is computed.
///
/// The paper prints R2 with the same formula as R1; whether that is
/// intended is unclear, so both readings are available.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum R2Reading {
    /// R2 = ½·√(L² + W²) − W/2, as printed (the default).
    #[default]
    AsPrinted,
    /// R2' = ½·√(L² + W²) − L/2, the front clearance of the circumscribed
    /// circle.
    FrontClearance,
}

/// R1 = ½·√(L² + W²) − W/2 (printed under eq. (4)), metres, for length and width in metres:
/// the circumscribed circle's radius less half the width.
#[inline]
pub fn r1(length_m: f64, width_m: f64) -> f64 {
    0.5 * length_m.hypot(width_m) - 0.5 * width_m
}

/// R2 under the chosen reading (printed under eq. (7)), metres.
#[inline]
pub fn r2(length_m: f64, width_m: f64, reading: R2Reading) -> f64 {
    match reading {
        R2Reading::AsPrinted => r1(length_m, width_m),
        R2Reading::FrontClearance => 0.5 * length_m.hypot(width_m) - 0.5 * length_m,
    }
}

/// Bounds of every factor, W/(2L) ≤ Ki ≤ L/W, dimensionless: eq. (8).
#[inline]
pub fn k_bounds(length_m: f64, width_m: f64) -> (f64, f64) {
    (width_m / (2.0 * length_m), length_m / width_m)
}

/// The adaptive dimension factors K1, K2, K3 of the left, front and right
/// groups, kept within eq. (8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveFactors {
    /// Current K1, K2, K3 (dimensionless).
    pub k: [f64; 3],
    /// Lower bound W/(2L).
    pub lower: f64,
    /// Upper bound L/W.
    pub upper: f64,
}

impl AdaptiveFactors {
    /// Factors for a car of `length_m` × `width_m` starting at `initial`
    /// (clamped into the bounds).
    pub fn new(length_m: f64, width_m: f64, initial: [f64; 3]) -> Self {
        let (lower, upper) = k_bounds(length_m, width_m);
        AdaptiveFactors {
            k: initial.map(|k| k.clamp(lower, upper)),
            lower,
            upper,
        }
    }

    /// ΔKi of eq. (12) for the group distances `d` (metres), learning rates
    /// `eta` (square metres, so that ΔK is dimensionless) and safe distances
    /// `safe` (metres):
    /// ΔKi = −(ηi/2)(1/di − 1/dis)² when di > dis (far: shrink),
    /// ΔKi = +(ηi/2)(1/di − 1/dis)² when di < dis (too close: grow).
    /// Distances are floored at 1 cm so that the term stays finite.
    #[inline]
    pub fn eq12_delta(d: [f64; 3], eta: [f64; 3], safe: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for i in 0..3 {
            let di = d[i].max(0.01);
            let term = 0.5 * eta[i] * (1.0 / di - 1.0 / safe[i]).powi(2);
            out[i] = if di > safe[i] {
                -term
            } else if di < safe[i] {
                term
            } else {
                0.0
            };
        }
        out
    }

    /// Adds `delta` and clamps into the bounds of eq. (8).
    #[inline]
    pub fn apply(&mut self, delta: [f64; 3]) {
        for (k, d) in self.k.iter_mut().zip(delta) {
            *k = (*k + d).clamp(self.lower, self.upper);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radii_of_the_paper_cars() {
        // i20: ½·√(3.996² + 1.734²) − 0.867
        let r = r1(3.996, 1.734);
        assert!((r - (0.5 * (3.996f64.powi(2) + 1.734f64.powi(2)).sqrt() - 0.867)).abs() < 1e-12);
        assert!((r - 1.3111).abs() < 1e-3);
        assert!((r1(5.2, 2.22) - 1.7171).abs() < 1e-3);
        assert_eq!(r2(5.2, 2.22, R2Reading::AsPrinted), r1(5.2, 2.22));
        assert!((r2(3.996, 1.734, R2Reading::FrontClearance) - 0.1801).abs() < 1e-3);
    }

    #[test]
    fn bounds_and_update_signs() {
        let (lo, hi) = k_bounds(5.2, 2.22);
        assert!((lo - 2.22 / 10.4).abs() < 1e-12 && (hi - 5.2 / 2.22).abs() < 1e-12);
        let d = AdaptiveFactors::eq12_delta([2.0, 0.5, 0.5], [0.1; 3], [0.5, 1.0, 0.5]);
        assert!(d[0] < 0.0, "far shrinks");
        assert!(d[1] > 0.0, "too close grows");
        assert_eq!(d[2], 0.0, "at the safe distance nothing changes");
        assert!((d[1] - 0.05 * (2.0f64 - 1.0).powi(2)).abs() < 1e-12);
        let mut f = AdaptiveFactors::new(5.2, 2.22, [10.0, 1.0, -3.0]);
        assert_eq!(f.k, [hi, 1.0, lo]);
        f.apply([1e9, -1e9, 0.0]);
        assert_eq!(f.k, [hi, lo, lo]);
        let zero = AdaptiveFactors::eq12_delta([0.0; 3], [0.0; 3], [0.5, 1.0, 0.5]);
        assert!(zero.iter().all(|v| v.is_finite()));
    }
}
