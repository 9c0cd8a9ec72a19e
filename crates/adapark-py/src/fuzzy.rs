//! The core's Mamdani engine, built from the serde form of its types.

use adapark_core::fuzzy::{MamdaniSystem as CoreSystem, MembershipFunction};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{Error, ErrorKind, Result};

/// A Mamdani fuzzy system (min AND, min implication, max aggregation).
#[pyclass(module = "adapark._adapark", name = "MamdaniSystem", frozen)]
pub struct PyMamdaniSystem {
    inner: CoreSystem,
}

#[pymethods]
impl PyMamdaniSystem {
    /// Builds and validates a system from its JSON text.
    #[new]
    fn new(spec_json: &str) -> Result<Self> {
        let inner: CoreSystem = serde_json::from_str(spec_json)
            .map_err(|e| Error::new(ErrorKind::Config, format!("fuzzy system: {e}")))?;
        Ok(PyMamdaniSystem { inner })
    }

    /// Number of input variables.
    #[getter]
    fn num_inputs(&self) -> usize {
        self.inner.inputs.len()
    }

    /// The system's JSON text.
    fn to_json(&self) -> String {
        serde_json::to_string(&self.inner).unwrap_or_default()
    }

    /// Crisp output, whether a rule fired, largest firing strength.
    fn evaluate(&self, inputs: Vec<f64>) -> Result<(f64, bool, f64)> {
        let e = self.inner.evaluate(&inputs)?;
        Ok((e.output, e.fired, e.max_strength))
    }

    /// Crisp outputs for many input rows (rows × inputs float64), with the
    /// GIL released.
    fn evaluate_many<'py>(
        &self,
        py: Python<'py>,
        inputs: PyReadonlyArray2<'py, f64>,
    ) -> Result<Bound<'py, PyArray1<f64>>> {
        let view = inputs.as_array();
        let rows: Vec<Vec<f64>> = view.outer_iter().map(|r| r.to_vec()).collect();
        let system = &self.inner;
        let out = py.detach(|| -> Result<Vec<f64>> {
            rows.iter()
                .map(|r| Ok(system.evaluate(r)?.output))
                .collect()
        })?;
        Ok(PyArray1::from_vec(py, out))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let args = PyTuple::new(py, [slf.get().to_json()])?;
        PyTuple::new(
            py,
            [py.get_type::<PyMamdaniSystem>().into_any(), args.into_any()],
        )
    }
}

/// Degrees of one membership function (JSON text of its serde form) at
/// each of `x`.
#[pyfunction]
pub fn membership_degrees<'py>(
    py: Python<'py>,
    mf_json: &str,
    x: PyReadonlyArray1<'py, f64>,
) -> Result<Bound<'py, PyArray1<f64>>> {
    let mf: MembershipFunction = serde_json::from_str(mf_json)
        .map_err(|e| Error::new(ErrorKind::Config, format!("membership function: {e}")))?;
    mf.validate()?;
    let out: Vec<f64> = x.as_array().iter().map(|&v| mf.degree(v)).collect();
    Ok(PyArray1::from_vec(py, out))
}
