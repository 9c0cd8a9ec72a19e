//! A user's own car: a vehicle given by some of its fields as JSON text,
//! the others from the nearest preset, through the lanes' vehicle choice
//! and a whole episode.

use adapark_core::batch::{ScenarioSource, VehicleChoice};
use adapark_core::sim::EpisodeConfig;
use adapark_core::vehicle::{preset, VehicleFields, VehicleSpec};
use proptest::prelude::*;

/// A real car's data sheet: wheelbase, overhangs, width and steering.
const REAL_CAR: &str = r#"{"wheelbase_m": 2.8, "front_overhang_m": 0.96,
    "rear_overhang_m": 0.929, "width_m": 1.942, "max_steer_rad": 0.75}"#;

fn spec(json: &str) -> VehicleSpec {
    VehicleChoice::Name(json.into())
        .spec()
        .expect("a valid vehicle")
}

/// The episode's outcome and metrics (as JSON) of `vehicle` on the empty
/// scenario, run to its end.
fn episode(vehicle: &VehicleSpec, seed: u64) -> (String, String) {
    let source = ScenarioSource::parse("empty", None).unwrap();
    let mut ep = source
        .episode(seed, vehicle.clone(), EpisodeConfig::default())
        .expect("episode");
    ep.run_to_end().expect("run");
    (
        ep.summary().outcome.as_str().to_string(),
        serde_json::to_string(&ep.metrics).unwrap(),
    )
}

#[test]
fn a_real_car_parks_and_repeats() {
    let car = spec(REAL_CAR);
    assert_eq!(car.length_m, 4.689);
    assert_eq!(
        (car.width_m, car.wheelbase_m, car.rear_overhang_m),
        (1.942, 2.8, 0.929)
    );
    assert!((car.front_overhang_m() - 0.96).abs() < 1e-12);
    assert_eq!(car.max_steer_rad, 0.75);
    let (outcome, metrics) = episode(&car, 3);
    assert_eq!(outcome, "parked", "{metrics}");
    assert_eq!(
        episode(&car, 3),
        (outcome, metrics),
        "same seed, same episode"
    );
}

#[test]
fn a_partial_car_takes_the_rest_from_the_nearest_preset() {
    let car = spec(r#"{"length_m": 5.1, "width_m": 2.2, "max_steer_rad": 0.5}"#);
    let base = VehicleSpec::from_length_width(5.1, 2.2).unwrap();
    assert_eq!(
        car,
        VehicleSpec {
            max_steer_rad: 0.5,
            ..base.clone()
        }
    );
    let rr = preset("range-rover").unwrap();
    assert_eq!(base.max_steer_rate_rad_s, rr.max_steer_rate_rad_s);
    assert!((base.wheelbase_m - rr.wheelbase_m * 5.1 / rr.length_m).abs() < 1e-12);
    // A complete specification is taken as it is.
    let golf = preset("golf").unwrap();
    assert_eq!(spec(&serde_json::to_string(&golf).unwrap()), golf);
}

#[test]
fn bad_fields_are_named() {
    for (json, words) in [
        (
            r#"{"width_m": 1.9, "length_m": 4.5, "colour": 1}"#,
            "colour is not a vehicle field",
        ),
        (r#"{"length_m": 4.5}"#, "width_m is missing"),
        (
            r#"{"width_m": 1.9, "length_m": "4.5"}"#,
            "length_m must be a number",
        ),
        (
            r#"{"width_m": 1.9, "length_m": 4.5, "max_steer_rad": 3}"#,
            "max_steer_rad must be between",
        ),
        (
            r#"{"width_m": 1.942, "length_m": 4.7, "wheelbase_m": 2.8,
                "rear_overhang_m": 0.929, "front_overhang_m": 0.96}"#,
            "wheelbase_m + rear_overhang_m + front_overhang_m",
        ),
    ] {
        let err = VehicleChoice::Name(json.into()).spec().unwrap_err();
        assert!(err.to_string().contains(words), "{json}: {err}");
    }
}

fn some(range: std::ops::Range<f64>) -> impl Strategy<Value = Option<f64>> {
    prop_oneof![Just(None), range.prop_map(Some)]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Any fields resolve to a valid vehicle whose parts add up to its
    /// length, or to an error; never a panic.
    #[test]
    fn any_fields_resolve_or_say_why(
        length_m in some(-1.0..25.0),
        width_m in some(-1.0..5.0),
        wheelbase_m in some(-1.0..8.0),
        rear_overhang_m in some(-0.5..3.0),
        front_overhang_m in some(-0.5..3.0),
        max_steer_rad in some(0.0..1.5),
        cruise_speed_m_s in some(0.0..12.0),
    ) {
        let fields = VehicleFields {
            length_m,
            width_m,
            wheelbase_m,
            rear_overhang_m,
            front_overhang_m,
            max_steer_rad,
            cruise_speed_m_s,
            ..VehicleFields::default()
        };
        match fields.resolve() {
            Ok(spec) => {
                prop_assert!(spec.validate().is_ok());
                prop_assert!(spec.front_overhang_m() >= 0.0);
                for (given, got) in [
                    (length_m, spec.length_m),
                    (width_m, spec.width_m),
                    (wheelbase_m, spec.wheelbase_m),
                    (rear_overhang_m, spec.rear_overhang_m),
                    (front_overhang_m, spec.front_overhang_m()),
                    (max_steer_rad, spec.max_steer_rad),
                    (cruise_speed_m_s, spec.cruise_speed_m_s),
                ] {
                    if let Some(given) = given {
                        prop_assert!((given - got).abs() < 2e-6, "{given} vs {got}: {spec:?}");
                    }
                }
            }
            Err(e) => prop_assert!(!e.reason.is_empty()),
        }
    }
}
