//! Conversions between Python arguments and core types.

use adapark_core::batch::{VehicleChoice, MAX_LANES, MAX_TICKS_PER_STEP};
use adapark_core::render::episode_frame;
use adapark_core::sim::{Episode, EpisodeConfig, TraceColumns};
use adapark_core::vehicle::{VehicleError, VehicleSpec};
use numpy::prelude::*;
use numpy::{PyArray1, PyArray3};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyList, PyMapping, PyString, PyTuple};

use crate::errors::{Error, ErrorKind, Result};

/// A vehicle as Python gives it: a preset name, `(L, W)` in metres, a
/// mapping of its fields (held as their JSON text, `fields_json`), or
/// that JSON text (a complete specification or some of its fields).
#[derive(Debug, Clone, PartialEq, IntoPyObject)]
pub enum VehicleArg {
    /// Preset name, or JSON text of vehicle fields (starting with `{`).
    Name(String),
    /// Length and width, metres.
    Dimensions(f64, f64),
}

impl<'a, 'py> FromPyObject<'a, 'py> for VehicleArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(name) = obj.cast::<PyString>() {
            return Ok(VehicleArg::Name(name.to_str()?.to_owned()));
        }
        if let Ok(fields) = obj.cast::<PyMapping>() {
            return Ok(VehicleArg::Name(fields_json(&fields)?));
        }
        if obj.is_instance_of::<PyTuple>() {
            if let Ok((l, w)) = obj.extract::<(f64, f64)>() {
                return Ok(VehicleArg::Dimensions(l, w));
            }
        }
        Err(PyTypeError::new_err(format!(
            "vehicle must be a preset name, (length_m, width_m), a dict of vehicle fields \
             or their JSON text, got {}",
            short_repr(&obj)
        )))
    }
}

/// The JSON text (keys sorted) of a vehicle given by its `fields`: field
/// names to numbers, `name` to a string. A key that is not a string or a
/// value of another type (a bool, None, a list...) or not finite is an
/// `InvalidVehicleError` naming the field; the core checks the names and
/// the values (`VehicleFields`).
pub fn fields_json(fields: &Bound<'_, PyMapping>) -> Result<String> {
    let mut entries: Vec<(String, serde_json::Value)> = Vec::new();
    for item in fields.items()?.iter() {
        let (key, value): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
        let Ok(key) = key.cast::<PyString>() else {
            return Err(VehicleError::new(
                "fields",
                format!("must be named by strings, got {}", short_repr(&key)),
            )
            .into());
        };
        let key = key.to_str()?.to_owned();
        let bad = |why: &str| -> Error {
            VehicleError::new(key.clone(), format!("{why}, got {}", short_repr(&value))).into()
        };
        let json = if let Ok(text) = value.cast::<PyString>() {
            serde_json::Value::String(text.to_str()?.to_owned())
        } else if key == "name" {
            return Err(bad("must be a string"));
        } else if value.is_instance_of::<PyBool>() {
            return Err(bad("must be a number"));
        } else {
            let x: f64 = value.extract().map_err(|_| bad("must be a number"))?;
            serde_json::Number::from_f64(x)
                .map(serde_json::Value::Number)
                .ok_or_else(|| bad("must be finite"))?
        };
        entries.push((key, json));
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    let map: serde_json::Map<String, serde_json::Value> = entries.into_iter().collect();
    serde_json::to_string(&map)
        .map_err(|e| Error::new(ErrorKind::Vehicle, format!("vehicle fields: {e}")))
}

impl From<VehicleArg> for VehicleChoice {
    fn from(v: VehicleArg) -> Self {
        match v {
            VehicleArg::Name(name) => VehicleChoice::Name(name),
            VehicleArg::Dimensions(l, w) => VehicleChoice::Dimensions(l, w),
        }
    }
}

impl From<&VehicleChoice> for VehicleArg {
    fn from(v: &VehicleChoice) -> Self {
        match v {
            VehicleChoice::Name(name) => VehicleArg::Name(name.clone()),
            VehicleChoice::Dimensions(l, w) => VehicleArg::Dimensions(*l, *w),
        }
    }
}

impl VehicleArg {
    /// The specification (`VehicleChoice::spec`).
    pub fn spec(&self) -> Result<VehicleSpec> {
        Ok(VehicleChoice::from(self.clone()).spec()?)
    }
}

/// The per-tick trace as columns of numpy arrays (`k` and `groups_m`
/// ticks × 3).
pub fn trace_dict(py: Python<'_>, t: TraceColumns) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let n = t.k.len();
    let three = |rows: Vec<[f64; 3]>| {
        let flat: Vec<f64> = rows.into_iter().flatten().collect();
        PyArray1::from_vec(py, flat).reshape([n, 3])
    };
    d.set_item("time_s", PyArray1::from_vec(py, t.time_s))?;
    d.set_item("x_m", PyArray1::from_vec(py, t.x_m))?;
    d.set_item("y_m", PyArray1::from_vec(py, t.y_m))?;
    d.set_item("heading_rad", PyArray1::from_vec(py, t.heading_rad))?;
    d.set_item("steer_rad", PyArray1::from_vec(py, t.steer_rad))?;
    d.set_item("speed_m_s", PyArray1::from_vec(py, t.speed_m_s))?;
    d.set_item("k", three(t.k)?)?;
    d.set_item("groups_m", three(t.groups_m)?)?;
    d.set_item("avoiding", PyArray1::from_vec(py, t.avoiding))?;
    Ok(d)
}

/// A frame of `ep` (`adapark_core::render`) as a `height × width × 3`
/// uint8 array, drawn with the GIL released.
pub fn frame_array<'py>(
    py: Python<'py>,
    ep: &Episode,
    width: usize,
    height: usize,
) -> Result<Bound<'py, PyArray3<u8>>> {
    let canvas = py
        .detach(|| episode_frame(ep, width, height))
        .map_err(|e| Error::new(ErrorKind::Config, e.to_string()))?;
    Ok(PyArray1::from_vec(py, canvas.pixels).reshape([height, width, 3])?)
}

/// `T` from JSON text; an error names the field it is about (its path,
/// such as `planner.parking`) before serde's message.
pub fn from_json<T: serde::de::DeserializeOwned>(text: &str) -> std::result::Result<T, String> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        if path == "." {
            e.into_inner().to_string()
        } else {
            format!("{path}: {}", e.into_inner())
        }
    })
}

/// Parses an episode configuration from JSON text (missing fields take
/// their defaults) and validates it.
pub fn episode_config(text: &str) -> Result<EpisodeConfig> {
    let config: EpisodeConfig = from_json(text)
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

/// The range `[lo, hi]` as an error message says it.
fn range_text(lo: u64, hi: u64) -> String {
    if hi == u64::MAX {
        format!("an int >= {lo} and below 2**64")
    } else {
        format!("an int in [{lo}, {hi}]")
    }
}

/// A short `repr` of a Python value for an error message (a huge int or a
/// long list is cut).
fn short_repr(ob: &Bound<'_, PyAny>) -> String {
    let text = ob
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "<unprintable>".to_string());
    let ty = ob
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    let text = if text.chars().count() > 48 {
        format!("{}…", text.chars().take(48).collect::<String>())
    } else {
        text
    };
    format!("{text} ({ty})")
}

/// An integer argument in `[lo, hi]`: a Python int or anything with
/// `__index__` (numpy integers), not a bool. Anything else, a negative
/// number for an unsigned argument or a number too large included, is an
/// `InvalidConfigError` naming `what` (pyo3's own conversion would raise a
/// bare `OverflowError` or `TypeError`).
pub fn int_in(ob: &Bound<'_, PyAny>, what: &str, lo: u64, hi: u64) -> Result<u64> {
    let bad = || {
        Error::new(
            ErrorKind::Config,
            format!(
                "{what} must be {}, got {}",
                range_text(lo, hi),
                short_repr(ob)
            ),
        )
    };
    if ob.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    let v: i128 = ob.extract().map_err(|_| bad())?;
    if v < lo as i128 || v > hi as i128 {
        return Err(bad());
    }
    Ok(v as u64)
}

/// A sequence of integers in `[lo, hi]` (a list, a tuple, a range, a numpy
/// array); a bad entry is an `InvalidConfigError` naming `what[index]`.
pub fn int_list(ob: &Bound<'_, PyAny>, what: &str, lo: u64, hi: u64) -> Result<Vec<u64>> {
    if !ob.is_instance_of::<PyString>() && !ob.is_instance_of::<PyBytes>() {
        // The common case: pyo3's conversion of a list of ints in range.
        if let Ok(v) = ob.extract::<Vec<u64>>() {
            if v.iter().all(|x| (lo..=hi).contains(x)) {
                return Ok(v);
            }
        }
        if let Ok(items) = ob.try_iter() {
            let mut out = Vec::new();
            for (i, item) in items.enumerate() {
                out.push(int_in(&item?, &format!("{what}[{i}]"), lo, hi)?);
            }
            return Ok(out);
        }
    }
    Err(Error::new(
        ErrorKind::Config,
        format!(
            "{what} must be a list of ints ({} each), got {}",
            range_text(lo, hi),
            short_repr(ob)
        ),
    ))
}

/// `num_lanes` of a batch: an int in `[1, MAX_LANES]`.
pub fn num_lanes_arg(ob: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(int_in(ob, "num_lanes", 1, MAX_LANES)? as usize)
}

/// `ticks_per_step`: an int in `[1, MAX_TICKS_PER_STEP]`.
pub fn ticks_per_step_arg(ob: &Bound<'_, PyAny>) -> PyResult<u32> {
    Ok(int_in(ob, "ticks_per_step", 1, MAX_TICKS_PER_STEP)? as u32)
}

/// A `lane` index: an int >= 0 (the batch checks it against its lanes).
pub fn lane_arg(ob: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(int_in(ob, "lane", 0, usize::MAX as u64)? as usize)
}

/// An episode `seed`: an int in `[0, 2**64)`.
pub fn seed_arg(ob: &Bound<'_, PyAny>) -> PyResult<u64> {
    Ok(int_in(ob, "seed", 0, u64::MAX)?)
}

/// A frame `width` in pixels (the renderer checks 16 to 4096).
pub fn width_arg(ob: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(int_in(ob, "width", 0, usize::MAX as u64)? as usize)
}

/// A frame `height` in pixels (the renderer checks 16 to 4096).
pub fn height_arg(ob: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(int_in(ob, "height", 0, usize::MAX as u64)? as usize)
}

/// `seeds` of a reset or a step's restarts: ints in `[0, 2**64)`.
pub fn seeds_arg(ob: &Bound<'_, PyAny>) -> PyResult<Vec<u64>> {
    Ok(int_list(ob, "seeds", 0, u64::MAX)?)
}

/// `lanes` of a reset: lane indices (ints >= 0; the batch checks them
/// against its lanes).
pub fn lanes_arg(ob: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    Ok(int_list(ob, "lanes", 0, usize::MAX as u64)?
        .into_iter()
        .map(|v| v as usize)
        .collect())
}

/// `frame_size` of `simulate`: `(width, height)` in pixels.
pub fn frame_size_arg(ob: &Bound<'_, PyAny>) -> PyResult<(usize, usize)> {
    let v = int_list(ob, "frame_size", 0, usize::MAX as u64)?;
    match v[..] {
        [w, h] => Ok((w as usize, h as usize)),
        _ => Err(Error::new(
            ErrorKind::Config,
            format!(
                "frame_size must be (width, height) in pixels, got {} values",
                v.len()
            ),
        )
        .into()),
    }
}
