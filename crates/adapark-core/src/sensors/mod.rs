//! Ultrasonic sensors: exact beam geometry, the 12-sensor array and the
//! grouping of eq. (1).

mod cone;
mod groups;
mod ultrasonic;

pub use cone::Beam;
pub use groups::{group_distances, FORWARD_GROUPS, REVERSE_GROUPS};
pub(crate) use ultrasonic::ReadingOrder;
pub use ultrasonic::{
    standard_normal, SensorConfig, SensorMount, UltrasonicArray, DEFAULT_LAYOUT, SENSOR_COUNT,
};
