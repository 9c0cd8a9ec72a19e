//! The planned manoeuvres: a plan never brings the footprint into a body
//! (checked by parry on every sample, independently of the planner's own
//! pruned check), over random slots, cars, start poses and parked cars.

use std::sync::Arc;

use adapark_core::control::{Clearance, ManeuverPlanner, ParkingGoal, SAMPLE_STEP_M};
use adapark_core::vehicle::{Pose, VehicleSpec};
use adapark_core::world::{embedded, Obstacle, ShapeSpec, World};
use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Cuboid;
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
}

fn case() -> impl Strategy<Value = Case> {
    (
        3.4..6.2f64,
        1.55..2.3f64,
        0.0..1.0f64,
        (2.6..12.0f64, 7.8..10.0f64, -0.3..0.3f64),
        any::<bool>(),
        prop_oneof![Just(0.0), 3.5..5.0f64],
    )
        .prop_map(|(length, width, share, start, reverse, behind)| Case {
            length,
            width,
            // From L + 1 m to 2 L.
            slot_length: length + 1.0 + share * (length - 1.0),
            start,
            reverse,
            behind,
        })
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
        let v = VehicleSpec::from_length_width(c.length, c.width).unwrap();
        let mut world = World::new(Arc::new(sc.clone()));
        world.update(0.0, 0.0);
        let heading = c.start.2 + if c.reverse { std::f64::consts::PI } else { 0.0 };
        let start = Pose { x: c.start.0, y: c.start.1, heading };
        let footprint = Cuboid::new(Vector::new(0.5 * v.length_m, 0.5 * v.width_m));
        let off = v.center_offset_m();
        let touches = |p: Pose| {
            let c = [p.x + off * p.heading.cos(), p.y + off * p.heading.sin()];
            let fp = PPose::new(Vector::new(c[0], c[1]), p.heading);
            world.bodies.iter().filter(|b| b.active).any(|b| {
                query::intersection_test(&fp, &footprint, &b.pose(), b.parry.as_ref())
                    .map(|r| r.intersecting)
                    .unwrap_or(false)
            })
        };
        prop_assume!(!touches(start));
        let goal = ParkingGoal::new(&sc, &v, c.reverse);
        let planner = ManeuverPlanner::new(goal, sc.slot, &v, c.reverse);
        let clear = Clearance::new(&world, &v);
        if let Some(path) = planner.plan(start, &clear, &|_| true) {
            for m in &path.moves {
                for w in m.samples.windows(2) {
                    prop_assert!(w[1].s_m - w[0].s_m <= SAMPLE_STEP_M + 1e-9);
                }
                for s in &m.samples {
                    prop_assert!(!touches(s.pose), "{:?} at {:?}", c, s.pose);
                }
            }
            // Every plan ends on the goal line along the slot.
            let end = path.end().unwrap();
            prop_assert!((end.y - goal.center_y).abs() < 1e-3, "{:?} {:?}", c, end);
        }
    }
}
