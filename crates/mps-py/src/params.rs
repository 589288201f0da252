//! The model parameters between a Python dict and `SimulationParams`, by the
//! core's settings ([`Settings`]): the dict's keys are the settings' names.

use mps_core::params::Settings;
use mps_core::SimulationParams;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{input_error, CoreError};

/// The parameters as a dict of settings, keys with units in their names.
pub(crate) fn params_to_dict<'py>(py: Python<'py>, params: &SimulationParams) -> PyResult<Bound<'py, PyDict>> {
    let dict = pythonize::pythonize(py, &Settings::from(params)).map_err(|e| input_error(format!("params: {e}")))?;
    Ok(dict.cast_into::<PyDict>()?)
}

/// Parameters from a dict of settings for a scene of `phases` phases; every
/// key optional, unknown keys rejected.
pub(crate) fn params_from_dict(d: &Bound<'_, PyDict>, phases: usize) -> PyResult<SimulationParams> {
    let settings: Settings = pythonize::depythonize(d.as_any()).map_err(|e| input_error(format!("params: {e}")))?;
    Ok(settings.to_params(phases).map_err(CoreError)?)
}

/// Every model parameter with its default value.
#[pyfunction]
pub(crate) fn default_params(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    params_to_dict(py, &SimulationParams::default())
}
