//! Errors of vehicle specifications.

/// A vehicle specification that cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid vehicle: {field} {reason}")]
pub struct VehicleError {
    /// The offending field, e.g. `"wheelbase_m"`.
    pub field: &'static str,
    /// Why it is wrong, in words.
    pub reason: String,
}

impl VehicleError {
    /// A new error about `field`.
    pub fn new(field: &'static str, reason: String) -> Self {
        Self { field, reason }
    }
}
