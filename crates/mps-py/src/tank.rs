//! The tank's particles on a square lattice, for Python.

use mps_core::tank::{Baffle, FluidRegion, Tank, Wave};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{guarded, input_error};

/// One fluid region as Python gives it: x0, x1, y0, y1 (m), phase, and the
/// bottom and top edges' waves as (amplitude m, wavenumber rad/m).
type RegionTuple = (f64, f64, f64, f64, u32, (f64, f64), (f64, f64));

/// Particles of a closed rectangular tank on a square lattice (see `_core.pyi`).
#[pyfunction]
pub(crate) fn build_tank<'py>(
    py: Python<'py>,
    length_m: f64,
    height_m: f64,
    spacing_m: f64,
    wall_layers: usize,
    regions: Vec<RegionTuple>,
    baffles: Vec<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(length_m > 0.0 && height_m > 0.0 && spacing_m > 0.0) {
        return Err(input_error("build_tank: length_m, height_m and spacing_m must be > 0"));
    }
    if wall_layers == 0 {
        return Err(input_error("build_tank: wall_layers must be >= 1"));
    }
    let tank = Tank {
        length: length_m,
        height: height_m,
        baffles: baffles.into_iter().map(|(x, height, thickness)| Baffle { x, height, thickness }).collect(),
    };
    let wave = |(amplitude, wavenumber): (f64, f64)| Wave { amplitude, wavenumber };
    let regions: Vec<FluidRegion> = regions
        .into_iter()
        .map(|(x0, x1, y0, y1, phase, bottom, top)| FluidRegion {
            x: [x0, x1],
            y: [y0, y1],
            phase,
            bottom_wave: wave(bottom),
            top_wave: wave(top),
        })
        .collect();
    let built = guarded(py, || Ok(tank.particles(spacing_m, wall_layers, &regions)))?;
    let n = built.position.len();
    let d = PyDict::new(py);
    let flat: Vec<f64> = built.position.into_iter().flatten().collect();
    d.set_item("position", PyArray1::from_vec(py, flat).reshape([n, 2])?)?;
    d.set_item("kind", PyArray1::from_vec(py, built.kind.into_iter().map(|k| k as u8).collect()))?;
    d.set_item("phase", PyArray1::from_vec(py, built.phase))?;
    Ok(d)
}
