//! The error tree's core side: the core's errors as Python exceptions that
//! derive from `slosh.errors.SloshError`.

use mps_core::{Divergence, MpsError};
use pyo3::prelude::*;
use pyo3::{create_exception, import_exception};

// The root of the package's one error tree, defined in Python so that the front-end's errors
// derive from it without the compiled core.
import_exception!(slosh.errors, SloshError);
create_exception!(slosh._core, InputError, SloshError, "A parameter or an array handed to the core is invalid.");
create_exception!(slosh._core, DivergedError, SloshError, "The simulation stopped on a physical failure.");

/// The binding's view of a core error (the orphan rule forbids `From<MpsError> for PyErr` here).
pub(crate) struct CoreError(pub(crate) MpsError);

impl From<MpsError> for CoreError {
    fn from(e: MpsError) -> Self {
        CoreError(e)
    }
}

impl From<CoreError> for PyErr {
    fn from(CoreError(e): CoreError) -> PyErr {
        let message = e.to_string();
        match e {
            MpsError::InvalidInput(_) => InputError::new_err(message),
            MpsError::Diverged { reason, step, time, particle_id } => Python::attach(|py| {
                let err = DivergedError::new_err(message);
                let value = err.value(py);
                let reason = match reason {
                    Divergence::NonFinite => "non_finite",
                    Divergence::LeftDomain => "left_domain",
                    Divergence::PressureSolve { .. } => "pressure_solve",
                };
                let set = || -> PyResult<()> {
                    value.setattr("reason", reason)?;
                    value.setattr("step", step)?;
                    value.setattr("time_s", time)?;
                    value.setattr("particle_id", particle_id.map_or(-1, |id| id as i64))
                };
                set().err().unwrap_or(err)
            }),
        }
    }
}

pub(crate) fn input_error(msg: impl Into<String>) -> PyErr {
    InputError::new_err(msg.into())
}
