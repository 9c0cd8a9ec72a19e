//! Vehicle dimensions and limits.

use serde::{Deserialize, Serialize};

use super::VehicleError;

/// Physical description of a car-like vehicle (all lengths in metres).
///
/// The reference point of the motion model is the centre of the rear axle;
/// the body is a rectangle of `length_m` × `width_m` whose rear edge lies
/// `rear_overhang_m` behind the rear axle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Preset or user-given name.
    #[serde(default)]
    pub name: String,
    /// Overall body length L, metres.
    pub length_m: f64,
    /// Overall body width W (without mirrors), metres.
    pub width_m: f64,
    /// Distance between the axles, metres.
    pub wheelbase_m: f64,
    /// Distance from the rear axle to the rear bumper, metres.
    pub rear_overhang_m: f64,
    /// Largest steering angle of the virtual (bicycle) front wheel, radians.
    pub max_steer_rad: f64,
    /// Largest rate of change of the steering angle, radians per second.
    pub max_steer_rate_rad_s: f64,
    /// Speed used while driving and manoeuvring, metres per second.
    pub cruise_speed_m_s: f64,
}

/// Largest body length accepted, metres (a long rigid bus).
pub const MAX_LENGTH_M: f64 = 20.0;
/// Largest body width accepted, metres.
pub const MAX_WIDTH_M: f64 = 4.0;
/// Smallest body dimension accepted, metres.
pub const MIN_DIMENSION_M: f64 = 0.3;

/// Largest cruise speed a vehicle may have, metres per second.
pub const MAX_CRUISE_SPEED_M_S: f64 = 10.0;

impl VehicleSpec {
    /// Distance from the front axle to the front bumper, metres.
    pub fn front_overhang_m(&self) -> f64 {
        self.length_m - self.wheelbase_m - self.rear_overhang_m
    }

    /// Signed distance from the rear axle to the body centre along the
    /// heading, metres.
    pub fn center_offset_m(&self) -> f64 {
        0.5 * self.length_m - self.rear_overhang_m
    }

    /// Distance from the rear-axle centre to the body's farthest corner,
    /// metres: no point of the body moves farther than
    /// `distance × (1 + |curvature| × this)` while the rear axle drives
    /// `distance` on an arc.
    pub fn corner_radius_m(&self) -> f64 {
        (self.length_m - self.rear_overhang_m)
            .max(self.rear_overhang_m)
            .hypot(0.5 * self.width_m)
    }

    /// Smallest turning radius of the rear-axle centre, metres.
    pub fn min_turn_radius_m(&self) -> f64 {
        self.wheelbase_m / self.max_steer_rad.tan()
    }

    /// Checks every field; the error names the field and why it is wrong.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let finite = [
            ("length_m", self.length_m),
            ("width_m", self.width_m),
            ("wheelbase_m", self.wheelbase_m),
            ("rear_overhang_m", self.rear_overhang_m),
            ("max_steer_rad", self.max_steer_rad),
            ("max_steer_rate_rad_s", self.max_steer_rate_rad_s),
            ("cruise_speed_m_s", self.cruise_speed_m_s),
        ];
        for (field, value) in finite {
            if !value.is_finite() {
                return Err(VehicleError::new(
                    field,
                    format!("must be finite, got {value}"),
                ));
            }
        }
        for (field, value, max) in [
            ("length_m", self.length_m, MAX_LENGTH_M),
            ("width_m", self.width_m, MAX_WIDTH_M),
        ] {
            if !(MIN_DIMENSION_M..=max).contains(&value) {
                return Err(VehicleError::new(
                    field,
                    format!("must be between {MIN_DIMENSION_M} and {max} m, got {value}"),
                ));
            }
        }
        // eq. (8) bounds each factor by W/(2L) <= Ki <= L/W, an empty range
        // once W > √2·L; a car is longer than it is wide.
        if self.width_m > self.length_m {
            return Err(VehicleError::new(
                "width_m",
                format!(
                    "{} m exceeds the length {} m; the body must be at least as long as it is wide (eq. (8))",
                    self.width_m, self.length_m
                ),
            ));
        }
        if self.wheelbase_m <= 0.0 {
            return Err(VehicleError::new(
                "wheelbase_m",
                format!("must be positive, got {}", self.wheelbase_m),
            ));
        }
        if self.wheelbase_m >= self.length_m {
            return Err(VehicleError::new(
                "wheelbase_m",
                format!(
                    "{} m is not shorter than the body length {} m",
                    self.wheelbase_m, self.length_m
                ),
            ));
        }
        if self.rear_overhang_m < 0.0 || self.front_overhang_m() < 0.0 {
            return Err(VehicleError::new(
                "rear_overhang_m",
                format!(
                    "{} m leaves a front overhang of {:.3} m; both overhangs must be >= 0",
                    self.rear_overhang_m,
                    self.front_overhang_m()
                ),
            ));
        }
        if !(0.05..=1.2).contains(&self.max_steer_rad) {
            return Err(VehicleError::new(
                "max_steer_rad",
                format!(
                    "must be between 0.05 and 1.2 rad, got {}",
                    self.max_steer_rad
                ),
            ));
        }
        if self.max_steer_rate_rad_s <= 0.0 {
            return Err(VehicleError::new(
                "max_steer_rate_rad_s",
                format!("must be positive, got {}", self.max_steer_rate_rad_s),
            ));
        }
        if !(0.05..=MAX_CRUISE_SPEED_M_S).contains(&self.cruise_speed_m_s) {
            return Err(VehicleError::new(
                "cruise_speed_m_s",
                format!(
                    "must be between 0.05 and {MAX_CRUISE_SPEED_M_S} m/s, got {}",
                    self.cruise_speed_m_s
                ),
            ));
        }
        Ok(())
    }

    /// A vehicle of the given length and width (metres) whose other
    /// dimensions are taken, in proportion, from the preset nearest in size
    /// (by length, then width).
    ///
    /// Wheelbase and rear overhang scale with the length ratio, the steering
    /// limits and speed are copied. The name is `"custom-LxW"`.
    pub fn from_length_width(length_m: f64, width_m: f64) -> Result<Self, VehicleError> {
        // Validate the two user numbers before using them to pick a preset.
        for (field, value, max) in [
            ("length_m", length_m, MAX_LENGTH_M),
            ("width_m", width_m, MAX_WIDTH_M),
        ] {
            if !value.is_finite() || !(MIN_DIMENSION_M..=max).contains(&value) {
                return Err(VehicleError::new(
                    field,
                    format!("must be a finite number between {MIN_DIMENSION_M} and {max} m, got {value}"),
                ));
            }
        }
        let nearest = super::presets::all_presets()
            .into_iter()
            .min_by(|a, b| {
                let da = (a.length_m - length_m).abs() + 0.5 * (a.width_m - width_m).abs();
                let db = (b.length_m - length_m).abs() + 0.5 * (b.width_m - width_m).abs();
                da.total_cmp(&db)
            })
            .ok_or_else(|| VehicleError::new("length_m", "no preset to derive from".into()))?;
        let ratio = length_m / nearest.length_m;
        let spec = VehicleSpec {
            name: format!("custom-{length_m}x{width_m}"),
            length_m,
            width_m,
            wheelbase_m: nearest.wheelbase_m * ratio,
            rear_overhang_m: nearest.rear_overhang_m * ratio,
            ..nearest
        };
        spec.validate()?;
        Ok(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::preset;

    #[test]
    fn presets_are_valid_and_consistent() {
        for spec in crate::vehicle::all_presets() {
            spec.validate().unwrap();
            assert!(spec.front_overhang_m() > 0.3, "{}", spec.name);
            assert!(spec.min_turn_radius_m() > spec.wheelbase_m);
        }
    }

    #[test]
    fn rejects_impossible_vehicles() {
        let good = preset("i20").unwrap();
        let cases = [
            VehicleSpec {
                length_m: f64::NAN,
                ..good.clone()
            },
            VehicleSpec {
                width_m: -1.0,
                ..good.clone()
            },
            VehicleSpec {
                length_m: 1e9,
                ..good.clone()
            },
            VehicleSpec {
                wheelbase_m: 5.0,
                ..good.clone()
            },
            VehicleSpec {
                wheelbase_m: 0.0,
                ..good.clone()
            },
            VehicleSpec {
                rear_overhang_m: 3.0,
                ..good.clone()
            },
            VehicleSpec {
                max_steer_rad: 1.5,
                ..good.clone()
            },
            VehicleSpec {
                cruise_speed_m_s: f64::INFINITY,
                ..good.clone()
            },
        ];
        for case in cases {
            let err = case.validate().unwrap_err();
            assert!(!err.to_string().is_empty());
        }
        let err = VehicleSpec {
            wheelbase_m: 5.0,
            ..good
        }
        .validate()
        .unwrap_err();
        assert_eq!(err.field, "wheelbase_m");
        assert!(err.to_string().contains("not shorter"));
    }

    #[test]
    fn custom_dimensions_take_the_nearest_preset() {
        let spec = VehicleSpec::from_length_width(5.1, 2.2).unwrap();
        assert_eq!(spec.length_m, 5.1);
        assert!(spec.wheelbase_m < 5.1 && spec.wheelbase_m > 2.5);
        assert!(VehicleSpec::from_length_width(f64::NAN, 2.0).is_err());
        assert!(VehicleSpec::from_length_width(4.0, 0.0).is_err());
    }
}
