//! Mamdani inference: min AND, min implication, max aggregation, then defuzzification.

use serde::{Deserialize, Serialize};

use crate::fuzzy::defuzz::DefuzzScratch;
use crate::fuzzy::rule::RuleIndex;
use crate::fuzzy::variable::clamp_to;
use crate::fuzzy::{Defuzzifier, FuzzyError, LinguisticVariable, Rule};

/// A Mamdani fuzzy system with several inputs and one output.
///
/// Rule `r` fires with strength `s_r = weight_r · min_i μ_{i,t_ri}(x_i)`. With min implication
/// and max aggregation the output fuzzy set is `μ(y) = max_j min(s_j, μ_j(y))`, where `s_j` is the
/// largest strength among the rules concluding output term `j`; [`Defuzzifier`] turns it into a
/// crisp value. Inputs are clamped to their universes first.
///
/// Build with [`new`](Self::new) or deserialise (which validates the same way; an omitted
/// `defuzzifier` means [`Defuzzifier::CentroidExact`], a rule's omitted `weight` 1). The fields are
/// public for inspection and tuning; after changing them call [`validate`](Self::validate) again —
/// an invalid system never makes evaluation panic but gives unspecified results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SystemSpec")]
pub struct MamdaniSystem {
    /// Input variables, in the order of the values given to `evaluate`.
    pub inputs: Vec<LinguisticVariable>,
    /// Output variable.
    pub output: LinguisticVariable,
    /// Rule base.
    pub rules: Vec<Rule>,
    /// Defuzzification method.
    pub defuzzifier: Defuzzifier,
    /// Output when no rule fires (every strength 0, or no fired output area inside the output
    /// universe), in the output's unit; finite.
    pub no_fire_output: f64,
}

/// Serialised form, validated into a [`MamdaniSystem`].
#[derive(Deserialize)]
struct SystemSpec {
    inputs: Vec<LinguisticVariable>,
    output: LinguisticVariable,
    rules: Vec<Rule>,
    #[serde(default)]
    defuzzifier: Defuzzifier,
    no_fire_output: f64,
}

impl TryFrom<SystemSpec> for MamdaniSystem {
    type Error = FuzzyError;

    fn try_from(s: SystemSpec) -> Result<Self, FuzzyError> {
        Self::new(s.inputs, s.output, s.rules, s.defuzzifier, s.no_fire_output)
    }
}

/// Result of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Crisp output in the output's unit; [`MamdaniSystem::no_fire_output`] when `fired` is false.
    pub output: f64,
    /// Whether some rule fired with an output area inside the output universe.
    pub fired: bool,
    /// Largest rule firing strength, weights included, in `[0, 1]`.
    pub max_strength: f64,
}

/// Preallocated buffers and a rule index for [`MamdaniSystem::evaluate_scaled`].
///
/// Built for one system by [`new`](Self::new): it indexes that system's rules (a prefix tree
/// over the inputs, so that only rules whose antecedents all have nonzero degrees are visited)
/// and sizes every buffer, so evaluations allocate nothing.
///
/// Membership parameters, universes, the defuzzifier and `no_fire_output` are read on every
/// call, so editing them needs nothing else. After editing the rules, build a new scratch:
/// passed a system of another shape (term counts, output terms, rule count) it rebuilds itself,
/// allocating once, but rules edited in place without a shape change are not detected in release
/// builds (debug builds panic on them).
#[derive(Debug, Clone)]
pub struct EvalScratch {
    index: RuleIndex,
    /// One slot per input term; the nonzero `(term, degree)` pairs of every input, input after
    /// input, come first.
    active: Vec<(usize, f64)>,
    /// End of each input's pairs in `active`.
    ends: Vec<usize>,
    /// Firing strength per output term.
    strengths: Vec<f64>,
    defuzz: DefuzzScratch,
}

impl EvalScratch {
    /// Index and buffers for `system`.
    pub fn new(system: &MamdaniSystem) -> Self {
        let terms = system.inputs.iter().map(|v| v.terms.len()).sum();
        let outputs = system.output.terms.len();
        let mut defuzz = DefuzzScratch::default();
        defuzz.reserve(outputs);
        Self {
            index: RuleIndex::new(&system.inputs, &system.output, &system.rules),
            active: vec![(0, 0.0); terms],
            ends: Vec::with_capacity(system.inputs.len()),
            strengths: Vec::with_capacity(outputs),
            defuzz,
        }
    }

    /// Firing strength per output term from the last evaluation, in output term order.
    pub fn output_strengths(&self) -> &[f64] {
        &self.strengths
    }
}

impl MamdaniSystem {
    /// Builds and validates a system.
    ///
    /// Errors when there is no input or no rule, a variable is invalid (see
    /// [`LinguisticVariable::validate`]), a rule has the wrong arity, an out-of-range term index
    /// or a weight outside `[0, 1]`, the defuzzifier resolution is below 2, or `no_fire_output`
    /// is not finite.
    pub fn new(
        inputs: Vec<LinguisticVariable>,
        output: LinguisticVariable,
        rules: Vec<Rule>,
        defuzzifier: Defuzzifier,
        no_fire_output: f64,
    ) -> Result<Self, FuzzyError> {
        let system = Self {
            inputs,
            output,
            rules,
            defuzzifier,
            no_fire_output,
        };
        system.validate()?;
        Ok(system)
    }

    /// Checks everything [`new`](Self::new) checks.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        if self.inputs.is_empty() {
            return Err(FuzzyError::NoInputs);
        }
        for var in &self.inputs {
            var.validate()?;
        }
        self.output.validate()?;
        if self.rules.is_empty() {
            return Err(FuzzyError::NoRules);
        }
        for (i, rule) in self.rules.iter().enumerate() {
            rule.validate(i, &self.inputs, &self.output)?;
        }
        self.defuzzifier.validate()?;
        if !self.no_fire_output.is_finite() {
            return Err(FuzzyError::NonFiniteNoFireOutput {
                value: self.no_fire_output,
            });
        }
        Ok(())
    }

    /// Evaluates the system at `x` (one value per input, each in its variable's unit).
    ///
    /// Values outside a universe are clamped to it (`±inf` included). Errors on a wrong number of
    /// values or a NaN. When nothing fires the result is `no_fire_output` with `fired == false`.
    /// Allocates its buffers; hot loops should keep an [`EvalScratch`] and call
    /// [`evaluate_scaled`](Self::evaluate_scaled) with unit scales, which gives the same result.
    pub fn evaluate(&self, x: &[f64]) -> Result<Evaluation, FuzzyError> {
        if x.len() != self.inputs.len() {
            return Err(FuzzyError::InputLength {
                expected: self.inputs.len(),
                found: x.len(),
            });
        }
        if let Some(var) = self.inputs.iter().zip(x).find(|(_, v)| v.is_nan()) {
            return Err(FuzzyError::NanInput {
                variable: var.0.name.clone(),
            });
        }
        let mut scratch = EvalScratch::new(self);
        Ok(self.infer(x.iter().copied(), &mut scratch))
    }

    /// Allocation-free evaluation with every membership function of input `i` scaled by
    /// `scales[i]` (eqs. (9)-(11): `trap(K·a, K·b, K·c, K·d)`), universe included.
    ///
    /// Uses the identity `mf.scaled(k).degree(x) == mf.degree(x / k)`: each `x[i] / scales[i]` is
    /// clamped to the unscaled universe, which equals clamping `x[i]` to the scaled one.
    ///
    /// The caller guarantees `x.len() == scales.len() == inputs.len()`, finite `x` and finite
    /// `scales > 0`; this is only `debug_assert`ed. In release builds nothing panics: mismatched
    /// lengths give the no-fire result, a NaN input acts as the universe's lower end, and other
    /// scales give unspecified but finite results. `scratch` should come from
    /// [`EvalScratch::new`] for this system (see there for what happens otherwise).
    pub fn evaluate_scaled(
        &self,
        x: &[f64],
        scales: &[f64],
        scratch: &mut EvalScratch,
    ) -> Evaluation {
        debug_assert_eq!(x.len(), self.inputs.len(), "one value per input");
        debug_assert_eq!(scales.len(), self.inputs.len(), "one scale per input");
        debug_assert!(x.iter().all(|v| v.is_finite()), "finite inputs");
        debug_assert!(
            scales.iter().all(|k| *k > 0.0 && k.is_finite()),
            "scales > 0"
        );
        if x.len() != self.inputs.len() || scales.len() != self.inputs.len() {
            return self.no_fire(0.0);
        }
        self.infer(x.iter().zip(scales).map(|(v, k)| v / k), scratch)
    }

    fn no_fire(&self, max_strength: f64) -> Evaluation {
        Evaluation {
            output: self.no_fire_output,
            fired: false,
            max_strength,
        }
    }

    /// Core inference on unscaled input values (one per input, in order).
    fn infer(&self, values: impl Iterator<Item = f64>, scratch: &mut EvalScratch) -> Evaluation {
        if !scratch.index.fits(&self.inputs, &self.output, &self.rules) {
            *scratch = EvalScratch::new(self);
        }
        let EvalScratch {
            index,
            active,
            ends,
            strengths,
            defuzz,
        } = scratch;

        // `active` has a slot per input term; the nonzero pairs are packed to the front without
        // branching on the degree (every slot is written, the count advances only if nonzero).
        let mut packed = 0;
        ends.clear();
        for (var, v) in self.inputs.iter().zip(values) {
            let u = clamp_to(v, var.universe.0, var.universe.1);
            for (t, term) in var.terms.iter().enumerate() {
                let d = term.mf.degree(u);
                if let Some(slot) = active.get_mut(packed) {
                    *slot = (t, d);
                }
                packed += usize::from(d > 0.0);
            }
            ends.push(packed);
        }
        if strengths.len() == self.output.terms.len() {
            strengths.fill(0.0);
        } else {
            strengths.clear();
            strengths.resize(self.output.terms.len(), 0.0);
        }
        index.fire(active, ends, strengths);
        let max_strength = strengths
            .iter()
            .fold(0.0_f64, |m, &s| if s > m { s } else { m });
        if max_strength <= 0.0 {
            return self.no_fire(max_strength);
        }
        match self
            .defuzzifier
            .defuzzify_with(&self.output, strengths, defuzz)
        {
            Some(output) => Evaluation {
                output,
                fired: true,
                max_strength,
            },
            None => self.no_fire(max_strength),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::{MembershipFunction, Term};

    fn tri(a: f64, b: f64, c: f64) -> MembershipFunction {
        MembershipFunction::Triangle { a, b, c }
    }

    /// Three triangles "low", "mid", "high" on `[0, r]`.
    fn three(name: &str, r: f64) -> LinguisticVariable {
        let h = 0.5 * r;
        LinguisticVariable::new(
            name,
            (0.0, r),
            vec![
                Term::new("low", tri(-h, 0.0, h)),
                Term::new("mid", tri(0.0, h, r)),
                Term::new("high", tri(h, r, r + h)),
            ],
        )
    }

    /// y follows x: low→low, mid→mid, high→high.
    fn identity_system(defuzzifier: Defuzzifier) -> MamdaniSystem {
        MamdaniSystem::new(
            vec![three("x", 2.0)],
            three("y", 10.0),
            (0..3).map(|t| Rule::new(vec![Some(t)], t)).collect(),
            defuzzifier,
            -1.0,
        )
        .unwrap()
    }

    #[test]
    fn quickstart() -> Result<(), FuzzyError> {
        // Keep in sync with the example in `fuzzy/mod.rs`.
        let var = |name: &str| {
            LinguisticVariable::new(
                name,
                (0.0, 1.0),
                vec![
                    Term::new("low", tri(-1.0, 0.0, 1.0)),
                    Term::new("high", tri(0.0, 1.0, 2.0)),
                ],
            )
        };
        let rules = vec![Rule::new(vec![Some(0)], 1), Rule::new(vec![Some(1)], 0)];
        let sys = MamdaniSystem::new(
            vec![var("x")],
            var("y"),
            rules,
            Defuzzifier::CentroidExact,
            0.5,
        )?;
        let e = sys.evaluate(&[0.25])?;
        assert!(e.fired && e.output > 0.5);
        let mut scratch = EvalScratch::new(&sys);
        let fast = sys.evaluate_scaled(&[0.5], &[2.0], &mut scratch);
        assert!((fast.output - e.output).abs() < 1e-12);
        Ok(())
    }

    #[test]
    fn single_rule_peaks() {
        let sys = identity_system(Defuzzifier::CentroidExact);
        let e = sys.evaluate(&[1.0]).unwrap();
        assert!(e.fired && e.max_strength == 1.0);
        assert!((e.output - 5.0).abs() < 1e-12);
        // At x = 0 only "low" fires fully; its half inside [0, 10] has centroid 5/3.
        let e = sys.evaluate(&[0.0]).unwrap();
        assert!((e.output - 5.0 / 3.0).abs() < 1e-12, "{e:?}");
        // Clamping: far outside acts as the edge.
        assert_eq!(sys.evaluate(&[-100.0]).unwrap(), e);
        assert_eq!(sys.evaluate(&[f64::NEG_INFINITY]).unwrap(), e);
    }

    #[test]
    fn no_fire_result() {
        let mut sys = identity_system(Defuzzifier::CentroidExact);
        sys.rules = vec![Rule::new(vec![Some(2)], 2)];
        sys.validate().unwrap();
        let e = sys.evaluate(&[0.5]).unwrap();
        assert_eq!(
            e,
            Evaluation {
                output: -1.0,
                fired: false,
                max_strength: 0.0
            }
        );
        let e = sys.evaluate(&[1.5]).unwrap();
        assert!(e.fired && (e.max_strength - 0.5).abs() < 1e-15);
    }

    #[test]
    fn weights_scale_strength() {
        let mut sys = identity_system(Defuzzifier::CentroidExact);
        sys.rules[1].weight = 0.5;
        sys.validate().unwrap();
        let e = sys.evaluate(&[1.0]).unwrap();
        assert_eq!(e.max_strength, 0.5);
        // "mid" clipped at 0.5 is symmetric about 5.
        assert!((e.output - 5.0).abs() < 1e-12);
        // A heavier competitor pulls the centroid: weight 0 removes the rule entirely.
        sys.rules[1].weight = 0.0;
        let e = sys.evaluate(&[1.0]).unwrap();
        assert!(!e.fired && e.output == -1.0);
    }

    #[test]
    fn scaled_matches_scaled_shapes() {
        let sys = identity_system(Defuzzifier::CentroidExact);
        let k = 1.7;
        let mut scaled = sys.clone();
        for t in &mut scaled.inputs[0].terms {
            t.mf = t.mf.scaled(k);
        }
        scaled.inputs[0].universe = (0.0, 2.0 * k);
        let mut scratch = EvalScratch::new(&sys);
        for i in 0..=40 {
            let x = f64::from(i) * 0.1 - 0.3;
            let fast = sys.evaluate_scaled(&[x], &[k], &mut scratch);
            let slow = scaled.evaluate(&[x]).unwrap();
            assert!((fast.output - slow.output).abs() < 1e-9, "x={x}");
            assert_eq!(fast.fired, slow.fired);
            assert!((fast.max_strength - slow.max_strength).abs() < 1e-12);
        }
        // Unit scales reproduce `evaluate` exactly.
        for x in [0.0, 0.3, 1.0, 1.99, 5.0] {
            assert_eq!(
                sys.evaluate_scaled(&[x], &[1.0], &mut scratch),
                sys.evaluate(&[x]).unwrap()
            );
        }
    }

    #[test]
    fn scratch_reports_strengths_and_survives_reuse() {
        let sys = identity_system(Defuzzifier::CentroidExact);
        let mut scratch = EvalScratch::new(&sys);
        sys.evaluate_scaled(&[0.5], &[1.0], &mut scratch);
        assert_eq!(scratch.output_strengths(), &[0.5, 0.5, 0.0]);
        // A scratch built for a system of another shape rebuilds itself.
        let big = MamdaniSystem::new(
            vec![three("a", 1.0), three("b", 1.0)],
            three("y", 1.0),
            vec![Rule::new(vec![Some(1), Some(1)], 1)],
            Defuzzifier::CentroidExact,
            0.0,
        )
        .unwrap();
        let e = big.evaluate_scaled(&[0.5, 0.5], &[1.0, 1.0], &mut scratch);
        assert!(e.fired && (e.output - 0.5).abs() < 1e-12);
    }

    /// The check is compiled into debug builds and into these unit tests
    /// (`cfg(test)`), so it runs under `cargo test --release` too; a release
    /// library (benches, examples, the wheel) does not carry it.
    #[test]
    #[should_panic(expected = "rules changed after the EvalScratch was built")]
    fn stale_scratch_is_caught_in_debug_builds() {
        let mut sys = identity_system(Defuzzifier::CentroidExact);
        let mut scratch = EvalScratch::new(&sys);
        sys.rules[0].consequent = 2;
        sys.evaluate_scaled(&[0.5], &[1.0], &mut scratch);
    }

    #[test]
    fn evaluate_rejects_bad_input() {
        let sys = identity_system(Defuzzifier::CentroidExact);
        assert_eq!(
            sys.evaluate(&[1.0, 2.0]),
            Err(FuzzyError::InputLength {
                expected: 1,
                found: 2
            })
        );
        assert_eq!(
            sys.evaluate(&[f64::NAN]),
            Err(FuzzyError::NanInput {
                variable: "x".into()
            })
        );
    }

    #[test]
    #[cfg(not(debug_assertions))]
    fn scaled_with_wrong_lengths_does_not_panic_in_release() {
        let sys = identity_system(Defuzzifier::CentroidExact);
        let mut scratch = EvalScratch::new(&sys);
        assert!(!sys.evaluate_scaled(&[], &[1.0], &mut scratch).fired);
        assert!(sys
            .evaluate_scaled(&[f64::NAN], &[0.0], &mut scratch)
            .output
            .is_finite());
    }

    #[test]
    fn validation_errors() {
        let ok = identity_system(Defuzzifier::CentroidExact);
        let build = |f: &dyn Fn(&mut MamdaniSystem)| {
            let mut s = ok.clone();
            f(&mut s);
            MamdaniSystem::new(s.inputs, s.output, s.rules, s.defuzzifier, s.no_fire_output)
        };
        assert_eq!(build(&|s| s.inputs.clear()), Err(FuzzyError::NoInputs));
        assert_eq!(build(&|s| s.rules.clear()), Err(FuzzyError::NoRules));
        assert!(matches!(
            build(&|s| s.rules[1].consequent = 3),
            Err(FuzzyError::RuleTermOutOfRange { rule: 1, ref variable, index: 3, count: 3 })
                if variable == "y"
        ));
        assert!(matches!(
            build(&|s| s.rules[2].antecedents = vec![Some(0), None]),
            Err(FuzzyError::RuleArity {
                rule: 2,
                expected: 1,
                found: 2
            })
        ));
        assert!(matches!(
            build(&|s| s.rules[0].weight = 1.01),
            Err(FuzzyError::InvalidRuleWeight { rule: 0, .. })
        ));
        assert!(matches!(
            build(&|s| s.output.universe = (3.0, f64::INFINITY)),
            Err(FuzzyError::InvalidUniverse { .. })
        ));
        assert!(matches!(
            build(&|s| s.inputs[0].terms[0].mf = tri(0.0, f64::NAN, 1.0)),
            Err(FuzzyError::InvalidTerm { ref variable, ref term, .. })
                if variable == "x" && term == "low"
        ));
        assert!(matches!(
            build(&|s| s.defuzzifier = Defuzzifier::Bisector { resolution: 1 }),
            Err(FuzzyError::InvalidDefuzzifier { .. })
        ));
        assert!(matches!(
            build(&|s| s.no_fire_output = f64::NAN),
            Err(FuzzyError::NonFiniteNoFireOutput { .. })
        ));
    }

    #[test]
    fn serde_round_trip_validates() {
        let sys = identity_system(Defuzzifier::CentroidDiscrete { resolution: 501 });
        let json = serde_json::to_string(&sys).unwrap();
        let back: MamdaniSystem = serde_json::from_str(&json).unwrap();
        assert_eq!(back, sys);
        let broken = json.replace(r#""consequent":2"#, r#""consequent":7"#);
        let err = serde_json::from_str::<MamdaniSystem>(&broken).unwrap_err();
        assert!(err.to_string().contains("rule 2"), "{err}");
    }
}
