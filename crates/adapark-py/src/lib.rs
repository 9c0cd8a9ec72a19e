//! Python bindings of `adapark-core`, built by maturin as the private module
//! `adapark._adapark`: conversions, the exception tree, GIL release and
//! drawing. No simulation logic lives here; the public API and its user
//! documentation are the Python package `adapark`.
#![warn(missing_docs)]

pub mod batch;
pub mod convert;
pub mod errors;
pub mod fuzzy;
pub mod render;
pub mod simulate;

use adapark_core::control::DEFAULT_ETA;
use adapark_core::sim::{OBS_NAMES, OBS_SIZE};
use pyo3::prelude::*;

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
    m.add_function(wrap_pyfunction!(simulate::validate_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::default_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::vehicle_spec, m)?)?;
    m.add("OBS_SIZE", OBS_SIZE)?;
    m.add("OBS_NAMES", OBS_NAMES.to_vec())?;
    m.add("REWARD_TERM_NAMES", batch::REWARD_TERM_NAMES.to_vec())?;
    m.add("OUTCOME_NAMES", batch::OUTCOME_NAMES.to_vec())?;
    m.add("DEFAULT_ETA", DEFAULT_ETA)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
