//! A lane's vehicle as the user names it: a preset, `(L, W)` or a full
//! specification as JSON text.

use super::BatchError;
use crate::vehicle::{preset, preset_names, VehicleSpec};

/// A vehicle as the user names it (kept as given, so a pickled lane names
/// it the same way).
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleChoice {
    /// Preset name, or JSON text of a [`VehicleSpec`] (starting with `{`).
    Name(String),
    /// Length and width, metres.
    Dimensions(f64, f64),
}

impl VehicleChoice {
    /// The vehicle as an error message names it: the preset, `(L, W)` or
    /// the name in a JSON specification.
    pub fn describe(&self) -> String {
        match self {
            VehicleChoice::Name(text) if text.trim_start().starts_with('{') => {
                match serde_json::from_str::<serde_json::Value>(text)
                    .ok()
                    .and_then(|v| v.get("name").and_then(|n| n.as_str().map(str::to_string)))
                {
                    Some(name) => format!("{name:?} (a JSON specification)"),
                    None => "given as a JSON specification".to_string(),
                }
            }
            VehicleChoice::Name(name) => format!("{name:?}"),
            VehicleChoice::Dimensions(l, w) => format!("({l:?}, {w:?})"),
        }
    }

    /// The specification, validated.
    pub fn spec(&self) -> Result<VehicleSpec, BatchError> {
        match self {
            VehicleChoice::Name(text) if text.trim_start().starts_with('{') => {
                let spec: VehicleSpec = serde_json::from_str(text)
                    .map_err(|e| BatchError::Vehicle(format!("vehicle JSON: {e}")))?;
                spec.validate()?;
                Ok(spec)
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
}
