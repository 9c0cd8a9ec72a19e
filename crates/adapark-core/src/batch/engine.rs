//! The vector environments' engine: a [`Batch`] of lanes with their
//! records, resets, restarts within a step, the InitialK semantics (one
//! decision, then the planner to the end) and ticks per step.
//!
//! Every call that changes lanes writes the per-lane outputs (observations,
//! rewards, flags, reward terms, outcome codes) into caller-owned buffers,
//! [`LaneOutputs`], so the bindings hand numpy arrays in without copies.

use rayon::prelude::*;

use super::{
    check_lane_memory, check_sizes, outcome_code, reward_term_row, step_lane, ActionBounds,
    ActionMode, Batch, BatchError, LaneRecord, LaneStep, ScenarioSource, VehicleChoice,
    REWARD_TERM_NAMES,
};
use crate::control::Adaptation;
use crate::sim::{Control, Episode, EpisodeConfig, Outcome, OBS_SIZE};

/// What a [`BatchEngine`] is built from.
#[derive(Debug, Clone)]
pub struct BatchSettings {
    /// Number of lanes, in `[1, MAX_LANES]`.
    pub num_lanes: usize,
    /// Where each episode's scenario comes from.
    pub source: ScenarioSource,
    /// Episode configuration of every lane.
    pub config: EpisodeConfig,
    /// The action mode and the box its rows are clipped into.
    pub bounds: ActionBounds,
    /// Control ticks per step, in `[1, MAX_TICKS_PER_STEP]`.
    pub ticks_per_step: u32,
    /// The vehicle of a lane reset without one.
    pub vehicle: VehicleChoice,
}

/// The per-lane outputs of a call, each with one entry (row) per lane.
#[derive(Debug)]
pub struct LaneOutputs<'a> {
    /// Observations, lanes × `OBS_SIZE`.
    pub obs: &'a mut [f32],
    /// Reward of the last step (sum of the reward terms).
    pub rewards: &'a mut [f32],
    /// The lane ended by parking or collision at the last step.
    pub terminated: &'a mut [bool],
    /// The lane ended by timeout at the last step.
    pub truncated: &'a mut [bool],
    /// Reward terms of the last step, lanes × `REWARD_TERM_NAMES.len()`.
    pub terms: &'a mut [f64],
    /// Outcome codes (`outcome_code`).
    pub codes: &'a mut [u8],
}

/// Lanes of parking episodes with what they need to be reset, stepped,
/// run to the end and replayed.
#[derive(Debug, Clone)]
pub struct BatchEngine {
    settings: BatchSettings,
    batch: Batch,
    /// A fresh episode of the fixed scenario and the default vehicle, which
    /// new episodes of that vehicle copy (`Episode::reseeded`) instead of
    /// building; `None` for generated scenarios.
    template: Option<Episode>,
    records: Vec<LaneRecord>,
    results: Vec<LaneStep>,
    closed: bool,
}

fn call_order(message: impl Into<String>) -> BatchError {
    BatchError::CallOrder(message.into())
}

impl BatchEngine {
    /// An engine of `settings`, without episodes until the first
    /// [`reset`](Self::reset). Fails on sizes out of range, more lanes than
    /// the memory available holds, or a default vehicle that cannot start
    /// in the scenario.
    pub fn new(settings: BatchSettings) -> Result<Self, BatchError> {
        check_sizes(settings.num_lanes, settings.ticks_per_step)?;
        check_lane_memory(settings.num_lanes, &settings.config)?;
        // Fail at construction, not at the first reset, on a bad vehicle or
        // a start pose that overlaps an obstacle.
        let probe = check_fits(&settings.source, &settings.vehicle, &settings.config)?;
        let template = matches!(settings.source, ScenarioSource::Fixed(_)).then_some(probe);
        Ok(BatchEngine {
            results: vec![LaneStep::default(); settings.num_lanes],
            settings,
            batch: Batch::default(),
            template,
            records: Vec::new(),
            closed: false,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &BatchSettings {
        &self.settings
    }

    /// The action mode.
    pub fn mode(&self) -> ActionMode {
        self.settings.bounds.mode
    }

    /// The lanes' episodes (empty before the first reset and after close).
    pub fn lanes(&self) -> &[Episode] {
        &self.batch.lanes
    }

    /// The lanes' records (what pickling keeps).
    pub fn records(&self) -> &[LaneRecord] {
        &self.records
    }

    /// True after [`close`](Self::close).
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// Drops the episodes; every later call that needs them fails.
    pub fn close(&mut self) {
        self.batch = Batch::default();
        self.records = Vec::new();
        self.closed = true;
    }

    /// Fails after `close()`.
    pub fn check_open(&self) -> Result<(), BatchError> {
        if self.closed {
            return Err(call_order(
                "this environment is closed; make a new one to simulate again",
            ));
        }
        Ok(())
    }

    /// The episode of `lane`.
    pub fn lane(&self, lane: usize) -> Result<&Episode, BatchError> {
        self.check_open()?;
        if self.batch.is_empty() {
            return Err(call_order("call reset() first"));
        }
        self.batch.lanes.get(lane).ok_or_else(|| {
            BatchError::Config(format!(
                "lane {lane} out of range for a batch of {} lanes",
                self.settings.num_lanes
            ))
        })
    }

    /// The record of `lane` (after [`lane`](Self::lane) succeeded).
    pub fn record(&self, lane: usize) -> Option<&LaneRecord> {
        self.records.get(lane)
    }

    /// Fails unless `vehicle` can start an episode in the scenario.
    pub fn check_vehicle(&self, vehicle: &VehicleChoice) -> Result<(), BatchError> {
        self.check_open()?;
        check_fits(&self.settings.source, vehicle, &self.settings.config).map(|_| ())
    }

    /// A new episode for a lane, with the initial factors and η of an
    /// `initial_k` action when given.
    fn episode(
        &self,
        seed: u64,
        vehicle: &VehicleChoice,
        initial: Option<&[f32]>,
    ) -> Result<Episode, BatchError> {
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
        let mut config = self.settings.config.clone();
        if let Some(a) = initial {
            for i in 0..3 {
                config.planner.initial_k[i] = a[i] as f64;
                config.planner.eta[i] = a[3 + i] as f64;
            }
        }
        self.settings.source.episode(seed, spec, config)
    }

    /// New episodes, one per `(seed, vehicle)`, on rayon's pool when there
    /// are several (building an episode costs about as much as a hundred
    /// ticks).
    fn episodes(&self, jobs: &[(u64, &VehicleChoice)]) -> Result<Vec<Episode>, BatchError> {
        let build = |&(seed, vehicle): &(u64, &VehicleChoice)| self.episode(seed, vehicle, None);
        if jobs.len() < 2 {
            return jobs.iter().map(build).collect();
        }
        jobs.par_iter().map(build).collect()
    }

    /// One vehicle per lane to reset: `vehicles`, or the default vehicle.
    fn lane_vehicles(
        &self,
        count: usize,
        vehicles: Option<Vec<VehicleChoice>>,
    ) -> Result<Vec<VehicleChoice>, BatchError> {
        match vehicles {
            Some(v) if v.len() != count => Err(BatchError::Vehicle(format!(
                "one vehicle per lane reset ({count}) is needed, got {}",
                v.len()
            ))),
            Some(v) => Ok(v),
            None => Ok(vec![self.settings.vehicle.clone(); count]),
        }
    }

    /// Starts lanes `lanes` (all when `None`; the first reset must reset
    /// all) with one seed each and `vehicles` (or the default vehicle),
    /// writing their observations and cleared results into `out`. On
    /// failure the records are as before.
    pub fn reset(
        &mut self,
        seeds: Vec<u64>,
        lanes: Option<Vec<usize>>,
        vehicles: Option<Vec<VehicleChoice>>,
        out: &mut LaneOutputs<'_>,
    ) -> Result<(), BatchError> {
        self.check_open()?;
        let n = self.settings.num_lanes;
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
                return Err(BatchError::Config(format!(
                    "lanes must be distinct indices below {n}, got {targets:?}"
                )));
            }
        }
        if seeds.len() != targets.len() {
            return Err(BatchError::Config(format!(
                "reset() needs one seed per lane reset ({}), got {}",
                targets.len(),
                seeds.len()
            )));
        }
        let vehicles = self.lane_vehicles(targets.len(), vehicles)?;
        if self.records.len() != n {
            self.records = targets
                .iter()
                .map(|_| LaneRecord::new(0, self.settings.vehicle.clone()))
                .collect();
        }
        let previous = self.records.clone();
        for ((&i, seed), vehicle) in targets.iter().zip(seeds).zip(vehicles) {
            self.records[i] = LaneRecord::new(seed, vehicle);
        }
        if let Err(e) = self.start_lanes(&targets, out) {
            self.records = previous;
            return Err(e);
        }
        Ok(())
    }

    /// Resets lanes `targets` from their records (already in place).
    fn start_lanes(
        &mut self,
        targets: &[usize],
        out: &mut LaneOutputs<'_>,
    ) -> Result<(), BatchError> {
        let jobs: Vec<(u64, &VehicleChoice)> = targets
            .iter()
            .map(|&i| (self.records[i].seed, &self.records[i].vehicle))
            .collect();
        let made = self.episodes(&jobs)?;
        if self.batch.is_empty() {
            self.batch = Batch::new(made);
        } else {
            for (&i, ep) in targets.iter().zip(made) {
                self.batch.lanes[i] = ep;
            }
        }
        for &i in targets {
            self.batch.lanes[i].observe(&mut out.obs[i * OBS_SIZE..(i + 1) * OBS_SIZE]);
        }
        self.write_results(targets, true, out);
        Ok(())
    }

    /// Copies the results of `targets` into the reward, flag, term and code
    /// outputs (zeros when `clear`).
    fn write_results(&self, targets: &[usize], clear: bool, out: &mut LaneOutputs<'_>) {
        let k = REWARD_TERM_NAMES.len();
        for &i in targets {
            let res = if clear {
                LaneStep::default()
            } else {
                self.results[i]
            };
            out.rewards[i] = res.terms.total() as f32;
            out.codes[i] = self
                .batch
                .lanes
                .get(i)
                .map_or(0, |l| outcome_code(l.outcome));
            out.terminated[i] = res.terminated;
            out.truncated[i] = res.truncated;
            out.terms[i * k..(i + 1) * k].copy_from_slice(&reward_term_row(&res.terms));
        }
    }

    /// Fails unless every lane not marked in `skip` is still running.
    fn check_running(&self, skip: &[bool]) -> Result<(), BatchError> {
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

    /// Steps every lane with its row of `actions` (shape and row-major
    /// values; see [`ActionBounds::clip`]), except the lanes marked in
    /// `restart`, which start a new episode instead with one seed (and
    /// vehicle) each from `seeds` (`vehicles`), in lane order: reward 0,
    /// flags false, the new episode's first observation.
    pub fn step(
        &mut self,
        actions: Option<(&[usize], &[f32])>,
        restart: Option<&[bool]>,
        seeds: Vec<u64>,
        vehicles: Option<Vec<VehicleChoice>>,
        out: &mut LaneOutputs<'_>,
    ) -> Result<(), BatchError> {
        let n = self.settings.num_lanes;
        let mut skip = vec![false; n];
        if let Some(mask) = restart {
            if mask.len() != n {
                return Err(BatchError::Config(format!(
                    "restart must be a mask of {n} lanes, got {}",
                    mask.len()
                )));
            }
            skip.copy_from_slice(mask);
        }
        let targets: Vec<usize> = (0..n).filter(|&i| skip[i]).collect();
        if seeds.len() != targets.len() {
            return Err(BatchError::Config(format!(
                "step() needs one seed per restarted lane ({}), got {}",
                targets.len(),
                seeds.len()
            )));
        }
        self.check_running(&skip)?;
        let vehicles = self.lane_vehicles(targets.len(), vehicles)?;
        let rows = self.settings.bounds.clip(n, actions)?;
        let jobs: Vec<(u64, &VehicleChoice)> = seeds.iter().copied().zip(&vehicles).collect();
        let restarted: Vec<(usize, Episode)> =
            targets.iter().copied().zip(self.episodes(&jobs)?).collect();
        for ((&i, seed), vehicle) in targets.iter().zip(seeds).zip(vehicles) {
            self.records[i] = LaneRecord::new(seed, vehicle);
        }
        self.advance(rows, false, restarted, out)
    }

    /// Runs every lane to its end under the configured planner.
    pub fn run_to_end(&mut self, out: &mut LaneOutputs<'_>) -> Result<(), BatchError> {
        self.check_running(&[])?;
        self.advance(Vec::new(), true, Vec::new(), out)
    }

    /// Ticks and control of a step of `rows` (all lanes' clipped rows):
    /// `to_end` and InitialK run the planner to the end.
    fn controls(&self, rows: &[f32], to_end: bool) -> (Vec<Control>, u32) {
        let n = self.settings.num_lanes;
        let mode = self.mode();
        let dim = mode.dim();
        if to_end || mode == ActionMode::InitialK {
            (
                vec![Control::Planner(Adaptation::Configured); n],
                self.settings.config.max_ticks,
            )
        } else {
            (
                (0..n)
                    .map(|i| mode.control(&rows[i * dim..(i + 1) * dim]))
                    .collect(),
                self.settings.ticks_per_step,
            )
        }
    }

    /// Steps every lane with these clipped rows (InitialK: restarts each
    /// lane with its row and runs it to the end), except the lanes of
    /// `restart`, which take their new episode instead.
    fn advance(
        &mut self,
        rows: Vec<f32>,
        to_end: bool,
        restart: Vec<(usize, Episode)>,
        out: &mut LaneOutputs<'_>,
    ) -> Result<(), BatchError> {
        let n = self.settings.num_lanes;
        let dim = self.mode().dim();
        let mut restarting = vec![false; n];
        for (i, _) in &restart {
            restarting[*i] = true;
        }
        let stepping = restart.len() < n;
        if stepping && self.mode() == ActionMode::InitialK && !to_end {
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
        if stepping {
            let (controls, ticks) = self.controls(&rows, to_end);
            self.batch
                .step_except(&controls, ticks, out.obs, &mut self.results, &restarting)?;
        }
        for (i, ep) in restart {
            ep.observe(&mut out.obs[i * OBS_SIZE..(i + 1) * OBS_SIZE]);
            self.batch.lanes[i] = ep;
            self.results[i] = LaneStep::default();
        }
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
        self.write_results(&all, false, out);
        Ok(())
    }

    /// Rebuilds every lane from `records` (one per lane, as
    /// [`records`](Self::records) gave them) by replaying them; an empty
    /// `records` leaves the engine as it is.
    pub fn restore(
        &mut self,
        records: Vec<LaneRecord>,
        out: &mut LaneOutputs<'_>,
    ) -> Result<(), BatchError> {
        if records.is_empty() {
            return Ok(());
        }
        let n = self.settings.num_lanes;
        if records.len() != n {
            return Err(BatchError::Config(format!(
                "pickled state has {} lanes, batch has {n}",
                records.len()
            )));
        }
        self.records = records;
        let all: Vec<usize> = (0..n).collect();
        self.batch = Batch::default();
        self.start_lanes(&all, out)?;
        for i in 0..n {
            self.replay(i)?;
        }
        for (i, lane) in self.batch.lanes.iter().enumerate() {
            lane.observe(&mut out.obs[i * OBS_SIZE..(i + 1) * OBS_SIZE]);
        }
        self.write_results(&all, false, out);
        Ok(())
    }

    /// Replays one lane's record into its episode.
    fn replay(&mut self, lane: usize) -> Result<(), BatchError> {
        let r = self.records[lane].clone();
        let mode = self.mode();
        let dim = mode.dim();
        if r.actions.len() != r.steps as usize * dim {
            return Err(BatchError::Config(format!(
                "pickled lane {lane} has {} action values for {} steps of {dim}",
                r.actions.len(),
                r.steps
            )));
        }
        let initial = (mode == ActionMode::InitialK && r.steps > 0).then(|| &r.actions[..dim]);
        let mut ep = self.episode(r.seed, &r.vehicle, initial)?;
        let mut last = LaneStep::default();
        for s in 0..r.steps as usize {
            let row = &r.actions[s * dim..(s + 1) * dim];
            let ticks = if mode == ActionMode::InitialK {
                self.settings.config.max_ticks
            } else {
                self.settings.ticks_per_step
            };
            last = step_lane(&mut ep, mode.control(row), ticks)?;
        }
        if r.ran_to_end {
            last = step_lane(
                &mut ep,
                Control::Planner(Adaptation::Configured),
                self.settings.config.max_ticks,
            )?;
        }
        self.results[lane] = last;
        self.batch.lanes[lane] = ep;
        Ok(())
    }
}

/// Fails unless an episode of `vehicle` can start in `source` (the episode
/// seeded 0; generated scenarios are drawn again as at any reset), with an
/// error naming the vehicle (and the scenario, when it is the scenario that
/// does not fit); returns that episode.
pub(crate) fn check_fits(
    source: &ScenarioSource,
    vehicle: &VehicleChoice,
    config: &EpisodeConfig,
) -> Result<Episode, BatchError> {
    use crate::sim::SimError as S;
    vehicle
        .spec()
        .and_then(|spec| source.episode(0, spec, config.clone()))
        .map_err(|e| {
            let v = vehicle.describe();
            let named = format!("vehicle {v}: {e}");
            match e {
                BatchError::Scenario(_)
                | BatchError::Sim(S::Scenario(_) | S::StartBlocked { .. }) => BatchError::Scenario(
                    format!("vehicle {v} does not fit {}: {e}", source.label()),
                ),
                BatchError::Config(_) | BatchError::Sim(S::Config(_)) => BatchError::Config(named),
                BatchError::Action(_) | BatchError::Sim(S::BadAction(_)) => {
                    BatchError::Action(named)
                }
                BatchError::CallOrder(_) | BatchError::Sim(S::Finished { .. }) => {
                    BatchError::CallOrder(named)
                }
                BatchError::Vehicle(_) | BatchError::Sim(S::Vehicle(_)) => {
                    BatchError::Vehicle(named)
                }
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine(mode: ActionMode, lanes: usize) -> BatchEngine {
        BatchEngine::new(BatchSettings {
            num_lanes: lanes,
            source: ScenarioSource::parse("paper-static", None).unwrap(),
            config: EpisodeConfig::default(),
            bounds: ActionBounds::new(mode, &[], &[]).unwrap(),
            ticks_per_step: 4,
            vehicle: VehicleChoice::Name("i20".into()),
        })
        .unwrap()
    }

    struct Buffers {
        obs: Vec<f32>,
        rewards: Vec<f32>,
        terminated: Vec<bool>,
        truncated: Vec<bool>,
        terms: Vec<f64>,
        codes: Vec<u8>,
    }

    impl Buffers {
        fn new(n: usize) -> Self {
            Buffers {
                obs: vec![0.0; n * OBS_SIZE],
                rewards: vec![0.0; n],
                terminated: vec![false; n],
                truncated: vec![false; n],
                terms: vec![0.0; n * REWARD_TERM_NAMES.len()],
                codes: vec![0; n],
            }
        }

        fn out(&mut self) -> LaneOutputs<'_> {
            LaneOutputs {
                obs: &mut self.obs,
                rewards: &mut self.rewards,
                terminated: &mut self.terminated,
                truncated: &mut self.truncated,
                terms: &mut self.terms,
                codes: &mut self.codes,
            }
        }
    }

    #[test]
    fn a_replayed_record_gives_the_same_lanes_bit_for_bit() {
        let mut a = engine(ActionMode::DeltaK, 3);
        let mut buf = Buffers::new(3);
        assert!(matches!(
            a.step(
                Some((&[3, 3], &[0.0; 9])),
                None,
                Vec::new(),
                None,
                &mut buf.out()
            ),
            Err(BatchError::CallOrder(_))
        ));
        a.reset(vec![1, 2, 3], None, None, &mut buf.out()).unwrap();
        for k in 0..5 {
            let v = 0.01 * k as f32;
            let restart = [false, k == 3, false];
            let seeds = if k == 3 { vec![9] } else { Vec::new() };
            a.step(
                Some((&[3, 3], &[v; 9])),
                Some(&restart),
                seeds,
                None,
                &mut buf.out(),
            )
            .unwrap();
        }
        let mut b = engine(ActionMode::DeltaK, 3);
        let mut copy = Buffers::new(3);
        b.restore(a.records().to_vec(), &mut copy.out()).unwrap();
        assert_eq!(buf.obs, copy.obs);
        assert_eq!(buf.rewards, copy.rewards);
        assert_eq!(buf.codes, copy.codes);
        assert_eq!(a.records(), b.records());
    }

    #[test]
    fn initial_k_takes_one_step_that_runs_to_the_end() {
        let mut e = engine(ActionMode::InitialK, 2);
        let mut buf = Buffers::new(2);
        e.reset(vec![5, 6], None, None, &mut buf.out()).unwrap();
        let row = [1.0f32, 1.0, 1.0, 0.002, 0.002, 0.002];
        let rows = [row, row].concat();
        e.step(
            Some((&[2, 6], &rows)),
            None,
            Vec::new(),
            None,
            &mut buf.out(),
        )
        .unwrap();
        assert!(e.lanes().iter().all(|l| l.outcome != Outcome::Running));
        assert!(e
            .step(
                Some((&[2, 6], &rows)),
                None,
                Vec::new(),
                None,
                &mut buf.out()
            )
            .is_err());
    }

    #[test]
    fn a_vehicle_that_does_not_fit_is_named() {
        let e = engine(ActionMode::Planner, 1);
        let err = e
            .check_vehicle(&VehicleChoice::Name("nope".into()))
            .unwrap_err();
        assert!(
            matches!(&err, BatchError::Vehicle(m) if m.starts_with("vehicle \"nope\": ")),
            "{err}"
        );
    }
}
