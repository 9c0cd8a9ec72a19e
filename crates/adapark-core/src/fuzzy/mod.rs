//! Fuzzy-logic engine: membership functions, linguistic variables, rules, Mamdani inference and
//! defuzzification.
//!
//! Everything is generic: a value, a universe and the parameters of the terms defined on it share
//! one unit, whatever the caller chooses. The engine follows scikit-fuzzy's conventions (linear
//! `trimf`/`trapmf` edges, clamping of inputs to the universe, polyline centroid), so results can
//! be checked against it; see `tests/fuzzy_skfuzzy.rs`.
//!
//! Example (not compiled here because the crate path depends on the host crate; the same code runs
//! as the unit test `mamdani::tests::quickstart`):
//!
//! ```
//! # fn main() -> Result<(), adapark_core::fuzzy::FuzzyError> {
//! use adapark_core::fuzzy::{
//!     Defuzzifier, EvalScratch, LinguisticVariable, MamdaniSystem, MembershipFunction, Rule, Term,
//! };
//! let tri = |a, b, c| MembershipFunction::Triangle { a, b, c };
//! let var = |name: &str| {
//!     LinguisticVariable::new(
//!         name,
//!         (0.0, 1.0),
//!         vec![Term::new("low", tri(-1.0, 0.0, 1.0)), Term::new("high", tri(0.0, 1.0, 2.0))],
//!     )
//! };
//! let rules = vec![Rule::new(vec![Some(0)], 1), Rule::new(vec![Some(1)], 0)];
//! let sys = MamdaniSystem::new(vec![var("x")], var("y"), rules, Defuzzifier::CentroidExact, 0.5)?;
//! let e = sys.evaluate(&[0.25])?;
//! assert!(e.fired && e.output > 0.5);
//! // Hot path: reuse buffers; scale 2 stretches the input terms and universe to [0, 2].
//! let mut scratch = EvalScratch::new(&sys);
//! let fast = sys.evaluate_scaled(&[0.5], &[2.0], &mut scratch);
//! assert!((fast.output - e.output).abs() < 1e-12);
//! # Ok(())
//! # }
//! ```

mod defuzz;
mod error;
mod mamdani;
mod membership;
mod rule;
mod variable;

pub use defuzz::{Defuzzifier, EXACT_FALLBACK_RESOLUTION};
pub use error::FuzzyError;
pub use mamdani::{EvalScratch, Evaluation, MamdaniSystem};
pub use membership::MembershipFunction;
pub use rule::Rule;
pub use variable::{LinguisticVariable, Term};
