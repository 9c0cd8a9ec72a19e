//! Embedded scenarios, files and the generator.

use adapark_core::world::{embedded, embedded_names, load, GeneratorConfig, Scenario};

#[test]
fn every_embedded_scenario_loads_and_validates() {
    for name in [
        "empty",
        "paper-static",
        "paper-narrow",
        "u-shape",
        "valet-oncoming",
    ] {
        assert!(embedded_names().contains(&name));
        let s = embedded(name).unwrap();
        s.validate().unwrap();
        assert_eq!(s.name, name);
    }
    assert!(load("nope")
        .unwrap_err()
        .to_string()
        .contains("paper-static"));
}

#[test]
fn a_bad_file_names_the_file_and_the_field() {
    let dir = std::env::temp_dir().join(format!("adapark-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.json");
    let mut s = embedded("paper-static").unwrap();
    if let adapark_core::world::ShapeSpec::Box { size, .. } = &mut s.obstacles[0].shape {
        size[0] = -1.0;
    }
    std::fs::write(&path, serde_json::to_string(&s).unwrap()).unwrap();
    let e = Scenario::from_file(&path).unwrap_err().to_string();
    assert!(
        e.contains("bad.json") && e.contains("obstacles[0].shape.size"),
        "{e}"
    );
    std::fs::write(&path, "{\"version\": 1, \"name\": ").unwrap();
    let e = load(path.to_str().unwrap()).unwrap_err().to_string();
    assert!(e.contains("bad.json"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn generated_scenarios_are_valid_and_reproducible() {
    let g = GeneratorConfig::default();
    for seed in 0..200 {
        let s = g.generate(seed).unwrap();
        s.validate().unwrap();
        assert_eq!(s, g.generate(seed).unwrap());
    }
}

/// The y range (metres) an obstacle's box covers over its whole motion, and
/// its x range.
fn swept(ob: &adapark_core::world::Obstacle) -> ([f64; 2], [f64; 2]) {
    let adapark_core::world::ShapeSpec::Box { center, size, .. } = ob.shape else {
        panic!("generated obstacles are boxes");
    };
    let mut ys = vec![center[1]];
    if let Some(m) = &ob.motion {
        ys.extend(m.waypoints.iter().map(|p| p[1]));
        assert!(
            m.waypoints.iter().all(|p| p[0] == center[0]),
            "moves across only"
        );
    }
    let lo = ys.iter().cloned().fold(f64::INFINITY, f64::min) - 0.5 * size[1];
    let hi = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + 0.5 * size[1];
    (
        [center[0] - 0.5 * size[0], center[0] + 0.5 * size[0]],
        [lo, hi],
    )
}

#[test]
fn generated_scenarios_keep_a_corridor_the_start_and_the_slot_free() {
    let g = GeneratorConfig::default();
    let widest = adapark_core::vehicle::all_presets()
        .iter()
        .map(|v| v.width_m)
        .fold(0.0, f64::max);
    assert!(g.corridor_width_m >= widest + 0.6, "room for every preset");
    let eps = 1e-9;
    let mut moving = 0;
    for seed in 0..500 {
        let s = g.generate(seed).unwrap();
        let [c0, c1] = g.corridor(seed).unwrap();
        assert!((c1 - c0 - g.corridor_width_m).abs() < eps);
        assert!(c0 >= 5.0 - eps && c1 <= 12.0 + eps, "corridor on the road");
        let slot_top = s.slot.kerb_y_m + s.slot.depth_m;
        assert!(!s.obstacles.is_empty());
        for ob in &s.obstacles {
            let ([x0, x1], [y0, y1]) = swept(ob);
            moving += ob.motion.is_some() as u32;
            assert!(
                y0 >= 5.0 - eps && y1 <= 12.0 + eps,
                "seed {seed}: on the road"
            );
            assert!(
                y1 <= c0 + eps || y0 >= c1 - eps,
                "seed {seed}: out of the corridor"
            );
            assert!(
                x0 >= s.start.x_m + g.start_clearance_m - eps,
                "seed {seed}: start"
            );
            if y0 < slot_top + g.slot_clearance_m {
                assert!(
                    x1 <= s.slot.x_min_m - g.slot_clearance_m + eps,
                    "seed {seed}: slot approach"
                );
            }
        }
    }
    assert!(moving > 0, "some generated obstacles move");
}

/// The empty road with an L-shaped obstacle above the lane by the start
/// (its long arm facing the car) and a U-shaped one opening towards the
/// far wall, both as a user would draw them (the U clockwise).
fn shaped_scenario() -> Scenario {
    use adapark_core::world::{Appearance, Obstacle, ShapeSpec};
    let mut s = embedded("empty").unwrap();
    s.name = "l-and-u".into();
    let polygon = |points: &[[f64; 2]]| ShapeSpec::Polygon {
        points: points.to_vec(),
    };
    s.obstacles.push(Obstacle {
        name: "L-shaped building".into(),
        shape: polygon(&[
            [2.0, 10.0],
            [7.0, 10.0],
            [7.0, 11.8],
            [6.6, 11.8],
            [6.6, 10.4],
            [2.0, 10.4],
        ]),
        appear: Appearance::Always,
        motion: None,
    });
    s.obstacles.push(Obstacle {
        name: "U-shaped building".into(),
        shape: polygon(&[
            [12.0, 11.8],
            [12.4, 11.8],
            [12.4, 10.6],
            [14.6, 10.6],
            [14.6, 11.8],
            [15.0, 11.8],
            [15.0, 10.2],
            [12.0, 10.2],
        ]),
        appear: Appearance::Always,
        motion: None,
    });
    s
}

/// True when a 1 cm disc at `p` overlaps body `b` (parry's test, as the
/// collision test uses).
fn touches(b: &adapark_core::world::Body, p: [f64; 2]) -> bool {
    use parry2d_f64::math::Pose;
    use parry2d_f64::shape::Ball;
    parry2d_f64::query::intersection_test(
        &Pose::translation(p[0], p[1]),
        &Ball::new(0.01),
        &b.pose(),
        b.parry.as_ref(),
    )
    .unwrap()
    .intersecting
}

#[test]
fn l_and_u_shaped_obstacles_become_convex_parts_of_one_obstacle() {
    use adapark_core::world::{Appearance, PathMotion, World};
    use std::sync::Arc;
    let s = shaped_scenario();
    s.validate().unwrap();
    let back = Scenario::from_json(&s.to_json(), "l-and-u.json").unwrap();
    assert_eq!(back, s);
    let world = World::new(Arc::new(s.clone()));
    let of = |k: usize| -> Vec<usize> {
        (0..world.bodies.len())
            .filter(|&i| world.bodies[i].obstacle == Some(k))
            .collect()
    };
    let (l, u) = (of(0), of(1));
    assert_eq!((l.len(), u.len()), (2, 3));
    for parts in [&l, &u] {
        for &i in parts.iter() {
            assert_eq!(world.parts_of(i), parts[0]..parts[parts.len() - 1] + 1);
            assert_eq!(world.body_kind(i), "obstacle");
        }
    }
    // Walls stand alone.
    assert_eq!(world.parts_of(0), 0..1);
    assert_eq!(
        world.parts_of(world.bodies.len()),
        world.bodies.len()..world.bodies.len()
    );
    let hit = |parts: &[usize], p: [f64; 2]| parts.iter().any(|&i| touches(&world.bodies[i], p));
    // The notches are free, the arms are material.
    assert!(!hit(&l, [4.0, 11.0]) && !hit(&l, [6.5, 11.7]));
    assert!(hit(&l, [4.0, 10.2]) && hit(&l, [6.8, 11.5]) && hit(&l, [6.8, 10.2]));
    assert!(!hit(&u, [13.5, 11.2]) && !hit(&u, [12.45, 11.0]));
    assert!(hit(&u, [12.2, 11.5]) && hit(&u, [14.8, 11.5]) && hit(&u, [13.5, 10.4]));
    // Bit for bit the same world from the same scenario.
    let again = World::new(Arc::new(back));
    let bits = |w: &World| {
        format!(
            "{:?}",
            w.bodies.iter().map(|b| &b.shape).collect::<Vec<_>>()
        )
    };
    assert_eq!(bits(&world), bits(&again));
    // The parts of an appearing, moving obstacle appear and move as one.
    let mut moving = s;
    moving.obstacles[1].appear = Appearance::AtTime { time_s: 1.0 };
    moving.obstacles[1].motion = Some(PathMotion {
        waypoints: vec![[12.0, 9.0]],
        speed_m_s: 0.5,
        looped: false,
    });
    moving.validate().unwrap();
    let mut world = World::new(Arc::new(moving));
    world.update(0.5, 0.0);
    assert!(u.iter().all(|&i| !world.bodies[i].active));
    for t in [1.0, 2.0, 3.5, 9.0] {
        world.update(t, 0.0);
        let first = &world.bodies[u[0]];
        for &i in &u {
            let b = &world.bodies[i];
            assert!(b.active && b.moving);
            assert_eq!(b.offset, first.offset, "t = {t}");
        }
    }
    // The anchor (first vertex, y = 11.8) has reached its waypoint (y = 9).
    let end = world.bodies[u[0]].offset;
    assert!(end[0] == 0.0 && (end[1] + 2.8).abs() < 1e-12, "{end:?}");
}

#[test]
fn a_reading_from_one_part_makes_the_whole_obstacle_seen() {
    use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome};
    use std::sync::Arc;
    let s = Arc::new(shaped_scenario());
    let v = adapark_core::vehicle::preset("i20").unwrap();
    let mut ep = Episode::new(s, v, EpisodeConfig::default(), 0).unwrap();
    let obstacle_parts: Vec<std::ops::Range<usize>> = (0..ep.world.bodies.len())
        .filter(|&i| ep.world.bodies[i].obstacle.is_some())
        .map(|i| ep.world.parts_of(i))
        .collect();
    let mut l_seen = false;
    while ep.outcome == Outcome::Running && ep.ticks < 2000 {
        for parts in &obstacle_parts {
            let seen = &ep.seen()[parts.clone()];
            assert!(seen.iter().all(|&s| s == seen[0]), "tick {}", ep.ticks);
        }
        l_seen |= ep.seen()[obstacle_parts[0].clone()][0];
        ep.tick(Control::Planner(Default::default())).unwrap();
    }
    assert!(l_seen, "the L beside the start is sensed");
}
