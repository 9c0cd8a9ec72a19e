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
