//! `NativeBatch`: a core `BatchEngine` behind preallocated numpy arrays.
//! Conversion, GIL release and pickling glue only; the engine is
//! `adapark_core::batch`.

use adapark_core::batch::{
    ActionBounds, ActionMode, BatchEngine, BatchSettings, LaneOutputs, LaneRecord, ScenarioSource,
    REWARD_TERM_NAMES,
};
use adapark_core::sim::OBS_SIZE;
use numpy::prelude::*;
use numpy::{
    PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1,
    PyReadwriteArray2,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};

use crate::convert::{self, episode_config, frame_array, to_py, trace_dict, VehicleArg};
use crate::errors::{Error, ErrorKind, Result};

/// A lane's record as pickled: a dict of the core `LaneRecord`'s fields.
#[derive(Debug, Clone, PartialEq, FromPyObject, IntoPyObject)]
#[pyo3(from_item_all)]
struct LaneState {
    seed: u64,
    vehicle: VehicleArg,
    actions: Vec<f32>,
    steps: u32,
    ran_to_end: bool,
}

impl From<LaneState> for LaneRecord {
    fn from(s: LaneState) -> Self {
        LaneRecord {
            seed: s.seed,
            vehicle: s.vehicle.into(),
            actions: s.actions,
            steps: s.steps,
            ran_to_end: s.ran_to_end,
        }
    }
}

impl From<&LaneRecord> for LaneState {
    fn from(r: &LaneRecord) -> Self {
        LaneState {
            seed: r.seed,
            vehicle: (&r.vehicle).into(),
            actions: r.actions.clone(),
            steps: r.steps,
            ran_to_end: r.ran_to_end,
        }
    }
}

/// A batch of parking episodes stepped together in Rust.
///
/// Observations, rewards, termination flags and reward terms are written
/// into arrays owned by the batch and returned by `reset`/`step`; they are
/// overwritten by the next call, so copy what you keep.
#[pyclass(module = "adapark._adapark")]
pub struct NativeBatch {
    /// The constructor's arguments, for pickling.
    args: Py<PyTuple>,
    engine: BatchEngine,
    obs: Py<PyArray2<f32>>,
    rewards: Py<PyArray1<f32>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    terms: Py<PyArray2<f64>>,
    codes: Py<PyArray1<u8>>,
}

/// The output arrays borrowed writeable for one call.
struct Borrowed<'py> {
    obs: PyReadwriteArray2<'py, f32>,
    rewards: PyReadwriteArray1<'py, f32>,
    terminated: PyReadwriteArray1<'py, bool>,
    truncated: PyReadwriteArray1<'py, bool>,
    terms: PyReadwriteArray2<'py, f64>,
    codes: PyReadwriteArray1<'py, u8>,
}

impl Borrowed<'_> {
    fn outputs(&mut self) -> Result<LaneOutputs<'_>> {
        Ok(LaneOutputs {
            obs: self.obs.as_slice_mut().map_err(borrow_error)?,
            rewards: self.rewards.as_slice_mut().map_err(borrow_error)?,
            terminated: self.terminated.as_slice_mut().map_err(borrow_error)?,
            truncated: self.truncated.as_slice_mut().map_err(borrow_error)?,
            terms: self.terms.as_slice_mut().map_err(borrow_error)?,
            codes: self.codes.as_slice_mut().map_err(borrow_error)?,
        })
    }
}

impl NativeBatch {
    /// The output arrays, borrowed writeable.
    fn borrow<'py>(&self, py: Python<'py>) -> Result<Borrowed<'py>> {
        Ok(Borrowed {
            obs: self.obs.bind(py).try_readwrite().map_err(borrow_error)?,
            rewards: self
                .rewards
                .bind(py)
                .try_readwrite()
                .map_err(borrow_error)?,
            terminated: self
                .terminated
                .bind(py)
                .try_readwrite()
                .map_err(borrow_error)?,
            truncated: self
                .truncated
                .bind(py)
                .try_readwrite()
                .map_err(borrow_error)?,
            terms: self.terms.bind(py).try_readwrite().map_err(borrow_error)?,
            codes: self.codes.bind(py).try_readwrite().map_err(borrow_error)?,
        })
    }

    /// Runs `call` on the engine and the output arrays with the GIL
    /// released.
    fn with_engine<T: Send>(
        &mut self,
        py: Python<'_>,
        call: impl FnOnce(
                &mut BatchEngine,
                &mut LaneOutputs<'_>,
            ) -> Result<T, adapark_core::batch::BatchError>
            + Send,
    ) -> Result<T> {
        let mut arrays = self.borrow(py)?;
        let mut out = arrays.outputs()?;
        let engine = &mut self.engine;
        Ok(py.detach(|| call(engine, &mut out))?)
    }

    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            [
                self.obs.bind(py).clone().into_any(),
                self.rewards.bind(py).clone().into_any(),
                self.terminated.bind(py).clone().into_any(),
                self.truncated.bind(py).clone().into_any(),
            ],
        )
    }

    /// An independent copy: same episodes, new output arrays.
    fn duplicate(&self, py: Python<'_>) -> PyResult<Self> {
        Ok(NativeBatch {
            args: self.args.clone_ref(py),
            engine: self.engine.clone(),
            obs: copy_array(py, &self.obs)?,
            rewards: copy_array(py, &self.rewards)?,
            terminated: copy_array(py, &self.terminated)?,
            truncated: copy_array(py, &self.truncated)?,
            terms: copy_array(py, &self.terms)?,
            codes: copy_array(py, &self.codes)?,
        })
    }
}

/// The batch borrowed for a call that changes it, or a `CallOrderError`
/// when another thread is inside a call on it (pyo3 would raise a bare
/// `RuntimeError: Already borrowed`).
fn exclusive<'py>(slf: &Bound<'py, NativeBatch>) -> Result<PyRefMut<'py, NativeBatch>> {
    slf.try_borrow_mut()
        .map_err(|_| crate::errors::busy("NativeBatch"))
}

/// The batch borrowed for a call that reads it, or a `CallOrderError` when
/// another thread is inside a call that changes it.
fn shared<'py>(slf: &Bound<'py, NativeBatch>) -> Result<PyRef<'py, NativeBatch>> {
    slf.try_borrow()
        .map_err(|_| crate::errors::busy("NativeBatch"))
}

fn borrow_error(e: impl std::fmt::Display) -> Error {
    Error::new(
        ErrorKind::CallOrder,
        format!("the batch's output arrays are borrowed elsewhere or not writeable: {e}"),
    )
}

fn copy_array<T: pyo3::PyTypeCheck>(py: Python<'_>, a: &Py<T>) -> PyResult<Py<T>> {
    Ok(a.bind(py)
        .as_any()
        .call_method0("copy")?
        .cast_into::<T>()?
        .unbind())
}

fn choices(v: Option<Vec<VehicleArg>>) -> Option<Vec<adapark_core::batch::VehicleChoice>> {
    v.map(|v| v.into_iter().map(Into::into).collect())
}

#[pymethods]
impl NativeBatch {
    /// See the stub file `adapark/_adapark.pyi` for the documentation.
    #[new]
    #[pyo3(signature = (
        num_lanes,
        scenario = "paper-static".to_string(),
        vehicle = VehicleArg::Name("i20".to_string()),
        config_json = "{}".to_string(),
        action_mode = "eta".to_string(),
        action_low = Vec::new(),
        action_high = Vec::new(),
        ticks_per_step = 1,
        generator = None,
    ), text_signature = "(num_lanes, scenario='paper-static', vehicle='i20', config_json='{}', action_mode='eta', action_low=[], action_high=[], ticks_per_step=1, generator=None)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = convert::num_lanes_arg)] num_lanes: usize,
        scenario: String,
        vehicle: VehicleArg,
        config_json: String,
        action_mode: String,
        action_low: Vec<f32>,
        action_high: Vec<f32>,
        #[pyo3(from_py_with = convert::ticks_per_step_arg)] ticks_per_step: u32,
        generator: Option<String>,
    ) -> Result<Self> {
        let mode = ActionMode::parse(&action_mode)?;
        let bounds = ActionBounds::new(mode, &action_low, &action_high)?;
        let source = ScenarioSource::parse(&scenario, generator.as_deref())?;
        let config = episode_config(&config_json)?;
        let engine = BatchEngine::new(BatchSettings {
            num_lanes,
            source,
            config,
            bounds,
            ticks_per_step,
            vehicle: vehicle.clone().into(),
        })?;
        let args = (
            num_lanes,
            scenario,
            vehicle,
            config_json,
            action_mode,
            action_low,
            action_high,
            ticks_per_step,
            generator,
        )
            .into_pyobject(py)?
            .unbind();
        let n = num_lanes;
        Ok(NativeBatch {
            engine,
            obs: PyArray2::zeros(py, [n, OBS_SIZE], false).unbind(),
            rewards: PyArray1::zeros(py, n, false).unbind(),
            terminated: PyArray1::zeros(py, n, false).unbind(),
            truncated: PyArray1::zeros(py, n, false).unbind(),
            terms: PyArray2::zeros(py, [n, REWARD_TERM_NAMES.len()], false).unbind(),
            codes: PyArray1::zeros(py, n, false).unbind(),
            args,
        })
    }

    /// Number of lanes.
    #[getter]
    fn num_lanes(slf: &Bound<'_, Self>) -> Result<usize> {
        Ok(shared(slf)?.engine.settings().num_lanes)
    }

    /// The action mode's name.
    #[getter]
    fn action_mode(slf: &Bound<'_, Self>) -> Result<String> {
        Ok(shared(slf)?.engine.mode().name().to_string())
    }

    /// Values per action row.
    #[getter]
    fn action_dim(slf: &Bound<'_, Self>) -> Result<usize> {
        Ok(shared(slf)?.engine.mode().dim())
    }

    /// Control ticks per step.
    #[getter]
    fn ticks_per_step(slf: &Bound<'_, Self>) -> Result<u32> {
        Ok(shared(slf)?.engine.settings().ticks_per_step)
    }

    /// The episode configuration in force, as JSON.
    #[getter]
    fn config_json(slf: &Bound<'_, Self>) -> Result<String> {
        let this = shared(slf)?;
        Ok(serde_json::to_string(&this.engine.settings().config).unwrap_or_default())
    }

    /// Observations, lanes × 26 float32 (see `OBS_NAMES`).
    #[getter]
    fn observations<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray2<f32>>> {
        Ok(shared(slf)?.obs.bind(slf.py()).clone())
    }

    /// Rewards of the last step, float32 per lane.
    #[getter]
    fn rewards<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<f32>>> {
        Ok(shared(slf)?.rewards.bind(slf.py()).clone())
    }

    /// Lanes that ended by parking or collision at the last step.
    #[getter]
    fn terminated<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<bool>>> {
        Ok(shared(slf)?.terminated.bind(slf.py()).clone())
    }

    /// Lanes that ended by timeout at the last step.
    #[getter]
    fn truncated<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<bool>>> {
        Ok(shared(slf)?.truncated.bind(slf.py()).clone())
    }

    /// Reward terms of the last step, lanes × 5 float64 (`REWARD_TERM_NAMES`).
    #[getter]
    fn reward_terms<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray2<f64>>> {
        Ok(shared(slf)?.terms.bind(slf.py()).clone())
    }

    /// Outcome of each lane after the last call, a code of `OUTCOME_NAMES`.
    #[getter]
    fn outcome_codes<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<u8>>> {
        Ok(shared(slf)?.codes.bind(slf.py()).clone())
    }

    #[pyo3(signature = (seeds, lanes = None, vehicles = None))]
    fn reset<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::seeds_arg)] seeds: Vec<u64>,
        lanes: Option<Bound<'py, PyAny>>,
        vehicles: Option<Vec<VehicleArg>>,
    ) -> Result<Bound<'py, PyArray2<f32>>> {
        let lanes = lanes
            .filter(|l| !l.is_none())
            .map(|l| convert::lanes_arg(&l))
            .transpose()?;
        let mut this = exclusive(slf)?;
        this.with_engine(slf.py(), |e, out| {
            e.reset(seeds, lanes, choices(vehicles), out)
        })?;
        Ok(this.obs.bind(slf.py()).clone())
    }

    #[pyo3(signature = (actions = None, restart = None, seeds = None, vehicles = None))]
    fn step<'py>(
        slf: &Bound<'py, Self>,
        actions: Option<PyReadonlyArray2<'py, f32>>,
        restart: Option<PyReadonlyArray1<'py, bool>>,
        seeds: Option<Bound<'py, PyAny>>,
        vehicles: Option<Vec<VehicleArg>>,
    ) -> Result<Bound<'py, PyTuple>> {
        let seeds = seeds
            .filter(|s| !s.is_none())
            .map(|s| convert::seeds_arg(&s))
            .transpose()?;
        let py = slf.py();
        let mut this = exclusive(slf)?;
        let view = actions.as_ref().map(|a| a.as_array());
        // C-contiguous (the usual case) without a copy; otherwise in
        // row-major order, which is the order of the checks.
        let copied: Option<Vec<f32>> = view
            .as_ref()
            .filter(|v| v.as_slice().is_none())
            .map(|v| v.iter().copied().collect());
        let actions = view.as_ref().map(|v| {
            let values = v.as_slice().or(copied.as_deref()).unwrap_or(&[]);
            (v.shape(), values)
        });
        let restart: Option<Vec<bool>> = restart.map(|m| m.as_array().iter().copied().collect());
        let seeds = seeds.unwrap_or_default();
        this.with_engine(py, |e, out| {
            e.step(actions, restart.as_deref(), seeds, choices(vehicles), out)
        })?;
        Ok(this.arrays(py)?)
    }

    fn run_to_end<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyTuple>> {
        let mut this = exclusive(slf)?;
        this.with_engine(slf.py(), |e, out| e.run_to_end(out))?;
        Ok(this.arrays(slf.py())?)
    }

    /// Ends the batch: its episodes are dropped and every later call but
    /// the getters of the output arrays is a `CallOrderError`.
    fn close(slf: &Bound<'_, Self>) -> Result<()> {
        exclusive(slf)?.engine.close();
        Ok(())
    }

    /// True after `close()`.
    #[getter]
    fn closed(slf: &Bound<'_, Self>) -> Result<bool> {
        Ok(shared(slf)?.engine.closed())
    }

    /// Fails unless every vehicle of `vehicles` can start an episode in the
    /// batch's scenario, with an error naming the first that cannot and the
    /// scenario (the envs check every vehicle they may draw up front).
    fn check_vehicles(slf: &Bound<'_, Self>, vehicles: Vec<VehicleArg>) -> Result<()> {
        let this = shared(slf)?;
        this.engine.check_open()?;
        for v in vehicles {
            this.engine.check_vehicle(&v.into())?;
        }
        Ok(())
    }

    fn outcomes(slf: &Bound<'_, Self>) -> Result<Vec<&'static str>> {
        Ok(shared(slf)?
            .engine
            .lanes()
            .iter()
            .map(|l| l.outcome.as_str())
            .collect())
    }

    fn metrics<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<Bound<'py, PyAny>> {
        Ok(to_py(slf.py(), &shared(slf)?.engine.lane(lane)?.metrics)?)
    }

    fn lane_info<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<Bound<'py, PyDict>> {
        let (this, py) = (shared(slf)?, slf.py());
        let ep = this.engine.lane(lane)?;
        let seed = this.engine.record(lane).map_or(0, |r| r.seed);
        let steps = this.engine.record(lane).map_or(0, |r| r.steps);
        let sm = ep.summary();
        let d = PyDict::new(py);
        d.set_item("seed", seed)?;
        d.set_item("steps", steps)?;
        d.set_item("ticks", sm.ticks)?;
        d.set_item("time_s", sm.time_s)?;
        d.set_item("outcome", sm.outcome.as_str())?;
        d.set_item("scenario", sm.scenario.as_str())?;
        d.set_item("vehicle", to_py(py, &sm.vehicle)?)?;
        d.set_item("k", sm.k.to_vec())?;
        d.set_item("k_bounds", sm.k_bounds)?;
        d.set_item("center", sm.center.to_vec())?;
        d.set_item("heading_rad", sm.heading_rad)?;
        d.set_item("corners", sm.corners.map(|c| c.to_vec()).to_vec())?;
        d.set_item("goal", sm.goal)?;
        d.set_item("world_size_m", sm.world_size_m)?;
        Ok(d)
    }

    fn trace<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<Bound<'py, PyDict>> {
        Ok(trace_dict(
            slf.py(),
            shared(slf)?.engine.lane(lane)?.trace_columns(),
        )?)
    }

    fn scenario_json(
        slf: &Bound<'_, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<String> {
        Ok(shared(slf)?.engine.lane(lane)?.world.scenario.to_json())
    }

    #[pyo3(signature = (lane = 0, width = 600, height = 600))]
    fn render_rgb<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
        #[pyo3(from_py_with = convert::width_arg)] width: usize,
        #[pyo3(from_py_with = convert::height_arg)] height: usize,
    ) -> Result<Bound<'py, PyArray3<u8>>> {
        frame_array(slf.py(), shared(slf)?.engine.lane(lane)?, width, height)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = shared(slf)?;
        let cls: Bound<'py, PyType> = py.get_type::<NativeBatch>();
        let args = this.args.bind(py).clone();
        let state: Vec<LaneState> = this.engine.records().iter().map(Into::into).collect();
        let state = state.into_pyobject(py)?;
        PyTuple::new(py, [cls.into_any(), args.into_any(), state.into_any()])
    }

    fn __setstate__(&mut self, py: Python<'_>, state: Vec<LaneState>) -> Result<()> {
        let records: Vec<LaneRecord> = state.into_iter().map(Into::into).collect();
        self.with_engine(py, |e, out| e.restore(records, out))
    }

    fn __copy__(slf: &Bound<'_, Self>) -> PyResult<Self> {
        shared(slf)?.duplicate(slf.py())
    }

    fn __deepcopy__(slf: &Bound<'_, Self>, _memo: Bound<'_, PyAny>) -> PyResult<Self> {
        shared(slf)?.duplicate(slf.py())
    }
}
