//! Whole episodes in one call, and the catalogue of presets and scenarios.

use adapark_core::control::k_bounds;
use adapark_core::sim::{Control, Episode, Outcome};
use adapark_core::vehicle::{all_presets, preset_source};
use adapark_core::world::{embedded_names, load, ConvexShape, GeneratorConfig, Scenario};
use numpy::prelude::*;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use adapark_core::batch::ScenarioSource;

use crate::convert::{episode_config, to_py, VehicleArg};
use crate::errors::{Error, ErrorKind, Result};

/// The per-tick trace of `ep` as columns of numpy arrays.
pub fn trace_dict<'py>(py: Python<'py>, ep: &Episode) -> PyResult<Bound<'py, PyDict>> {
    let t = &ep.trace;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&adapark_core::sim::TraceRow) -> f64| -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, t.iter().map(f).collect())
    };
    d.set_item("time_s", col(&|r| r.time_s))?;
    d.set_item("x_m", col(&|r| r.x_m))?;
    d.set_item("y_m", col(&|r| r.y_m))?;
    d.set_item("heading_rad", col(&|r| r.heading_rad))?;
    d.set_item("steer_rad", col(&|r| r.steer_rad))?;
    d.set_item("speed_m_s", col(&|r| r.speed_m_s))?;
    let n = t.len();
    let three = |f: &dyn Fn(&adapark_core::sim::TraceRow) -> [f64; 3]| {
        let flat: Vec<f64> = t.iter().flat_map(f).collect();
        PyArray1::from_vec(py, flat).reshape([n, 3])
    };
    let k: Bound<'py, PyArray2<f64>> = three(&|r| r.k)?;
    d.set_item("k", k)?;
    d.set_item("groups_m", three(&|r| r.groups_m)?)?;
    let avoiding: Vec<bool> = t
        .iter()
        .map(|r| r.mode == adapark_core::control::Mode::Avoiding)
        .collect();
    d.set_item("avoiding", PyArray1::from_vec(py, avoiding))?;
    Ok(d)
}

/// The bodies of the episode's world now, for plotting.
fn bodies<'py>(py: Python<'py>, ep: &Episode) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for body in &ep.world.bodies {
        let d = PyDict::new(py);
        match &body.shape {
            ConvexShape::Polygon { vertices, .. } => {
                d.set_item("kind", "polygon")?;
                d.set_item(
                    "points",
                    vertices.iter().map(|v| v.to_vec()).collect::<Vec<_>>(),
                )?;
            }
            ConvexShape::Circle { center, radius } => {
                d.set_item("kind", "circle")?;
                d.set_item("center", center.to_vec())?;
                d.set_item("radius", *radius)?;
            }
        }
        let name = body
            .obstacle
            .map(|i| ep.world.scenario.obstacles[i].name.clone());
        d.set_item("obstacle", body.obstacle.is_some())?;
        d.set_item("name", name.unwrap_or_else(|| "wall".into()))?;
        d.set_item("active", body.active)?;
        d.set_item("moving", body.moving)?;
        list.append(d)?;
    }
    Ok(list)
}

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
    py.detach(|| -> Result<()> {
        while ep.outcome == Outcome::Running {
            ep.tick(Control::Planner(Default::default()))?;
        }
        Ok(())
    })?;
    let d = PyDict::new(py);
    let s = &ep.world.scenario;
    d.set_item("outcome", ep.outcome.as_str())?;
    d.set_item("metrics", to_py(py, &ep.metrics)?)?;
    d.set_item("trace", trace_dict(py, &ep)?)?;
    d.set_item("vehicle", to_py(py, &ep.vehicle)?)?;
    d.set_item("config", to_py(py, &ep.config)?)?;
    d.set_item("scenario", to_py(py, s.as_ref())?)?;
    d.set_item("bodies", bodies(py, &ep)?)?;
    let g = &ep.planner.parking.goal;
    d.set_item("goal", (g.center_x, g.center_y, g.heading))?;
    d.set_item("corners", ep.corners().map(|c| c.to_vec()).to_vec())?;
    d.set_item(
        "k_bounds",
        k_bounds(ep.vehicle.length_m, ep.vehicle.width_m),
    )?;
    d.set_item("seed", seed)?;
    if let Some((w, h)) = frame_size {
        let frame: Bound<'py, PyArray3<u8>> = crate::batch::render_episode(py, &ep, w, h)?;
        d.set_item("frame", frame)?;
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

/// The JSON text of the scenario the generator makes for `seed`
/// (`generator_json`: a `GeneratorConfig`, `"{}"` for the defaults).
#[pyfunction]
#[pyo3(signature = (generator_json = "{}", seed = 0))]
pub fn generate_scenario(
    generator_json: &str,
    #[pyo3(from_py_with = crate::convert::seed_arg)] seed: u64,
) -> Result<String> {
    let g: GeneratorConfig = serde_json::from_str(generator_json)
        .map_err(|e| Error::new(ErrorKind::Config, format!("generator configuration: {e}")))?;
    Ok(g.generate(seed)?.to_json())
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

/// The full specification of a vehicle argument (preset name, `(L, W)` or
/// JSON text), as a dict.
#[pyfunction]
pub fn vehicle_spec<'py>(py: Python<'py>, vehicle: VehicleArg) -> Result<Bound<'py, PyAny>> {
    Ok(to_py(py, &vehicle.spec()?)?)
}
