//! A vehicle given by some of its fields (a user's own car), the others
//! filled from the nearest preset as for `(L, W)`.
//!
//! The rule, in order:
//!
//! 1. `width_m` is required; a wheelbase given must be positive, an
//!    overhang given >= 0. The length L is `length_m`, or else
//!    `wheelbase_m + rear_overhang_m + front_overhang_m` (all three given;
//!    the sum rounded to the nanometre). Given with all three, `length_m`
//!    must equal their sum within [`LENGTH_TOLERANCE_M`].
//! 2. The base is [`VehicleSpec::from_length_width`]`(L, W)`: the preset
//!    nearest in size, its wheelbase and rear overhang scaled by L over the
//!    preset's length, its steering limits and speed copied, the name
//!    `"custom-LxW"`.
//! 3. Of the wheelbase, rear and front overhang (which sum to L), those
//!    given are kept. One left out is what the others leave of L; two left
//!    out share what the given one leaves of L in the proportion of their
//!    base values (so a given wheelbase keeps the preset's split between the
//!    overhangs). A part left out that would come out negative (a zero or
//!    negative wheelbase) is an error naming `length_m` and the given parts.
//! 4. `max_steer_rad`, `max_steer_rate_rad_s`, `cruise_speed_m_s` and
//!    `name` replace the base's when given. A complete specification (the
//!    seven stored fields all given) keeps an empty name when it has none,
//!    as it always did.
//! 5. The result is checked by [`VehicleSpec::validate`].
//!
//! Every error names the field: an unknown one, a value that is not a
//! number (a string for `name`), a missing width or length, a value out of
//! range.

use serde_json::Value;

use super::{VehicleError, VehicleSpec};

/// The fields a vehicle may be given by, in the order errors list them.
pub const VEHICLE_FIELD_NAMES: [&str; 9] = [
    "name",
    "length_m",
    "width_m",
    "wheelbase_m",
    "rear_overhang_m",
    "front_overhang_m",
    "max_steer_rad",
    "max_steer_rate_rad_s",
    "cruise_speed_m_s",
];

/// How far `length_m` may differ from the sum of the wheelbase and both
/// overhangs when all four are given, metres.
pub const LENGTH_TOLERANCE_M: f64 = 1e-6;

/// Some of a vehicle's fields; [`VehicleFields::resolve`] fills the others.
///
/// Lengths in metres, angles in radians, rates in radians per second,
/// speeds in metres per second; `None` is a field left out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VehicleFields {
    /// Name shown in infos and tables (default `"custom-LxW"`).
    pub name: Option<String>,
    /// Overall body length L, metres.
    pub length_m: Option<f64>,
    /// Overall body width W (without mirrors), metres; required.
    pub width_m: Option<f64>,
    /// Distance between the axles, metres.
    pub wheelbase_m: Option<f64>,
    /// Distance from the rear axle to the rear bumper, metres.
    pub rear_overhang_m: Option<f64>,
    /// Distance from the front axle to the front bumper, metres.
    pub front_overhang_m: Option<f64>,
    /// Largest steering angle of the virtual (bicycle) front wheel, radians.
    pub max_steer_rad: Option<f64>,
    /// Largest rate of change of the steering angle, radians per second.
    pub max_steer_rate_rad_s: Option<f64>,
    /// Speed used while driving and manoeuvring, metres per second.
    pub cruise_speed_m_s: Option<f64>,
}

/// `x` metres rounded to the nanometre (a sum of decimal figures such as
/// 2.8 + 0.96 + 0.929 reads 4.689, not 4.689000000000001).
fn round_nm(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

impl VehicleFields {
    /// The fields of a JSON object. An unknown field, a value that is not a
    /// number (`name`: not a string) or anything but an object is an error
    /// naming the field; values are checked by [`VehicleFields::resolve`].
    pub fn from_json_value(value: &Value) -> Result<Self, VehicleError> {
        let Value::Object(map) = value else {
            return Err(VehicleError::new(
                "fields",
                format!("must be a JSON object of vehicle fields, got {value}"),
            ));
        };
        let mut fields = VehicleFields::default();
        for (key, v) in map {
            let Some(&field) = VEHICLE_FIELD_NAMES.iter().find(|&&f| f == key) else {
                return Err(VehicleError::new(
                    key.clone(),
                    format!(
                        "is not a vehicle field; the fields are {}",
                        VEHICLE_FIELD_NAMES.join(", ")
                    ),
                ));
            };
            if field == "name" {
                let Value::String(name) = v else {
                    return Err(VehicleError::new(
                        field,
                        format!("must be a string, got {v}"),
                    ));
                };
                fields.name = Some(name.clone());
                continue;
            }
            let number = v
                .as_f64()
                .ok_or_else(|| VehicleError::new(field, format!("must be a number, got {v}")))?;
            *fields.number_mut(field) = Some(number);
        }
        Ok(fields)
    }

    /// The slot of a numeric field (`field` one of [`VEHICLE_FIELD_NAMES`]
    /// but `name`).
    fn number_mut(&mut self, field: &str) -> &mut Option<f64> {
        match field {
            "length_m" => &mut self.length_m,
            "width_m" => &mut self.width_m,
            "wheelbase_m" => &mut self.wheelbase_m,
            "rear_overhang_m" => &mut self.rear_overhang_m,
            "front_overhang_m" => &mut self.front_overhang_m,
            "max_steer_rad" => &mut self.max_steer_rad,
            "max_steer_rate_rad_s" => &mut self.max_steer_rate_rad_s,
            _ => &mut self.cruise_speed_m_s,
        }
    }

    /// The numeric fields with their names.
    fn numbers(&self) -> [(&'static str, Option<f64>); 8] {
        [
            ("length_m", self.length_m),
            ("width_m", self.width_m),
            ("wheelbase_m", self.wheelbase_m),
            ("rear_overhang_m", self.rear_overhang_m),
            ("front_overhang_m", self.front_overhang_m),
            ("max_steer_rad", self.max_steer_rad),
            ("max_steer_rate_rad_s", self.max_steer_rate_rad_s),
            ("cruise_speed_m_s", self.cruise_speed_m_s),
        ]
    }

    /// Whether the seven fields a [`VehicleSpec`] stores are all given
    /// (what a complete specification gives).
    pub fn is_complete(&self) -> bool {
        self.numbers()
            .iter()
            .all(|&(field, v)| v.is_some() || field == "front_overhang_m")
    }

    /// The length L the fields give, metres: `length_m`, or the sum of the
    /// wheelbase and both overhangs.
    fn length(&self) -> Result<f64, VehicleError> {
        let parts = (
            self.wheelbase_m,
            self.rear_overhang_m,
            self.front_overhang_m,
        );
        match (self.length_m, parts) {
            (Some(length), (Some(wb), Some(rear), Some(front))) => {
                let sum = wb + rear + front;
                if (length - sum).abs() > LENGTH_TOLERANCE_M {
                    return Err(VehicleError::new(
                        "length_m",
                        format!(
                            "{length} m differs from wheelbase_m + rear_overhang_m + \
                             front_overhang_m = {wb} + {rear} + {front} = {} m; give three \
                             of the four, or all four consistently (within {LENGTH_TOLERANCE_M:e} m)",
                            round_nm(sum)
                        ),
                    ));
                }
                Ok(length)
            }
            (Some(length), _) => Ok(length),
            (None, (Some(wb), Some(rear), Some(front))) => Ok(round_nm(wb + rear + front)),
            (None, _) => Err(VehicleError::new(
                "length_m",
                "is missing: give length_m, or wheelbase_m, rear_overhang_m and \
                 front_overhang_m (the length is their sum)"
                    .to_string(),
            )),
        }
    }

    /// The complete specification, validated; see the module documentation
    /// for how the fields left out are filled.
    pub fn resolve(&self) -> Result<VehicleSpec, VehicleError> {
        for (field, value) in self.numbers() {
            if let Some(v) = value.filter(|v| !v.is_finite()) {
                return Err(VehicleError::new(field, format!("must be finite, got {v}")));
            }
        }
        let width = self.width_m.ok_or_else(|| {
            VehicleError::new(
                "width_m",
                "is missing; a vehicle given by its fields needs its width".to_string(),
            )
        })?;
        // The parts first: the length may be their sum.
        if let Some(wb) = self.wheelbase_m.filter(|wb| *wb <= 0.0) {
            return Err(VehicleError::new(
                "wheelbase_m",
                format!("must be positive, got {wb}"),
            ));
        }
        for (field, part) in [
            ("rear_overhang_m", self.rear_overhang_m),
            ("front_overhang_m", self.front_overhang_m),
        ] {
            if let Some(v) = part.filter(|v| *v < 0.0) {
                return Err(VehicleError::new(field, format!("must be >= 0 m, got {v}")));
            }
        }
        let length = self.length()?;
        let mut spec = VehicleSpec::from_length_width(length, width).map_err(|mut e| {
            if self.length_m.is_none() && e.field == "length_m" {
                e.reason
                    .push_str(" (the sum of wheelbase_m, rear_overhang_m and front_overhang_m)");
            }
            e
        })?;
        self.lay_out(&mut spec, length)?;
        if let Some(name) = &self.name {
            spec.name = name.clone();
        } else if self.is_complete() {
            spec.name = String::new();
        }
        for (given, slot) in [
            (self.max_steer_rad, &mut spec.max_steer_rad),
            (self.max_steer_rate_rad_s, &mut spec.max_steer_rate_rad_s),
            (self.cruise_speed_m_s, &mut spec.cruise_speed_m_s),
        ] {
            if let Some(v) = given {
                *slot = v;
            }
        }
        spec.validate()?;
        Ok(spec)
    }

    /// Sets the wheelbase and rear overhang of `spec` (whose base values
    /// come from the nearest preset) from the parts given, the parts left
    /// out filling the rest of the `length` metres.
    fn lay_out(&self, spec: &mut VehicleSpec, length: f64) -> Result<(), VehicleError> {
        if let Some(wb) = self.wheelbase_m.filter(|wb| *wb >= length) {
            // Nothing is left for the overhangs: `validate` names the
            // wheelbase as not shorter than the body.
            spec.wheelbase_m = wb;
            return Ok(());
        }
        let (wb0, rear0, front0) = (
            spec.wheelbase_m,
            spec.rear_overhang_m,
            spec.front_overhang_m(),
        );
        let (wb, rear) = match (
            self.wheelbase_m,
            self.rear_overhang_m,
            self.front_overhang_m,
        ) {
            (Some(wb), Some(rear), _) => {
                // Both stored as given (a given front overhang agreed with
                // them and the length): `validate` checks them, as it
                // checks a complete specification.
                spec.wheelbase_m = wb;
                spec.rear_overhang_m = rear;
                return Ok(());
            }
            (Some(wb), None, Some(front)) => (wb, round_nm(length - wb - front)),
            (None, Some(rear), Some(front)) => (round_nm(length - rear - front), rear),
            (Some(wb), None, None) => (wb, (length - wb) * rear0 / (rear0 + front0)),
            (None, Some(rear), None) => ((length - rear) * wb0 / (wb0 + front0), rear),
            (None, None, Some(front)) => {
                let wb = (length - front) * wb0 / (wb0 + rear0);
                (wb, length - front - wb)
            }
            (None, None, None) => return Ok(()),
        };
        let derived = [
            ("wheelbase_m", self.wheelbase_m.is_none(), wb, wb > 0.0),
            (
                "rear_overhang_m",
                self.rear_overhang_m.is_none(),
                rear,
                rear >= 0.0,
            ),
            (
                "front_overhang_m",
                self.front_overhang_m.is_none(),
                length - wb - rear,
                length - wb - rear >= 0.0,
            ),
        ];
        for (field, left_out, value, fine) in derived {
            if left_out && !fine {
                let given: Vec<&str> = derived.iter().filter(|d| !d.1).map(|d| d.0).collect();
                let sum: f64 = derived.iter().filter(|d| !d.1).map(|d| d.2).sum();
                let bound = if field == "wheelbase_m" {
                    "> 0"
                } else {
                    ">= 0"
                };
                return Err(VehicleError::new(
                    "length_m",
                    format!(
                        "{length} m is too short for {} = {} m: it leaves {field} = {:.3} m \
                         (must be {bound})",
                        given.join(" + "),
                        round_nm(sum),
                        value
                    ),
                ));
            }
        }
        spec.wheelbase_m = wb;
        // A front overhang given as (nearly) 0 may come out a rounding
        // error below 0 from the two stored parts: snap it to 0.
        let front = length - wb - rear;
        spec.rear_overhang_m = if (-1e-9..0.0).contains(&front) {
            length - wb
        } else {
            rear
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::preset;

    fn fields(json: &str) -> Result<VehicleSpec, VehicleError> {
        let value: Value = serde_json::from_str(json).unwrap();
        VehicleFields::from_json_value(&value)?.resolve()
    }

    fn field_of(json: &str) -> String {
        fields(json).unwrap_err().field.into_owned()
    }

    const REAL_CAR: &str = r#"{"wheelbase_m": 2.8, "front_overhang_m": 0.96,
        "rear_overhang_m": 0.929, "width_m": 1.942, "max_steer_rad": 0.75}"#;

    #[test]
    fn a_real_car_from_its_data_sheet() {
        let spec = fields(REAL_CAR).unwrap();
        assert_eq!(spec.length_m, 4.689);
        assert_eq!(spec.width_m, 1.942);
        assert_eq!(spec.wheelbase_m, 2.8);
        assert_eq!(spec.rear_overhang_m, 0.929);
        assert!((spec.front_overhang_m() - 0.96).abs() < 1e-12);
        assert_eq!(spec.max_steer_rad, 0.75);
        assert_eq!(spec.name, "custom-4.689x1.942");
        // Left out: the nearest preset's (the camry's) steering rate and speed.
        let camry = preset("camry").unwrap();
        assert_eq!(spec.max_steer_rate_rad_s, camry.max_steer_rate_rad_s);
        assert_eq!(spec.cruise_speed_m_s, camry.cruise_speed_m_s);
    }

    #[test]
    fn length_and_width_alone_are_the_pair() {
        let spec = fields(r#"{"length_m": 4.5, "width_m": 1.8}"#).unwrap();
        assert_eq!(spec, VehicleSpec::from_length_width(4.5, 1.8).unwrap());
        let named = fields(r#"{"length_m": 4.5, "width_m": 1.8, "name": "mine"}"#).unwrap();
        assert_eq!(named.name, "mine");
        let slow = fields(r#"{"length_m": 4.5, "width_m": 1.8, "cruise_speed_m_s": 1}"#).unwrap();
        assert_eq!(slow.cruise_speed_m_s, 1.0);
    }

    #[test]
    fn a_complete_specification_is_taken_as_given() {
        let golf = preset("golf").unwrap();
        let mut value = serde_json::to_value(&golf).unwrap();
        assert_eq!(fields(&value.to_string()).unwrap(), golf);
        value.as_object_mut().unwrap().remove("name");
        let unnamed = fields(&value.to_string()).unwrap();
        assert_eq!(unnamed.name, "");
        assert_eq!(
            unnamed,
            VehicleSpec {
                name: String::new(),
                ..golf
            }
        );
    }

    #[test]
    fn parts_left_out_fill_the_length() {
        let base = VehicleSpec::from_length_width(4.689, 1.942).unwrap();
        let (r0, f0) = (base.rear_overhang_m, base.front_overhang_m());
        // Wheelbase only: the overhangs keep the preset's proportion.
        let wb = fields(r#"{"length_m": 4.689, "width_m": 1.942, "wheelbase_m": 2.8}"#).unwrap();
        assert_eq!(wb.wheelbase_m, 2.8);
        let ratio = wb.rear_overhang_m / wb.front_overhang_m();
        assert!((ratio - r0 / f0).abs() < 1e-9, "{ratio} vs {}", r0 / f0);
        // Two parts: the third is what they leave.
        let two = fields(
            r#"{"length_m": 4.689, "width_m": 1.942, "wheelbase_m": 2.8, "front_overhang_m": 0.96}"#,
        )
        .unwrap();
        assert_eq!(two.rear_overhang_m, 0.929);
        let two = fields(
            r#"{"length_m": 4.689, "width_m": 1.942, "rear_overhang_m": 0.929, "front_overhang_m": 0.96}"#,
        )
        .unwrap();
        assert_eq!(two.wheelbase_m, 2.8);
        // One overhang: the wheelbase and the other share the rest.
        for json in [
            r#"{"length_m": 4.689, "width_m": 1.942, "rear_overhang_m": 0.9}"#,
            r#"{"length_m": 4.689, "width_m": 1.942, "front_overhang_m": 0.9}"#,
        ] {
            let spec = fields(json).unwrap();
            assert!(spec.rear_overhang_m >= 0.0 && spec.front_overhang_m() >= 0.0);
            assert!(
                (spec.wheelbase_m + spec.rear_overhang_m + spec.front_overhang_m() - 4.689).abs()
                    < 1e-12
            );
        }
        // Zero overhangs are allowed.
        for json in [
            r#"{"length_m": 4.7, "width_m": 1.9, "wheelbase_m": 3.1, "front_overhang_m": 0}"#,
            r#"{"length_m": 4.7, "width_m": 1.9, "rear_overhang_m": 0.3, "front_overhang_m": 0}"#,
            r#"{"length_m": 4.7, "width_m": 1.9, "rear_overhang_m": 0, "front_overhang_m": 0.7}"#,
            r#"{"length_m": 4.689, "width_m": 1.9, "rear_overhang_m": 0.929, "front_overhang_m": 0}"#,
        ] {
            let spec = fields(json).unwrap();
            assert!(spec.front_overhang_m() >= 0.0, "{json}: {spec:?}");
        }
        // All four, consistent.
        let four = fields(
            r#"{"length_m": 4.689, "width_m": 1.942, "wheelbase_m": 2.8, "rear_overhang_m": 0.929, "front_overhang_m": 0.96}"#,
        )
        .unwrap();
        assert_eq!((four.wheelbase_m, four.rear_overhang_m), (2.8, 0.929));
    }

    #[test]
    fn bad_fields_are_named() {
        let cases = [
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "colour": "red"}"#,
                "colour",
                "not a vehicle field",
            ),
            (r#"{"length_m": 4.5}"#, "width_m", "missing"),
            (r#"{"width_m": 1.9}"#, "length_m", "missing"),
            (
                r#"{"width_m": 1.9, "wheelbase_m": 2.8}"#,
                "length_m",
                "missing",
            ),
            (
                r#"{"width_m": "1.9", "length_m": 4.5}"#,
                "width_m",
                "must be a number",
            ),
            (
                r#"{"width_m": null, "length_m": 4.5}"#,
                "width_m",
                "must be a number",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "name": 3}"#,
                "name",
                "must be a string",
            ),
            (r#"{"width_m": 1.9, "length_m": 25}"#, "length_m", "between"),
            (r#"{"width_m": 5, "length_m": 6}"#, "width_m", "between"),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "max_steer_rad": 2}"#,
                "max_steer_rad",
                "between",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "max_steer_rate_rad_s": 0}"#,
                "max_steer_rate_rad_s",
                "positive",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "cruise_speed_m_s": 50}"#,
                "cruise_speed_m_s",
                "between",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "wheelbase_m": 5}"#,
                "wheelbase_m",
                "not shorter",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "wheelbase_m": -1}"#,
                "wheelbase_m",
                "positive",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "front_overhang_m": -0.1}"#,
                "front_overhang_m",
                ">= 0",
            ),
            (
                r#"{"width_m": 1.9, "wheelbase_m": 2.8, "rear_overhang_m": -0.2,
                    "front_overhang_m": 1}"#,
                "rear_overhang_m",
                ">= 0",
            ),
            (
                r#"{"width_m": 1.9, "wheelbase_m": -2.8, "rear_overhang_m": 1,
                    "front_overhang_m": 1}"#,
                "wheelbase_m",
                "positive",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 4.5, "rear_overhang_m": 3, "wheelbase_m": 2.8}"#,
                "rear_overhang_m",
                "front overhang",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 3, "rear_overhang_m": 1.5, "front_overhang_m": 1.5}"#,
                "length_m",
                "leaves wheelbase_m",
            ),
            (
                r#"{"width_m": 1.9, "length_m": 3.5, "wheelbase_m": 2.8, "front_overhang_m": 1}"#,
                "length_m",
                "leaves rear_overhang_m",
            ),
            (
                r#"{"width_m": 1.9, "wheelbase_m": 20, "rear_overhang_m": 1, "front_overhang_m": 1}"#,
                "length_m",
                "sum of wheelbase_m",
            ),
            ("[1, 2]", "fields", "JSON object"),
        ];
        for (json, field, words) in cases {
            let err = fields(json).unwrap_err();
            assert_eq!(err.field, field, "{json}: {err}");
            assert!(err.to_string().contains(words), "{json}: {err}");
        }
        let err = fields(
            r#"{"length_m": 4.7, "width_m": 1.942, "wheelbase_m": 2.8, "rear_overhang_m": 0.929, "front_overhang_m": 0.96}"#,
        )
        .unwrap_err();
        assert_eq!(err.field, "length_m");
        for named in [
            "wheelbase_m",
            "rear_overhang_m",
            "front_overhang_m",
            "4.689",
        ] {
            assert!(err.to_string().contains(named), "{err}");
        }
        let nan = VehicleFields {
            width_m: Some(1.9),
            length_m: Some(4.5),
            max_steer_rad: Some(f64::NAN),
            ..VehicleFields::default()
        };
        assert_eq!(nan.resolve().unwrap_err().field, "max_steer_rad");
        assert_eq!(field_of(r#"{"width_m": 1.9, "length_m": 1.0}"#), "width_m");
    }
}
