//! What an action row means: the action modes, their dimensions, default
//! bounds, checks and clipping, and the control a row becomes.

use super::BatchError;
use crate::control::{Adaptation, DEFAULT_ETA};
use crate::sim::Control;

/// Largest η of the `eta` action space by default, square metres: five
/// times the paper planner's [`DEFAULT_ETA`].
pub const DEFAULT_ETA_MAX: f64 = 5.0 * DEFAULT_ETA;

/// Bound of each ΔKi of the `delta_k` action space, per step
/// (dimensionless, like K).
pub const DELTA_K_MAX: f64 = 0.05;

/// Range of the initial Ki of the `initial_k` action space (dimensionless;
/// eq. (8) then clamps them per vehicle).
pub const INITIAL_K_RANGE: (f64, f64) = (0.2, 3.0);

/// What an action row means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActionMode {
    /// No action: the planner adapts with its configured η.
    Planner,
    /// η1..η3 of eq. (12) for this step, square metres.
    Eta,
    /// ΔK1..ΔK3 for this step (eq. (12) bypassed).
    DeltaK,
    /// Steering and speed fractions in [-1, 1] (the planner is bypassed).
    Steer,
    /// Initial K1..K3 and η1..η3 (m²); the step runs the episode to its end.
    InitialK,
}

impl ActionMode {
    /// Every mode, in the order the native module lists them.
    pub const ALL: [ActionMode; 5] = [
        ActionMode::Eta,
        ActionMode::DeltaK,
        ActionMode::Steer,
        ActionMode::InitialK,
        ActionMode::Planner,
    ];

    /// Parses the Python name of a mode.
    pub fn parse(name: &str) -> Result<Self, BatchError> {
        ActionMode::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| {
                BatchError::Config(format!(
                    "unknown action_mode {name:?}; use \"eta\", \"delta_k\", \"steer\", \"initial_k\" or \"planner\""
                ))
            })
    }

    /// The Python name of the mode.
    pub fn name(self) -> &'static str {
        match self {
            ActionMode::Planner => "planner",
            ActionMode::Eta => "eta",
            ActionMode::DeltaK => "delta_k",
            ActionMode::Steer => "steer",
            ActionMode::InitialK => "initial_k",
        }
    }

    /// Values per action row.
    pub fn dim(self) -> usize {
        match self {
            ActionMode::Planner => 0,
            ActionMode::Eta | ActionMode::DeltaK => 3,
            ActionMode::Steer => 2,
            ActionMode::InitialK => 6,
        }
    }

    /// Whether a Gymnasium environment exposes the mode to an agent
    /// (`planner` is for evaluations of the planner alone).
    pub fn agent(self) -> bool {
        self != ActionMode::Planner
    }

    /// The bounds the environments give the mode's action space, lower and
    /// upper, `dim` values each; η bounds (m²) go up to `eta_max_m2`.
    pub fn default_bounds(self, eta_max_m2: f64) -> (Vec<f64>, Vec<f64>) {
        let (k_lo, k_hi) = INITIAL_K_RANGE;
        match self {
            ActionMode::Planner => (Vec::new(), Vec::new()),
            ActionMode::Eta => (vec![0.0; 3], vec![eta_max_m2; 3]),
            ActionMode::DeltaK => (vec![-DELTA_K_MAX; 3], vec![DELTA_K_MAX; 3]),
            ActionMode::Steer => (vec![-1.0; 2], vec![1.0; 2]),
            ActionMode::InitialK => (
                [[k_lo; 3], [0.0; 3]].concat(),
                [[k_hi; 3], [eta_max_m2; 3]].concat(),
            ),
        }
    }

    /// The control of one (clipped) action row; a short row reads as zeros.
    pub fn control(self, row: &[f32]) -> Control {
        let v = |i: usize| row.get(i).copied().unwrap_or(0.0) as f64;
        match self {
            ActionMode::Planner | ActionMode::InitialK => Control::Planner(Adaptation::Configured),
            ActionMode::Eta => Control::Planner(Adaptation::Eta([v(0), v(1), v(2)])),
            ActionMode::DeltaK => Control::Planner(Adaptation::DeltaK([v(0), v(1), v(2)])),
            ActionMode::Steer => Control::Direct {
                steer: v(0),
                speed: v(1),
            },
        }
    }
}

/// The box actions of one mode are clipped into.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionBounds {
    /// The mode.
    pub mode: ActionMode,
    /// Lower bound of each value of a row (units of the mode).
    pub low: Vec<f32>,
    /// Upper bound of each value of a row.
    pub high: Vec<f32>,
}

impl ActionBounds {
    /// Bounds of `mode`; an empty `low` or `high` means no bound on that
    /// side. Fails unless there are `dim` of each with `low <= high`.
    pub fn new(mode: ActionMode, low: &[f32], high: &[f32]) -> Result<Self, BatchError> {
        let dim = mode.dim();
        let side = |given: &[f32], unbounded: f32| {
            if given.is_empty() {
                vec![unbounded; dim]
            } else {
                given.to_vec()
            }
        };
        let (low, high) = (side(low, f32::NEG_INFINITY), side(high, f32::INFINITY));
        if low.len() != dim
            || high.len() != dim
            || low
                .iter()
                .zip(&high)
                .any(|(l, h)| l.is_nan() || h.is_nan() || l > h)
        {
            return Err(BatchError::Config(format!(
                "action_low and action_high need {dim} values each with low <= high for action_mode {:?}, got {:?} and {:?}",
                mode.name(),
                low,
                high
            )));
        }
        Ok(ActionBounds { mode, low, high })
    }

    /// Checks and clips the actions of `lanes` lanes: `actions` is the
    /// array's shape and its values in row-major order (`None`: no array).
    /// Returns `lanes × dim` clipped values.
    pub fn clip(
        &self,
        lanes: usize,
        actions: Option<(&[usize], &[f32])>,
    ) -> Result<Vec<f32>, BatchError> {
        let dim = self.mode.dim();
        let Some((shape, values)) = actions else {
            if dim == 0 {
                return Ok(Vec::new());
            }
            return Err(BatchError::Action(format!(
                "action_mode {:?} needs actions of shape ({lanes}, {dim}), got None",
                self.mode.name()
            )));
        };
        if shape != [lanes, dim] || values.len() != lanes * dim {
            return Err(BatchError::Action(format!(
                "action_mode {:?} needs actions of shape ({lanes}, {dim}), got {shape:?}",
                self.mode.name(),
            )));
        }
        let mut out = Vec::with_capacity(lanes * dim);
        if dim == 0 {
            return Ok(out);
        }
        for (lane, row) in values.chunks_exact(dim).enumerate() {
            for (j, ((&v, &lo), &hi)) in row.iter().zip(&self.low).zip(&self.high).enumerate() {
                if !v.is_finite() {
                    return Err(BatchError::Action(format!(
                        "action [{lane}, {j}] is {v}; actions must be finite numbers"
                    )));
                }
                out.push(v.clamp(lo, hi));
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_to_their_mode() {
        for m in ActionMode::ALL {
            assert_eq!(ActionMode::parse(m.name()), Ok(m));
            let (lo, hi) = m.default_bounds(DEFAULT_ETA_MAX);
            assert_eq!((lo.len(), hi.len()), (m.dim(), m.dim()));
            assert!(lo.iter().zip(&hi).all(|(l, h)| l <= h));
        }
        assert!(matches!(
            ActionMode::parse("Eta"),
            Err(BatchError::Config(_))
        ));
    }

    #[test]
    fn clipping_bounds_values_and_rejects_non_finite_and_bad_shapes() {
        let b = ActionBounds::new(ActionMode::Steer, &[-1.0, -0.5], &[1.0, 0.5]).unwrap();
        assert_eq!(
            b.clip(2, Some((&[2, 2], &[3.0, -3.0, 0.25, 0.75]))),
            Ok(vec![1.0, -0.5, 0.25, 0.5])
        );
        assert!(matches!(
            b.clip(2, Some((&[2, 2], &[0.0, f32::NAN, 0.0, 0.0]))),
            Err(BatchError::Action(m)) if m.contains("[0, 1]")
        ));
        assert!(matches!(
            b.clip(2, Some((&[2, 3], &[0.0; 6]))),
            Err(BatchError::Action(_))
        ));
        assert!(matches!(b.clip(2, None), Err(BatchError::Action(_))));
        let none = ActionBounds::new(ActionMode::Planner, &[], &[]).unwrap();
        assert_eq!(none.clip(3, None), Ok(Vec::new()));
        assert!(ActionBounds::new(ActionMode::Eta, &[1.0; 3], &[0.0; 3]).is_err());
        assert!(ActionBounds::new(ActionMode::Eta, &[0.0; 2], &[]).is_err());
    }

    #[test]
    fn unbounded_sides_pass_any_finite_value() {
        let b = ActionBounds::new(ActionMode::DeltaK, &[], &[]).unwrap();
        assert_eq!(
            b.clip(1, Some((&[1, 3], &[-1e30, 0.0, 1e30]))),
            Ok(vec![-1e30, 0.0, 1e30])
        );
    }

    #[test]
    fn rows_become_the_controls_of_their_mode() {
        let row = [0.5f32, -0.25, 0.125];
        assert_eq!(
            ActionMode::DeltaK.control(&row),
            Control::Planner(Adaptation::DeltaK([0.5, -0.25, 0.125]))
        );
        assert_eq!(
            ActionMode::Steer.control(&row),
            Control::Direct {
                steer: 0.5,
                speed: -0.25
            }
        );
        assert_eq!(
            ActionMode::InitialK.control(&row),
            Control::Planner(Adaptation::Configured)
        );
    }
}
