//! Fuzzy rules: `IF x1 is A AND x2 is B ... THEN y is C`, with AND = min.

use serde::{Deserialize, Serialize};

use crate::fuzzy::{FuzzyError, LinguisticVariable};

/// One rule of a rule base, referring to terms by index.
///
/// Its firing strength is `weight · min_i μ_i(x_i)` over the inputs that have an antecedent
/// (a rule with no antecedent at all always fires with strength `weight`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// Term index per input variable, in input order; `None` means "don't care".
    pub antecedents: Vec<Option<usize>>,
    /// Term index of the output variable.
    pub consequent: usize,
    /// Multiplier of the firing strength, within `[0, 1]`; 1 when omitted in serialised form.
    #[serde(default = "default_weight")]
    pub weight: f64,
}

fn default_weight() -> f64 {
    1.0
}

impl Rule {
    /// A rule with weight 1.
    pub fn new(antecedents: Vec<Option<usize>>, consequent: usize) -> Self {
        Self {
            antecedents,
            consequent,
            weight: 1.0,
        }
    }

    /// The same rule with another weight.
    #[must_use]
    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }

    /// Checks arity, term indices and weight against the system's variables; `index` is the
    /// rule's position, used in the error.
    pub fn validate(
        &self,
        index: usize,
        inputs: &[LinguisticVariable],
        output: &LinguisticVariable,
    ) -> Result<(), FuzzyError> {
        if self.antecedents.len() != inputs.len() {
            return Err(FuzzyError::RuleArity {
                rule: index,
                expected: inputs.len(),
                found: self.antecedents.len(),
            });
        }
        let in_range = |var: &LinguisticVariable, term: usize| {
            if term < var.terms.len() {
                Ok(())
            } else {
                Err(FuzzyError::RuleTermOutOfRange {
                    rule: index,
                    variable: var.name.clone(),
                    index: term,
                    count: var.terms.len(),
                })
            }
        };
        for (var, term) in inputs.iter().zip(&self.antecedents) {
            if let Some(term) = *term {
                in_range(var, term)?;
            }
        }
        in_range(output, self.consequent)?;
        if !(0.0..=1.0).contains(&self.weight) {
            return Err(FuzzyError::InvalidRuleWeight {
                rule: index,
                weight: self.weight,
            });
        }
        Ok(())
    }

    /// Firing strength from the flat membership table of [`EvalScratch`]: the degree of term `t`
    /// of input `i` is `degrees[offsets[i] + t]`. Missing entries count as degree 0, so an
    /// invalid rule can give a wrong strength but never panics.
    ///
    /// [`EvalScratch`]: crate::fuzzy::EvalScratch
    #[inline]
    pub(crate) fn strength(&self, degrees: &[f64], offsets: &[usize]) -> f64 {
        let mut m = 1.0_f64;
        for (term, &offset) in self.antecedents.iter().zip(offsets) {
            if let Some(term) = *term {
                let d = match degrees.get(offset.wrapping_add(term)) {
                    Some(&d) => d,
                    None => 0.0,
                };
                // Degrees are never NaN, so a plain comparison is the minimum.
                if d < m {
                    m = d;
                }
            }
        }
        m * self.weight
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::{MembershipFunction, Term};

    fn var(name: &str, n: usize) -> LinguisticVariable {
        let terms = (0..n)
            .map(|i| {
                let c = i as f64;
                Term::new(
                    format!("t{i}"),
                    MembershipFunction::Triangle {
                        a: c - 1.0,
                        b: c,
                        c: c + 1.0,
                    },
                )
            })
            .collect();
        LinguisticVariable::new(name, (0.0, (n - 1) as f64), terms)
    }

    #[test]
    fn strength_is_weighted_min() {
        // Input 0 has terms with degrees [0.2, 0.9], input 1 [0.6, 0.4, 0.0].
        let degrees = [0.2, 0.9, 0.6, 0.4, 0.0];
        let offsets = [0, 2];
        assert_eq!(
            Rule::new(vec![Some(1), Some(0)], 0).strength(&degrees, &offsets),
            0.6
        );
        assert_eq!(
            Rule::new(vec![Some(0), Some(0)], 0).strength(&degrees, &offsets),
            0.2
        );
        assert_eq!(
            Rule::new(vec![Some(1), None], 0).strength(&degrees, &offsets),
            0.9
        );
        assert_eq!(
            Rule::new(vec![None, None], 0).strength(&degrees, &offsets),
            1.0
        );
        assert_eq!(
            Rule::new(vec![Some(1), Some(2)], 0).strength(&degrees, &offsets),
            0.0
        );
        let w = Rule::new(vec![Some(1), Some(0)], 0).with_weight(0.5);
        assert_eq!(w.strength(&degrees, &offsets), 0.3);
        // Out-of-range index: degree 0, no panic.
        assert_eq!(
            Rule::new(vec![Some(9), None], 0).strength(&degrees, &offsets),
            0.0
        );
    }

    #[test]
    fn validation_errors() {
        let inputs = [var("a", 2), var("b", 3)];
        let out = var("y", 4);
        Rule::new(vec![Some(1), None], 3)
            .validate(0, &inputs, &out)
            .unwrap();
        assert_eq!(
            Rule::new(vec![Some(1)], 0).validate(4, &inputs, &out),
            Err(FuzzyError::RuleArity {
                rule: 4,
                expected: 2,
                found: 1
            })
        );
        assert_eq!(
            Rule::new(vec![None, Some(3)], 0).validate(2, &inputs, &out),
            Err(FuzzyError::RuleTermOutOfRange {
                rule: 2,
                variable: "b".into(),
                index: 3,
                count: 3
            })
        );
        assert!(matches!(
            Rule::new(vec![None, None], 4).validate(0, &inputs, &out),
            Err(FuzzyError::RuleTermOutOfRange { variable, .. }) if variable == "y"
        ));
        for w in [-0.1, 1.5, f64::NAN] {
            assert!(matches!(
                Rule::new(vec![None, None], 0)
                    .with_weight(w)
                    .validate(1, &inputs, &out),
                Err(FuzzyError::InvalidRuleWeight { rule: 1, .. })
            ));
        }
    }

    #[test]
    fn weight_defaults_to_one_in_json() {
        let r: Rule = serde_json::from_str(r#"{"antecedents":[0,null],"consequent":2}"#).unwrap();
        assert_eq!(r, Rule::new(vec![Some(0), None], 2));
    }
}
