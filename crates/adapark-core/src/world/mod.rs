//! World geometry and scenarios: walls, the parking slot, static, appearing
//! and moving obstacles, the embedded presets and the randomised generator.

mod decompose;
mod error;
mod footprint;
mod generator;
mod scenario;
mod shape;
#[allow(clippy::module_inception)]
mod world;

pub use error::ScenarioError;
pub use footprint::{parry_pose, Footprint, TYRE_INSET_M, TYRE_RADIUS_M};
pub use generator::{GeneratorConfig, REFERENCE_CAR_LENGTH_M};
pub use scenario::{
    Appearance, Obstacle, ParkingSlot, PathMotion, Scenario, StartPose, Wall, WorldBounds,
    MAX_FILE_BYTES, MAX_ITEMS, MAX_OBSTACLE_SPEED_M_S, MAX_WAYPOINTS, SCENARIO_VERSION,
};
pub use shape::{ConvexShape, ShapeSpec, MAX_COORDINATE_M, MAX_POLYGON_VERTICES, MIN_THICKNESS_M};
pub use world::{is_kerb, position_on_path, Body, World, BOUNDARY_THICKNESS_M};

const EMBEDDED: &[(&str, &str)] = &[
    ("empty", include_str!("../../scenarios/empty.json")),
    (
        "paper-static",
        include_str!("../../scenarios/paper-static.json"),
    ),
    (
        "paper-narrow",
        include_str!("../../scenarios/paper-narrow.json"),
    ),
    ("u-shape", include_str!("../../scenarios/u-shape.json")),
    (
        "valet-oncoming",
        include_str!("../../scenarios/valet-oncoming.json"),
    ),
];

/// Names of the embedded scenarios.
pub fn embedded_names() -> Vec<&'static str> {
    EMBEDDED.iter().map(|(n, _)| *n).collect()
}

/// The embedded scenario of that name.
pub fn embedded(name: &str) -> Result<Scenario, ScenarioError> {
    match EMBEDDED.iter().find(|(n, _)| *n == name) {
        Some((n, text)) => Scenario::from_json(text, n),
        None => Err(ScenarioError::Unknown {
            name: name.into(),
            known: embedded_names().join(", "),
        }),
    }
}

/// An embedded name, or else a path to a JSON file.
pub fn load(name_or_path: &str) -> Result<Scenario, ScenarioError> {
    if EMBEDDED.iter().any(|(n, _)| *n == name_or_path) {
        return embedded(name_or_path);
    }
    let path = std::path::Path::new(name_or_path);
    if path.exists() {
        return Scenario::from_file(path);
    }
    Err(ScenarioError::Unknown {
        name: name_or_path.into(),
        known: format!(
            "{} (or a path to a scenario JSON file)",
            embedded_names().join(", ")
        ),
    })
}
