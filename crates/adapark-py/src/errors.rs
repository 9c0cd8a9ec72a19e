//! The exception tree and the one mapping from core errors to it.
//!
//! `AdaparkError` is made by `create_exception!`. Its subclasses must also
//! derive from `ValueError` (or `RuntimeError`), and `create_exception!`
//! takes a single base, so they are made once per interpreter by calling
//! `type(name, (AdaparkError, ValueError), ...)`, as a Python class
//! statement would.

use adapark_core::batch::BatchError;
use adapark_core::fuzzy::FuzzyError;
use adapark_core::sim::SimError;
use adapark_core::world::ScenarioError;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

create_exception!(
    adapark,
    AdaparkError,
    PyException,
    "Base class of every error raised by adapark."
);

/// Which exception of the tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// `AdaparkError` itself.
    Base,
    /// `InvalidVehicleError(AdaparkError, ValueError)`.
    Vehicle,
    /// `InvalidScenarioError(AdaparkError, ValueError)`.
    Scenario,
    /// `InvalidActionError(AdaparkError, ValueError)`.
    Action,
    /// `InvalidConfigError(AdaparkError, ValueError)`.
    Config,
    /// `CallOrderError(AdaparkError, RuntimeError)`.
    CallOrder,
}

/// The subclasses, with their documentation.
pub const SUBCLASSES: [(ErrorKind, &str, &str); 5] = [
    (
        ErrorKind::Vehicle,
        "InvalidVehicleError",
        "The vehicle cannot be simulated (unknown preset, impossible dimensions).",
    ),
    (
        ErrorKind::Scenario,
        "InvalidScenarioError",
        "The scenario cannot be loaded: unknown name, unreadable file, bad field (the message names the file and the field), or a start pose that overlaps an obstacle.",
    ),
    (
        ErrorKind::Action,
        "InvalidActionError",
        "An action (or a value given to evaluate) has the wrong shape or holds NaN or infinity.",
    ),
    (
        ErrorKind::Config,
        "InvalidConfigError",
        "A setting is invalid: episode configuration, generator configuration, fuzzy system, keyword argument.",
    ),
    (
        ErrorKind::CallOrder,
        "CallOrderError",
        "Methods called in the wrong order, e.g. step() before reset() or after the episode ended.",
    ),
];

static TYPES: [PyOnceLock<Py<PyType>>; 5] = [const { PyOnceLock::new() }; 5];

impl ErrorKind {
    /// The Python type of this kind.
    pub fn type_object(self, py: Python<'_>) -> PyResult<Bound<'_, PyType>> {
        let Some(index) = SUBCLASSES.iter().position(|(k, _, _)| *k == self) else {
            return Ok(py.get_type::<AdaparkError>());
        };
        let (_, name, doc) = SUBCLASSES[index];
        let ty = TYPES[index].get_or_try_init(py, || -> PyResult<Py<PyType>> {
            let second = if self == ErrorKind::CallOrder {
                py.get_type::<PyRuntimeError>()
            } else {
                py.get_type::<PyValueError>()
            };
            let bases = PyTuple::new(py, [py.get_type::<AdaparkError>(), second])?;
            let namespace = PyDict::new(py);
            namespace.set_item("__module__", "adapark")?;
            namespace.set_item("__doc__", doc)?;
            let made = py
                .get_type::<PyType>()
                .call1((name, bases, namespace))?
                .cast_into::<PyType>()?;
            Ok(made.unbind())
        })?;
        Ok(ty.bind(py).clone())
    }
}

/// An error on its way to Python: an adapark error of some kind with its
/// message, or an error Python itself raised during a conversion.
#[derive(Debug)]
pub enum Error {
    /// One of the tree.
    Adapark {
        /// Which exception.
        kind: ErrorKind,
        /// What went wrong and what to do about it.
        message: String,
    },
    /// Raised by Python (a failed conversion, out of memory).
    Python(PyErr),
}

impl Error {
    /// An error of `kind` saying `message`.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Error::Adapark {
            kind,
            message: message.into(),
        }
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Error::Python(e)
    }
}

impl From<SimError> for Error {
    fn from(e: SimError) -> Self {
        let kind = match &e {
            SimError::Vehicle(_) => ErrorKind::Vehicle,
            SimError::Scenario(_) | SimError::StartBlocked { .. } => ErrorKind::Scenario,
            SimError::Config(_) => ErrorKind::Config,
            SimError::BadAction(_) => ErrorKind::Action,
            SimError::Finished { .. } => ErrorKind::CallOrder,
        };
        Error::new(kind, e.to_string())
    }
}

impl From<BatchError> for Error {
    fn from(e: BatchError) -> Self {
        match e {
            BatchError::Config(m) => Error::new(ErrorKind::Config, m),
            BatchError::Action(m) => Error::new(ErrorKind::Action, m),
            BatchError::CallOrder(m) => Error::new(ErrorKind::CallOrder, m),
            BatchError::Scenario(m) => Error::new(ErrorKind::Scenario, m),
            BatchError::Vehicle(m) => Error::new(ErrorKind::Vehicle, m),
            BatchError::Sim(e) => e.into(),
        }
    }
}

impl From<ScenarioError> for Error {
    fn from(e: ScenarioError) -> Self {
        SimError::Scenario(e).into()
    }
}

impl From<adapark_core::vehicle::VehicleError> for Error {
    fn from(e: adapark_core::vehicle::VehicleError) -> Self {
        SimError::Vehicle(e).into()
    }
}

impl From<FuzzyError> for Error {
    fn from(e: FuzzyError) -> Self {
        let kind = match e {
            FuzzyError::InputLength { .. } | FuzzyError::NanInput { .. } => ErrorKind::Action,
            _ => ErrorKind::Config,
        };
        Error::new(kind, e.to_string())
    }
}

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match e {
            Error::Adapark { kind, message } => Python::attach(|py| match kind.type_object(py) {
                Ok(ty) => PyErr::from_type(ty, message),
                Err(err) => err,
            }),
            Error::Python(err) => err,
        }
    }
}

/// Result of the bindings.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Adds the tree to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AdaparkError", py.get_type::<AdaparkError>())?;
    for (kind, name, _) in SUBCLASSES {
        m.add(name, kind.type_object(py)?)?;
    }
    Ok(())
}

/// The error of a call on an object that another thread is inside a call
/// on (the GIL is released while lanes are stepped): `what` names the
/// object.
pub fn busy(what: &str) -> Error {
    Error::new(
        ErrorKind::CallOrder,
        format!(
            "this {what} is in use by another thread (a step or reset is running); \
             an environment is not thread-safe: give each thread its own, or guard it with a lock"
        ),
    )
}
