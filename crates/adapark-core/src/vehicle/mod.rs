//! Vehicle dimensions, segment presets and the kinematic bicycle model.

mod bicycle;
mod error;
mod fields;
mod presets;
mod spec;

pub use bicycle::{advance, drive, drive_with, wrap_angle, Pose};
pub use error::VehicleError;
pub use fields::{VehicleFields, LENGTH_TOLERANCE_M, VEHICLE_FIELD_NAMES};
pub use presets::{all_presets, preset, preset_names, preset_source, PARKING_SPEED_M_S};
pub use spec::{VehicleSpec, MAX_CRUISE_SPEED_M_S, MAX_LENGTH_M, MAX_WIDTH_M, MIN_DIMENSION_M};
