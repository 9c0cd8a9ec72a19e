//! The planned manoeuvre: a plan never brings the footprint into a body
//! (checked by parry on every sample, independently of the planner's own
//! pruned check), over random slots, cars, start poses and parked cars;
//! every preset parks between parked cars, in tight slots in at most three
//! plans; the supervisor stops for a body
//! the plan did not know; old configurations naming the removed reactive
//! controller get a clear error.

mod common;

use std::sync::Arc;

use adapark_core::control::parking::planner::{shortest_move, MIN_MOVE_M};
use adapark_core::control::parking::{Clearance, SAMPLE_STEP_M};
use adapark_core::control::{ManeuverPlanner, ParkingGoal, Path, Phase, PlannerConfig, Segment};
use adapark_core::sim::{Episode, EpisodeConfig, Outcome};
use adapark_core::vehicle::{all_presets, Pose, VehicleSpec};
use adapark_core::world::{embedded, Appearance, GeneratorConfig, Obstacle, ShapeSpec, World};
use parry2d_f64::query;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    length: f64,
    width: f64,
    slot_length: f64,
    start: (f64, f64, f64),
    reverse: bool,
    /// A parked car's length behind the slot (0: none).
    behind: f64,
    /// A parked car's length ahead of the slot (0: none).
    ahead: f64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        3.4..6.2f64,
        1.55..2.3f64,
        0.0..1.0f64,
        (2.6..12.0f64, 7.8..10.0f64, -0.3..0.3f64),
        any::<bool>(),
        prop_oneof![Just(0.0), 3.5..5.0f64],
        prop_oneof![Just(0.0), 3.5..5.0f64],
    )
        .prop_map(
            |(length, width, share, start, reverse, behind, ahead)| Case {
                length,
                width,
                // From L + 1 m to 2 L.
                slot_length: length + 1.0 + share * (length - 1.0),
                start,
                reverse,
                behind,
                ahead,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_plan_never_brings_the_footprint_into_a_body(c in case()) {
        let mut sc = embedded("empty").unwrap();
        if c.ahead > 0.0 {
            // Room on the road for the car ahead.
            sc.slot.x_max_m -= 5.0;
        }
        sc.slot.x_min_m = sc.slot.x_max_m - c.slot_length;
        if c.behind > 0.0 {
            sc.obstacles.push(Obstacle {
                name: "parked car behind".into(),
                shape: ShapeSpec::Box {
                    center: [sc.slot.x_min_m - 0.5 * c.behind, sc.slot.kerb_y_m + 1.1],
                    size: [c.behind, 1.8],
                    angle_rad: 0.0,
                },
                appear: Default::default(),
                motion: None,
            });
        }
        if c.ahead > 0.0 {
            // A bounded slot: the road runs on past the car ahead.
            sc.obstacles.push(Obstacle {
                name: "parked car ahead".into(),
                shape: ShapeSpec::Box {
                    center: [sc.slot.x_max_m + 0.5 * c.ahead, sc.slot.kerb_y_m + 1.1],
                    size: [c.ahead, 1.8],
                    angle_rad: 0.0,
                },
                appear: Default::default(),
                motion: None,
            });
        }
        let v = VehicleSpec::from_length_width(c.length, c.width).unwrap();
        let mut world = World::new(Arc::new(sc.clone()));
        world.update(0.0, 0.0);
        let heading = c.start.2 + if c.reverse { std::f64::consts::PI } else { 0.0 };
        let start = Pose { x: c.start.0, y: c.start.1, heading };
        let touches = |p: Pose| {
            world.bodies.iter().filter(|b| b.active).any(|b| {
                let (at, shape) = common::car_rect(&v, p, b.low);
                query::intersection_test(&at, &shape, &b.pose(), b.parry.as_ref())
                    .map(|r| r.intersecting)
                    .unwrap_or(false)
            })
        };
        prop_assume!(!touches(start));
        let goal = ParkingGoal::new(&sc, &v, c.reverse);
        let planner = ManeuverPlanner::new(goal, sc.slot, &v, sc.lane_y_m);
        let clear = Clearance::new(&world, &v);
        if let Some(plan) = planner.plan(start, &clear) {
            // No move too short to drive (the tracker would end it where
            // it starts).
            prop_assert!(
                shortest_move(&plan.segments, 0.0) >= MIN_MOVE_M - 1e-9,
                "{:?} {:?}", c, plan.segments
            );
            let path = plan.path;
            for m in &path.moves {
                for w in m.samples.windows(2) {
                    prop_assert!(w[1].s_m - w[0].s_m <= SAMPLE_STEP_M + 1e-9);
                }
                for s in &m.samples {
                    prop_assert!(!touches(s.pose), "{:?} at {:?}", c, s.pose);
                }
            }
            // Every plan ends parked: along the slot, the footprint inside
            // it.
            let end = path.end().unwrap();
            let e = (end.heading - goal.heading).sin().abs();
            prop_assert!(e < 1e-3, "{:?} {:?}", c, end);
            let cx = end.x + v.center_offset_m() * end.heading.cos();
            let s = &sc.slot;
            prop_assert!(cx - 0.5 * v.length_m >= s.x_min_m - 1e-9, "{:?} {:?}", c, end);
            prop_assert!(cx + 0.5 * v.length_m <= s.x_max_m + 1e-9, "{:?} {:?}", c, end);
            prop_assert!(end.y - 0.5 * v.width_m >= s.kerb_y_m - 1e-9, "{:?} {:?}", c, end);
            prop_assert!(
                end.y + 0.5 * v.width_m <= s.kerb_y_m + s.depth_m + 1e-9,
                "{:?} {:?}", c, end
            );
        }
    }

    /// The pruned checks of segments and of a path's samples give the
    /// answer of the check of every sample of the path, and its end.
    #[test]
    fn segments_clear_agrees_with_the_path_check(
        start in (0.5..19.0f64, 5.2..11.8f64, -3.2..3.2f64),
        pieces in proptest::collection::vec(
            (prop_oneof![Just(1.0), Just(-1.0)], prop_oneof![Just(0.0), -0.25..0.25f64], 0.0..6.0f64),
            0..6,
        ),
        margin in prop_oneof![Just(0.0), Just(0.015), 0.0..0.3f64],
        parked in any::<bool>(),
        scenario in prop_oneof![Just("empty"), Just("paper-static"), Just("paper-narrow")],
    ) {
        let mut sc = embedded(scenario).unwrap();
        if parked {
            sc.obstacles.push(Obstacle {
                name: "parked car".into(),
                shape: ShapeSpec::Box {
                    center: [sc.slot.x_min_m - 2.0, sc.slot.kerb_y_m + 1.1],
                    size: [4.0, 1.8],
                    angle_rad: 0.0,
                },
                appear: Default::default(),
                motion: None,
            });
        }
        let mut world = World::new(Arc::new(sc));
        // Late enough for obstacles that appear on a timer.
        world.update(100.0, 0.0);
        let v = VehicleSpec::from_length_width(4.5, 1.8).unwrap();
        let clear = Clearance::new(&world, &v);
        let pose = Pose { x: start.0, y: start.1, heading: start.2 };
        let segments: Vec<Segment> = pieces
            .iter()
            .map(|&(gear, curvature, length_m)| Segment { gear, curvature, length_m })
            .collect();
        let path = Path::from_segments(pose, &segments);
        let every = path.samples().all(|s| clear.pose_clear(s.pose, margin));
        prop_assert_eq!(clear.path_clear(&path, margin), every);
        let expected = every.then(|| path.end());
        prop_assert_eq!(clear.segments_clear(pose, &segments, margin), expected);
    }
}

fn bounded(extra_share: f64, v: &VehicleSpec, seed: u64) -> adapark_core::world::Scenario {
    // A slot of exactly (1 + extra_share) L between two parked cars.
    let g = GeneratorConfig {
        obstacle_count: [0, 0],
        parked_cars_probability: 1.0,
        bounded_slot_tight_m: extra_share * v.length_m,
        bounded_slot_roomy_factor: 1.0,
        ..Default::default()
    };
    g.generate_for(seed, v.length_m).unwrap()
}

/// A pickup in a tight slot forward: a join whose first move was 2 cm long
/// ended where it started, and the replan made the same plan until the
/// episode's search budget ran out (no plan).
#[test]
fn a_pickup_parks_forward_in_a_tight_slot_without_a_move_too_short_to_drive() {
    let v = adapark_core::vehicle::preset("pickup").unwrap();
    let g = GeneratorConfig {
        obstacle_count: [0, 0],
        parked_cars_probability: 1.0,
        bounded_slot_roomy_factor: 1.4,
        ..Default::default()
    };
    let sc = Arc::new(g.generate_for(6, v.length_m).unwrap());
    assert!(sc.slot.length_m() < 1.4 * v.length_m);
    let mut ep = Episode::new(sc, v, EpisodeConfig::default(), 6).unwrap();
    ep.run_to_end().unwrap();
    assert_eq!(ep.outcome, Outcome::Parked, "{:?}", ep.metrics);
    assert!(
        ep.metrics.plans < adapark_core::control::parking::controller::MAX_PLANS,
        "{:?}",
        ep.metrics
    );
}

#[test]
fn every_preset_parks_between_parked_cars_in_a_slot_of_1_4_l_both_ways() {
    for v in all_presets() {
        for reverse in [false, true] {
            for seed in 0..3 {
                let sc = Arc::new(bounded(0.4, &v, seed));
                assert!((sc.slot.length_m() - 1.4 * v.length_m).abs() < 1e-9);
                let config = EpisodeConfig {
                    reverse,
                    ..Default::default()
                };
                let mut ep = Episode::new(sc, v.clone(), config, seed).unwrap();
                ep.run_to_end().unwrap();
                assert_eq!(
                    ep.outcome,
                    Outcome::Parked,
                    "{} reverse={reverse} seed {seed}: {:?}",
                    v.name,
                    ep.metrics
                );
                assert!(ep.metrics.gear_changes <= 8, "{}: {:?}", v.name, ep.metrics);
                assert!(ep.metrics.min_clearance_m > 0.0);
            }
        }
    }
}

/// In tight slots (L + 1 m to 1.4 L) every preset parks in at most three
/// plans both ways: each move ends where it was planned to end, so the rest
/// of the plan is driven from there as planned (stopping 2-3 cm short, the
/// Range Rover planned again at most stops, up to 8 plans in one episode).
#[test]
fn every_preset_parks_in_a_tight_slot_in_at_most_three_plans() {
    let g = GeneratorConfig {
        obstacle_count: [0, 0],
        parked_cars_probability: 1.0,
        bounded_slot_roomy_factor: 1.4,
        ..Default::default()
    };
    for v in all_presets() {
        for reverse in [false, true] {
            for seed in [24, 34, 35, 48] {
                let sc = Arc::new(g.generate_for(seed, v.length_m).unwrap());
                assert!(sc.slot.length_m() < 1.4 * v.length_m);
                let config = EpisodeConfig {
                    reverse,
                    ..Default::default()
                };
                let mut ep = Episode::new(sc, v.clone(), config, seed).unwrap();
                ep.run_to_end().unwrap();
                let m = &ep.metrics;
                assert_eq!(
                    ep.outcome,
                    Outcome::Parked,
                    "{} {reverse} {seed}: {m:?}",
                    v.name
                );
                assert!(
                    m.plans <= 3,
                    "{} reverse={reverse} seed {seed}: {m:?}",
                    v.name
                );
            }
        }
    }
}

#[test]
fn the_supervisor_stops_for_a_body_the_plan_did_not_know() {
    // Reversing into the empty road's slot, a box appears in the slot once
    // the manoeuvre has begun: the plan made at the hand-over did not know
    // it. The sensors find it, the car stops and plans again, and it never
    // touches it.
    let v = adapark_core::vehicle::preset("i20").unwrap();
    let mut sc = embedded("empty").unwrap();
    let config = EpisodeConfig {
        reverse: true,
        ..Default::default()
    };
    // Where the hand-over happens without the box.
    let mut probe = Episode::new(Arc::new(sc.clone()), v.clone(), config.clone(), 0).unwrap();
    while probe.planner.parking.phase == Phase::Approach {
        probe
            .tick(adapark_core::sim::Control::Planner(Default::default()))
            .unwrap();
    }
    let handover_x = probe.center()[0];
    let goal = probe.planner.parking.goal;
    sc.obstacles.push(Obstacle {
        name: "a bin".into(),
        shape: ShapeSpec::Box {
            center: [goal.center_x - 0.3, goal.center_y + 0.2],
            size: [0.5, 0.5],
            angle_rad: 0.0,
        },
        appear: Appearance::WhenCarPasses {
            x_m: handover_x + 0.5,
        },
        motion: None,
    });
    let mut ep = Episode::new(Arc::new(sc), v, config, 0).unwrap();
    ep.run_to_end().unwrap();
    assert_ne!(ep.outcome, Outcome::Collision, "{:?}", ep.metrics);
    assert!(ep.metrics.plans >= 2, "{:?}", ep.metrics);
    assert!(ep.metrics.handover_s.is_some());
    if ep.outcome != Outcome::Parked {
        assert_eq!(ep.metrics.failure_phase.as_deref(), Some("manoeuvre"));
        assert_eq!(ep.metrics.failure_cause.as_deref(), Some("no_plan"));
    }
}

/// Generated scenes (the generator's defaults) where a box shuttles across
/// the van's manoeuvre forward, found with `examples/parking obstacles`:
/// before the supervisor predicted moving bodies it stood in the box's way
/// and was hit (seeds 150 and 169). Now it waits for the box, plans again
/// around where the box travels once it has seen both ends of its travel,
/// and is never hit.
#[test]
fn the_supervisor_waits_for_a_moving_body_and_plans_around_where_it_travels() {
    let v = adapark_core::vehicle::preset("van").unwrap();
    for (seed, parks) in [(150, true), (169, false)] {
        let sc = Arc::new(
            GeneratorConfig::default()
                .generate_for(seed, v.length_m)
                .unwrap(),
        );
        assert!(sc.obstacles.iter().any(|o| o.motion.is_some()));
        let mut ep = Episode::new(sc, v.clone(), EpisodeConfig::default(), seed).unwrap();
        ep.run_to_end().unwrap();
        let m = &ep.metrics;
        assert_eq!(m.failure_phase.is_some(), !parks, "seed {seed}: {m:?}");
        assert_ne!(ep.outcome, Outcome::Collision, "seed {seed}: {m:?}");
        assert!(m.plans >= 2, "seed {seed}: {m:?}");
        if parks {
            assert_eq!(ep.outcome, Outcome::Parked, "seed {seed}: {m:?}");
        } else {
            assert_eq!(
                m.failure_cause.as_deref(),
                Some("blocked"),
                "seed {seed}: {m:?}"
            );
        }
    }
}

#[test]
fn the_removed_reactive_controller_gets_a_clear_error() {
    let c: PlannerConfig = serde_json::from_str(r#"{"parking": "planned"}"#).unwrap();
    assert!(c.validate().is_ok());
    let c: PlannerConfig = serde_json::from_str(r#"{"parking": "reactive"}"#).unwrap();
    let err = c.validate().unwrap_err();
    assert!(
        err.contains("planner.parking") && err.contains("removed"),
        "{err}"
    );
    let c: PlannerConfig = serde_json::from_str(r#"{"parking": "plan"}"#).unwrap();
    assert!(c.validate().unwrap_err().contains("planner.parking"));
    assert!(PlannerConfig::default().validate().is_ok());
}

#[test]
fn every_preset_parks_on_the_open_road_in_a_few_moves_both_ways() {
    for v in all_presets() {
        for reverse in [false, true] {
            let ep = common::run_with(
                "empty",
                &v.name,
                EpisodeConfig {
                    reverse,
                    ..Default::default()
                },
                0,
            );
            assert_eq!(
                ep.outcome,
                Outcome::Parked,
                "{} {reverse}: {:?}",
                v.name,
                ep.metrics
            );
            assert!(ep.metrics.gear_changes <= 3, "{}: {:?}", v.name, ep.metrics);
            assert!(ep.metrics.time_to_park_s.is_some_and(|t| t <= 30.0));
            assert_eq!(ep.metrics.failure_cause, None);
        }
    }
}

/// A search cut into short budgets in one kept tree (the hand-over's
/// retries) finds a plan where one long search does, without starting
/// again: together its pieces expand about as many nodes as the long one.
#[test]
fn a_search_goes_on_in_its_kept_tree() {
    use adapark_core::control::parking::search::Tree;
    let mut tried = 0;
    for v in all_presets() {
        for seed in 0..6 {
            let sc = bounded(0.3, &v, seed);
            let mut world = World::new(Arc::new(sc.clone()));
            world.update(0.0, 0.0);
            let goal = ParkingGoal::new(&sc, &v, false);
            let planner = ManeuverPlanner::new(goal, sc.slot, &v, sc.lane_y_m);
            let clear = Clearance::new(&world, &v);
            let roots = planner.all_roots(&clear, planner.margin_m());
            // Poses the approach may leave the car in: in the lane before,
            // beside or past the slot, straight or turned.
            for (k, heading) in [0.0, 0.3, -0.3].into_iter().enumerate() {
                for dx in [-3.0, 0.0, 2.0] {
                    let start = Pose {
                        x: sc.slot.x_min_m + dx + 0.5 * k as f64,
                        y: sc.lane_y_m + 0.2 * k as f64,
                        heading,
                    };
                    let (whole, n) =
                        planner.plan_from(start, &clear, &roots, &mut Tree::default(), 20_000);
                    if whole.is_none() || n < 60 || tried >= 6 {
                        continue;
                    }
                    tried += 1;
                    let mut tree = Tree::default();
                    let (mut found, mut total) = (None, 0);
                    for _ in 0..40 {
                        let (plan, used) =
                            planner.plan_from(start, &clear, &roots, &mut tree, n / 4);
                        total += used;
                        if plan.is_some() {
                            found = plan;
                            break;
                        }
                    }
                    let plan =
                        found.unwrap_or_else(|| panic!("{} seed {seed}: none in {total}", v.name));
                    assert!(
                        total <= 2 * n,
                        "{} seed {seed}: {total} nodes, {n} in one",
                        v.name
                    );
                    assert!(clear.path_clear(&plan.path, 0.0));
                }
            }
        }
    }
    assert!(tried > 0, "no case needed the search");
}
