//! Bad input found by the robustness catalogue (`docs/robustness.md`) and by
//! the fuzz targets (`fuzz/`): each case once broke the core (a panic, a
//! hang or a NaN) and must now be an error with a message, or run cleanly.

use std::sync::Arc;

use adapark_core::control::Adaptation;
use adapark_core::sim::{Control, Episode, EpisodeConfig, Outcome, SimError};
use adapark_core::vehicle::{preset, VehicleSpec};
use adapark_core::world::{embedded, Scenario};

fn empty_episode() -> Episode {
    Episode::new(
        Arc::new(embedded("empty").unwrap()),
        preset("i20").unwrap(),
        EpisodeConfig::default(),
        0,
    )
    .unwrap()
}

#[test]
fn non_finite_adaptation_actions_are_rejected() {
    let mut ep = empty_episode();
    for bad in [
        Adaptation::Eta([0.0, f64::NAN, 0.0]),
        Adaptation::DeltaK([f64::INFINITY, 0.0, 0.0]),
    ] {
        let err = ep.tick(Control::Planner(bad)).unwrap_err();
        assert!(matches!(err, SimError::BadAction(_)), "{err}");
    }
    assert_eq!(ep.outcome, Outcome::Running);
    assert!(ep.planner.factors.k.iter().all(|k| k.is_finite()));
}

/// A body wider than long made eq. (8)'s bounds cross (W/2L > L/W) and
/// `f64::clamp` panicked in `Planner::new`.
#[test]
fn a_car_wider_than_long_is_a_vehicle_error_not_a_panic() {
    for (l, w) in [(0.5, 2.0), (1.0, 1.5), (0.3, 4.0)] {
        let err = VehicleSpec::from_length_width(l, w).unwrap_err();
        assert_eq!(err.field, "width_m", "{err}");
        let mut spec = preset("i20").unwrap();
        spec.width_m = spec.length_m + 0.1;
        assert!(spec.validate().is_err());
    }
}

/// With the kerb on the world's edge (y = 0) the slot's start was not
/// checked, so a slot reaching to x = -1e300 loaded.
#[test]
fn the_slot_start_is_checked_with_the_kerb_on_the_edge() {
    for x_min in [-5.0, -1e300, 25.0] {
        let mut s = embedded("empty").unwrap();
        s.slot.kerb_y_m = 0.0;
        s.slot.depth_m = 2.0;
        s.slot.x_min_m = x_min;
        let err = s.validate().unwrap_err().to_string();
        assert!(err.contains("slot"), "{err}");
    }
}

/// `/dev/zero` reports a length of 0 and was read to the end: a hang that
/// ate memory. Only regular files are read, and at most 16 MiB of them.
#[test]
fn devices_and_oversized_files_are_refused_without_reading_them() {
    let err = Scenario::from_file(std::path::Path::new("/dev/zero"));
    if std::path::Path::new("/dev/zero").exists() {
        let err = err.unwrap_err().to_string();
        assert!(err.contains("not a regular file"), "{err}");
    }
    let dir = std::env::temp_dir().join(format!("adapark-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.json");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(adapark_core::world::MAX_FILE_BYTES + 1)
        .unwrap();
    let err = Scenario::from_file(&big).unwrap_err().to_string();
    assert!(err.contains("16 MiB"), "{err}");
    let bad = dir.join("latin1.json");
    std::fs::write(&bad, b"{\"version\": 1, \"name\": \"caf\xe9\"}").unwrap();
    let err = Scenario::from_file(&bad).unwrap_err().to_string();
    assert!(err.contains("UTF-8"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

// The fuzz targets' checks (`fuzz/src/checks.rs`), run here on every input
// kept in `fuzz/regressions/<target>/`: the inputs that once broke the core
// and seeds that reach deep into it.
mod fuzz_checks {
    include!("../../../fuzz/src/checks.rs");
}

fn regression_inputs(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions")
        .join(target);
    let mut inputs: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&path).unwrap())
        })
        .collect();
    inputs.sort();
    assert!(!inputs.is_empty(), "no inputs in {}", dir.display());
    inputs
}

#[test]
fn fuzz_regressions_of_scenario_json() {
    for (name, data) in regression_inputs("scenario_json") {
        let run = std::panic::catch_unwind(|| fuzz_checks::scenario_json(&data));
        assert!(
            run.is_ok(),
            "fuzz/regressions/scenario_json/{name} fails again"
        );
    }
}

#[test]
fn fuzz_regressions_of_step_actions() {
    for (name, data) in regression_inputs("step_actions") {
        let run = std::panic::catch_unwind(|| fuzz_checks::step_actions(&data));
        assert!(
            run.is_ok(),
            "fuzz/regressions/step_actions/{name} fails again"
        );
    }
}
