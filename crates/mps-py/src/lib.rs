//! `slosh._core`: thin PyO3 bindings of `mps-core`. Conversion, error mapping
//! and GIL handling only; all physics lives in the core.

mod errors;
mod motion;
mod params;
mod simulation;
mod tank;

use mps_core::ParticleKind;
use pyo3::prelude::*;

use errors::{BusyError, DivergedError, InputError, InternalError, SloshError};

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("FLUID", ParticleKind::Fluid as u8)?;
    m.add("WALL", ParticleKind::Wall as u8)?;
    m.add("DUMMY_WALL", ParticleKind::DummyWall as u8)?;
    m.add("ESCAPED", ParticleKind::Escaped as u8)?;
    m.add("SloshError", py.get_type::<SloshError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("DivergedError", py.get_type::<DivergedError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add("BusyError", py.get_type::<BusyError>())?;
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(tank::build_tank, m)?)?;
    m.add_function(wrap_pyfunction!(params::default_params, m)?)?;
    m.add_function(wrap_pyfunction!(motion::tank_kinematics_history, m)?)?;
    Ok(())
}
