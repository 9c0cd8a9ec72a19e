//! Errors of scenario files and worlds.

/// A scenario that cannot be loaded or simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A field holds a value that is out of range or inconsistent.
    #[error("{source_name}: field `{field}` {reason}")]
    Field {
        /// Where the scenario came from (file path, preset name), or
        /// `"scenario"` before that is known.
        source_name: String,
        /// Dotted path of the field, e.g. `obstacles[2].shape.size`.
        field: String,
        /// Why it is wrong.
        reason: String,
    },
    /// The text is not valid scenario JSON.
    #[error("{source_name}: {reason}")]
    Parse {
        /// Where the text came from.
        source_name: String,
        /// The parser's message, with line and column.
        reason: String,
    },
    /// No embedded scenario of that name.
    #[error("unknown scenario {name:?}; embedded scenarios are: {known}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The embedded names, comma-separated.
        known: String,
    },
}

impl ScenarioError {
    /// A field error whose source is filled in later by [`Self::in_source`].
    pub fn field(field: String, reason: String) -> Self {
        ScenarioError::Field {
            source_name: "scenario".into(),
            field,
            reason,
        }
    }

    /// The same error, naming `source` (a file path or preset name).
    pub fn in_source(self, source: &str) -> Self {
        match self {
            ScenarioError::Field { field, reason, .. } => ScenarioError::Field {
                source_name: source.into(),
                field,
                reason,
            },
            ScenarioError::Parse { reason, .. } => ScenarioError::Parse {
                source_name: source.into(),
                reason,
            },
            other => other,
        }
    }
}
