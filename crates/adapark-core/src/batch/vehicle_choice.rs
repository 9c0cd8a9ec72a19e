//! A lane's vehicle as the user names it: a preset, `(L, W)` or its fields
//! as JSON text (a complete specification or some fields, the others from
//! the nearest preset: [`VehicleFields`]).

use super::BatchError;
use crate::vehicle::{preset, preset_names, VehicleFields, VehicleSpec};

/// A vehicle as the user names it (kept as given, so a pickled lane names
/// it the same way).
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleChoice {
    /// Preset name, or JSON text (starting with `{`) of an object of
    /// [`VehicleFields`]: a complete [`VehicleSpec`] or some of its fields.
    Name(String),
    /// Length and width, metres.
    Dimensions(f64, f64),
}

impl VehicleChoice {
    /// The vehicle as an error message names it: the preset, `(L, W)` or
    /// the name of a JSON specification (given, or `"custom-LxW"` for
    /// fields without one).
    pub fn describe(&self) -> String {
        match self {
            VehicleChoice::Name(text) if text.trim_start().starts_with('{') => {
                let resolved = self.spec().ok().map(|s| s.name).filter(|n| !n.is_empty());
                match resolved.or_else(|| {
                    serde_json::from_str::<serde_json::Value>(text)
                        .ok()
                        .and_then(|v| v.get("name").and_then(|n| n.as_str().map(str::to_string)))
                }) {
                    Some(name) => format!("{name:?} (a JSON specification)"),
                    None => "given as a JSON specification".to_string(),
                }
            }
            VehicleChoice::Name(name) => format!("{name:?}"),
            VehicleChoice::Dimensions(l, w) => format!("({l:?}, {w:?})"),
        }
    }

    /// The specification, validated (JSON text: the fields left out filled
    /// as [`VehicleFields::resolve`] says).
    pub fn spec(&self) -> Result<VehicleSpec, BatchError> {
        match self {
            VehicleChoice::Name(text) if text.trim_start().starts_with('{') => {
                let value: serde_json::Value = serde_json::from_str(text)
                    .map_err(|e| BatchError::Vehicle(format!("vehicle JSON: {e}")))?;
                Ok(VehicleFields::from_json_value(&value)?.resolve()?)
            }
            VehicleChoice::Name(name) => preset(name).ok_or_else(|| {
                BatchError::Vehicle(format!(
                    "unknown vehicle preset {name:?}; presets are: {} (or give (length_m, width_m))",
                    preset_names().join(", ")
                ))
            }),
            VehicleChoice::Dimensions(l, w) => Ok(VehicleSpec::from_length_width(*l, *w)?),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_resolve_or_say_why_not() {
        assert!(VehicleChoice::Name("i20".into()).spec().is_ok());
        assert!(VehicleChoice::Dimensions(4.0, 1.8).spec().is_ok());
        assert!(matches!(
            VehicleChoice::Name("nope".into()).spec(),
            Err(BatchError::Vehicle(m)) if m.contains("presets are")
        ));
        assert!(matches!(
            VehicleChoice::Name("{".into()).spec(),
            Err(BatchError::Vehicle(_))
        ));
        assert!(matches!(
            VehicleChoice::Dimensions(1.0, 3.0).spec(),
            Err(BatchError::Sim(_))
        ));
        assert_eq!(VehicleChoice::Dimensions(4.0, 1.8).describe(), "(4.0, 1.8)");
        assert_eq!(
            VehicleChoice::Name(r#"{"name": "x"}"#.into()).describe(),
            "\"x\" (a JSON specification)"
        );
    }

    #[test]
    fn json_fields_fill_from_the_nearest_preset() {
        let own = VehicleChoice::Name(
            r#"{"width_m": 1.942, "wheelbase_m": 2.8, "rear_overhang_m": 0.929,
                "front_overhang_m": 0.96, "max_steer_rad": 0.75}"#
                .into(),
        );
        let spec = own.spec().unwrap();
        assert_eq!((spec.length_m, spec.max_steer_rad), (4.689, 0.75));
        assert_eq!(
            own.describe(),
            "\"custom-4.689x1.942\" (a JSON specification)"
        );
        // A complete specification, as before.
        let golf = preset("golf").unwrap();
        let text = serde_json::to_string(&golf).unwrap();
        assert_eq!(VehicleChoice::Name(text).spec().unwrap(), golf);
        // Errors name the field.
        let err = VehicleChoice::Name(r#"{"length_m": 4.5, "width": 1.8}"#.into())
            .spec()
            .unwrap_err();
        assert!(
            err.to_string().contains("width is not a vehicle field"),
            "{err}"
        );
        assert!(matches!(
            VehicleChoice::Name(r#"{"length_m": 4.5}"#.into()).spec(),
            Err(BatchError::Sim(_))
        ));
        assert!(matches!(
            VehicleChoice::Name(r#"{"length_m": 1e999}"#.into()).spec(),
            Err(BatchError::Vehicle(m)) if m.contains("number out of range")
        ));
    }
}
