//! The tank's motion from Python arguments, and its kinematics history.

use mps_core::motion::{Dof, Harmonic, Kinematics, MotionTable, TankMotion};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{guarded, input_error, CoreError};

/// A motion table from a dict of 1-D arrays: `t_s` and any of `x_m`, `y_m`, `theta_rad`.
pub(crate) fn motion_table(d: &Bound<'_, PyDict>) -> PyResult<MotionTable> {
    let column = |name: &str| -> PyResult<Option<Vec<f64>>> {
        d.get_item(name)?.map(|v| v.extract::<Vec<f64>>()).transpose().map_err(|e| input_error(format!("motion table: {name}: {e}")))
    };
    for key in d.keys() {
        let key: String = key.extract()?;
        if !["t_s", "x_m", "y_m", "theta_rad"].contains(&key.as_str()) {
            return Err(input_error(format!("motion table: unknown column {key}")));
        }
    }
    let t = column("t_s")?.ok_or_else(|| input_error("motion table: t_s is missing"))?;
    let (x, y, theta) = (column("x_m")?, column("y_m")?, column("theta_rad")?);
    MotionTable::new(&t, x.as_deref(), y.as_deref(), theta.as_deref()).map_err(|e| CoreError(e).into())
}

/// The motion of `Simulation.set_motion`'s arguments; None for a tank at rest.
pub(crate) fn tank_motion(
    harmonics: Vec<(String, f64, f64, f64)>,
    center_m: (f64, f64),
    ramp_s: f64,
    table: Option<Bound<'_, PyDict>>,
) -> PyResult<Option<TankMotion>> {
    let harmonics = harmonics
        .into_iter()
        .enumerate()
        .map(|(k, (dof, amplitude, omega, phase))| {
            let dof = match dof.as_str() {
                "sway" => Dof::Sway,
                "heave" => Dof::Heave,
                "roll" => Dof::Roll,
                other => return Err(input_error(format!("motion[{k}].dof: '{other}' is not sway, heave or roll"))),
            };
            Ok(Harmonic { dof, amplitude, omega, phase })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let table = table.map(|t| motion_table(&t)).transpose()?;
    let motion = (!harmonics.is_empty() || table.is_some()).then_some(TankMotion {
        harmonics,
        table,
        center: [center_m.0, center_m.1],
        ramp_duration: ramp_s,
    });
    Ok(motion)
}

/// The names of [`kinematics_values`], as `Simulation.tank_kinematics` gives them.
pub(crate) const KINEMATICS_NAMES: [&str; 9] =
    ["x_m", "y_m", "theta_rad", "vx_m_s", "vy_m_s", "omega_rad_s", "ax_m_s2", "ay_m_s2", "alpha_rad_s2"];

/// Displacement, angle, their rates and accelerations, in the order of [`KINEMATICS_NAMES`].
pub(crate) fn kinematics_values(k: &Kinematics) -> [f64; 9] {
    [k.x.value, k.y.value, k.theta.value, k.x.rate, k.y.rate, k.theta.rate, k.x.acceleration, k.y.acceleration, k.theta.acceleration]
}

/// The tank's kinematics at the times `t_s` for `Simulation.set_motion`'s arguments (see `_core.pyi`).
#[pyfunction]
#[pyo3(
    signature = (t_s, harmonics, center_m=(0.0, 0.0), ramp_s=0.0, table=None),
    text_signature = "(t_s, harmonics, center_m=(0.0, 0.0), ramp_s=0.0, table=None)"
)]
pub(crate) fn tank_kinematics_history<'py>(
    py: Python<'py>,
    t_s: PyReadonlyArray1<'py, f64>,
    harmonics: Vec<(String, f64, f64, f64)>,
    center_m: (f64, f64),
    ramp_s: f64,
    table: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let motion = tank_motion(harmonics, center_m, ramp_s, table)?;
    if let Some(m) = &motion {
        m.validate().map_err(CoreError)?;
    }
    let times = t_s.as_array().to_vec();
    let rows: Vec<[f64; 9]> = guarded(py, || {
        Ok(times.iter().map(|&t| kinematics_values(&motion.as_ref().map_or_else(Kinematics::default, |m| m.at(t)))).collect())
    })?;
    let d = PyDict::new(py);
    for (c, name) in KINEMATICS_NAMES.iter().enumerate() {
        d.set_item(*name, PyArray1::from_iter(py, rows.iter().map(|row| row[c])))?;
    }
    Ok(d)
}
