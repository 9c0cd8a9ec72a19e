//! Car-segment presets.
//!
//! Lengths and widths (body, without mirrors) and wheelbases come from the
//! manufacturers' published specifications of the model named; the i20 and
//! Range Rover body sizes are exactly those of Nakrani & Joshi (2021), sec. 3.
//! Rear overhangs are rounded from the same sheets. The steering limits are
//! derived from the published kerb-to-kerb turning circles with the bicycle
//! model and rounded; the cruise speed is a parking manoeuvre speed
//! (about 5 km/h) shared by every preset.

use super::VehicleSpec;

/// Manoeuvring speed shared by the presets, metres per second.
pub const PARKING_SPEED_M_S: f64 = 1.4;

struct Row {
    name: &'static str,
    source: &'static str,
    length_m: f64,
    width_m: f64,
    wheelbase_m: f64,
    rear_overhang_m: f64,
    max_steer_rad: f64,
}

const ROWS: &[Row] = &[
    Row {
        name: "city",
        source: "Fiat 500 (2007-2020), A segment: L 3.546, W 1.627, wheelbase 2.300 m",
        length_m: 3.546,
        width_m: 1.627,
        wheelbase_m: 2.300,
        rear_overhang_m: 0.530,
        max_steer_rad: 0.62,
    },
    Row {
        name: "i20",
        source: "Hyundai i20 (GB, 2014), B segment: L 3.996, W 1.734 m as in the paper; wheelbase 2.570 m",
        length_m: 3.996,
        width_m: 1.734,
        wheelbase_m: 2.570,
        rear_overhang_m: 0.660,
        max_steer_rad: 0.60,
    },
    Row {
        name: "golf",
        source: "Volkswagen Golf Mk8 (2020), C segment: L 4.284, W 1.789, wheelbase 2.636 m",
        length_m: 4.284,
        width_m: 1.789,
        wheelbase_m: 2.636,
        rear_overhang_m: 0.760,
        max_steer_rad: 0.58,
    },
    Row {
        name: "camry",
        source: "Toyota Camry XV70 (2018), D/E segment: L 4.885, W 1.840, wheelbase 2.825 m",
        length_m: 4.885,
        width_m: 1.840,
        wheelbase_m: 2.825,
        rear_overhang_m: 1.080,
        max_steer_rad: 0.56,
    },
    Row {
        name: "range-rover",
        source: "Land Rover Range Rover L405 LWB, full-size SUV: L 5.200, W 2.220 m as in the paper; wheelbase 3.120 m",
        length_m: 5.200,
        width_m: 2.220,
        wheelbase_m: 3.120,
        rear_overhang_m: 1.080,
        max_steer_rad: 0.56,
    },
    Row {
        name: "pickup",
        source: "Ford F-150 SuperCrew 5.5 ft box (2021), full-size pickup: L 5.885, W 2.029, wheelbase 3.683 m",
        length_m: 5.885,
        width_m: 2.029,
        wheelbase_m: 3.683,
        rear_overhang_m: 1.240,
        max_steer_rad: 0.55,
    },
    Row {
        name: "van",
        source: "Mercedes-Benz Sprinter W907 standard wheelbase, large van: L 5.932, W 2.020, wheelbase 3.665 m",
        length_m: 5.932,
        width_m: 2.020,
        wheelbase_m: 3.665,
        rear_overhang_m: 1.270,
        max_steer_rad: 0.55,
    },
];

/// Names of the presets, smallest first.
pub fn preset_names() -> Vec<&'static str> {
    ROWS.iter().map(|r| r.name).collect()
}

/// Where a preset's figures come from (model, segment, published sizes).
pub fn preset_source(name: &str) -> Option<&'static str> {
    ROWS.iter().find(|r| r.name == name).map(|r| r.source)
}

/// The preset of that name, or `None`.
pub fn preset(name: &str) -> Option<VehicleSpec> {
    ROWS.iter().find(|r| r.name == name).map(|r| VehicleSpec {
        name: r.name.to_string(),
        length_m: r.length_m,
        width_m: r.width_m,
        wheelbase_m: r.wheelbase_m,
        rear_overhang_m: r.rear_overhang_m,
        max_steer_rad: r.max_steer_rad,
        max_steer_rate_rad_s: 1.2,
        cruise_speed_m_s: PARKING_SPEED_M_S,
    })
}

/// Every preset, smallest first.
pub fn all_presets() -> Vec<VehicleSpec> {
    ROWS.iter().filter_map(|r| preset(r.name)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_vehicles_match_the_paper() {
        let i20 = preset("i20").unwrap();
        assert_eq!((i20.length_m, i20.width_m), (3.996, 1.734));
        let rr = preset("range-rover").unwrap();
        assert_eq!((rr.length_m, rr.width_m), (5.200, 2.220));
        assert!(preset_names().len() >= 7);
        assert!(preset("nope").is_none());
        assert!(preset_source("van").unwrap().contains("Sprinter"));
    }
}
