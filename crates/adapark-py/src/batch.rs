//! `NativeBatch`: a `adapark_core::batch::Batch` of lanes behind
//! preallocated numpy arrays.

use adapark_core::batch::{
    check_lane_memory, check_sizes, outcome_code, reward_term_row, step_lane, ActionBounds,
    ActionMode, Batch, LaneStep, ScenarioSource, REWARD_TERM_NAMES,
};
use adapark_core::control::{k_bounds, Adaptation};
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, RewardTerms, OBS_SIZE};
use numpy::prelude::*;
use numpy::{PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use rayon::prelude::*;

use crate::convert::{self, check_fits, episode_config, to_py, VehicleArg};
use crate::errors::{Error, ErrorKind, Result};
use crate::render;

/// How a lane was started and what it was given since: enough to replay
/// it exactly (pickling).
#[derive(Debug, Clone, PartialEq, FromPyObject, IntoPyObject)]
#[pyo3(from_item_all)]
struct LaneRecord {
    seed: u64,
    vehicle: VehicleArg,
    /// Action rows since the reset, clipped, `dim` values each.
    actions: Vec<f32>,
    /// Steps since the reset.
    steps: u32,
    /// `run_to_end` was called after those steps.
    ran_to_end: bool,
}

/// The constructor arguments, kept for pickling.
#[derive(Debug, Clone, IntoPyObject)]
struct Args {
    num_lanes: usize,
    scenario: String,
    vehicle: VehicleArg,
    config_json: String,
    action_mode: String,
    action_low: Vec<f32>,
    action_high: Vec<f32>,
    ticks_per_step: u32,
    generator: Option<String>,
}

/// A batch of parking episodes stepped together in Rust.
///
/// Observations, rewards, termination flags and reward terms are written
/// into arrays owned by the batch and returned by `reset`/`step`; they are
/// overwritten by the next call, so copy what you keep.
#[pyclass(module = "adapark._adapark")]
pub struct NativeBatch {
    args: Args,
    source: ScenarioSource,
    config: EpisodeConfig,
    mode: ActionMode,
    bounds: ActionBounds,
    batch: Batch,
    /// A fresh episode of the fixed scenario and the batch's vehicle, which
    /// new episodes of that vehicle copy (`Episode::reseeded`) instead of
    /// building; `None` for generated scenarios.
    template: Option<Episode>,
    records: Vec<LaneRecord>,
    results: Vec<LaneStep>,
    obs: Py<PyArray2<f32>>,
    rewards: Py<PyArray1<f32>>,
    terminated: Py<PyArray1<bool>>,
    truncated: Py<PyArray1<bool>>,
    terms: Py<PyArray2<f64>>,
    codes: Py<PyArray1<u8>>,
    /// `close()` was called.
    closed: bool,
}

fn call_order(message: impl Into<String>) -> Error {
    Error::new(ErrorKind::CallOrder, message)
}

impl NativeBatch {
    fn build(py: Python<'_>, args: Args) -> Result<Self> {
        check_sizes(args.num_lanes, args.ticks_per_step)?;
        let mode = ActionMode::parse(&args.action_mode)?;
        let bounds = ActionBounds::new(mode, &args.action_low, &args.action_high)?;
        let source = ScenarioSource::parse(&args.scenario, args.generator.as_deref())?;
        let config = episode_config(&args.config_json)?;
        check_lane_memory(args.num_lanes, &config)?;
        // Fail at construction, not at the first reset, on a bad vehicle or
        // a start pose that overlaps an obstacle.
        let probe = check_fits(&source, &args.vehicle, &config)?;
        let template = matches!(source, ScenarioSource::Fixed(_)).then_some(probe);
        let n = args.num_lanes;
        Ok(NativeBatch {
            source,
            config,
            mode,
            bounds,
            batch: Batch::default(),
            template,
            records: Vec::new(),
            results: vec![LaneStep::default(); n],
            obs: PyArray2::zeros(py, [n, OBS_SIZE], false).unbind(),
            rewards: PyArray1::zeros(py, n, false).unbind(),
            terminated: PyArray1::zeros(py, n, false).unbind(),
            truncated: PyArray1::zeros(py, n, false).unbind(),
            terms: PyArray2::zeros(py, [n, REWARD_TERM_NAMES.len()], false).unbind(),
            codes: PyArray1::zeros(py, n, false).unbind(),
            closed: false,
            args,
        })
    }

    fn lane(&self, lane: usize) -> Result<&Episode> {
        self.check_open()?;
        if self.batch.is_empty() {
            return Err(call_order("call reset() first"));
        }
        self.batch.lanes.get(lane).ok_or_else(|| {
            Error::new(
                ErrorKind::Config,
                format!(
                    "lane {lane} out of range for a batch of {} lanes",
                    self.args.num_lanes
                ),
            )
        })
    }

    /// A new episode for a lane, with the initial factors and η of an
    /// `initial_k` action when given.
    fn episode(&self, seed: u64, vehicle: &VehicleArg, initial: Option<&[f32]>) -> Result<Episode> {
        let spec = vehicle.spec()?;
        if initial.is_none() {
            if let Some(ep) = self
                .template
                .as_ref()
                .filter(|t| t.vehicle == spec)
                .and_then(|t| t.reseeded(seed))
            {
                return Ok(ep);
            }
        }
        let mut config = self.config.clone();
        if let Some(a) = initial {
            for i in 0..3 {
                config.planner.initial_k[i] = a[i] as f64;
                config.planner.eta[i] = a[3 + i] as f64;
            }
        }
        Ok(self.source.episode(seed, spec, config)?)
    }

    /// New episodes, one per `(seed, vehicle)`, built with the GIL released
    /// and, when there are several, on rayon's pool (building an episode
    /// costs about as much as a hundred ticks).
    fn episodes(&self, py: Python<'_>, jobs: &[(u64, &VehicleArg)]) -> Result<Vec<Episode>> {
        let build = |&(seed, vehicle): &(u64, &VehicleArg)| self.episode(seed, vehicle, None);
        if jobs.len() < 2 {
            return jobs.iter().map(build).collect();
        }
        py.detach(|| jobs.par_iter().map(build).collect())
    }

    /// Resets lanes `targets` from their records (already in place).
    fn start_lanes(&mut self, py: Python<'_>, targets: &[usize]) -> Result<()> {
        let jobs: Vec<(u64, &VehicleArg)> = targets
            .iter()
            .map(|&i| (self.records[i].seed, &self.records[i].vehicle))
            .collect();
        let made = self.episodes(py, &jobs)?;
        if self.batch.is_empty() {
            self.batch = Batch::new(made);
        } else {
            for (&i, ep) in targets.iter().zip(made) {
                self.batch.lanes[i] = ep;
            }
        }
        let obs = self.obs.bind(py).clone();
        let mut rw = obs.try_readwrite().map_err(borrow_error)?;
        let out = rw.as_slice_mut().map_err(borrow_error)?;
        for &i in targets {
            self.batch.lanes[i].observe(&mut out[i * OBS_SIZE..(i + 1) * OBS_SIZE]);
        }
        drop(rw);
        self.write_results(py, targets, true)
    }

    /// Copies `results` of `targets` into the reward and flag arrays (zeros
    /// when `clear`).
    fn write_results(&self, py: Python<'_>, targets: &[usize], clear: bool) -> Result<()> {
        let rewards = self.rewards.bind(py).clone();
        let terminated = self.terminated.bind(py).clone();
        let truncated = self.truncated.bind(py).clone();
        let terms = self.terms.bind(py).clone();
        let codes = self.codes.bind(py).clone();
        let mut r = rewards.try_readwrite().map_err(borrow_error)?;
        let mut te = terminated.try_readwrite().map_err(borrow_error)?;
        let mut tr = truncated.try_readwrite().map_err(borrow_error)?;
        let mut tm = terms.try_readwrite().map_err(borrow_error)?;
        let mut oc = codes.try_readwrite().map_err(borrow_error)?;
        let (r, te, tr, tm, oc) = (
            r.as_slice_mut().map_err(borrow_error)?,
            te.as_slice_mut().map_err(borrow_error)?,
            tr.as_slice_mut().map_err(borrow_error)?,
            tm.as_slice_mut().map_err(borrow_error)?,
            oc.as_slice_mut().map_err(borrow_error)?,
        );
        let k = REWARD_TERM_NAMES.len();
        for &i in targets {
            let res = if clear {
                LaneStep::default()
            } else {
                self.results[i]
            };
            let t: RewardTerms = res.terms;
            r[i] = t.total() as f32;
            oc[i] = self
                .batch
                .lanes
                .get(i)
                .map_or(0, |l| outcome_code(l.outcome));
            te[i] = res.terminated;
            tr[i] = res.truncated;
            tm[i * k..(i + 1) * k].copy_from_slice(&reward_term_row(&t));
        }
        Ok(())
    }

    /// Validates and clips an action array into rows of `dim` values.
    fn clipped_actions(&self, actions: Option<PyReadonlyArray2<'_, f32>>) -> Result<Vec<f32>> {
        let Some(actions) = actions else {
            return Ok(self.bounds.clip(self.args.num_lanes, None)?);
        };
        let view = actions.as_array();
        // C-contiguous (the usual case) without a copy; otherwise in
        // row-major order, which is the order of the checks.
        let copied;
        let values = match view.as_slice() {
            Some(flat) => flat,
            None => {
                copied = view.iter().copied().collect::<Vec<f32>>();
                &copied
            }
        };
        Ok(self
            .bounds
            .clip(self.args.num_lanes, Some((view.shape(), values)))?)
    }

    /// Fails after `close()`.
    fn check_open(&self) -> Result<()> {
        if self.closed {
            return Err(call_order(
                "this environment is closed; make a new one to simulate again",
            ));
        }
        Ok(())
    }

    /// Fails unless every lane not marked in `skip` is still running.
    fn check_running(&self, skip: &[bool]) -> Result<()> {
        self.check_open()?;
        if self.batch.is_empty() {
            return Err(call_order("call reset() before step()"));
        }
        if let Some((i, lane)) =
            self.batch.lanes.iter().enumerate().find(|(i, l)| {
                l.outcome != Outcome::Running && !skip.get(*i).copied().unwrap_or(false)
            })
        {
            return Err(call_order(format!(
                "lane {i} has already ended ({}); reset it before stepping again",
                lane.outcome.as_str()
            )));
        }
        Ok(())
    }

    /// Steps every lane with these clipped rows (`InitialK`: restarts each
    /// lane with its row and runs it to the end), except the lanes of
    /// `restart`, which take their new episode instead (reward 0, flags
    /// false, the new episode's first observation).
    ///
    /// The core steps every other lane (`Batch::step_except`); a restarted
    /// lane is not stepped.
    fn advance(
        &mut self,
        py: Python<'_>,
        rows: Vec<f32>,
        to_end: bool,
        restart: Vec<(usize, Episode)>,
    ) -> Result<()> {
        let n = self.args.num_lanes;
        let dim = self.mode.dim();
        let mut restarting = vec![false; n];
        for (i, _) in &restart {
            restarting[*i] = true;
        }
        let stepping = restart.len() < n;
        if stepping && self.mode == ActionMode::InitialK && !to_end {
            let mut fresh = Vec::with_capacity(n);
            for (i, r) in self.records.iter().enumerate() {
                if r.steps > 0 {
                    return Err(call_order(format!(
                        "lane {i} already took its one step; reset it first"
                    )));
                }
                fresh.push(self.episode(
                    r.seed,
                    &r.vehicle,
                    Some(&rows[i * dim..(i + 1) * dim]),
                )?);
            }
            self.batch.lanes = fresh;
        }
        let obs = self.obs.bind(py).clone();
        let mut rw = obs.try_readwrite().map_err(borrow_error)?;
        let out = rw.as_slice_mut().map_err(borrow_error)?;
        if stepping {
            let (controls, ticks): (Vec<Control>, u32) =
                if to_end || self.mode == ActionMode::InitialK {
                    (
                        vec![Control::Planner(Adaptation::Configured); n],
                        self.config.max_ticks,
                    )
                } else {
                    (
                        (0..n)
                            .map(|i| self.mode.control(&rows[i * dim..(i + 1) * dim]))
                            .collect(),
                        self.args.ticks_per_step,
                    )
                };
            let batch = &mut self.batch;
            let results = &mut self.results;
            let skip = &restarting;
            py.detach(|| batch.step_except(&controls, ticks, out, results, skip))?;
        }
        for (i, ep) in restart {
            ep.observe(&mut out[i * OBS_SIZE..(i + 1) * OBS_SIZE]);
            self.batch.lanes[i] = ep;
            self.results[i] = LaneStep::default();
        }
        drop(rw);
        for (i, r) in self.records.iter_mut().enumerate() {
            if restarting[i] {
                continue;
            }
            if to_end {
                r.ran_to_end = true;
            } else {
                r.actions.extend_from_slice(&rows[i * dim..(i + 1) * dim]);
                r.steps += 1;
            }
        }
        let all: Vec<usize> = (0..n).collect();
        self.write_results(py, &all, false)
    }

    /// One vehicle per lane to reset: `vehicles`, or the batch's vehicle.
    fn lane_vehicles(
        &self,
        count: usize,
        vehicles: Option<Vec<VehicleArg>>,
    ) -> Result<Vec<VehicleArg>> {
        match vehicles {
            Some(v) if v.len() != count => Err(Error::new(
                ErrorKind::Vehicle,
                format!(
                    "one vehicle per lane reset ({count}) is needed, got {}",
                    v.len()
                ),
            )),
            Some(v) => Ok(v),
            None => Ok(vec![self.args.vehicle.clone(); count]),
        }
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

    /// Replays one lane's record into its episode (pickling).
    fn replay(&mut self, lane: usize) -> Result<()> {
        let r = self.records[lane].clone();
        let dim = self.mode.dim();
        if r.actions.len() != r.steps as usize * dim {
            return Err(Error::new(
                ErrorKind::Config,
                format!(
                    "pickled lane {lane} has {} action values for {} steps of {dim}",
                    r.actions.len(),
                    r.steps
                ),
            ));
        }
        let initial = (self.mode == ActionMode::InitialK && r.steps > 0).then(|| &r.actions[..dim]);
        let mut ep = self.episode(r.seed, &r.vehicle, initial)?;
        let mut last = LaneStep::default();
        for s in 0..r.steps as usize {
            let row = &r.actions[s * dim..(s + 1) * dim];
            let ticks = if self.mode == ActionMode::InitialK {
                self.config.max_ticks
            } else {
                self.args.ticks_per_step
            };
            last = step_lane(&mut ep, self.mode.control(row), ticks)?;
        }
        if r.ran_to_end {
            last = step_lane(
                &mut ep,
                Control::Planner(Adaptation::Configured),
                self.config.max_ticks,
            )?;
        }
        self.results[lane] = last;
        self.batch.lanes[lane] = ep;
        Ok(())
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

/// The calls that change the batch, behind [`exclusive`].
impl NativeBatch {
    fn reset_lanes<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<u64>,
        lanes: Option<Vec<usize>>,
        vehicles: Option<Vec<VehicleArg>>,
    ) -> Result<Bound<'py, PyArray2<f32>>> {
        self.check_open()?;
        let n = self.args.num_lanes;
        let targets: Vec<usize> = match lanes {
            Some(l) => {
                if self.batch.is_empty() && l.len() != n {
                    return Err(call_order(
                        "the first reset() must reset every lane (lanes=None)",
                    ));
                }
                l
            }
            None => (0..n).collect(),
        };
        let mut seen = vec![false; n];
        for &i in &targets {
            if i >= n || std::mem::replace(&mut seen[i], true) {
                return Err(Error::new(
                    ErrorKind::Config,
                    format!("lanes must be distinct indices below {n}, got {targets:?}"),
                ));
            }
        }
        if seeds.len() != targets.len() {
            return Err(Error::new(
                ErrorKind::Config,
                format!(
                    "reset() needs one seed per lane reset ({}), got {}",
                    targets.len(),
                    seeds.len()
                ),
            ));
        }
        let vehicles = self.lane_vehicles(targets.len(), vehicles)?;
        if self.records.len() != n {
            self.records = targets
                .iter()
                .map(|_| LaneRecord {
                    seed: 0,
                    vehicle: self.args.vehicle.clone(),
                    actions: Vec::new(),
                    steps: 0,
                    ran_to_end: false,
                })
                .collect();
        }
        let previous = self.records.clone();
        for ((&i, seed), vehicle) in targets.iter().zip(seeds).zip(vehicles) {
            self.records[i] = LaneRecord {
                seed,
                vehicle,
                actions: Vec::new(),
                steps: 0,
                ran_to_end: false,
            };
        }
        if let Err(e) = self.start_lanes(py, &targets) {
            self.records = previous;
            return Err(e);
        }
        Ok(self.obs.bind(py).clone())
    }

    fn step_lanes<'py>(
        &mut self,
        py: Python<'py>,
        actions: Option<PyReadonlyArray2<'py, f32>>,
        restart: Option<PyReadonlyArray1<'py, bool>>,
        seeds: Option<Vec<u64>>,
        vehicles: Option<Vec<VehicleArg>>,
    ) -> Result<Bound<'py, PyTuple>> {
        let n = self.args.num_lanes;
        let mut skip = vec![false; n];
        if let Some(mask) = &restart {
            let mask = mask.as_array();
            if mask.len() != n {
                return Err(Error::new(
                    ErrorKind::Config,
                    format!("restart must be a mask of {n} lanes, got {}", mask.len()),
                ));
            }
            skip.iter_mut().zip(mask.iter()).for_each(|(s, m)| *s = *m);
        }
        let targets: Vec<usize> = (0..n).filter(|&i| skip[i]).collect();
        let seeds = seeds.unwrap_or_default();
        if seeds.len() != targets.len() {
            return Err(Error::new(
                ErrorKind::Config,
                format!(
                    "step() needs one seed per restarted lane ({}), got {}",
                    targets.len(),
                    seeds.len()
                ),
            ));
        }
        self.check_running(&skip)?;
        let vehicles = self.lane_vehicles(targets.len(), vehicles)?;
        let rows = self.clipped_actions(actions)?;
        let jobs: Vec<(u64, &VehicleArg)> = seeds.iter().copied().zip(&vehicles).collect();
        let restarted: Vec<(usize, Episode)> = targets
            .iter()
            .copied()
            .zip(self.episodes(py, &jobs)?)
            .collect();
        let mut records = Vec::with_capacity(targets.len());
        for (seed, vehicle) in seeds.into_iter().zip(vehicles) {
            records.push(LaneRecord {
                seed,
                vehicle,
                actions: Vec::new(),
                steps: 0,
                ran_to_end: false,
            });
        }
        for (&i, r) in targets.iter().zip(records) {
            self.records[i] = r;
        }
        self.advance(py, rows, false, restarted)?;
        Ok(self.arrays(py)?)
    }

    fn run_lanes_to_end<'py>(&mut self, py: Python<'py>) -> Result<Bound<'py, PyTuple>> {
        self.check_running(&[])?;
        self.advance(py, Vec::new(), true, Vec::new())?;
        Ok(self.arrays(py)?)
    }
}

fn borrow_error(e: impl std::fmt::Display) -> Error {
    Error::new(
        ErrorKind::CallOrder,
        format!("the batch's output arrays are borrowed elsewhere or not writeable: {e}"),
    )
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
        Self::build(
            py,
            Args {
                num_lanes,
                scenario,
                vehicle,
                config_json,
                action_mode,
                action_low,
                action_high,
                ticks_per_step,
                generator,
            },
        )
    }

    /// Number of lanes.
    #[getter]
    fn num_lanes(slf: &Bound<'_, Self>) -> Result<usize> {
        let this = shared(slf)?;
        Ok(this.args.num_lanes)
    }

    /// The action mode's name.
    #[getter]
    fn action_mode(slf: &Bound<'_, Self>) -> Result<String> {
        let this = shared(slf)?;
        Ok(this.args.action_mode.clone())
    }

    /// Values per action row.
    #[getter]
    fn action_dim(slf: &Bound<'_, Self>) -> Result<usize> {
        let this = shared(slf)?;
        Ok(this.mode.dim())
    }

    /// Control ticks per step.
    #[getter]
    fn ticks_per_step(slf: &Bound<'_, Self>) -> Result<u32> {
        let this = shared(slf)?;
        Ok(this.args.ticks_per_step)
    }

    /// The episode configuration in force, as JSON.
    #[getter]
    fn config_json(slf: &Bound<'_, Self>) -> Result<String> {
        let this = shared(slf)?;
        Ok(serde_json::to_string(&this.config).unwrap_or_default())
    }

    /// Observations, lanes × 26 float32 (see `OBS_NAMES`).
    #[getter]
    fn observations<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray2<f32>>> {
        let this = shared(slf)?;
        Ok(this.obs.bind(slf.py()).clone())
    }

    /// Rewards of the last step, float32 per lane.
    #[getter]
    fn rewards<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<f32>>> {
        let this = shared(slf)?;
        Ok(this.rewards.bind(slf.py()).clone())
    }

    /// Lanes that ended by parking or collision at the last step.
    #[getter]
    fn terminated<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<bool>>> {
        let this = shared(slf)?;
        Ok(this.terminated.bind(slf.py()).clone())
    }

    /// Lanes that ended by timeout at the last step.
    #[getter]
    fn truncated<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<bool>>> {
        let this = shared(slf)?;
        Ok(this.truncated.bind(slf.py()).clone())
    }

    /// Reward terms of the last step, lanes × 5 float64 (`REWARD_TERM_NAMES`).
    #[getter]
    fn reward_terms<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray2<f64>>> {
        let this = shared(slf)?;
        Ok(this.terms.bind(slf.py()).clone())
    }

    /// Outcome of each lane after the last call, a code of `OUTCOME_NAMES`.
    #[getter]
    fn outcome_codes<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyArray1<u8>>> {
        let this = shared(slf)?;
        Ok(this.codes.bind(slf.py()).clone())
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
        exclusive(slf)?.reset_lanes(slf.py(), seeds, lanes, vehicles)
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
        exclusive(slf)?.step_lanes(slf.py(), actions, restart, seeds, vehicles)
    }

    fn run_to_end<'py>(slf: &Bound<'py, Self>) -> Result<Bound<'py, PyTuple>> {
        exclusive(slf)?.run_lanes_to_end(slf.py())
    }

    /// Ends the batch: its episodes are dropped and every later call but
    /// the getters of the output arrays is a `CallOrderError`.
    fn close(slf: &Bound<'_, Self>) -> Result<()> {
        let mut this = exclusive(slf)?;
        this.batch = Batch::default();
        this.records = Vec::new();
        this.closed = true;
        Ok(())
    }

    /// True after `close()`.
    #[getter]
    fn closed(slf: &Bound<'_, Self>) -> Result<bool> {
        Ok(shared(slf)?.closed)
    }

    /// Fails unless every vehicle of `vehicles` can start an episode in the
    /// batch's scenario, with an error naming the first that cannot and the
    /// scenario (the envs check every vehicle they may draw up front).
    fn check_vehicles(slf: &Bound<'_, Self>, vehicles: Vec<VehicleArg>) -> Result<()> {
        let this = shared(slf)?;
        this.check_open()?;
        for v in &vehicles {
            check_fits(&this.source, v, &this.config)?;
        }
        Ok(())
    }

    fn outcomes(slf: &Bound<'_, Self>) -> Result<Vec<&'static str>> {
        Ok(shared(slf)?
            .batch
            .lanes
            .iter()
            .map(|l| l.outcome.as_str())
            .collect())
    }

    fn metrics<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<Bound<'py, PyAny>> {
        Ok(to_py(slf.py(), &shared(slf)?.lane(lane)?.metrics)?)
    }

    fn lane_info<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<Bound<'py, PyDict>> {
        let (this, py) = (shared(slf)?, slf.py());
        let ep = this.lane(lane)?;
        let r = &this.records[lane];
        let d = PyDict::new(py);
        let (lo, hi) = k_bounds(ep.vehicle.length_m, ep.vehicle.width_m);
        let goal = &ep.planner.parking.goal;
        d.set_item("seed", r.seed)?;
        d.set_item("steps", r.steps)?;
        d.set_item("ticks", ep.ticks)?;
        d.set_item("time_s", ep.time_s)?;
        d.set_item("outcome", ep.outcome.as_str())?;
        d.set_item("scenario", ep.world.scenario.name.as_str())?;
        d.set_item("vehicle", to_py(py, &ep.vehicle)?)?;
        d.set_item("k", ep.planner.factors.k.to_vec())?;
        d.set_item("k_bounds", (lo, hi))?;
        d.set_item("center", ep.center().to_vec())?;
        d.set_item("heading_rad", ep.pose.heading)?;
        d.set_item("corners", ep.corners().map(|c| c.to_vec()).to_vec())?;
        d.set_item("goal", (goal.center_x, goal.center_y, goal.heading))?;
        d.set_item("world_size_m", {
            let w = &ep.world.scenario.world;
            (w.width_m, w.height_m)
        })?;
        Ok(d)
    }

    fn trace<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<Bound<'py, PyDict>> {
        Ok(crate::simulate::trace_dict(
            slf.py(),
            shared(slf)?.lane(lane)?,
        )?)
    }

    fn scenario_json(
        slf: &Bound<'_, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
    ) -> Result<String> {
        Ok(shared(slf)?.lane(lane)?.world.scenario.to_json())
    }

    #[pyo3(signature = (lane = 0, width = 600, height = 600))]
    fn render_rgb<'py>(
        slf: &Bound<'py, Self>,
        #[pyo3(from_py_with = convert::lane_arg)] lane: usize,
        #[pyo3(from_py_with = convert::width_arg)] width: usize,
        #[pyo3(from_py_with = convert::height_arg)] height: usize,
    ) -> Result<Bound<'py, PyArray3<u8>>> {
        render_episode(slf.py(), shared(slf)?.lane(lane)?, width, height)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = shared(slf)?;
        let cls: Bound<'py, PyType> = py.get_type::<NativeBatch>();
        let a = this.args.clone();
        let args = (
            a.num_lanes,
            a.scenario,
            a.vehicle,
            a.config_json,
            a.action_mode,
            a.action_low,
            a.action_high,
            a.ticks_per_step,
            a.generator,
        )
            .into_pyobject(py)?;
        let state = this.records.clone().into_pyobject(py)?;
        PyTuple::new(py, [cls.into_any(), args.into_any(), state.into_any()])
    }

    fn __setstate__(&mut self, py: Python<'_>, state: Vec<LaneRecord>) -> Result<()> {
        if state.is_empty() {
            return Ok(());
        }
        let n = self.args.num_lanes;
        if state.len() != n {
            return Err(Error::new(
                ErrorKind::Config,
                format!("pickled state has {} lanes, batch has {n}", state.len()),
            ));
        }
        self.records = state;
        let all: Vec<usize> = (0..n).collect();
        self.batch = Batch::default();
        self.start_lanes(py, &all)?;
        for i in 0..n {
            self.replay(i)?;
        }
        let obs = self.obs.bind(py).clone();
        let mut rw = obs.try_readwrite().map_err(borrow_error)?;
        let out = rw.as_slice_mut().map_err(borrow_error)?;
        for (i, lane) in self.batch.lanes.iter().enumerate() {
            lane.observe(&mut out[i * OBS_SIZE..(i + 1) * OBS_SIZE]);
        }
        drop(rw);
        self.write_results(py, &all, false)
    }

    fn __copy__(slf: &Bound<'_, Self>) -> PyResult<Self> {
        shared(slf)?.duplicate(slf.py())
    }

    fn __deepcopy__(slf: &Bound<'_, Self>, _memo: Bound<'_, PyAny>) -> PyResult<Self> {
        shared(slf)?.duplicate(slf.py())
    }
}

impl NativeBatch {
    /// An independent copy: same episodes, new output arrays.
    fn duplicate(&self, py: Python<'_>) -> PyResult<Self> {
        Ok(NativeBatch {
            args: self.args.clone(),
            source: self.source.clone(),
            config: self.config.clone(),
            mode: self.mode,
            bounds: self.bounds.clone(),
            batch: self.batch.clone(),
            template: self.template.clone(),
            records: self.records.clone(),
            results: self.results.clone(),
            obs: copy_array(py, &self.obs)?,
            rewards: copy_array(py, &self.rewards)?,
            terminated: copy_array(py, &self.terminated)?,
            truncated: copy_array(py, &self.truncated)?,
            terms: copy_array(py, &self.terms)?,
            codes: copy_array(py, &self.codes)?,
            closed: self.closed,
        })
    }
}

fn copy_array<T: pyo3::PyTypeCheck>(py: Python<'_>, a: &Py<T>) -> PyResult<Py<T>> {
    Ok(a.bind(py)
        .as_any()
        .call_method0("copy")?
        .cast_into::<T>()?
        .unbind())
}

/// A frame of `ep` as a `height × width × 3` uint8 array.
pub fn render_episode<'py>(
    py: Python<'py>,
    ep: &Episode,
    width: usize,
    height: usize,
) -> Result<Bound<'py, PyArray3<u8>>> {
    if !(16..=4096).contains(&width) || !(16..=4096).contains(&height) {
        return Err(Error::new(
            ErrorKind::Config,
            format!("frame size must be within 16..=4096 pixels, got {width} × {height}"),
        ));
    }
    let path: Vec<[f64; 2]> = ep.trace.iter().map(|r| [r.x_m, r.y_m]).collect();
    let canvas = py.detach(|| render::frame(ep, &path, width, height));
    let flat = PyArray1::from_vec(py, canvas.pixels);
    Ok(flat.reshape([height, width, 3])?)
}
