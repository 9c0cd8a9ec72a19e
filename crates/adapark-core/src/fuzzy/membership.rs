//! Membership functions: shapes mapping a crisp value to a degree in `[0, 1]`.

use serde::{Deserialize, Serialize};

use crate::fuzzy::FuzzyError;

/// A membership function over a universe of discourse.
///
/// Every location and width parameter is in the same unit as the universe of the variable the
/// function belongs to. Serialised with an internal `kind` tag, e.g.
/// `{"kind": "trapezoid", "a": -1.0, "b": 0.0, "c": 0.75, "d": 1.0}`.
///
/// Triangles and trapezoids follow scikit-fuzzy's `trimf`/`trapmf`: linear edges, and an edge of
/// zero width (`a == b` or `c == d`) is vertical, with degree 1 at the edge itself and 0 beyond it.
/// A shoulder that should stay at 1 up to the end of the universe is written with its outer
/// vertices outside the universe, e.g. the left shoulder `trap(-R, 0, 0.75R, R)` on `[0, R]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MembershipFunction {
    /// Rises linearly from 0 at `a` to 1 at `b`, falls linearly back to 0 at `c`.
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Rises from 0 at `a` to 1 at `b`, stays at 1 up to `c`, falls back to 0 at `d`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left end of the plateau.
        b: f64,
        /// Right end of the plateau.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// `exp(-(x - mean)² / (2 sigma²))`.
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation, `> 0`.
        sigma: f64,
    },
    /// Generalised bell `1 / (1 + |(x - c) / a|^(2b))`, as scikit-fuzzy's `gbellmf`.
    GeneralizedBell {
        /// Half width at degree 0.5, `> 0`.
        a: f64,
        /// Slope exponent (dimensionless), `> 0`.
        b: f64,
        /// Centre.
        c: f64,
    },
    /// Logistic `1 / (1 + exp(-gain (x - center)))`; increasing for `gain > 0`.
    Sigmoid {
        /// Steepness, per unit of the universe; nonzero.
        gain: f64,
        /// Point where the degree is 0.5.
        center: f64,
    },
}

impl MembershipFunction {
    /// Degree of membership of `x`, always within `[0, 1]`; a NaN `x` has degree 0.
    ///
    /// Expects parameters that pass [`validate`](Self::validate); other parameters give an
    /// unspecified value in `[0, 1]`, never a panic.
    #[inline]
    pub fn degree(&self, x: f64) -> f64 {
        let v = match *self {
            Self::Triangle { a, b, c } => linear_edges(x, a, b, b, c),
            Self::Trapezoid { a, b, c, d } => linear_edges(x, a, b, c, d),
            Self::Gaussian { mean, sigma } => {
                let z = (x - mean) / sigma;
                (-0.5 * z * z).exp()
            }
            Self::GeneralizedBell { a, b, c } => 1.0 / (1.0 + ((x - c) / a).abs().powf(2.0 * b)),
            Self::Sigmoid { gain, center } => 1.0 / (1.0 + (-gain * (x - center)).exp()),
        };
        // Every shape is <= 1 by construction; this maps a NaN `v` (invalid parameters) to 0 and
        // a NaN `x` (which makes `linear_edges` return 1) to 0 as well.
        if v > 0.0 && !x.is_nan() {
            v
        } else {
            0.0
        }
    }

    /// The same shape stretched by `k` about the origin: eq. (9) (Near,
    /// `trap(k·a, k·b, k·c, k·d)`), eq. (10) (Medium, `tri(k·a, k·b, k·c)`) and eq. (11) (Far).
    ///
    /// Every location and width parameter is multiplied by `k` (Gaussian `mean` and `sigma`, bell
    /// `a` and `c`, sigmoid `center`); the sigmoid `gain` is divided by `k` and the bell exponent
    /// `b` is unchanged. For finite `k > 0`, `scaled(k).degree(x) == degree(x / k)` up to
    /// rounding, which is what [`MamdaniSystem::evaluate_scaled`] relies on to avoid rebuilding
    /// shapes. A `k <= 0` yields parameters that fail [`validate`](Self::validate).
    ///
    /// [`MamdaniSystem::evaluate_scaled`]: crate::fuzzy::MamdaniSystem::evaluate_scaled
    #[must_use]
    pub fn scaled(&self, k: f64) -> Self {
        match *self {
            Self::Triangle { a, b, c } => Self::Triangle {
                a: a * k,
                b: b * k,
                c: c * k,
            },
            Self::Trapezoid { a, b, c, d } => Self::Trapezoid {
                a: a * k,
                b: b * k,
                c: c * k,
                d: d * k,
            },
            Self::Gaussian { mean, sigma } => Self::Gaussian {
                mean: mean * k,
                sigma: sigma * k,
            },
            Self::GeneralizedBell { a, b, c } => Self::GeneralizedBell {
                a: a * k,
                b,
                c: c * k,
            },
            Self::Sigmoid { gain, center } => Self::Sigmoid {
                gain: gain / k,
                center: center * k,
            },
        }
    }

    /// Checks that all parameters are finite and consistent.
    ///
    /// Triangles need `a <= b <= c` and `a < c`; trapezoids `a <= b <= c <= d` and `a < d`;
    /// Gaussians `sigma > 0`; bells `a > 0` and `b > 0`; sigmoids a nonzero `gain`.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        let shape = self.shape_name();
        let fail = |reason: &str| {
            Err(FuzzyError::InvalidMembership {
                shape,
                reason: reason.to_owned(),
            })
        };
        let (params, n) = self.params();
        if !params[..n].iter().all(|p| p.is_finite()) {
            return fail(&format!("parameters {:?} must be finite", &params[..n]));
        }
        match *self {
            Self::Triangle { a, b, c } => {
                if !(a <= b && b <= c) {
                    return fail(&format!(
                        "parameters must satisfy a <= b <= c, got ({a}, {b}, {c})"
                    ));
                }
                if a == c {
                    return fail(&format!("zero width (a == c == {a})"));
                }
            }
            Self::Trapezoid { a, b, c, d } => {
                if !(a <= b && b <= c && c <= d) {
                    return fail(&format!(
                        "parameters must satisfy a <= b <= c <= d, got ({a}, {b}, {c}, {d})"
                    ));
                }
                if a == d {
                    return fail(&format!("zero width (a == d == {a})"));
                }
            }
            Self::Gaussian { sigma, .. } => {
                if sigma <= 0.0 {
                    return fail(&format!("sigma must be > 0, got {sigma}"));
                }
            }
            Self::GeneralizedBell { a, b, .. } => {
                if a <= 0.0 || b <= 0.0 {
                    return fail(&format!("a and b must be > 0, got a = {a}, b = {b}"));
                }
            }
            Self::Sigmoid { gain, .. } => {
                if gain == 0.0 {
                    return fail("gain must be nonzero");
                }
            }
        }
        Ok(())
    }

    /// Closed interval outside of which the degree is exactly 0, in the unit of the universe.
    ///
    /// Gaussians, bells and sigmoids never reach 0: their support is `(-inf, +inf)`.
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Self::Triangle { a, c, .. } => (a, c),
            Self::Trapezoid { a, d, .. } => (a, d),
            Self::Gaussian { .. } | Self::GeneralizedBell { .. } | Self::Sigmoid { .. } => {
                (f64::NEG_INFINITY, f64::INFINITY)
            }
        }
    }

    /// Whether the shape is piecewise linear (triangle or trapezoid).
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(self, Self::Triangle { .. } | Self::Trapezoid { .. })
    }

    /// Triangles and trapezoids as trapezoid vertices `[a, b, c, d]`; `None` for smooth shapes.
    pub(crate) fn trapezoid_vertices(&self) -> Option<[f64; 4]> {
        match *self {
            Self::Triangle { a, b, c } => Some([a, b, b, c]),
            Self::Trapezoid { a, b, c, d } => Some([a, b, c, d]),
            _ => None,
        }
    }

    fn shape_name(&self) -> &'static str {
        match self {
            Self::Triangle { .. } => "triangle",
            Self::Trapezoid { .. } => "trapezoid",
            Self::Gaussian { .. } => "gaussian",
            Self::GeneralizedBell { .. } => "generalized_bell",
            Self::Sigmoid { .. } => "sigmoid",
        }
    }

    fn params(&self) -> ([f64; 4], usize) {
        match *self {
            Self::Triangle { a, b, c } => ([a, b, c, 0.0], 3),
            Self::Trapezoid { a, b, c, d } => ([a, b, c, d], 4),
            Self::Gaussian { mean, sigma } => ([mean, sigma, 0.0, 0.0], 2),
            Self::GeneralizedBell { a, b, c } => ([a, b, c, 0.0], 3),
            Self::Sigmoid { gain, center } => ([gain, center, 0.0, 0.0], 2),
        }
    }
}

/// Trapezoid `a <= b <= c <= d` without branches, capped at 1 (negative below the feet).
///
/// A vertical edge divides by zero: `±inf` on either side, and NaN (0/0) exactly at the edge.
/// The select compiles to `minsd`, which returns its second operand when the comparison fails,
/// so a NaN rise yields the fall; a NaN fall passes through and `f64::min` (which drops NaN)
/// turns it into the cap 1. So the degree is 1 at a vertical edge, as in scikit-fuzzy.
#[inline(always)]
fn linear_edges(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    let rise = (x - a) / (b - a);
    let fall = (d - x) / (d - c);
    let edge = if rise < fall { rise } else { fall };
    edge.min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: MembershipFunction = MembershipFunction::Triangle {
        a: 1.0,
        b: 2.0,
        c: 4.0,
    };
    const TRAP: MembershipFunction = MembershipFunction::Trapezoid {
        a: 0.0,
        b: 1.0,
        c: 3.0,
        d: 5.0,
    };

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12
    }

    #[test]
    fn triangle_vertices_and_edges() {
        assert_eq!(TRI.degree(1.0), 0.0);
        assert_eq!(TRI.degree(2.0), 1.0);
        assert_eq!(TRI.degree(4.0), 0.0);
        assert!(close(TRI.degree(1.5), 0.5));
        assert!(close(TRI.degree(3.0), 0.5));
        assert_eq!(TRI.degree(0.0), 0.0);
        assert_eq!(TRI.degree(9.0), 0.0);
        assert_eq!(TRI.degree(f64::NAN), 0.0);
        assert_eq!(TRI.degree(f64::INFINITY), 0.0);
        assert_eq!(TRI.degree(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn trapezoid_vertices_and_plateau() {
        assert_eq!(TRAP.degree(0.0), 0.0);
        assert_eq!(TRAP.degree(1.0), 1.0);
        assert_eq!(TRAP.degree(2.0), 1.0);
        assert_eq!(TRAP.degree(3.0), 1.0);
        assert_eq!(TRAP.degree(5.0), 0.0);
        assert!(close(TRAP.degree(0.25), 0.25));
        assert!(close(TRAP.degree(4.5), 0.25));
        assert_eq!(TRAP.degree(-1.0), 0.0);
        assert_eq!(TRAP.degree(f64::NAN), 0.0);
    }

    #[test]
    fn shoulders_and_vertical_edges() {
        let r = 4.0;
        // Left shoulder trap(-R, 0, 0.75R, R) on the universe [0, R].
        let left = MembershipFunction::Trapezoid {
            a: -r,
            b: 0.0,
            c: 0.75 * r,
            d: r,
        };
        assert_eq!(left.degree(0.0), 1.0);
        assert_eq!(left.degree(3.0), 1.0);
        assert!(close(left.degree(3.5), 0.5));
        assert_eq!(left.degree(r), 0.0);
        // Vertical edges as in scikit-fuzzy: 1 at the edge, 0 just outside.
        let right = MembershipFunction::Trapezoid {
            a: 2.0,
            b: 3.0,
            c: 4.0,
            d: 4.0,
        };
        assert_eq!(right.degree(4.0), 1.0);
        assert_eq!(right.degree(4.0 + 1e-12), 0.0);
        assert!(close(right.degree(2.5), 0.5));
        let tri = MembershipFunction::Triangle {
            a: 0.0,
            b: 0.0,
            c: 2.0,
        };
        assert_eq!(tri.degree(0.0), 1.0);
        assert_eq!(tri.degree(-1e-12), 0.0);
        assert!(close(tri.degree(1.0), 0.5));
        let tri = MembershipFunction::Triangle {
            a: 0.0,
            b: 2.0,
            c: 2.0,
        };
        assert_eq!(tri.degree(2.0), 1.0);
        assert_eq!(tri.degree(2.0 + 1e-12), 0.0);
        let rect = MembershipFunction::Trapezoid {
            a: 1.0,
            b: 1.0,
            c: 2.0,
            d: 2.0,
        };
        assert_eq!(rect.degree(1.0), 1.0);
        assert_eq!(rect.degree(1.5), 1.0);
        assert_eq!(rect.degree(2.0), 1.0);
        assert_eq!(rect.degree(0.999), 0.0);
    }

    #[test]
    fn smooth_shapes() {
        let g = MembershipFunction::Gaussian {
            mean: 1.0,
            sigma: 2.0,
        };
        assert_eq!(g.degree(1.0), 1.0);
        assert!(close(g.degree(3.0), (-0.5f64).exp()));
        let bell = MembershipFunction::GeneralizedBell {
            a: 2.0,
            b: 3.0,
            c: 1.0,
        };
        assert_eq!(bell.degree(1.0), 1.0);
        assert!(close(bell.degree(3.0), 0.5));
        assert!(close(bell.degree(-1.0), 0.5));
        let s = MembershipFunction::Sigmoid {
            gain: 2.0,
            center: 1.0,
        };
        assert!(close(s.degree(1.0), 0.5));
        assert!(s.degree(10.0) > 0.999_999);
        assert!(s.degree(-1e6) == 0.0);
        assert!(s.degree(1e6) == 1.0);
    }

    #[test]
    fn scaling_identity() {
        let shapes = [
            TRI,
            TRAP,
            MembershipFunction::Trapezoid {
                a: -3.0,
                b: 0.0,
                c: 2.25,
                d: 3.0,
            },
            MembershipFunction::Gaussian {
                mean: 0.5,
                sigma: 0.7,
            },
            MembershipFunction::GeneralizedBell {
                a: 1.5,
                b: 2.0,
                c: -0.3,
            },
            MembershipFunction::Sigmoid {
                gain: -3.0,
                center: 0.4,
            },
        ];
        for mf in shapes {
            for k in [0.25, 0.8, 1.0, 1.7, 12.0] {
                let s = mf.scaled(k);
                s.validate().unwrap();
                for i in -40..=40 {
                    let x = f64::from(i) * 0.37;
                    let (lhs, rhs) = (s.degree(x), mf.degree(x / k));
                    assert!(
                        (lhs - rhs).abs() <= 1e-12,
                        "{mf:?} k={k} x={x}: {lhs} vs {rhs}"
                    );
                }
            }
        }
        assert_eq!(
            TRAP.scaled(2.0),
            MembershipFunction::Trapezoid {
                a: 0.0,
                b: 2.0,
                c: 6.0,
                d: 10.0
            }
        );
        assert!(TRI.scaled(-1.0).validate().is_err());
    }

    #[test]
    fn validation() {
        for bad in [
            MembershipFunction::Triangle {
                a: 0.0,
                b: f64::NAN,
                c: 1.0,
            },
            MembershipFunction::Triangle {
                a: 0.0,
                b: 2.0,
                c: 1.0,
            },
            MembershipFunction::Triangle {
                a: 1.0,
                b: 1.0,
                c: 1.0,
            },
            MembershipFunction::Trapezoid {
                a: 0.0,
                b: 2.0,
                c: 1.0,
                d: 3.0,
            },
            MembershipFunction::Trapezoid {
                a: 0.0,
                b: 1.0,
                c: 2.0,
                d: f64::INFINITY,
            },
            MembershipFunction::Gaussian {
                mean: 0.0,
                sigma: 0.0,
            },
            MembershipFunction::GeneralizedBell {
                a: 1.0,
                b: -1.0,
                c: 0.0,
            },
            MembershipFunction::Sigmoid {
                gain: 0.0,
                center: 0.0,
            },
        ] {
            assert!(
                matches!(bad.validate(), Err(FuzzyError::InvalidMembership { .. })),
                "{bad:?}"
            );
        }
        TRI.validate().unwrap();
        TRAP.validate().unwrap();
        let msg = MembershipFunction::Triangle {
            a: 0.0,
            b: 2.0,
            c: 1.0,
        }
        .validate()
        .unwrap_err()
        .to_string();
        assert!(
            msg.contains("triangle") && msg.contains("a <= b <= c"),
            "{msg}"
        );
    }

    #[test]
    fn support_and_linearity() {
        assert_eq!(TRI.support(), (1.0, 4.0));
        assert_eq!(TRAP.support(), (0.0, 5.0));
        let g = MembershipFunction::Gaussian {
            mean: 0.0,
            sigma: 1.0,
        };
        assert_eq!(g.support(), (f64::NEG_INFINITY, f64::INFINITY));
        assert!(TRI.is_piecewise_linear() && !g.is_piecewise_linear());
    }

    #[test]
    fn serde_form() {
        let json = serde_json::to_string(&TRAP).unwrap();
        assert_eq!(
            json,
            r#"{"kind":"trapezoid","a":0.0,"b":1.0,"c":3.0,"d":5.0}"#
        );
        let bell: MembershipFunction =
            serde_json::from_str(r#"{"kind":"generalized_bell","a":1,"b":2,"c":0.5}"#).unwrap();
        assert_eq!(
            bell,
            MembershipFunction::GeneralizedBell {
                a: 1.0,
                b: 2.0,
                c: 0.5
            }
        );
    }
}
