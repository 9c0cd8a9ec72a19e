//! Property tests of the core (proptest): for any valid generated scenario,
//! vehicle, configuration and action sequence,
//! - actions go through the batch's own path (`ActionBounds::clip`, then
//!   `ActionMode::control`);
//! - every observation is finite and within the bounds the environments
//!   declare (`sim::observation_bounds`, which Python's
//!   `_config.py::observation_bounds` calls);
//! - K1..K3 stay within eq. (8), W/(2L) ≤ Ki ≤ L/W;
//! - a tick that leaves the footprint touching a body ends the episode as a
//!   collision, and an ended episode refuses further ticks;
//! - between two ticks the car never gets deeper into a body than one
//!   collision sub-step ([`MAX_SUBSTEP_M`]), so nothing of the minimum
//!   thickness (twice that) can be passed through.
//!
//! Case counts are kept small so the file runs in a few seconds in release;
//! `PROPTEST_CASES` raises them for a longer search.

mod common;

use std::sync::Arc;

use adapark_core::batch::{ActionBounds, ActionMode, DEFAULT_ETA_MAX};
use adapark_core::control::k_bounds;
use adapark_core::sim::{
    Control, Episode, EpisodeConfig, Outcome, SimError, MAX_SUBSTEP_M, OBS_SIZE,
};
use adapark_core::vehicle::{advance, Pose, VehicleSpec};
use adapark_core::world::{GeneratorConfig, World};
use parry2d_f64::query;
use proptest::prelude::*;

/// One generated case.
#[derive(Debug, Clone)]
struct Case {
    generator: GeneratorConfig,
    scenario_seed: u64,
    episode_seed: u64,
    length_m: f64,
    width_m: f64,
    reverse: bool,
    noise_std_m: f64,
    dropout: f64,
    dt_s: f64,
    mode: ActionMode,
    /// Clip into the mode's default bounds (else unbounded, as a batch
    /// built without bounds).
    bounded: bool,
    /// Raw action values, three per tick (the steer mode uses two).
    actions: Vec<[f64; 3]>,
}

fn generator() -> impl Strategy<Value = GeneratorConfig> {
    (
        (0u32..=3, 0u32..=3),
        // Within what GeneratorConfig::validate accepts with the default
        // corridor and clearances.
        (0.1f64..=0.8, 0.0f64..=1.5),
        (0.1f64..=1.9, 0.0f64..=1.5),
        (6.5f64..=8.0, 0.0f64..=2.5),
        (9.0f64..=10.3, 0.0f64..=1.0),
        (0.0f64..=1.0, 0.0f64..=1.0),
    )
        .prop_map(
            |(
                (count_lo, count_extra),
                (len_lo, len_extra),
                (wid_lo, wid_extra),
                (x_lo, x_extra),
                (slot_lo, slot_extra),
                (appear, moving),
            )| GeneratorConfig {
                obstacle_count: [count_lo, count_lo + count_extra],
                obstacle_length_m: [len_lo, (len_lo + len_extra).min(5.0)],
                obstacle_width_m: [wid_lo, (wid_lo + wid_extra).min(5.0)],
                obstacle_x_m: [x_lo, (x_lo + x_extra).min(20.0)],
                slot_length_m: [slot_lo, (slot_lo + slot_extra).min(10.3)],
                appear_probability: appear,
                moving_probability: moving,
                ..GeneratorConfig::default()
            },
        )
}

fn mode() -> impl Strategy<Value = ActionMode> {
    prop_oneof![
        Just(ActionMode::Planner),
        Just(ActionMode::Eta),
        Just(ActionMode::DeltaK),
        Just(ActionMode::Steer),
    ]
}

/// Action values: mostly inside the environments' action spaces, sometimes
/// far outside (the core must clamp or cope, never break).
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -1.0f64..=1.0,
        2 => -0.06f64..=0.06,
        1 => -100.0f64..=100.0,
        1 => Just(0.0),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    (
        generator(),
        any::<u64>(),
        any::<u64>(),
        (1.0f64..=7.0, 0.6f64..=2.6),
        (any::<bool>(), 0.0f64..=0.2, 0.0f64..=0.2),
        prop_oneof![3 => Just(0.05f64), 1 => 0.01f64..=0.5],
        (mode(), any::<bool>()),
        prop::collection::vec([value(), value(), value()], 1..400),
    )
        .prop_map(
            |(
                generator,
                scenario_seed,
                episode_seed,
                (length_m, width_m),
                (reverse, noise_std_m, dropout),
                dt_s,
                (mode, bounded),
                actions,
            )| Case {
                generator,
                scenario_seed,
                episode_seed,
                length_m,
                // A car is at least as long as it is wide (VehicleSpec::validate).
                width_m: width_m.min(length_m),
                reverse,
                noise_std_m,
                dropout,
                dt_s,
                // η of eq. (12) is a non-negative learning rate (m²): always
                // within its bounds.
                bounded: bounded || mode == ActionMode::Eta,
                mode,
                actions,
            },
        )
}

/// The control of one action row through the batch's own path: clipped by
/// `ActionBounds`, then `ActionMode::control`.
fn control(c: &Case, a: [f64; 3]) -> Result<Control, TestCaseError> {
    let dim = c.mode.dim();
    let (low, high) = if c.bounded {
        let (lo, hi) = c.mode.default_bounds(DEFAULT_ETA_MAX);
        let f = |v: Vec<f64>| v.into_iter().map(|x| x as f32).collect::<Vec<f32>>();
        (f(lo), f(hi))
    } else {
        (Vec::new(), Vec::new())
    };
    let bounds = ActionBounds::new(c.mode, &low, &high)
        .map_err(|e| TestCaseError::fail(format!("bounds: {e}")))?;
    let row: Vec<f32> = a[..dim].iter().map(|&v| v as f32).collect();
    let clipped = bounds
        .clip(1, Some((&[1, dim], &row)))
        .map_err(|e| TestCaseError::fail(format!("clip: {e}")))?;
    Ok(c.mode.control(&clipped))
}

/// The episode of a case, or `None` when its start overlaps an obstacle
/// (the generator does not check that; the error must say so).
fn episode(c: &Case) -> Result<Option<Episode>, TestCaseError> {
    c.generator
        .validate()
        .map_err(|e| TestCaseError::reject(format!("generator config: {e}")))?;
    let scenario = c
        .generator
        .generate(c.scenario_seed)
        .map_err(|e| TestCaseError::fail(format!("generator: {e}")))?;
    let vehicle = VehicleSpec::from_length_width(c.length_m, c.width_m)
        .map_err(|e| TestCaseError::fail(format!("vehicle: {e}")))?;
    let mut config = EpisodeConfig {
        reverse: c.reverse,
        dt_s: c.dt_s,
        max_ticks: 400,
        ..Default::default()
    };
    config.sensors.noise_std_m = c.noise_std_m;
    config.sensors.dropout_probability = c.dropout;
    match Episode::new(Arc::new(scenario), vehicle, config, c.episode_seed) {
        Ok(ep) => Ok(Some(ep)),
        Err(SimError::StartBlocked { .. }) => Ok(None),
        Err(e) => Err(TestCaseError::fail(format!("Episode::new: {e}"))),
    }
}

/// Bounds of the observation as the environments declare them
/// (`sim::observation_bounds`, the definition Python uses), in the float32
/// the observation is written in.
fn observation_bounds(ep: &Episode) -> ([f32; OBS_SIZE], [f32; OBS_SIZE]) {
    let world = &ep.world.scenario.world;
    let (low, high) = adapark_core::sim::observation_bounds(
        ep.config.sensors.max_range_m,
        [world.width_m, world.height_m],
        ep.vehicle.length_m / ep.vehicle.width_m,
    );
    (low.map(|v| v as f32), high.map(|v| v as f32))
}

fn check_observation(ep: &Episode) -> Result<(), TestCaseError> {
    let mut obs = [0f32; OBS_SIZE];
    ep.observe(&mut obs);
    let (low, high) = observation_bounds(ep);
    for i in 0..OBS_SIZE {
        prop_assert!(
            obs[i].is_finite() && low[i] <= obs[i] && obs[i] <= high[i],
            "observation {} = {} outside [{}, {}] at tick {}",
            adapark_core::sim::OBS_NAMES[i],
            obs[i],
            low[i],
            high[i],
            ep.ticks
        );
    }
    let (lo, hi) = k_bounds(ep.vehicle.length_m, ep.vehicle.width_m);
    for (i, k) in ep.planner.factors.k.iter().enumerate() {
        prop_assert!(
            k.is_finite() && lo <= *k && *k <= hi,
            "K{} = {k} outside eq. (8) [{lo}, {hi}]",
            i + 1
        );
    }
    Ok(())
}

/// Deepest penetration (metres, ≥ 0) of the footprint at `pose` into any
/// body of `world` that `present` marks.
fn penetration(
    ep: &Episode,
    world: &World,
    pose: adapark_core::vehicle::Pose,
    present: &[bool],
) -> f64 {
    let mut deepest: f64 = 0.0;
    for (body, _) in world
        .bodies
        .iter()
        .zip(present)
        .filter(|(b, p)| b.active && **p)
    {
        let (fp, cuboid) = common::car_rect(&ep.vehicle, pose, body.low);
        if let Ok(Some(contact)) =
            query::contact(&fp, &cuboid, &body.pose(), body.parry.as_ref(), 0.0)
        {
            deepest = deepest.max(-contact.dist);
        }
    }
    deepest
}

/// Whether the footprint of `ep` now touches any active body.
fn touching(ep: &Episode) -> bool {
    ep.world.bodies.iter().filter(|b| b.active).any(|b| {
        let (fp, cuboid) = common::car_rect(&ep.vehicle, ep.pose, b.low);
        query::intersection_test(&fp, &cuboid, &b.pose(), b.parry.as_ref())
            .map(|r| r.intersecting)
            .unwrap_or(false)
    })
}

/// The motion of the tick from `before` to `after` sampled every 5 mm of
/// the car's travel and of the fastest obstacle's (the obstacles moving
/// with it): the car must never be more than one sub-step deep in a body
/// that was present when the tick began.
fn check_sweep(before: &Episode, after: &Episode) -> Result<(), TestCaseError> {
    let dt = before.config.dt_s;
    let present: Vec<bool> = before.world.bodies.iter().map(|b| b.active).collect();
    let obstacle_speed = before
        .world
        .scenario
        .obstacles
        .iter()
        .filter_map(|o| o.motion.as_ref().map(|m| m.speed_m_s))
        .fold(0.0, f64::max);
    let distance = (after.speed_m_s.abs() + obstacle_speed) * dt;
    let samples = ((distance / 0.005).ceil() as usize).clamp(4, 4000);
    let mut world = before.world.clone();
    for j in 1..=samples {
        let t = dt * j as f64 / samples as f64;
        let pose = advance(
            before.pose,
            after.speed_m_s,
            after.steer_rad,
            before.vehicle.wheelbase_m,
            t,
        );
        let cx = pose.x + before.vehicle.center_offset_m() * pose.heading.cos();
        world.update(before.time_s + t, cx);
        let depth = penetration(before, &world, pose, &present);
        prop_assert!(
            depth <= MAX_SUBSTEP_M + 1e-6,
            "the car got {depth} m deep into a body between ticks {} and {} (outcome {:?})",
            before.ticks,
            after.ticks,
            after.outcome
        );
        if depth > 0.0 && after.outcome == Outcome::Collision {
            // The episode stopped at the first sub-step that touched.
            break;
        }
    }
    Ok(())
}

fn run(c: &Case) -> Result<(), TestCaseError> {
    let Some(mut ep) = episode(c)? else {
        return Ok(());
    };
    check_observation(&ep)?;
    prop_assert!(!touching(&ep), "a valid start must not touch anything");
    for a in &c.actions {
        let before = ep.clone();
        let terms = ep
            .tick(control(c, *a)?)
            .map_err(|e| TestCaseError::fail(format!("tick {}: {e}", before.ticks)))?;
        prop_assert!(
            [
                terms.progress,
                terms.clearance,
                terms.time,
                terms.success,
                terms.collision
            ]
            .iter()
            .all(|v| v.is_finite()),
            "reward terms {terms:?}"
        );
        check_observation(&ep)?;
        check_sweep(&before, &ep)?;
        if touching(&ep) {
            prop_assert_eq!(ep.outcome, Outcome::Collision, "touching but not ended");
        }
        if ep.outcome == Outcome::Collision {
            prop_assert!(ep.metrics.collided_with.is_some());
            prop_assert!(terms.collision < 0.0 || ep.config.reward.collision == 0.0);
        }
        if ep.outcome != Outcome::Running {
            let again = ep.tick(control(c, *a)?);
            prop_assert!(
                matches!(again, Err(SimError::Finished { .. })),
                "an ended episode ticked again: {again:?}"
            );
            break;
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        max_shrink_iters: 2000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn episodes_stay_finite_bounded_and_never_tunnel(c in case()) {
        run(&c)?;
    }
}

/// The wheels' rectangle the property checks against the kerb is the
/// crate's, also for a car shorter than its wheelbase and two tyre radii
/// (found by the property above: a 1.0 m × 0.6 m car whose unclipped wheels
/// reached past its body "touched" the kerb the episode rightly missed).
#[test]
fn the_checked_wheels_are_the_footprints_for_any_car() {
    use adapark_core::world::Footprint;
    for (length_m, width_m) in [(1.0, 0.6), (2.0, 1.0), (4.0, 1.8), (6.2, 2.3)] {
        let v = VehicleSpec::from_length_width(length_m, width_m).unwrap();
        let pose = Pose {
            x: 3.0,
            y: 2.0,
            heading: 0.4,
        };
        let (at, cuboid) = common::car_rect(&v, pose, true);
        let fp = Footprint::of(&v);
        let ([hl, hw], shift) = fp.wheels();
        assert!(
            (cuboid.half_extents.x - hl).abs() < 1e-12,
            "{length_m} x {width_m}"
        );
        assert!(
            (cuboid.half_extents.y - hw).abs() < 1e-12,
            "{length_m} x {width_m}"
        );
        let center = fp.center(pose.x, pose.y, pose.heading.sin_cos());
        let (s, c) = pose.heading.sin_cos();
        let wheels = [center[0] + shift * c, center[1] + shift * s];
        assert!((at.translation.x - wheels[0]).abs() < 1e-12);
        assert!((at.translation.y - wheels[1]).abs() < 1e-12);
    }
}

/// Straight at full speed into the generated obstacles, with long ticks:
/// the sweep property where it is hardest (several sub-steps per tick).
#[test]
fn full_speed_with_long_ticks_never_tunnels() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 96,
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    let strategy = (any::<u64>(), 0.2f64..=1.0, -0.3f64..=0.3, any::<bool>());
    runner
        .run(&strategy, |(seed, dt_s, steer, reverse)| {
            let c = Case {
                generator: GeneratorConfig {
                    obstacle_count: [1, 3],
                    ..GeneratorConfig::default()
                },
                scenario_seed: seed,
                episode_seed: seed,
                length_m: 4.0,
                width_m: 1.8,
                reverse,
                noise_std_m: 0.0,
                dropout: 0.0,
                dt_s,
                mode: ActionMode::Steer,
                bounded: true,
                actions: vec![[steer, if reverse { -1.0 } else { 1.0 }, 0.0]; 200],
            };
            run(&c)
        })
        .unwrap();
}
