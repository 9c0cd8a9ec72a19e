//! Linguistic variables: a universe of discourse and its named terms.

use serde::{Deserialize, Serialize};

use crate::fuzzy::{FuzzyError, MembershipFunction};

/// A named fuzzy set of a linguistic variable, e.g. `"near"` of `"distance"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Term {
    /// Name, unique within its variable.
    pub name: String,
    /// Membership function, parameters in the unit of the variable's universe.
    pub mf: MembershipFunction,
}

impl Term {
    /// Builds a term.
    pub fn new(name: impl Into<String>, mf: MembershipFunction) -> Self {
        Self {
            name: name.into(),
            mf,
        }
    }
}

/// A linguistic variable: a universe of discourse `[lo, hi]` partitioned by named terms.
///
/// Crisp values are clamped to the universe before their degrees are taken, so a value beyond
/// either end has the degrees of that end. This mirrors scikit-fuzzy, whose
/// `interp_membership(..., zero_outside_x=False)` (i.e. `numpy.interp`) holds the edge values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinguisticVariable {
    /// Name, used in error messages.
    pub name: String,
    /// Universe of discourse `(lo, hi)`, finite with `lo < hi`, in the variable's own unit.
    pub universe: (f64, f64),
    /// Terms, referred to by index from [`Rule`](crate::fuzzy::Rule)s.
    pub terms: Vec<Term>,
}

impl LinguisticVariable {
    /// Builds a variable; call [`validate`](Self::validate) (or let
    /// [`MamdaniSystem::new`](crate::fuzzy::MamdaniSystem::new) do it) before use.
    pub fn new(name: impl Into<String>, universe: (f64, f64), terms: Vec<Term>) -> Self {
        Self {
            name: name.into(),
            universe,
            terms,
        }
    }

    /// Checks the universe, that there is at least one term, that term names are unique and that
    /// every membership function is valid.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        let (lo, hi) = self.universe;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(FuzzyError::InvalidUniverse {
                variable: self.name.clone(),
                lo,
                hi,
            });
        }
        if self.terms.is_empty() {
            return Err(FuzzyError::NoTerms {
                variable: self.name.clone(),
            });
        }
        for (i, term) in self.terms.iter().enumerate() {
            if self.terms[..i].iter().any(|t| t.name == term.name) {
                return Err(FuzzyError::DuplicateTerm {
                    variable: self.name.clone(),
                    term: term.name.clone(),
                });
            }
            term.mf.validate().map_err(|e| FuzzyError::InvalidTerm {
                variable: self.name.clone(),
                term: term.name.clone(),
                reason: e.to_string(),
            })?;
        }
        Ok(())
    }

    /// Index of the term called `name`, if any.
    pub fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    /// `x` clamped to the universe; NaN maps to the lower bound.
    #[inline]
    pub fn clamp(&self, x: f64) -> f64 {
        clamp_to(x, self.universe.0, self.universe.1)
    }

    /// Degrees of the clamped `x` in every term, in term order.
    pub fn fuzzify(&self, x: f64) -> impl Iterator<Item = f64> + '_ {
        let x = self.clamp(x);
        self.terms.iter().map(move |t| t.mf.degree(x))
    }
}

/// `x` clamped to `[lo, hi]` without panicking; NaN maps to `lo`.
#[inline(always)]
pub(crate) fn clamp_to(x: f64, lo: f64, hi: f64) -> f64 {
    // `f64::max` returns the non-NaN operand, unlike `f64::clamp` this never panics.
    x.max(lo).min(hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distance() -> LinguisticVariable {
        let r = 2.0;
        LinguisticVariable::new(
            "distance",
            (0.0, r),
            vec![
                Term::new(
                    "near",
                    MembershipFunction::Trapezoid {
                        a: -r,
                        b: 0.0,
                        c: 0.5,
                        d: 1.0,
                    },
                ),
                Term::new(
                    "mid",
                    MembershipFunction::Triangle {
                        a: 0.5,
                        b: 1.0,
                        c: 1.5,
                    },
                ),
                Term::new(
                    "far",
                    MembershipFunction::Trapezoid {
                        a: 1.0,
                        b: 1.5,
                        c: r,
                        d: 2.0 * r,
                    },
                ),
            ],
        )
    }

    #[test]
    fn lookup_and_clamping() {
        let v = distance();
        v.validate().unwrap();
        assert_eq!(v.term_index("mid"), Some(1));
        assert_eq!(v.term_index("nowhere"), None);
        assert_eq!(v.clamp(-5.0), 0.0);
        assert_eq!(v.clamp(7.0), 2.0);
        assert_eq!(v.clamp(f64::NAN), 0.0);
        assert_eq!(v.fuzzify(-3.0).collect::<Vec<_>>(), vec![1.0, 0.0, 0.0]);
        assert_eq!(v.fuzzify(99.0).collect::<Vec<_>>(), vec![0.0, 0.0, 1.0]);
        assert_eq!(v.fuzzify(0.75).collect::<Vec<_>>(), vec![0.5, 0.5, 0.0]);
    }

    #[test]
    fn validation_errors() {
        let mut v = distance();
        v.universe = (1.0, 1.0);
        assert!(matches!(
            v.validate(),
            Err(FuzzyError::InvalidUniverse { .. })
        ));
        v.universe = (0.0, f64::NAN);
        assert!(matches!(
            v.validate(),
            Err(FuzzyError::InvalidUniverse { .. })
        ));

        let mut v = distance();
        v.terms[2].name = "near".into();
        assert_eq!(
            v.validate(),
            Err(FuzzyError::DuplicateTerm {
                variable: "distance".into(),
                term: "near".into()
            })
        );

        let mut v = distance();
        v.terms[1].mf = MembershipFunction::Triangle {
            a: 1.0,
            b: 0.5,
            c: 1.5,
        };
        let err = v.validate().unwrap_err();
        assert!(matches!(&err, FuzzyError::InvalidTerm { term, .. } if term == "mid"));
        assert!(err
            .to_string()
            .starts_with("variable `distance`, term `mid`: invalid triangle"));

        let mut v = distance();
        v.terms.clear();
        assert!(matches!(v.validate(), Err(FuzzyError::NoTerms { .. })));
    }
}
