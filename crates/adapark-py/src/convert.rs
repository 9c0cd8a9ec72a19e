//! Conversions between Python arguments and core types.

use std::sync::Arc;

use adapark_core::sim::{Episode, EpisodeConfig, SimError};
use adapark_core::vehicle::{preset, preset_names, VehicleSpec};
use adapark_core::world::{load, GeneratorConfig, Scenario};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{Error, ErrorKind, Result};

/// Where the scenario of each episode comes from.
#[derive(Debug, Clone)]
pub enum ScenarioSource {
    /// The same scenario every episode.
    Fixed(Arc<Scenario>),
    /// A fresh scenario from the generator, seeded by the episode's seed.
    Generated(GeneratorConfig),
}

impl ScenarioSource {
    /// `scenario` is an embedded name, a path to a JSON file or JSON text
    /// (starting with `{`); `generator`, when given, is the JSON text of a
    /// generator configuration and takes precedence.
    pub fn parse(scenario: &str, generator: Option<&str>) -> Result<Self> {
        if let Some(text) = generator {
            let config: GeneratorConfig = serde_json::from_str(text).map_err(|e| {
                Error::new(ErrorKind::Config, format!("generator configuration: {e}"))
            })?;
            config.validate()?;
            return Ok(ScenarioSource::Generated(config));
        }
        let parsed = if scenario.trim_start().starts_with('{') {
            Scenario::from_json(scenario, "scenario JSON")?
        } else {
            load(scenario)?
        };
        Ok(ScenarioSource::Fixed(Arc::new(parsed)))
    }

    /// The scenario of an episode seeded by `seed`.
    pub fn get(&self, seed: u64) -> Result<Arc<Scenario>> {
        match self {
            ScenarioSource::Fixed(s) => Ok(Arc::clone(s)),
            ScenarioSource::Generated(g) => Ok(Arc::new(g.generate(seed)?)),
        }
    }

    /// A new episode of `vehicle` seeded by `seed`. A generated scenario
    /// whose start overlaps an obstacle or wall for this vehicle is drawn
    /// again, from seeds derived from `seed` and the attempt (so the same
    /// seed still gives the same episode), up to [`MAX_SCENARIO_DRAWS`]
    /// times: one bad draw must not end a long training run. A fixed
    /// scenario with a blocked start is an error at once.
    pub fn episode(
        &self,
        seed: u64,
        vehicle: VehicleSpec,
        config: EpisodeConfig,
    ) -> Result<Episode> {
        let mut attempt = 0;
        loop {
            let scenario_seed = redraw_seed(seed, attempt);
            match Episode::new(self.get(scenario_seed)?, vehicle.clone(), config.clone(), seed) {
                Err(SimError::StartBlocked { .. })
                    if matches!(self, ScenarioSource::Generated(_))
                        && attempt + 1 < MAX_SCENARIO_DRAWS =>
                {
                    attempt += 1
                }
                Err(SimError::StartBlocked { what }) if attempt > 0 => {
                    return Err(Error::new(
                        ErrorKind::Scenario,
                        format!(
                            "{MAX_SCENARIO_DRAWS} generated scenarios in a row put the start of the {} m × {} m vehicle on {what}; \
                             loosen the generator's start_clearance_m or obstacle ranges",
                            vehicle.length_m, vehicle.width_m
                        ),
                    ))
                }
                other => return Ok(other?),
            }
        }
    }
}

/// Most generated scenarios drawn for one episode before a blocked start is
/// an error (see [`ScenarioSource::episode`]).
pub const MAX_SCENARIO_DRAWS: u32 = 64;

/// The scenario seed of draw `attempt` for an episode seeded `seed`: `seed`
/// itself first, then a SplitMix64 mix of both.
pub fn redraw_seed(seed: u64, attempt: u32) -> u64 {
    if attempt == 0 {
        return seed;
    }
    let mut z = seed ^ (attempt as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A vehicle as Python gives it: a preset name, `(L, W)` in metres, or a
/// full specification as JSON text.
#[derive(Debug, Clone, PartialEq, FromPyObject, IntoPyObject)]
pub enum VehicleArg {
    /// Preset name, or JSON text of a `VehicleSpec` (starting with `{`).
    Name(String),
    /// Length and width, metres.
    Dimensions(f64, f64),
}

impl VehicleArg {
    /// The specification.
    pub fn spec(&self) -> Result<VehicleSpec> {
        match self {
            VehicleArg::Name(text) if text.trim_start().starts_with('{') => {
                let spec: VehicleSpec = serde_json::from_str(text).map_err(|e| {
                    Error::new(ErrorKind::Vehicle, format!("vehicle JSON: {e}"))
                })?;
                spec.validate()?;
                Ok(spec)
            }
            VehicleArg::Name(name) => preset(name).ok_or_else(|| {
                Error::new(
                    ErrorKind::Vehicle,
                    format!(
                        "unknown vehicle preset {name:?}; presets are: {} (or give (length_m, width_m))",
                        preset_names().join(", ")
                    ),
                )
            }),
            VehicleArg::Dimensions(l, w) => Ok(VehicleSpec::from_length_width(*l, *w)?),
        }
    }
}

/// Parses an episode configuration from JSON text (missing fields take
/// their defaults) and validates it.
pub fn episode_config(text: &str) -> Result<EpisodeConfig> {
    let config: EpisodeConfig = serde_json::from_str(text)
        .map_err(|e| Error::new(ErrorKind::Config, format!("episode configuration: {e}")))?;
    config
        .validate()
        .map_err(|e| Error::new(ErrorKind::Config, format!("episode configuration: {e}")))?;
    Ok(config)
}

/// A JSON value as the equivalent Python object.
pub fn json_to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(f)) => f.into_pyobject(py)?.into_any(),
            (None, None) => n.to_string().into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, json_to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// Any serialisable core value as a Python object (through its serde form).
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| PyErr::from(Error::new(ErrorKind::Base, format!("serialisation: {e}"))))?;
    json_to_py(py, &v)
}

/// Memory of one lane after its reset, bytes: an episode of an embedded or
/// generated scenario measures about 18 KiB (RSS over 20000 lanes), with
/// margin; a recorded trace adds one row per tick.
pub const LANE_BYTES: usize = 24 * 1024;

/// Fails, before anything is allocated, when `num_lanes` episodes of
/// `config` would need more memory than the machine has available now
/// (`MemAvailable` of `/proc/meminfo`; no check where that cannot be read).
pub fn check_lane_memory(num_lanes: usize, config: &EpisodeConfig) -> Result<()> {
    let trace = if config.record_trace {
        std::mem::size_of::<adapark_core::sim::TraceRow>() * config.max_ticks as usize
    } else {
        0
    };
    let per_lane = LANE_BYTES.saturating_add(trace);
    let need = per_lane.saturating_mul(num_lanes);
    let Some(available) = available_memory_bytes() else {
        return Ok(());
    };
    if need as u64 > available {
        return Err(Error::new(
            ErrorKind::Config,
            format!(
                "{num_lanes} lanes need about {} MiB ({per_lane} bytes each{}), more than the {} MiB available; use fewer lanes",
                need >> 20,
                if trace > 0 { ", with the recorded trace" } else { "" },
                available >> 20
            ),
        ));
    }
    Ok(())
}

/// `MemAvailable` of `/proc/meminfo`, bytes.
fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}
