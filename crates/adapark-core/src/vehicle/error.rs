//! Errors of vehicle specifications.

use std::borrow::Cow;

/// A vehicle specification that cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid vehicle: {field} {reason}")]
pub struct VehicleError {
    /// The offending field, e.g. `"wheelbase_m"` (or the unknown name given
    /// in a vehicle's fields).
    pub field: Cow<'static, str>,
    /// Why it is wrong, in words.
    pub reason: String,
}

impl VehicleError {
    /// A new error about `field`.
    pub fn new(field: impl Into<Cow<'static, str>>, reason: String) -> Self {
        Self {
            field: field.into(),
            reason,
        }
    }
}
