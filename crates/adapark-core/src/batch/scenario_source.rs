//! Where the scenario of each episode comes from, and the seeded redraws of
//! generated scenarios whose start is blocked.

use std::sync::Arc;

use super::BatchError;
use crate::sim::{Episode, EpisodeConfig, SimError};
use crate::vehicle::VehicleSpec;
use crate::world::{load, GeneratorConfig, Scenario};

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

/// Where the scenario of each episode comes from.
#[derive(Debug, Clone)]
pub enum ScenarioSource {
    /// The same scenario every episode.
    Fixed(Arc<Scenario>),
    /// A fresh scenario from the generator, seeded by the episode's seed.
    Generated(Box<GeneratorConfig>),
}

impl ScenarioSource {
    /// `scenario` is an embedded name, a path to a JSON file or JSON text
    /// (starting with `{`); `generator`, when given, is the JSON text of a
    /// generator configuration and takes precedence.
    pub fn parse(scenario: &str, generator: Option<&str>) -> Result<Self, BatchError> {
        if let Some(text) = generator {
            let config: GeneratorConfig = serde_json::from_str(text)
                .map_err(|e| BatchError::Config(format!("generator configuration: {e}")))?;
            config.validate()?;
            return Ok(ScenarioSource::Generated(Box::new(config)));
        }
        let parsed = if scenario.trim_start().starts_with('{') {
            Scenario::from_json(scenario, "scenario JSON")?
        } else {
            load(scenario)?
        };
        Ok(ScenarioSource::Fixed(Arc::new(parsed)))
    }

    /// The scenario of an episode seeded by `seed` for a car `car_length_m`
    /// metres long (which sizes a generated bounded slot).
    pub fn get_for(&self, seed: u64, car_length_m: f64) -> Result<Arc<Scenario>, BatchError> {
        match self {
            ScenarioSource::Fixed(s) => Ok(Arc::clone(s)),
            ScenarioSource::Generated(g) => Ok(Arc::new(g.generate_for(seed, car_length_m)?)),
        }
    }

    /// What the scenario is called in an error message.
    pub fn label(&self) -> String {
        match self {
            ScenarioSource::Fixed(s) => format!("scenario {:?}", s.name),
            ScenarioSource::Generated(_) => "the generated scenarios".to_string(),
        }
    }

    /// A new episode of `vehicle` seeded by `seed`. A generated scenario
    /// whose start overlaps an obstacle or wall for this vehicle is drawn
    /// again, from seeds derived from `seed` and the attempt
    /// ([`redraw_seed`], so the same seed still gives the same episode), up
    /// to [`MAX_SCENARIO_DRAWS`] times: one bad draw must not end a long
    /// training run. A fixed scenario with a blocked start is an error at
    /// once.
    pub fn episode(
        &self,
        seed: u64,
        vehicle: VehicleSpec,
        config: EpisodeConfig,
    ) -> Result<Episode, BatchError> {
        let mut attempt = 0;
        loop {
            let scenario_seed = redraw_seed(seed, attempt);
            let scenario = self.get_for(scenario_seed, vehicle.length_m)?;
            match Episode::new(scenario, vehicle.clone(), config.clone(), seed) {
                Err(SimError::StartBlocked { .. })
                    if matches!(self, ScenarioSource::Generated(_))
                        && attempt + 1 < MAX_SCENARIO_DRAWS =>
                {
                    attempt += 1
                }
                Err(SimError::StartBlocked { what }) if attempt > 0 => {
                    return Err(BatchError::Scenario(format!(
                        "{MAX_SCENARIO_DRAWS} generated scenarios in a row put the start of the {} m × {} m vehicle on {what}; \
                         loosen the generator's start_clearance_m or obstacle ranges",
                        vehicle.length_m, vehicle.width_m
                    )))
                }
                other => return Ok(other?),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_draw_uses_the_seed_and_later_draws_differ() {
        assert_eq!(redraw_seed(42, 0), 42);
        let draws: Vec<u64> = (1..MAX_SCENARIO_DRAWS)
            .map(|a| redraw_seed(42, a))
            .collect();
        assert!(draws.iter().all(|&s| s != 42));
        let mut sorted = draws.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), draws.len());
        // SplitMix64 pinned: a change would change every redrawn episode.
        assert_eq!(redraw_seed(0, 1), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn sources_parse_names_json_and_generators() {
        assert!(matches!(
            ScenarioSource::parse("paper-static", None),
            Ok(ScenarioSource::Fixed(_))
        ));
        assert!(matches!(
            ScenarioSource::parse("paper-static", Some("{}")),
            Ok(ScenarioSource::Generated(_))
        ));
        assert!(matches!(
            ScenarioSource::parse("x", Some("{")),
            Err(BatchError::Config(_))
        ));
        assert!(matches!(
            ScenarioSource::parse("no-such-scenario", None),
            Err(BatchError::Sim(SimError::Scenario(_)))
        ));
    }
}
