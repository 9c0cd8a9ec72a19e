//! Seeded generator of randomised scenarios on the embedded road.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use super::{
    Appearance, Obstacle, ParkingSlot, PathMotion, Scenario, ScenarioError, ShapeSpec, StartPose,
};

/// Parameters of the randomised scenarios (all ranges inclusive, metres
/// unless named otherwise). The road is that of the embedded presets: a
/// kerb at y = 5 m, an upper wall at y = 12 m, the lane centre at 8.6 m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeneratorConfig {
    /// Fewest and most obstacles placed between the start and the slot.
    pub obstacle_count: [u32; 2],
    /// Range of an obstacle's extent along the route, metres.
    pub obstacle_length_m: [f64; 2],
    /// Range of an obstacle's extent across the route, metres.
    pub obstacle_width_m: [f64; 2],
    /// Range of the y of an obstacle's centre, metres.
    pub obstacle_y_m: [f64; 2],
    /// Range of the x of an obstacle's centre, metres.
    pub obstacle_x_m: [f64; 2],
    /// Range of the slot length, metres.
    pub slot_length_m: [f64; 2],
    /// Range of the start's body-centre x, metres.
    pub start_x_m: [f64; 2],
    /// Range of the start's offset from the lane centre, metres.
    pub start_y_offset_m: [f64; 2],
    /// Probability that an obstacle appears only when the car passes a point.
    pub appear_probability: f64,
    /// Probability that an obstacle moves (across the road and back).
    pub moving_probability: f64,
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        GeneratorConfig {
            obstacle_count: [1, 2],
            obstacle_length_m: [0.4, 1.2],
            obstacle_width_m: [0.4, 1.8],
            obstacle_y_m: [6.6, 10.6],
            obstacle_x_m: [6.5, 9.0],
            slot_length_m: [9.0, 10.3],
            start_x_m: [3.1, 3.6],
            start_y_offset_m: [-0.2, 0.2],
            appear_probability: 0.3,
            moving_probability: 0.1,
        }
    }
}

impl GeneratorConfig {
    /// Checks that every range is ordered and inside the road.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let err = |f: &str, r: String| Err(ScenarioError::field(format!("generator.{f}"), r));
        if self.obstacle_count[0] > self.obstacle_count[1] || self.obstacle_count[1] > 16 {
            return err(
                "obstacle_count",
                format!("needs min <= max <= 16, got {:?}", self.obstacle_count),
            );
        }
        let ranges = [
            ("obstacle_length_m", self.obstacle_length_m, 0.1, 5.0),
            ("obstacle_width_m", self.obstacle_width_m, 0.1, 5.0),
            ("obstacle_y_m", self.obstacle_y_m, 5.0, 12.0),
            ("obstacle_x_m", self.obstacle_x_m, 0.0, 20.0),
            ("slot_length_m", self.slot_length_m, 3.0, 11.0),
            ("start_x_m", self.start_x_m, 2.5, 6.0),
            ("start_y_offset_m", self.start_y_offset_m, -1.0, 1.0),
        ];
        for (f, [lo, hi], min, max) in ranges {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
                return err(
                    f,
                    format!("needs {min} <= min <= max <= {max}, got [{lo}, {hi}]"),
                );
            }
        }
        for (f, p) in [
            ("appear_probability", self.appear_probability),
            ("moving_probability", self.moving_probability),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return err(f, format!("must be a probability in [0, 1], got {p}"));
            }
        }
        Ok(())
    }

    /// The scenario of `seed`: the same seed gives the same scenario.
    pub fn generate(&self, seed: u64) -> Result<Scenario, ScenarioError> {
        self.validate()?;
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0x5CE7_A210_0000_0001);
        let mut uniform = |r: [f64; 2]| {
            if r[1] > r[0] {
                rng.random_range(r[0]..=r[1])
            } else {
                r[0]
            }
        };
        let slot_len = uniform(self.slot_length_m);
        let x_max = 19.8;
        let slot = ParkingSlot {
            x_min_m: x_max - slot_len,
            x_max_m: x_max,
            kerb_y_m: 5.0,
            depth_m: 2.5,
        };
        let start = StartPose {
            x_m: uniform(self.start_x_m),
            y_m: 8.6 + uniform(self.start_y_offset_m),
            heading_rad: 0.0,
        };
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0x0B57_AC1E_0000_0002);
        let count = rng.random_range(self.obstacle_count[0]..=self.obstacle_count[1]);
        let mut obstacles = Vec::new();
        for i in 0..count {
            let mut u = |r: [f64; 2]| {
                if r[1] > r[0] {
                    rng.random_range(r[0]..=r[1])
                } else {
                    r[0]
                }
            };
            let center = [u(self.obstacle_x_m), u(self.obstacle_y_m)];
            let size = [u(self.obstacle_length_m), u(self.obstacle_width_m)];
            let appear_roll = u([0.0, 1.0]);
            let move_roll = u([0.0, 1.0]);
            let appear = if appear_roll < self.appear_probability {
                Appearance::WhenCarPasses {
                    x_m: start.x_m + 0.3,
                }
            } else {
                Appearance::Always
            };
            let motion = (move_roll < self.moving_probability).then(|| PathMotion {
                waypoints: vec![[center[0], 11.0], [center[0], 6.6]],
                speed_m_s: 0.6,
                looped: true,
            });
            obstacles.push(Obstacle {
                name: format!("random obstacle {i}"),
                shape: ShapeSpec::Box {
                    center,
                    size,
                    angle_rad: 0.0,
                },
                appear,
                motion,
            });
        }
        let mut scenario = super::embedded("empty")?;
        scenario.name = format!("random-{seed}");
        scenario.description = "Randomised by GeneratorConfig::generate".into();
        scenario.slot = slot;
        scenario.start = start;
        scenario.obstacles = obstacles;
        scenario.validate()?;
        Ok(scenario)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_scenario() {
        let g = GeneratorConfig::default();
        assert_eq!(g.generate(7).unwrap(), g.generate(7).unwrap());
        assert_ne!(g.generate(7).unwrap(), g.generate(8).unwrap());
    }

    #[test]
    fn rejects_bad_ranges() {
        let g = GeneratorConfig {
            slot_length_m: [9.0, 2.0],
            ..Default::default()
        };
        assert!(g
            .validate()
            .unwrap_err()
            .to_string()
            .contains("slot_length_m"));
        let g = GeneratorConfig {
            moving_probability: 2.0,
            ..Default::default()
        };
        assert!(g.generate(1).is_err());
    }
}
