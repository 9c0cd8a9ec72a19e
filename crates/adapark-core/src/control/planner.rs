//! The hybrid planner: decision module, parking controller, adaptive
//! motion-planning controller and the adaptive factors, in the three
//! variants of the paper's experiments.

use serde::{Deserialize, Serialize};

use super::parking::{Phase, CREEP_SPEED_M_S};
use super::{
    decide, r1, r2, AdaptiveFactors, AvoidanceController, ManoeuvreFailure, Mode,
    ParkingController, R2Reading,
};
use crate::vehicle::{preset, Pose, VehicleSpec};
use crate::world::{Scenario, World};

/// Which planner of the paper's experiments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerVariant {
    /// Memberships fixed at the values computed for the Hyundai i20 and
    /// Ki = 1 whatever the car (paper Fig. 5 baseline).
    Static,
    /// Memberships from the actual car's R1, R2 and Ki = 1 (η = 0).
    DimensionAware,
    /// The paper's full algorithm: memberships from the car, Ki adapted by
    /// eq. (12) within eq. (8).
    #[default]
    Adaptive,
}

/// When eq. (12) updates the factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UpdatePolicy {
    /// Every control tick (the reading that gives the K traces of the
    /// paper's Figs. 6b and 7b, which drift while the way is clear).
    #[default]
    EveryTick,
    /// Only on ticks where the decision module chose avoidance (Algorithm 1
    /// read literally).
    WhenAvoiding,
}

/// Configuration of the planner. Every field has a default; the paper gives
/// d1s = d3s = 0.5 m and d2s = 1 m, and neither η nor the initial Ki.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerConfig {
    /// Planner variant.
    pub variant: PlannerVariant,
    /// Reading of R2.
    pub r2_reading: R2Reading,
    /// Learning rates η1..η3 of eq. (12), square metres.
    pub eta: [f64; 3],
    /// Initial K1..K3 (clamped into eq. (8)), dimensionless.
    pub initial_k: [f64; 3],
    /// Safe distances d1s, d2s, d3s of eq. (12), metres.
    pub safe_distance_m: [f64; 3],
    /// When eq. (12) runs.
    pub update_policy: UpdatePolicy,
    /// Goal distance below which only the parking controller drives,
    /// metres; `None` means the car's length plus 2 m.
    pub goal_threshold_m: Option<f64>,
    /// Avoidance starts when d2 or d3 falls below this multiple of Ri·Ki
    /// (1.25: where the reading stops being fully Far).
    pub avoid_threshold_factor: f64,
    /// Accepted for configurations written before the planned manoeuvre
    /// became the only parking controller (v0.2.0): `"planned"` or absent;
    /// `"reactive"` is refused with a message that says where it went.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parking: Option<String>,
}

/// η of the paper's adaptive planner as this project calibrated it (the
/// paper gives none; see the sweep in docs/experiments/rates-v0.1.md), square metres.
pub const DEFAULT_ETA: f64 = 0.002;

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            variant: PlannerVariant::Adaptive,
            r2_reading: R2Reading::AsPrinted,
            eta: [DEFAULT_ETA; 3],
            initial_k: [1.0; 3],
            safe_distance_m: [0.5, 1.0, 0.5],
            update_policy: UpdatePolicy::EveryTick,
            goal_threshold_m: None,
            avoid_threshold_factor: 1.25,
            parking: None,
        }
    }
}

impl PlannerConfig {
    /// The configuration of a variant with the other fields at defaults.
    pub fn variant(variant: PlannerVariant) -> Self {
        PlannerConfig {
            variant,
            ..Default::default()
        }
    }

    /// Checks every field; the message names it.
    pub fn validate(&self) -> Result<(), String> {
        for i in 0..3 {
            if !(self.eta[i].is_finite() && (0.0..=10.0).contains(&self.eta[i])) {
                return Err(format!(
                    "planner.eta[{i}] must be in [0, 10], got {}",
                    self.eta[i]
                ));
            }
            if !(self.initial_k[i].is_finite() && self.initial_k[i] > 0.0) {
                return Err(format!(
                    "planner.initial_k[{i}] must be finite and > 0, got {}",
                    self.initial_k[i]
                ));
            }
            if !(self.safe_distance_m[i].is_finite()
                && self.safe_distance_m[i] > 0.01
                && self.safe_distance_m[i] <= 50.0)
            {
                return Err(format!(
                    "planner.safe_distance_m[{i}] must be in (0.01, 50] m, got {}",
                    self.safe_distance_m[i]
                ));
            }
        }
        if let Some(g) = self.goal_threshold_m {
            if !(g.is_finite() && g >= 0.0) {
                return Err(format!(
                    "planner.goal_threshold_m must be finite and >= 0, got {g}"
                ));
            }
        }
        if !(self.avoid_threshold_factor.is_finite()
            && (0.0..=4.0).contains(&self.avoid_threshold_factor))
        {
            return Err(format!(
                "planner.avoid_threshold_factor must be in [0, 4], got {}",
                self.avoid_threshold_factor
            ));
        }
        match self.parking.as_deref() {
            None | Some("planned") => {}
            Some("reactive") => {
                return Err(
                    "planner.parking: the reactive parking controller was removed in \
                     v0.2.0 (the planned manoeuvre is the only one; check out v0.1.0 to \
                     reproduce results measured with it)"
                        .into(),
                )
            }
            Some(other) => {
                return Err(format!(
                    "planner.parking must be \"planned\" (the only parking controller) or \
                     absent, got {other:?}"
                ))
            }
        }
        Ok(())
    }
}

/// What the agent (or nobody) supplies to the adaptation this tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Adaptation {
    /// Use the configuration's η.
    #[default]
    Configured,
    /// Use these η1..η3 this tick (square metres).
    Eta([f64; 3]),
    /// Bypass eq. (12): add these ΔK1..ΔK3 this tick (clamped by eq. (8)).
    DeltaK([f64; 3]),
}

/// What the planner decided this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerOutput {
    /// Steering angle, radians (positive left).
    pub steer_rad: f64,
    /// Signed speed, metres per second.
    pub speed_m_s: f64,
    /// Controller in charge.
    pub mode: Mode,
    /// The parking controller has finished: parked, or `failure` says why
    /// not.
    pub done: bool,
    /// Why the manoeuvre ended unparked.
    pub failure: Option<ManoeuvreFailure>,
    /// Bearing of the pursuit point in the frame of travel, radians.
    pub target_bearing_rad: f64,
}

/// The planner of one episode.
#[derive(Debug, Clone)]
pub struct Planner {
    /// Configuration.
    pub config: PlannerConfig,
    /// The adaptive factors (fixed at 1 for the non-adaptive variants).
    pub factors: AdaptiveFactors,
    /// Membership radii [R1, R2, R1] of the left, front and right groups,
    /// metres.
    pub radii: [f64; 3],
    /// Parking controller.
    pub parking: ParkingController,
    avoidance: AvoidanceController,
    goal_threshold_m: f64,
    reverse: bool,
    max_steer: f64,
}

impl Planner {
    /// A planner for `vehicle` parking in `scenario`.
    pub fn new(
        config: PlannerConfig,
        scenario: &Scenario,
        vehicle: &VehicleSpec,
        reverse: bool,
    ) -> Self {
        let (l, w) = match config.variant {
            PlannerVariant::Static => preset("i20")
                .map(|v| (v.length_m, v.width_m))
                .unwrap_or((3.996, 1.734)),
            _ => (vehicle.length_m, vehicle.width_m),
        };
        let radii = [r1(l, w), r2(l, w, config.r2_reading), r1(l, w)];
        let initial = match config.variant {
            PlannerVariant::Adaptive => config.initial_k,
            _ => [1.0; 3],
        };
        let factors = AdaptiveFactors::new(vehicle.length_m, vehicle.width_m, initial);
        let goal_threshold_m = config.goal_threshold_m.unwrap_or(vehicle.length_m + 2.0);
        Planner {
            parking: ParkingController::new(scenario, vehicle, reverse),
            avoidance: AvoidanceController::new(),
            factors,
            radii,
            goal_threshold_m,
            reverse,
            max_steer: vehicle.max_steer_rad,
            config,
        }
    }

    /// Goal-distance threshold of the decision module, metres.
    pub fn goal_threshold_m(&self) -> f64 {
        self.goal_threshold_m
    }

    /// Membership radii scaled by the factors, Ri·Ki, metres.
    #[inline]
    pub fn scaled_radii(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| self.radii[i] * self.factors.k[i])
    }

    /// One control tick for the rear axle at `pose` with the wheels at
    /// `steer_rad` (radians), group distances `d` (metres, frame of travel),
    /// body-centre distance to the goal `goal_distance_m`, among the bodies
    /// of `world` of which the sensors have returned from those `seen`
    /// flags (the manoeuvre plans among those). In the approach the
    /// decision module of Algorithm 1 chooses the controller; in the
    /// manoeuvre (from the first tick within the goal threshold, where
    /// Algorithm 1 leaves the car to parking) the plan owns the car.
    #[allow(clippy::too_many_arguments)]
    pub fn tick(
        &mut self,
        pose: Pose,
        steer_rad: f64,
        world: &World,
        seen: &[bool],
        d: [f64; 3],
        goal_distance_m: f64,
        adaptation: Adaptation,
    ) -> PlannerOutput {
        let thresholds = self
            .scaled_radii()
            .map(|r| r * self.config.avoid_threshold_factor);
        let mode = if self.parking.phase == Phase::Manoeuvre {
            Mode::Parking
        } else {
            decide(goal_distance_m, self.goal_threshold_m, d, thresholds)
        };
        let park = self.parking.command(
            pose,
            steer_rad,
            world,
            seen,
            goal_distance_m,
            self.goal_threshold_m,
        );
        if self.config.variant == PlannerVariant::Adaptive
            && (self.config.update_policy == UpdatePolicy::EveryTick || mode == Mode::Avoiding)
        {
            let delta = match adaptation {
                Adaptation::Configured => {
                    AdaptiveFactors::eq12_delta(d, self.config.eta, self.config.safe_distance_m)
                }
                Adaptation::Eta(eta) => {
                    AdaptiveFactors::eq12_delta(d, eta, self.config.safe_distance_m)
                }
                Adaptation::DeltaK(dk) => dk,
            };
            self.factors.apply(delta);
        }
        match mode {
            Mode::Parking => PlannerOutput {
                steer_rad: park.steer_rad,
                speed_m_s: park.speed_m_s,
                mode,
                done: park.done,
                failure: park.failure,
                target_bearing_rad: park.target_bearing_rad,
            },
            Mode::Avoiding => {
                let fraction =
                    self.avoidance
                        .steer(d, park.target_bearing_rad, self.scaled_radii());
                let travel_steer = fraction * self.max_steer;
                let speed = park.speed_m_s.abs().max(CREEP_SPEED_M_S);
                PlannerOutput {
                    steer_rad: if self.reverse {
                        -travel_steer
                    } else {
                        travel_steer
                    },
                    speed_m_s: if self.reverse { -speed } else { speed },
                    mode,
                    done: false,
                    failure: None,
                    target_bearing_rad: park.target_bearing_rad,
                }
            }
        }
    }
}
