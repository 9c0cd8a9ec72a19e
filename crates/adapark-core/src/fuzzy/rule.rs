//! Fuzzy rules: `IF x1 is A AND x2 is B ... THEN y is C`, with AND = min.

use std::sync::Arc;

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

    /// Firing strength `weight · min` of `degree(input, term)` over the antecedents (AND = min).
    ///
    /// `degree` returns the membership degree of term `term` of input `input`.
    pub fn strength(&self, mut degree: impl FnMut(usize, usize) -> f64) -> f64 {
        let m = self
            .antecedents
            .iter()
            .enumerate()
            .filter_map(|(i, t)| t.map(|t| degree(i, t)))
            .fold(1.0_f64, f64::min);
        m * self.weight
    }
}

/// No child in a [`RuleIndex`] table.
const NONE: usize = usize::MAX;

/// A rule base compiled into a prefix tree over the inputs, so that evaluation only visits rules
/// whose antecedents all have a nonzero degree.
///
/// A node at depth `i` is a dense table of `terms_i + 1` child links (one per term of input `i`,
/// the last for "don't care"); links at the last depth point into `leaves`, the ranges of
/// `(consequent, weight)` pairs of the rules ending there. It also owns the two frontier buffers
/// of its breadth-first walk, sized to the widest level, so firing allocates nothing.
#[derive(Debug, Clone, Default)]
pub(crate) struct RuleIndex {
    /// The tree, shared by the copies of an index (it never changes after
    /// `new`), so that many episodes' controllers keep one copy in cache.
    shared: Arc<RuleTables>,
    /// `(node, minimum degree along the path)` of the current and the next level.
    frontier: Vec<(usize, f64)>,
    next: Vec<(usize, f64)>,
}

/// The read-only part of a [`RuleIndex`].
#[derive(Debug, Default)]
struct RuleTables {
    term_counts: Vec<usize>,
    /// Whether some rule has "don't care" at each depth (otherwise that link is never followed).
    dont_cares: Vec<bool>,
    output_terms: usize,
    rule_count: usize,
    tables: Vec<usize>,
    leaves: Vec<(usize, usize)>,
    leaf_rules: Vec<(usize, f64)>,
    /// The rules indexed, to catch edits after indexing in debug builds.
    /// The rules as built, for the check of [`fits`](Self::fits): kept in
    /// debug builds and in the unit tests (also in release, so the check
    /// is tested there), not in a release library.
    #[cfg(any(debug_assertions, test))]
    rules: Vec<Rule>,
}

impl RuleIndex {
    /// Indexes `rules`; rules that do not fit the inputs (invalid systems) are left out.
    pub(crate) fn new(
        inputs: &[LinguisticVariable],
        output: &LinguisticVariable,
        rules: &[Rule],
    ) -> Self {
        let term_counts: Vec<usize> = inputs.iter().map(|v| v.terms.len()).collect();
        let depth_count = term_counts.len();
        let width = |depth: usize| term_counts.get(depth).map_or(0, |n| n + 1);
        let mut tables = vec![NONE; width(0)];
        let mut nodes_per_depth = vec![0_usize; depth_count + 1];
        let mut dont_cares = vec![false; depth_count];
        nodes_per_depth[0] = 1;
        let mut leaves: Vec<Vec<(usize, f64)>> = Vec::new();
        'rules: for rule in rules {
            if rule.antecedents.len() != depth_count || depth_count == 0 {
                continue;
            }
            let mut node = 0;
            for (depth, (term, &count)) in rule.antecedents.iter().zip(&term_counts).enumerate() {
                let key = match *term {
                    Some(t) if t < count => t,
                    Some(_) => continue 'rules,
                    None => {
                        dont_cares[depth] = true;
                        count
                    }
                };
                let slot = node + key;
                if tables[slot] == NONE {
                    tables[slot] = if depth + 1 == depth_count {
                        leaves.push(Vec::new());
                        leaves.len() - 1
                    } else {
                        let base = tables.len();
                        tables.resize(base + width(depth + 1), NONE);
                        base
                    };
                    nodes_per_depth[depth + 1] += 1;
                }
                node = tables[slot];
            }
            leaves[node].push((rule.consequent, rule.weight));
        }
        let mut leaf_rules = Vec::with_capacity(rules.len());
        let leaves = leaves
            .into_iter()
            .map(|list| {
                let start = leaf_rules.len();
                leaf_rules.extend(list);
                (start, leaf_rules.len())
            })
            .collect();
        // A level never holds more entries than it has nodes; one spare slot takes the write of
        // a missing link after a full level.
        let widest = nodes_per_depth.iter().copied().max().unwrap_or(0) + 1;
        Self {
            shared: Arc::new(RuleTables {
                term_counts,
                dont_cares,
                output_terms: output.terms.len(),
                rule_count: rules.len(),
                tables,
                leaves,
                leaf_rules,
                #[cfg(any(debug_assertions, test))]
                rules: rules.to_vec(),
            }),
            frontier: vec![(0, 0.0); widest],
            next: vec![(0, 0.0); widest],
        }
    }

    /// Whether the index was built for variables and rules of this shape (term counts, number of
    /// output terms and of rules). Debug builds (and the unit tests, release included) also check
    /// that the rules are the same.
    pub(crate) fn fits(
        &self,
        inputs: &[LinguisticVariable],
        output: &LinguisticVariable,
        rules: &[Rule],
    ) -> bool {
        let t = &*self.shared;
        let fits = t.rule_count == rules.len()
            && t.output_terms == output.terms.len()
            && t.term_counts.len() == inputs.len()
            && inputs
                .iter()
                .zip(&t.term_counts)
                .all(|(v, &n)| v.terms.len() == n);
        #[cfg(any(debug_assertions, test))]
        assert!(
            !fits || t.rules == rules,
            "the rules changed after the EvalScratch was built; rebuild it with EvalScratch::new"
        );
        fits
    }

    /// Raises `strengths[consequent]` to each rule's firing strength. `active` lists the
    /// `(term, degree)` pairs with a nonzero degree, input after input; input `i`'s pairs end at
    /// `ends[i]`.
    ///
    /// Breadth-first, level by level: each entry of the frontier is extended by the active terms
    /// of the next input and by "don't care"; missing links are dropped without a branch (the
    /// slot is written, the count only advances for a real link).
    pub(crate) fn fire(&mut self, active: &[(usize, f64)], ends: &[usize], strengths: &mut [f64]) {
        let Self {
            shared,
            frontier,
            next,
        } = self;
        let RuleTables {
            term_counts,
            dont_cares,
            tables,
            leaves,
            leaf_rules,
            ..
        } = &**shared;
        if term_counts.is_empty() || ends.len() != term_counts.len() {
            return;
        }
        let link = |key: usize| tables.get(key).copied().unwrap_or(NONE);
        if let Some(root) = frontier.first_mut() {
            *root = (0, 1.0);
        }
        let (mut len, mut start) = (1, 0);
        for ((&end, &dont_care), &any_dont_care) in
            ends.iter().zip(term_counts.iter()).zip(dont_cares.iter())
        {
            let terms = active.get(start..end).unwrap_or_default();
            let mut k = 0;
            for &(node, m) in frontier.get(..len).unwrap_or_default() {
                for &(term, degree) in terms {
                    let child = link(node.wrapping_add(term));
                    if let Some(slot) = next.get_mut(k) {
                        // Compiles to `minsd`; degrees are never NaN.
                        *slot = (child, if degree < m { degree } else { m });
                    }
                    k += usize::from(child != NONE);
                }
                if any_dont_care {
                    let child = link(node.wrapping_add(dont_care));
                    if let Some(slot) = next.get_mut(k) {
                        *slot = (child, m);
                    }
                    k += usize::from(child != NONE);
                }
            }
            std::mem::swap(frontier, next);
            (len, start) = (k, end);
        }
        for &(leaf, m) in frontier.get(..len).unwrap_or_default() {
            let &(first, last) = leaves.get(leaf).unwrap_or(&(0, 0));
            for &(consequent, weight) in leaf_rules.get(first..last).unwrap_or_default() {
                let s = m * weight;
                if let Some(slot) = strengths.get_mut(consequent) {
                    *slot = if s > *slot { s } else { *slot };
                }
            }
        }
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
        let degrees = [vec![0.2, 0.9], vec![0.6, 0.4, 0.0]];
        let deg = |i: usize, t: usize| degrees[i][t];
        assert_eq!(Rule::new(vec![Some(1), Some(0)], 0).strength(deg), 0.6);
        assert_eq!(Rule::new(vec![Some(0), Some(0)], 0).strength(deg), 0.2);
        assert_eq!(Rule::new(vec![Some(1), None], 0).strength(deg), 0.9);
        assert_eq!(Rule::new(vec![None, None], 0).strength(deg), 1.0);
        assert_eq!(Rule::new(vec![Some(1), Some(2)], 0).strength(deg), 0.0);
        let w = Rule::new(vec![Some(1), Some(0)], 0).with_weight(0.5);
        assert_eq!(w.strength(deg), 0.3);
    }

    #[test]
    fn index_fires_like_the_rules() {
        let inputs = [var("a", 2), var("b", 3)];
        let out = var("y", 4);
        let rules = vec![
            Rule::new(vec![Some(1), Some(0)], 0),
            Rule::new(vec![Some(1), Some(0)], 2).with_weight(0.5),
            Rule::new(vec![None, Some(1)], 1),
            Rule::new(vec![Some(0), None], 3).with_weight(0.25),
            Rule::new(vec![None, None], 2).with_weight(0.1),
            Rule::new(vec![Some(0), Some(2)], 1),
        ];
        let mut index = RuleIndex::new(&inputs, &out, &rules);
        assert!(index.fits(&inputs, &out, &rules));
        let degrees = [vec![0.2, 0.9], vec![0.6, 0.4, 0.0]];
        let mut active = Vec::new();
        let mut ends = Vec::new();
        for d in &degrees {
            active.extend(d.iter().copied().enumerate().filter(|p| p.1 > 0.0));
            ends.push(active.len());
        }
        let mut strengths = [0.0; 4];
        index.fire(&active, &ends, &mut strengths);
        let mut expected = [0.0_f64; 4];
        for r in &rules {
            let s = r.strength(|i, t| degrees[i][t]);
            expected[r.consequent] = expected[r.consequent].max(s);
        }
        assert_eq!(strengths, expected);
        assert_eq!(strengths, [0.6, 0.4, 0.3, 0.05]);
        assert!(!index.fits(&inputs, &out, &rules[..3]));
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
