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
