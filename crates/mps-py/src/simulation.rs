//! The `Simulation` class: the core's simulation, with read-only NumPy views
//! of its particle arrays.

use mps_core::simulation::StepPhase;
use mps_core::{Advance, ParticleKind, Particles, Phase, SavedState};
use numpy::ndarray::{ArrayView1, ArrayView2};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{input_error, panic_error, BusyError, CoreError, InternalError};
use crate::motion::{kinematics_values, tank_motion, KINEMATICS_NAMES};
use crate::params::{params_from_dict, params_to_dict};

/// A 2-D MPS simulation (see `_core.pyi`).
#[pyclass(module = "slosh._core")]
pub(crate) struct Simulation {
    inner: mps_core::Simulation,
    /// Set when a call panicked inside the core: its state is then unknown, and every later
    /// call that would step or read it refuses with InternalError.
    broken: bool,
}

impl Simulation {
    /// `f` on the core with the GIL released: a core error becomes its Python exception, a panic
    /// an InternalError that leaves this simulation broken.
    fn call<T: Send>(
        &mut self,
        py: Python<'_>,
        f: impl FnOnce(&mut mps_core::Simulation) -> Result<T, mps_core::MpsError> + Send,
    ) -> PyResult<T> {
        if self.broken {
            return Err(InternalError::new_err("an earlier call failed inside the core: build a new Simulation"));
        }
        let inner = &mut self.inner;
        match py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(inner)))) {
            Ok(result) => result.map_err(|e| CoreError(e).into()),
            Err(payload) => {
                self.broken = true;
                Err(panic_error(payload))
            }
        }
    }
}

/// The simulation behind `slf` for reading, or BusyError while another thread advances it.
fn reading<'py>(slf: &Bound<'py, Simulation>) -> PyResult<PyRef<'py, Simulation>> {
    slf.try_borrow().map_err(|_| BusyError::new_err("the simulation is advancing in another thread: read its arrays once advance returns"))
}

/// The walls' faces as NumPy arrays: each face's particle index, (F,), and unit normal, (F, 2).
type FaceArrays<'py> = (Bound<'py, PyArray1<u64>>, Bound<'py, PyArray2<f64>>);

/// A read-only NumPy view of Rust-owned memory kept alive by `owner`.
pub(crate) fn frozen<'py, A>(array: Bound<'py, A>) -> PyResult<Bound<'py, A>> {
    let kwargs = PyDict::new(array.py());
    kwargs.set_item("write", false)?;
    array.as_any().call_method("setflags", (), Some(&kwargs))?;
    Ok(array)
}

/// A read-only NumPy view (no copy) of one scalar column of the store.
pub(crate) fn column_view<'py, T: numpy::Element>(
    slf: &Bound<'py, Simulation>,
    pick: impl Fn(&Particles) -> &[T],
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let this = reading(slf)?;
    let column = pick(this.inner.particles());
    // SAFETY: the store's columns are allocated once and never reallocated,
    // and `slf` becomes the array's base object, so the memory outlives the view.
    let array = unsafe { PyArray1::borrow_from_array(&ArrayView1::from(column), slf.clone().into_any()) };
    frozen(array)
}

/// A read-only (N, 2) NumPy view (no copy) of one vector column of the store.
pub(crate) fn vector_view<'py>(
    slf: &Bound<'py, Simulation>,
    pick: impl Fn(&Particles) -> &[[f64; 2]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let this = reading(slf)?;
    let column = pick(this.inner.particles()).as_flattened();
    let view = ArrayView2::from_shape((column.len() / 2, 2), column).expect("(N, 2) layout");
    // SAFETY: as for `column_view`.
    let array = unsafe { PyArray2::borrow_from_array(&view, slf.clone().into_any()) };
    frozen(array)
}

#[pymethods]
impl Simulation {
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        position: PyReadonlyArray2<'_, f64>,
        velocity: PyReadonlyArray2<'_, f64>,
        kind: PyReadonlyArray1<'_, u8>,
        phase: PyReadonlyArray1<'_, u32>,
        phases: Vec<Bound<'_, PyDict>>,
        spacing_m: f64,
        params: Bound<'_, PyDict>,
        domain_m: (f64, f64, f64, f64),
    ) -> PyResult<Self> {
        let n = position.shape()[0];
        if position.shape()[1] != 2 || velocity.shape() != [n, 2] || kind.len() != n || phase.len() != n {
            return Err(input_error(format!("Simulation: position and velocity must be (N, 2) and kind, phase (N,), with N = {n}")));
        }
        let pairs = |a: &PyReadonlyArray2<'_, f64>| -> Vec<[f64; 2]> { a.as_array().rows().into_iter().map(|r| [r[0], r[1]]).collect() };
        let kinds = kind
            .as_array()
            .iter()
            .enumerate()
            .map(|(i, &k)| ParticleKind::from_code(k).ok_or_else(|| input_error(format!("kind[{i}]: {k} is not 0, 1 or 2"))))
            .collect::<PyResult<Vec<_>>>()?;
        let phases = phases
            .iter()
            .enumerate()
            .map(|(k, d)| {
                let get = |key: &str| -> PyResult<f64> {
                    d.get_item(key)?
                        .ok_or_else(|| input_error(format!("phases[{k}].{key}: missing")))?
                        .extract()
                        .map_err(|e| input_error(format!("phases[{k}].{key}: {e}")))
                };
                Ok(Phase { density: get("density_kg_m3")?, viscosity: get("viscosity_pa_s")? })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let phase = phase.as_array().to_vec();
        if let Some(i) = phase.iter().position(|&index| index as usize >= phases.len()) {
            return Err(input_error(format!("phase[{i}]: {} is not an index into phases", phase[i])));
        }
        let params = params_from_dict(&params, phases.len())?;
        let particles = Particles::new(pairs(&position), pairs(&velocity), kinds, phase, &phases);
        let domain = [domain_m.0, domain_m.1, domain_m.2, domain_m.3];
        let built = py.detach(|| std::panic::catch_unwind(|| mps_core::Simulation::new(particles, phases, spacing_m, params, domain)));
        let inner = built.map_err(panic_error)?.map_err(CoreError)?;
        Ok(Self { inner, broken: false })
    }

    /// Advance by `steps` steps or until `until_s` (one step towards it with `one_step`); releases the GIL.
    #[pyo3(signature = (steps=None, until_s=None, one_step=false, fresh=true))]
    fn advance<'py>(
        &mut self,
        py: Python<'py>,
        steps: Option<u64>,
        until_s: Option<f64>,
        one_step: bool,
        fresh: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let how = match (steps, until_s, one_step) {
            (Some(n), None, false) => Advance::Steps(n),
            (None, Some(t), false) if t.is_finite() => Advance::Until(t),
            (None, Some(t), true) if t.is_finite() => Advance::StepToward { until: t, fresh },
            _ => return Err(input_error("advance: give exactly one of steps or until_s (finite); one_step goes with until_s")),
        };
        let info = self.call(py, |sim| sim.advance(how))?;
        let d = PyDict::new(py);
        d.set_item("steps", info.steps)?;
        d.set_item("time_s", self.inner.time())?;
        d.set_item("dt_s", info.dt)?;
        let solves = info.solves;
        d.set_item("cg_iterations_mean", if solves.solves > 0 { solves.iterations as f64 / solves.solves as f64 } else { 0.0 })?;
        d.set_item("cg_iterations_max", solves.max_iterations)?;
        d.set_item("cg_residual_max", solves.max_residual)?;
        Ok(d)
    }

    /// The tank's motion (see `_core.pyi`); no components and no table for a tank at rest.
    #[pyo3(
        signature = (harmonics, center_m=(0.0, 0.0), ramp_s=0.0, table=None),
        text_signature = "($self, harmonics, center_m=(0.0, 0.0), ramp_s=0.0, table=None)"
    )]
    fn set_motion(
        &mut self,
        py: Python<'_>,
        harmonics: Vec<(String, f64, f64, f64)>,
        center_m: (f64, f64),
        ramp_s: f64,
        table: Option<Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let motion = tank_motion(harmonics, center_m, ramp_s, table)?;
        self.call(py, |sim| sim.set_motion(motion))
    }

    /// Put back a checkpointed state of the same scene (see `_core.pyi`).
    #[pyo3(signature = (position, velocity, pressure, time_s, steps, escaped=None))]
    fn restore_state(
        slf: &Bound<'_, Self>,
        position: PyReadonlyArray2<'_, f64>,
        velocity: PyReadonlyArray2<'_, f64>,
        pressure: PyReadonlyArray1<'_, f64>,
        time_s: f64,
        steps: u64,
        escaped: Option<PyReadonlyArray1<'_, u64>>,
    ) -> PyResult<()> {
        let pairs = |a: &PyReadonlyArray2<'_, f64>| -> PyResult<Vec<[f64; 2]>> {
            if a.shape()[1] != 2 {
                return Err(input_error("restore_state: position and velocity must be (N, 2)"));
            }
            Ok(a.as_array().rows().into_iter().map(|r| [r[0], r[1]]).collect())
        };
        let (x, u) = (pairs(&position)?, pairs(&velocity)?);
        let pressure = pressure.as_array().to_vec();
        let escaped: Vec<usize> = escaped.map_or_else(Vec::new, |e| e.as_array().iter().map(|&i| i as usize).collect());
        let mut this = slf.try_borrow_mut().map_err(|_| BusyError::new_err("the simulation is advancing in another thread"))?;
        this.call(slf.py(), |sim| {
            sim.restore_state(SavedState { position: &x, velocity: &u, pressure: &pressure, escaped: &escaped, time: time_s, steps })
        })
    }

    /// Fluid particles removed from the flow since the start (see `_core.pyi`).
    #[getter]
    fn escaped_count(&self) -> usize {
        self.inner.escaped_count()
    }

    /// The most fluid particles the run may lose, or None (see `_core.pyi`).
    #[getter]
    fn escape_limit(&self) -> Option<usize> {
        self.inner.escape_limit()
    }

    /// The longest step the present flow allows, s (see `_core.pyi`).
    fn stable_time_step(&mut self, py: Python<'_>) -> PyResult<f64> {
        self.call(py, |sim| sim.stable_time_step())
    }

    /// The liquid's force on each particle of the tank, (N, 2), N/m, tank frame (see `_core.pyi`).
    fn wall_forces<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let forces = self.call(py, |sim| sim.wall_forces())?;
        Ok(PyArray2::from_vec2(py, &forces.iter().map(|f| f.to_vec()).collect::<Vec<_>>())?)
    }

    /// The walls' faces: the particle of each and its unit normal into the liquid (see `_core.pyi`).
    fn wall_faces<'py>(&mut self, py: Python<'py>) -> PyResult<FaceArrays<'py>> {
        let faces = self.call(py, |sim| Ok(sim.wall_faces().to_vec()))?;
        let particle: Vec<u64> = faces.iter().map(|f| f.particle as u64).collect();
        let normal: Vec<Vec<f64>> = faces.iter().map(|f| f.normal.to_vec()).collect();
        Ok((PyArray1::from_vec(py, particle), PyArray2::from_vec2(py, &normal)?))
    }

    /// Copies of every particle array, with the time and step count (see `_core.pyi`).
    fn snapshot<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let py = slf.py();
        let this = reading(&slf)?;
        let particles = this.inner.particles();
        let pairs =
            |v: &[[f64; 2]]| -> PyResult<Bound<'py, PyArray2<f64>>> { PyArray1::from_slice(py, v.as_flattened()).reshape([v.len(), 2]) };
        let d = PyDict::new(py);
        d.set_item("position", pairs(&particles.position)?)?;
        d.set_item("velocity", pairs(&particles.velocity)?)?;
        d.set_item("pressure", PyArray1::from_slice(py, &particles.pressure))?;
        d.set_item("number_density", PyArray1::from_slice(py, &particles.number_density))?;
        d.set_item("density", PyArray1::from_slice(py, &particles.density))?;
        d.set_item("phase", PyArray1::from_slice(py, &particles.phase))?;
        d.set_item("particle_id", PyArray1::from_slice(py, &particles.particle_id))?;
        d.set_item("free_surface", PyArray1::from_slice(py, &particles.free_surface))?;
        d.set_item("kind", PyArray1::from_iter(py, particles.kind.iter().map(|&k| k as u8)))?;
        d.set_item("time_s", this.inner.time())?;
        d.set_item("step_count", this.inner.step_count())?;
        Ok(d)
    }

    /// Displacement, angle and their rates at `t_s` (see `_core.pyi`).
    fn tank_kinematics<'py>(&self, py: Python<'py>, t_s: f64) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, value) in KINEMATICS_NAMES.iter().zip(kinematics_values(&self.inner.tank_kinematics(t_s))) {
            d.set_item(name, value)?;
        }
        Ok(d)
    }

    #[getter]
    fn time_s(&self) -> f64 {
        self.inner.time()
    }

    #[getter]
    fn step_count(&self) -> u64 {
        self.inner.step_count()
    }

    #[getter]
    fn n_particles(&self) -> usize {
        self.inner.particles().len()
    }

    /// (N, 2) positions, m (live read-only view).
    #[getter]
    fn position<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vector_view(&slf, |particles| &particles.position)
    }

    /// (N, 2) velocities, m/s (live read-only view).
    #[getter]
    fn velocity<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vector_view(&slf, |particles| &particles.velocity)
    }

    /// (N,) gauge pressure, Pa (live read-only view).
    #[getter]
    fn pressure<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        column_view(&slf, |particles| &particles.pressure)
    }

    /// (N,) particle number density (live read-only view).
    #[getter]
    fn number_density<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        column_view(&slf, |particles| &particles.number_density)
    }

    /// (N,) phase index (live read-only view).
    #[getter]
    fn phase<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        column_view(&slf, |particles| &particles.phase)
    }

    /// (N,) stable particle id (live read-only view).
    #[getter]
    fn particle_id<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u64>>> {
        column_view(&slf, |particles| &particles.particle_id)
    }

    /// (N,) free-surface flag (live read-only view).
    #[getter]
    fn free_surface<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        column_view(&slf, |particles| &particles.free_surface)
    }

    /// (N,) density used by the PPE, kg/m^3 (live read-only view).
    #[getter]
    fn density<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        column_view(&slf, |particles| &particles.density)
    }

    /// (N,) kind codes FLUID / WALL / DUMMY_WALL / ESCAPED (live read-only view).
    #[getter]
    fn kind<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        // SAFETY: ParticleKind is repr(u8), so the column reads as a valid [u8].
        column_view(&slf, |particles| unsafe { std::slice::from_raw_parts(particles.kind.as_ptr().cast::<u8>(), particles.kind.len()) })
    }

    /// Totals since construction.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let s = self.inner.solve_stats();
        d.set_item("steps", self.inner.step_count())?;
        d.set_item("cg_iterations_mean", if s.solves > 0 { s.iterations as f64 / s.solves as f64 } else { 0.0 })?;
        d.set_item("cg_iterations_max", s.max_iterations)?;
        d.set_item("cg_residual_max", s.max_residual)?;
        let phases = PyDict::new(py);
        for phase in StepPhase::ALL {
            phases.set_item(phase.name(), self.inner.phase_times().get(phase))?;
        }
        d.set_item("phase_seconds", phases)?;
        let r = self.inner.reference_values();
        d.set_item("n0", r.n0_number_density)?;
        d.set_item("n0_laplacian", r.n0_laplacian)?;
        d.set_item("lambda", r.lambda)?;
        d.set_item("neighbour_pairs", self.inner.neighbour_pairs())?;
        d.set_item("neighbour_rebuilds", self.inner.neighbour_rebuilds())?;
        d.set_item("params", params_to_dict(py, self.inner.params())?)?;
        Ok(d)
    }
}
