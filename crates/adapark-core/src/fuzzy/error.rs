//! Error type shared by the fuzzy engine.

use thiserror::Error;

/// Everything that can be wrong with a fuzzy system or with the values given to it.
///
/// Rule indices are zero-based positions in [`MamdaniSystem::rules`](crate::fuzzy::MamdaniSystem::rules).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FuzzyError {
    /// A membership function has non-finite or inconsistent parameters.
    #[error("invalid {shape} membership function: {reason}")]
    InvalidMembership {
        /// Shape name as used in the serialised form (`"triangle"`, `"gaussian"`, ...).
        shape: &'static str,
        /// What is wrong with the parameters.
        reason: String,
    },
    /// A term of a linguistic variable has an invalid membership function.
    #[error("variable `{variable}`, term `{term}`: {reason}")]
    InvalidTerm {
        /// Name of the linguistic variable.
        variable: String,
        /// Name of the offending term.
        term: String,
        /// What is wrong with the term.
        reason: String,
    },
    /// A universe of discourse is not a finite interval with `lo < hi`.
    #[error("variable `{variable}`: universe ({lo}, {hi}) must be finite with lo < hi")]
    InvalidUniverse {
        /// Name of the linguistic variable.
        variable: String,
        /// Lower bound as given.
        lo: f64,
        /// Upper bound as given.
        hi: f64,
    },
    /// A linguistic variable has no terms.
    #[error("variable `{variable}` has no terms")]
    NoTerms {
        /// Name of the linguistic variable.
        variable: String,
    },
    /// Two terms of one linguistic variable share a name.
    #[error("variable `{variable}` defines term `{term}` more than once")]
    DuplicateTerm {
        /// Name of the linguistic variable.
        variable: String,
        /// The repeated term name.
        term: String,
    },
    /// The system has no input variables.
    #[error("the system has no input variables")]
    NoInputs,
    /// The system has no rules.
    #[error("the system has no rules")]
    NoRules,
    /// A rule's antecedent list does not have one entry per input.
    #[error("rule {rule}: has {found} antecedents but the system has {expected} inputs")]
    RuleArity {
        /// Zero-based rule index.
        rule: usize,
        /// Number of inputs of the system.
        expected: usize,
        /// Number of antecedents in the rule.
        found: usize,
    },
    /// A rule refers to a term index that the variable does not have.
    #[error(
        "rule {rule}: term index {index} is out of range for variable `{variable}` ({count} terms)"
    )]
    RuleTermOutOfRange {
        /// Zero-based rule index.
        rule: usize,
        /// Name of the input or output variable the index refers to.
        variable: String,
        /// The offending term index.
        index: usize,
        /// Number of terms of that variable.
        count: usize,
    },
    /// A rule weight is not within `[0, 1]`.
    #[error("rule {rule}: weight {weight} must be within [0, 1]")]
    InvalidRuleWeight {
        /// Zero-based rule index.
        rule: usize,
        /// The weight as given.
        weight: f64,
    },
    /// A defuzzifier setting is unusable.
    #[error("invalid defuzzifier: {reason}")]
    InvalidDefuzzifier {
        /// What is wrong with the setting.
        reason: String,
    },
    /// The value returned when no rule fires is not finite.
    #[error("no-fire output {value} must be finite")]
    NonFiniteNoFireOutput {
        /// The value as given.
        value: f64,
    },
    /// The number of input values does not match the number of input variables.
    #[error("expected {expected} input values, got {found}")]
    InputLength {
        /// Number of input variables of the system.
        expected: usize,
        /// Number of values supplied.
        found: usize,
    },
    /// An input value is NaN.
    #[error("input `{variable}` is NaN")]
    NanInput {
        /// Name of the input variable.
        variable: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_culprit() {
        let e = FuzzyError::RuleTermOutOfRange {
            rule: 7,
            variable: "distance".into(),
            index: 4,
            count: 3,
        };
        assert_eq!(
            e.to_string(),
            "rule 7: term index 4 is out of range for variable `distance` (3 terms)"
        );
        let e = FuzzyError::InvalidTerm {
            variable: "angle".into(),
            term: "left".into(),
            reason: "parameters must satisfy a <= b <= c".into(),
        };
        assert!(e.to_string().contains("`angle`") && e.to_string().contains("`left`"));
    }
}
