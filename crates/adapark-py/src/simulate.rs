//! Whole episodes in one call, and the catalogue of presets and scenarios.

use adapark_core::vehicle::{all_presets, preset_source};
use adapark_core::world::{embedded_names, load, GeneratorConfig, Scenario};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyMapping};

use adapark_core::batch::ScenarioSource;

use crate::convert::{episode_config, frame_array, from_json, to_py, trace_dict, VehicleArg};
use crate::errors::{Error, ErrorKind, Result};

/// Runs one episode to its end under the planner and returns everything
/// about it; see the stub file for the keys.
#[pyfunction]
#[pyo3(
    signature = (scenario = "paper-static".to_string(), vehicle = VehicleArg::Name("i20".to_string()), config_json = "{}".to_string(), seed = 0, generator = None, frame_size = None),
    text_signature = "(scenario='paper-static', vehicle='i20', config_json='{}', seed=0, generator=None, frame_size=None)"
)]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: String,
    vehicle: VehicleArg,
    config_json: String,
    #[pyo3(from_py_with = crate::convert::seed_arg)] seed: u64,
    generator: Option<String>,
    frame_size: Option<Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    let frame_size = frame_size
        .filter(|f| !f.is_none())
        .map(|f| crate::convert::frame_size_arg(&f))
        .transpose()?;
    let source = ScenarioSource::parse(&scenario, generator.as_deref())?;
    let mut config = episode_config(&config_json)?;
    config.record_trace = true;
    let mut ep = source.episode(seed, vehicle.spec()?, config)?;
    py.detach(|| ep.run_to_end())?;
    let summary = ep.summary();
    let d = PyDict::new(py);
    d.set_item("outcome", summary.outcome.as_str())?;
    d.set_item("metrics", to_py(py, &ep.metrics)?)?;
    d.set_item("trace", trace_dict(py, ep.trace_columns())?)?;
    d.set_item("vehicle", to_py(py, &summary.vehicle)?)?;
    d.set_item("config", to_py(py, &ep.config)?)?;
    d.set_item("scenario", to_py(py, ep.world.scenario.as_ref())?)?;
    d.set_item("bodies", to_py(py, &ep.body_summaries())?)?;
    d.set_item("goal", summary.goal)?;
    d.set_item("corners", summary.corners.map(|c| c.to_vec()).to_vec())?;
    d.set_item("k_bounds", summary.k_bounds)?;
    d.set_item("seed", seed)?;
    if let Some((w, h)) = frame_size {
        d.set_item("frame", frame_array(py, &ep, w, h)?)?;
    }
    Ok(d)
}

/// The vehicle presets, smallest first, each a dict of its specification
/// plus `source`.
#[pyfunction]
pub fn vehicle_presets<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for v in all_presets() {
        let d = to_py(py, &v)?;
        d.set_item("source", preset_source(&v.name).unwrap_or(""))?;
        list.append(d)?;
    }
    Ok(list)
}

/// Names of the embedded scenarios.
#[pyfunction]
pub fn scenario_names() -> Vec<&'static str> {
    embedded_names()
}

/// The JSON text of an embedded scenario or a scenario file (validated).
#[pyfunction]
pub fn scenario_json(name_or_path: &str) -> Result<String> {
    Ok(load(name_or_path)?.to_json())
}

fn generator(generator_json: &str) -> Result<GeneratorConfig> {
    let g: GeneratorConfig = from_json(generator_json)
        .map_err(|e| Error::new(ErrorKind::Config, format!("generator configuration: {e}")))?;
    g.validate()?;
    Ok(g)
}

// The signatures below spell these defaults as literals, so that the text
// signature (and the stub) shows them.
const _: () = assert!(adapark_core::world::REFERENCE_CAR_LENGTH_M == 4.5);
const _: () = assert!(adapark_core::vehicle::MAX_LENGTH_M == 20.0);

/// The JSON text of the scenario the generator makes for `seed`
/// (`generator_json`: a `GeneratorConfig`, `"{}"` for the defaults) for a
/// car `car_length_m` metres long (which sizes a bounded slot only).
#[pyfunction]
#[pyo3(signature = (generator_json = "{}", seed = 0, car_length_m = 4.5))]
pub fn generate_scenario(
    generator_json: &str,
    #[pyo3(from_py_with = crate::convert::seed_arg)] seed: u64,
    car_length_m: f64,
) -> Result<String> {
    Ok(generator(generator_json)?
        .generate_for(seed, car_length_m)?
        .to_json())
}

/// The largest world (width, height, metres) the generator makes for a car
/// up to `car_length_m` metres long.
#[pyfunction]
#[pyo3(signature = (generator_json = "{}", car_length_m = 20.0))]
pub fn generator_world_size(generator_json: &str, car_length_m: f64) -> Result<(f64, f64)> {
    let [w, h] = generator(generator_json)?.largest_world_m(car_length_m);
    Ok((w, h))
}

/// Validates scenario JSON text, returning it normalised.
#[pyfunction]
#[pyo3(signature = (text, source = "scenario JSON"))]
pub fn validate_scenario(text: &str, source: &str) -> Result<String> {
    Ok(Scenario::from_json(text, source)?.to_json())
}

/// The default episode configuration as JSON text.
#[pyfunction]
pub fn default_config_json() -> String {
    serde_json::to_string(&adapark_core::sim::EpisodeConfig::default()).unwrap_or_default()
}

/// The full specification of a vehicle argument (preset name, `(L, W)`, a
/// dict of fields or JSON text), as a dict.
#[pyfunction]
pub fn vehicle_spec<'py>(py: Python<'py>, vehicle: VehicleArg) -> Result<Bound<'py, PyAny>> {
    Ok(to_py(py, &vehicle.spec()?)?)
}

/// The JSON text (keys sorted) of a vehicle given by a mapping of its
/// fields, which every vehicle argument takes as it takes the mapping
/// (not resolved: `vehicle_spec` checks it).
#[pyfunction]
pub fn vehicle_fields_json(fields: &Bound<'_, PyMapping>) -> Result<String> {
    crate::convert::fields_json(fields)
}
