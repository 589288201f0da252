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
create_exception!(
    slosh._core,
    InternalError,
    SloshError,
    "The core failed in a way it must not (a bug, to be reported); the simulation cannot go on."
);
create_exception!(slosh._core, BusyError, SloshError, "The simulation is advancing in another thread.");

/// The InternalError of a panic's `payload`: no panic crosses into Python.
pub(crate) fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into());
    InternalError::new_err(format!("the core failed ({what}); this is a bug: please report it with the case"))
}

/// Runs `f` with the GIL released, a panic in it turned into InternalError.
pub(crate) fn guarded<T: Send>(py: Python<'_>, f: impl FnOnce() -> PyResult<T> + Send) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))).unwrap_or_else(|payload| Err(panic_error(payload)))
}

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
                    Divergence::Escaped { .. } => "escaped",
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
