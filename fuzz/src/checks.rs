// The checks of the fuzz targets, shared with the regression tests of
// `crates/adapark-core/tests/robustness.rs` (which `include!` this file and
// run every input kept in `fuzz/regressions/`). Plain Rust on adapark-core
// only; a check fails by panicking.

/// Scenario JSON (and generator JSON) of any bytes: a parse or validation
/// error is fine, a panic is not; a scenario that loads must give an
/// episode (or a blocked-start error) whose first ticks stay finite.
#[allow(dead_code)]
pub fn scenario_json(data: &[u8]) {
    use adapark_core::sim::{Control, Episode, EpisodeConfig, SimError, OBS_SIZE};
    use adapark_core::world::{GeneratorConfig, Scenario};
    let text = String::from_utf8_lossy(data);
    if let Ok(scenario) = Scenario::from_json(&text, "fuzz") {
        scenario.validate().expect("a parsed scenario validates");
        let back = Scenario::from_json(&scenario.to_json(), "fuzz round trip")
            .expect("a valid scenario round-trips through JSON");
        assert_eq!(back.validate(), Ok(()));
        let vehicle = adapark_core::vehicle::preset("i20").expect("preset");
        for reverse in [false, true] {
            let config = EpisodeConfig {
                reverse,
                max_ticks: 60,
                ..Default::default()
            };
            match Episode::new(std::sync::Arc::new(scenario.clone()), vehicle.clone(), config, 1) {
                Ok(mut ep) => {
                    let mut obs = [0f32; OBS_SIZE];
                    while ep.outcome == adapark_core::sim::Outcome::Running {
                        let terms = ep.tick(Control::Planner(Default::default())).expect("tick");
                        assert!(terms.total().is_finite(), "reward {terms:?}");
                        ep.observe(&mut obs);
                        assert!(obs.iter().all(|v| v.is_finite()), "observation {obs:?}");
                    }
                }
                Err(SimError::StartBlocked { .. }) => {}
                Err(e) => panic!("a validated scenario failed to start: {e}"),
            }
        }
    }
    if let Ok(generator) = serde_json::from_str::<GeneratorConfig>(&text) {
        if generator.validate().is_ok() {
            for seed in [0u64, 1, u64::MAX] {
                let s = generator
                    .generate(seed)
                    .expect("a valid generator configuration generates");
                s.validate().expect("a generated scenario validates");
            }
        } else {
            assert!(generator.generate(0).is_err());
        }
    }
}

/// Bytes read as a run: a scenario, a vehicle, a configuration and then
/// actions of any value (NaN, infinities, huge numbers included) and mode.
#[allow(dead_code)]
pub fn step_actions(data: &[u8]) {
    use adapark_core::batch::{ActionBounds, ActionMode, BatchError, DEFAULT_ETA_MAX};
    use adapark_core::control::k_bounds;
    use adapark_core::sim::{Episode, EpisodeConfig, Outcome, SimError, OBS_SIZE};
    use adapark_core::vehicle::VehicleSpec;
    use adapark_core::world::{embedded, embedded_names, GeneratorConfig};

    struct Bytes<'a>(&'a [u8]);
    impl Bytes<'_> {
        fn byte(&mut self) -> u8 {
            let (b, rest) = self.0.split_first().map_or((0, &[][..]), |(b, r)| (*b, r));
            self.0 = rest;
            b
        }
        fn f64(&mut self) -> f64 {
            let mut raw = [0u8; 8];
            for b in &mut raw {
                *b = self.byte();
            }
            f64::from_le_bytes(raw)
        }
        /// A value in [lo, hi] from one byte.
        fn within(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.byte() as f64 / 255.0
        }
        /// An action value: any f64 when the tag's low bits say so, else one
        /// in [-scale, scale].
        fn action(&mut self) -> f64 {
            match self.byte() % 4 {
                0 => self.f64(),
                1 => self.within(-1.0, 1.0) * 1e3,
                _ => self.within(-1.0, 1.0),
            }
        }
    }
    let mut b = Bytes(data);
    let names = embedded_names();
    let pick = b.byte() as usize;
    let scenario = if pick % 2 == 0 {
        embedded(names[(pick / 2) % names.len()]).expect("embedded")
    } else {
        let seed = b.f64().to_bits();
        match GeneratorConfig::default().generate(seed) {
            Ok(s) => s,
            Err(e) => panic!("the default generator failed for seed {seed}: {e}"),
        }
    };
    let vehicle = match VehicleSpec::from_length_width(b.within(0.2, 21.0), b.within(0.2, 4.5)) {
        Ok(v) => v,
        Err(_) => return,
    };
    let mut config = EpisodeConfig {
        reverse: b.byte() % 2 == 1,
        dt_s: b.within(0.001, 1.0),
        max_ticks: 1 + b.byte() as u32 * 4,
        ..Default::default()
    };
    config.sensors.noise_std_m = b.within(0.0, 0.5);
    config.sensors.dropout_probability = b.within(0.0, 1.0);
    let mut ep = match Episode::new(std::sync::Arc::new(scenario), vehicle, config, 7) {
        Ok(ep) => ep,
        Err(SimError::StartBlocked { .. }) => return,
        Err(e) => panic!("a valid vehicle and configuration failed: {e}"),
    };
    let (lo, hi) = k_bounds(ep.vehicle.length_m, ep.vehicle.width_m);
    let mut obs = [0f32; OBS_SIZE];
    while !b.0.is_empty() {
        // The batch's own action path: a mode, a row of its dimension,
        // clipped into the mode's default bounds or left unbounded (as a
        // batch built without bounds), then the mode's control.
        let modes = [
            ActionMode::Planner,
            ActionMode::Eta,
            ActionMode::DeltaK,
            ActionMode::Steer,
        ];
        let mode = modes[b.byte() as usize % modes.len()];
        let row: Vec<f32> = (0..mode.dim()).map(|_| b.action() as f32).collect();
        let bounds = if b.byte() % 2 == 0 {
            let (lo, hi) = mode.default_bounds(DEFAULT_ETA_MAX);
            let f = |v: Vec<f64>| v.into_iter().map(|x| x as f32).collect::<Vec<f32>>();
            ActionBounds::new(mode, &f(lo), &f(hi))
        } else {
            ActionBounds::new(mode, &[], &[])
        }
        .expect("the default bounds and no bounds are valid");
        let clipped = match bounds.clip(1, Some((&[1, mode.dim()], &row))) {
            Ok(r) => r,
            Err(BatchError::Action(_)) => {
                assert!(row.iter().any(|v| !v.is_finite()), "a finite row {row:?} refused");
                continue;
            }
            Err(e) => panic!("clip failed: {e}"),
        };
        let control = mode.control(&clipped);
        let running = ep.outcome == Outcome::Running;
        match ep.tick(control) {
            Ok(terms) => {
                assert!(running, "an ended episode ticked");
                assert!(terms.total().is_finite(), "reward {terms:?} after {control:?}");
            }
            Err(SimError::BadAction(_)) => assert!(running),
            Err(SimError::Finished { .. }) => {
                assert!(!running);
                return;
            }
            Err(e) => panic!("tick failed: {e}"),
        }
        ep.observe(&mut obs);
        assert!(
            obs.iter().all(|v| v.is_finite()),
            "observation {obs:?} after {control:?}"
        );
        for k in ep.planner.factors.k {
            assert!(lo <= k && k <= hi, "K {k} outside [{lo}, {hi}] after {control:?}");
        }
    }
}
