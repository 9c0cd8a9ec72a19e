//! Python bindings of `adapark-core`, built by maturin as the private module
//! `adapark._adapark`: conversions, the exception tree, GIL release and
//! numpy buffers. No simulation logic lives here; the public API and its user
//! documentation are the Python package `adapark`.
#![warn(missing_docs)]

pub mod batch;
pub mod convert;
pub mod errors;
pub mod fuzzy;
pub mod simulate;

use adapark_core::batch::{
    ActionMode, DEFAULT_ETA_MAX, DELTA_K_MAX, INITIAL_K_RANGE, MAX_LANES, MAX_SCENARIO_DRAWS,
    MAX_TICKS_PER_STEP, OUTCOME_NAMES, REWARD_TERM_NAMES,
};
use adapark_core::control::DEFAULT_ETA;
use adapark_core::sim::{
    RewardConfig, K_OBS_MAX, OBS_NAMES, OBS_SIZE, REWARD_PRESET_NAMES, SPEED_OBS_MAX,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The scenario generator's default configuration
/// (`adapark_core::world::GeneratorConfig`) as JSON: the fields a generator
/// dict may set, each with its default (metres, probabilities).
#[pyfunction]
fn default_generator_json() -> String {
    serde_json::to_string(&adapark_core::world::GeneratorConfig::default()).unwrap_or_default()
}

/// Lower and upper bounds of the observations (see `OBS_NAMES`):
/// `adapark_core::sim::observation_bounds`.
#[pyfunction]
fn observation_bounds(
    max_range_m: f64,
    world_size_m: (f64, f64),
    max_aspect: f64,
) -> (Vec<f64>, Vec<f64>) {
    let (low, high) = adapark_core::sim::observation_bounds(
        max_range_m,
        [world_size_m.0, world_size_m.1],
        max_aspect,
    );
    (low.to_vec(), high.to_vec())
}

/// `ACTION_MODES`: each mode's name to its `dim`, default bounds (`low`,
/// `high`; η up to `DEFAULT_ETA_MAX`) and whether an env exposes it
/// (`agent`).
fn action_modes(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let modes = PyDict::new(py);
    for mode in ActionMode::ALL {
        let (low, high) = mode.default_bounds(DEFAULT_ETA_MAX);
        let d = PyDict::new(py);
        d.set_item("dim", mode.dim())?;
        d.set_item("low", low)?;
        d.set_item("high", high)?;
        d.set_item("agent", mode.agent())?;
        modes.set_item(mode.name(), d)?;
    }
    Ok(modes)
}

/// `REWARD_PRESETS`: each reward preset's name to its weights by field.
fn reward_presets(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let presets = PyDict::new(py);
    for name in REWARD_PRESET_NAMES {
        let d = PyDict::new(py);
        if let Some(preset) = RewardConfig::preset(name) {
            for (field, weight) in preset.weights() {
                d.set_item(field, weight)?;
            }
        }
        presets.set_item(name, d)?;
    }
    Ok(presets)
}

/// The native module.
#[pymodule]
fn _adapark(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<batch::NativeBatch>()?;
    m.add_class::<fuzzy::PyMamdaniSystem>()?;
    m.add_function(wrap_pyfunction!(fuzzy::membership_degrees, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::vehicle_presets, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::scenario_names, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::scenario_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::generate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::generator_world_size, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::validate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::default_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::vehicle_spec, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::vehicle_fields_json, m)?)?;
    m.add("OBS_SIZE", OBS_SIZE)?;
    m.add("OBS_NAMES", OBS_NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(observation_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(default_generator_json, m)?)?;
    m.add("REWARD_TERM_NAMES", REWARD_TERM_NAMES.to_vec())?;
    m.add("OUTCOME_NAMES", OUTCOME_NAMES.to_vec())?;
    m.add("DEFAULT_ETA", DEFAULT_ETA)?;
    m.add("DEFAULT_ETA_MAX", DEFAULT_ETA_MAX)?;
    m.add("DELTA_K_MAX", DELTA_K_MAX)?;
    m.add("INITIAL_K_RANGE", INITIAL_K_RANGE)?;
    m.add("K_OBS_MAX", K_OBS_MAX)?;
    m.add("SPEED_OBS_MAX", SPEED_OBS_MAX)?;
    m.add("MAX_LANES", MAX_LANES)?;
    m.add("MAX_TICKS_PER_STEP", MAX_TICKS_PER_STEP)?;
    m.add("MAX_SCENARIO_DRAWS", MAX_SCENARIO_DRAWS)?;
    m.add("ACTION_MODES", action_modes(m.py())?)?;
    m.add("REWARD_PRESETS", reward_presets(m.py())?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
