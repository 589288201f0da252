//! `slosh._core`: thin PyO3 bindings of `mps-core`. Conversion, error mapping
//! and GIL handling only; all physics lives in the core.

use mps_core::models::collision::CollisionParams;
use mps_core::tank::{Baffle, FluidRegion, Tank, Wave};
use mps_core::motion::{Dof, Harmonic, Kinematics, MotionTable, TankMotion};
use mps_core::pressure::{DensityWeighting, DivergenceRelaxation, PpePreconditioner, SurfaceHead};
use mps_core::simulation::StepPhase;
use mps_core::models::surface_tension::SurfaceTensionParams;
use mps_core::timestep::TimeStepRule;
use mps_core::models::pressure_gradient::{ContactRepulsion, PressureGradientModel};
use mps_core::models::particle_shifting::ParticleShifting;
use mps_core::params::ProjectionPositions;
use mps_core::strength::Strength;
use mps_core::models::xsph::{SmoothingScope, VelocitySmoothing};
use mps_core::models::viscosity::ViscosityMean;
use mps_core::{Advance, Divergence, MpsError, ParticleKind, Particles, Phase, SimulationParams};
use numpy::ndarray::{ArrayView1, ArrayView2};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::{create_exception, import_exception};
use pyo3::types::PyDict;

// The root of the package's one error tree, defined in Python so that the front-end's errors
// derive from it without the compiled core.
import_exception!(slosh.errors, SloshError);
create_exception!(slosh._core, InputError, SloshError, "A parameter or an array handed to the core is invalid.");
create_exception!(slosh._core, DivergedError, SloshError, "The simulation stopped on a physical failure.");

/// The binding's view of a core error (the orphan rule forbids `From<MpsError> for PyErr` here).
struct CoreError(MpsError);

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

fn input_error(msg: impl Into<String>) -> PyErr {
    InputError::new_err(msg.into())
}

/// The model parameters as a dict, keys with units in their names.
fn params_to_dict<'py>(py: Python<'py>, p: &SimulationParams) -> PyResult<Bound<'py, PyDict>> {
    let (default_courant, default_viscous_number, _) = TimeStepRule::DEFAULT_ADAPTIVE;
    let d = PyDict::new(py);
    d.set_item("gravity_m_s2", p.gravity.to_vec())?;
    d.set_item("radius_number_density", p.radii.number_density)?;
    d.set_item("radius_gradient", p.radii.gradient)?;
    d.set_item("radius_laplacian", p.radii.laplacian)?;
    d.set_item("neighbour_skin", p.neighbour_skin)?;
    d.set_item("gamma", p.ppe.gamma)?;
    d.set_item("density_relaxation_time_s", p.ppe.density_relaxation_time.unwrap_or(0.0))?;
    match p.ppe.divergence_relaxation {
        DivergenceRelaxation::Off => d.set_item("divergence_relaxation_time_s", 0.0)?,
        DivergenceRelaxation::Time(theta) => d.set_item("divergence_relaxation_time_s", theta)?,
        DivergenceRelaxation::Lattice => d.set_item("divergence_relaxation_time_s", "auto")?,
    }
    d.set_item("free_surface_depth", p.ppe.free_surface_depth)?;
    d.set_item(
        "free_surface_head",
        match p.ppe.free_surface_head {
            SurfaceHead::BodyForce => "body_force",
            SurfaceHead::PressureGradient => "pressure_gradient",
        },
    )?;
    d.set_item(
        "ppe_density",
        match p.ppe.density_weighting {
            DensityWeighting::Pair => "pair",
            DensityWeighting::Particle => "particle",
        },
    )?;
    d.set_item("surface_alpha", p.free_surface.alpha)?;
    d.set_item("surface_beta1", p.free_surface.beta1)?;
    d.set_item("surface_beta2", p.free_surface.beta2)?;
    d.set_item("viscosity", p.viscosity.is_some())?;
    d.set_item(
        "viscosity_mean",
        match p.viscosity.unwrap_or(ViscosityMean::Harmonic) {
            ViscosityMean::Harmonic => "harmonic",
            ViscosityMean::Arithmetic => "arithmetic",
        },
    )?;
    let c = p.collision.unwrap_or_default();
    d.set_item("collision", p.collision.is_some())?;
    d.set_item("collision_distance", c.distance)?;
    d.set_item("collision_epsilon", c.epsilon)?;
    d.set_item("density_smoothing", p.density_smoothing)?;
    let split = |s: Option<Strength>| match s {
        Some(Strength::PerStep(v)) => (v, 0.0),
        Some(Strength::PerSecond(v)) => (0.0, v),
        None => (0.0, 0.0),
    };
    let (epsilon, smoothing_rate) = split(p.velocity_smoothing.map(|v| v.strength));
    d.set_item("velocity_smoothing_epsilon", epsilon)?;
    d.set_item("velocity_smoothing_rate_per_s", smoothing_rate)?;
    let (shifting, shifting_rate) = split(p.particle_shifting.map(|s| s.coefficient));
    d.set_item("particle_shifting", shifting)?;
    d.set_item("particle_shifting_rate_per_s", shifting_rate)?;
    // "auto": the scope the gradient model needs (`smoothing_scope`), what a case gets unless it says.
    let scope = p.velocity_smoothing.map_or(p.pressure_gradient.smoothing_scope(), |v| v.scope);
    d.set_item(
        "velocity_smoothing_scope",
        match scope {
            _ if scope == p.pressure_gradient.smoothing_scope() => "auto",
            SmoothingScope::All => "all",
            SmoothingScope::FreeSurface => "free_surface",
        },
    )?;
    let (gradient_model, contact) = match p.pressure_gradient {
        PressureGradientModel::Modified => ("modified", ContactRepulsion::default()),
        PressureGradientModel::Corrected(contact) => ("corrected", contact),
    };
    d.set_item("pressure_gradient", gradient_model)?;
    d.set_item("pressure_repulsion_radius", contact.radius)?;
    d.set_item("pressure_repulsion_stiffness", contact.stiffness)?;
    d.set_item("pressure_repulsion_head", contact.head)?;
    d.set_item("surface_tension", p.surface_tension.is_some())?;
    d.set_item("surface_tension_radius", p.surface_tension.as_ref().map_or(DEFAULT_SURFACE_TENSION_RADIUS, |s| s.radius))?;
    let table: Vec<Vec<f64>> = p.surface_tension.as_ref().map_or_else(Vec::new, |s| s.pair_tension.chunks(s.phases).map(<[f64]>::to_vec).collect());
    d.set_item("interfacial_tension_n_m", table)?;
    let free = p.surface_tension.as_ref().and_then(|s| s.free_surface_tension.clone());
    d.set_item("free_surface_tension_n_m", free.unwrap_or_default())?;
    d.set_item("ppe_rel_tolerance", p.ppe.rel_tolerance)?;
    d.set_item("ppe_max_iterations", p.ppe.max_iterations)?;
    d.set_item(
        "ppe_preconditioner",
        match p.ppe.preconditioner {
            PpePreconditioner::SmoothedAggregation => "multigrid",
            PpePreconditioner::Jacobi => "jacobi",
        },
    )?;
    let (dt, courant, viscous_number, dt_max, acceleration_number) = match p.time_step {
        TimeStepRule::Fixed(dt) => (dt, default_courant, default_viscous_number, dt, None),
        TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number } => (0.0, courant, viscous_number, dt_max, acceleration_number),
    };
    d.set_item(
        "projection_positions",
        match p.projection_positions {
            ProjectionPositions::Predicted => "predicted",
            ProjectionPositions::Start => "start",
        },
    )?;
    d.set_item("dt_s", dt)?;
    d.set_item("courant", courant)?;
    d.set_item("viscous_number", viscous_number)?;
    d.set_item("dt_max_s", dt_max)?;
    d.set_item("acceleration_number", acceleration_number.unwrap_or(0.0))?;
    d.set_item("threads", p.threads)?;
    Ok(d)
}

/// Gaussian radius of eq. (20), ratio of the spacing (see `SurfaceTensionParams::radius`).
const DEFAULT_SURFACE_TENSION_RADIUS: f64 = 3.1;

/// Parameters from a dict for a scene of `phases` phases; every key optional,
/// unknown keys rejected.
fn params_from_dict(d: &Bound<'_, PyDict>, phases: usize) -> PyResult<SimulationParams> {
    let mut p = SimulationParams::default();
    let mut viscosity_on = true;
    let mut mean = ViscosityMean::Harmonic;
    let mut collision_on = true;
    let mut c = CollisionParams::default();
    let (courant0, viscous_number0, dt_max0) = TimeStepRule::DEFAULT_ADAPTIVE;
    let (mut dt, mut courant, mut viscous_number, mut dt_max) = (0.0, courant0, viscous_number0, dt_max0);
    let mut acceleration_number = 0.0;
    let mut surface_tension_on = false;
    let mut surface_tension_radius = DEFAULT_SURFACE_TENSION_RADIUS;
    let mut pair_tension = vec![0.0; phases * phases];
    let mut free_surface_tension = None;
    let (mut smoothing_epsilon, mut smoothing_rate, mut smoothing_scope) = (None, 0.0, None);
    let (mut shifting, mut shifting_rate) = (0.0, 0.0);
    let (mut gradient_model, mut contact) = (String::from("corrected"), ContactRepulsion::default());
    for (key, value) in d.iter() {
        let key: String = key.extract()?;
        let bad = |e: PyErr| input_error(format!("params.{key}: {e}"));
        match key.as_str() {
            "gravity_m_s2" => {
                let g: Vec<f64> = value.extract().map_err(bad)?;
                if g.len() != 2 {
                    return Err(input_error("params.gravity_m_s2: needs two components [gx, gy]"));
                }
                p.gravity = [g[0], g[1]];
            }
            "radius_number_density" => p.radii.number_density = value.extract().map_err(bad)?,
            "radius_gradient" => p.radii.gradient = value.extract().map_err(bad)?,
            "radius_laplacian" => p.radii.laplacian = value.extract().map_err(bad)?,
            "neighbour_skin" => p.neighbour_skin = value.extract().map_err(bad)?,
            "gamma" => p.ppe.gamma = value.extract().map_err(bad)?,
            "density_relaxation_time_s" => {
                let tau: f64 = value.extract().map_err(bad)?;
                p.ppe.density_relaxation_time = (tau != 0.0).then_some(tau);
            }
            "divergence_relaxation_time_s" => {
                p.ppe.divergence_relaxation = match value.extract::<String>() {
                    Ok(word) if word == "auto" => DivergenceRelaxation::Lattice,
                    Ok(other) => return Err(input_error(format!("params.divergence_relaxation_time_s: '{other}' is not auto or a time in s"))),
                    Err(_) => match value.extract::<f64>().map_err(bad)? {
                        0.0 => DivergenceRelaxation::Off,
                        theta => DivergenceRelaxation::Time(theta),
                    },
                }
            }
            "free_surface_depth" => p.ppe.free_surface_depth = value.extract().map_err(bad)?,
            "free_surface_head" => {
                p.ppe.free_surface_head = match value.extract::<String>().map_err(bad)?.as_str() {
                    "body_force" => SurfaceHead::BodyForce,
                    "pressure_gradient" => SurfaceHead::PressureGradient,
                    other => return Err(input_error(format!("params.free_surface_head: '{other}' is not body_force or pressure_gradient"))),
                }
            }
            "ppe_density" => {
                p.ppe.density_weighting = match value.extract::<String>().map_err(bad)?.as_str() {
                    "pair" => DensityWeighting::Pair,
                    "particle" => DensityWeighting::Particle,
                    other => return Err(input_error(format!("params.ppe_density: '{other}' is not pair or particle"))),
                }
            }
            "surface_alpha" => p.free_surface.alpha = value.extract().map_err(bad)?,
            "surface_beta1" => p.free_surface.beta1 = value.extract().map_err(bad)?,
            "surface_beta2" => p.free_surface.beta2 = value.extract().map_err(bad)?,
            "viscosity" => viscosity_on = value.extract().map_err(bad)?,
            "viscosity_mean" => {
                mean = match value.extract::<String>().map_err(bad)?.as_str() {
                    "harmonic" => ViscosityMean::Harmonic,
                    "arithmetic" => ViscosityMean::Arithmetic,
                    other => return Err(input_error(format!("params.viscosity_mean: '{other}' is not harmonic or arithmetic"))),
                }
            }
            "collision" => collision_on = value.extract().map_err(bad)?,
            "collision_distance" => c.distance = value.extract().map_err(bad)?,
            "collision_epsilon" => c.epsilon = value.extract().map_err(bad)?,
            "density_smoothing" => p.density_smoothing = value.extract().map_err(bad)?,
            "velocity_smoothing_epsilon" => smoothing_epsilon = Some(value.extract().map_err(bad)?),
            "velocity_smoothing_rate_per_s" => smoothing_rate = value.extract().map_err(bad)?,
            "particle_shifting" => shifting = value.extract().map_err(bad)?,
            "particle_shifting_rate_per_s" => shifting_rate = value.extract().map_err(bad)?,
            "velocity_smoothing_scope" => {
                smoothing_scope = match value.extract::<String>().map_err(bad)?.as_str() {
                    "auto" => None,
                    "all" => Some(SmoothingScope::All),
                    "free_surface" => Some(SmoothingScope::FreeSurface),
                    other => return Err(input_error(format!("params.velocity_smoothing_scope: '{other}' is not auto, all or free_surface"))),
                }
            }
            "pressure_gradient" => gradient_model = value.extract().map_err(bad)?,
            "pressure_repulsion_radius" => contact.radius = value.extract().map_err(bad)?,
            "pressure_repulsion_stiffness" => contact.stiffness = value.extract().map_err(bad)?,
            "pressure_repulsion_head" => contact.head = value.extract().map_err(bad)?,
            "surface_tension" => surface_tension_on = value.extract().map_err(bad)?,
            "surface_tension_radius" => surface_tension_radius = value.extract().map_err(bad)?,
            "interfacial_tension_n_m" => {
                let table: Vec<Vec<f64>> = value.extract().map_err(bad)?;
                if table.len() != phases || table.iter().any(|row| row.len() != phases) {
                    return Err(input_error(format!("params.interfacial_tension_n_m: needs a {phases} x {phases} table, one row per phase")));
                }
                pair_tension = table.concat();
            }
            "free_surface_tension_n_m" => {
                let sigma: Vec<f64> = value.extract().map_err(bad)?;
                if !sigma.is_empty() && sigma.len() != phases {
                    return Err(input_error(format!("params.free_surface_tension_n_m: needs {phases} values, one per phase")));
                }
                // All zeros is off: the model then costs nothing.
                free_surface_tension = sigma.iter().any(|&s| s != 0.0).then_some(sigma);
            }
            "ppe_rel_tolerance" => p.ppe.rel_tolerance = value.extract().map_err(bad)?,
            "ppe_max_iterations" => p.ppe.max_iterations = value.extract().map_err(bad)?,
            "ppe_preconditioner" => {
                p.ppe.preconditioner = match value.extract::<String>().map_err(bad)?.as_str() {
                    "multigrid" => PpePreconditioner::SmoothedAggregation,
                    "jacobi" => PpePreconditioner::Jacobi,
                    other => return Err(input_error(format!("params.ppe_preconditioner: '{other}' is not multigrid or jacobi"))),
                }
            }
            "dt_s" => dt = value.extract().map_err(bad)?,
            "courant" => courant = value.extract().map_err(bad)?,
            "viscous_number" => viscous_number = value.extract().map_err(bad)?,
            "dt_max_s" => dt_max = value.extract().map_err(bad)?,
            "acceleration_number" => acceleration_number = value.extract().map_err(bad)?,
            "projection_positions" => {
                let name: String = value.extract().map_err(bad)?;
                p.projection_positions = match name.as_str() {
                    "predicted" => ProjectionPositions::Predicted,
                    "start" => ProjectionPositions::Start,
                    other => return Err(input_error(format!("params.projection_positions: '{other}' is not predicted or start"))),
                };
            }
            "threads" => p.threads = value.extract().map_err(bad)?,
            _ => return Err(input_error(format!("params.{key}: unknown parameter"))),
        }
    }
    p.viscosity = viscosity_on.then_some(mean);
    p.collision = collision_on.then_some(c);
    p.pressure_gradient = match gradient_model.as_str() {
        "modified" => PressureGradientModel::Modified,
        "corrected" => PressureGradientModel::Corrected(contact),
        other => return Err(input_error(format!("params.pressure_gradient: '{other}' is not modified or corrected"))),
    };
    let scope = smoothing_scope.unwrap_or(p.pressure_gradient.smoothing_scope());
    // A rate per second, where given, takes the place of the share per step.
    let strength = |share_key: &str, rate_key: &str, share: f64, rate: f64| match (share != 0.0, rate != 0.0) {
        (true, true) => Err(input_error(format!("params.{rate_key}: set {share_key} (a share per step) or {rate_key} (a rate per second), not both"))),
        (_, true) => Ok(Some(Strength::PerSecond(rate))),
        (true, false) => Ok(Some(Strength::PerStep(share))),
        (false, false) => Ok(None),
    };
    let epsilon = match smoothing_epsilon {
        Some(e) => e,
        None if smoothing_rate != 0.0 => 0.0,
        None => VelocitySmoothing::default().strength.value(),
    };
    p.velocity_smoothing = strength("velocity_smoothing_epsilon", "velocity_smoothing_rate_per_s", epsilon, smoothing_rate)?.map(|strength| VelocitySmoothing { strength, scope });
    p.particle_shifting = strength("particle_shifting", "particle_shifting_rate_per_s", shifting, shifting_rate)?.map(|coefficient| ParticleShifting { coefficient });
    if free_surface_tension.is_some() && !surface_tension_on {
        return Err(input_error("params.free_surface_tension_n_m: tension at the free surface needs surface_tension on"));
    }
    p.surface_tension =
        surface_tension_on.then(|| SurfaceTensionParams { radius: surface_tension_radius, pair_tension, phases, free_surface_tension });
    p.time_step = if dt > 0.0 { TimeStepRule::Fixed(dt) } else { TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number: (acceleration_number != 0.0).then_some(acceleration_number) }
    };
    p.validate().map_err(CoreError)?;
    Ok(p)
}

/// Every model parameter with its default value.
#[pyfunction]
fn default_params(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    params_to_dict(py, &SimulationParams::default())
}

/// Particles of a closed rectangular tank on a square lattice (see `_core.pyi`).
#[pyfunction]
fn build_tank<'py>(
    py: Python<'py>,
    length_m: f64,
    height_m: f64,
    spacing_m: f64,
    wall_layers: usize,
    regions: Vec<(f64, f64, f64, f64, u32, (f64, f64), (f64, f64))>,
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
    let built = py.detach(|| tank.particles(spacing_m, wall_layers, &regions));
    let n = built.position.len();
    let d = PyDict::new(py);
    let flat: Vec<f64> = built.position.into_iter().flatten().collect();
    d.set_item("position", PyArray1::from_vec(py, flat).reshape([n, 2])?)?;
    d.set_item("kind", PyArray1::from_vec(py, built.kind.into_iter().map(|k| k as u8).collect()))?;
    d.set_item("phase", PyArray1::from_vec(py, built.phase))?;
    Ok(d)
}

/// A motion table from a dict of 1-D arrays: `t_s` and any of `x_m`, `y_m`, `theta_rad`.
fn motion_table(d: &Bound<'_, PyDict>) -> PyResult<MotionTable> {
    let column = |name: &str| -> PyResult<Option<Vec<f64>>> {
        d.get_item(name)?
            .map(|v| v.extract::<Vec<f64>>())
            .transpose()
            .map_err(|e| input_error(format!("motion table: {name}: {e}")))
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
fn tank_motion(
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
    let motion = (!harmonics.is_empty() || table.is_some()).then(|| TankMotion {
        harmonics,
        table,
        center: [center_m.0, center_m.1],
        ramp_duration: ramp_s,
    });
    Ok(motion)
}

/// The names of [`kinematics_values`], as `Simulation.tank_kinematics` gives them.
const KINEMATICS_NAMES: [&str; 9] = ["x_m", "y_m", "theta_rad", "vx_m_s", "vy_m_s", "omega_rad_s", "ax_m_s2", "ay_m_s2", "alpha_rad_s2"];

/// Displacement, angle, their rates and accelerations, in the order of [`KINEMATICS_NAMES`].
fn kinematics_values(k: &Kinematics) -> [f64; 9] {
    [k.x.value, k.y.value, k.theta.value, k.x.rate, k.y.rate, k.theta.rate, k.x.acceleration, k.y.acceleration, k.theta.acceleration]
}

/// The tank's kinematics at the times `t_s` for `Simulation.set_motion`'s arguments (see `_core.pyi`).
#[pyfunction]
#[pyo3(signature = (t_s, harmonics, center_m=(0.0, 0.0), ramp_s=0.0, table=None))]
fn tank_kinematics_history<'py>(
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
    let rows: Vec<[f64; 9]> = t_s
        .as_array()
        .iter()
        .map(|&t| kinematics_values(&motion.as_ref().map_or_else(Kinematics::default, |m| m.at(t))))
        .collect();
    let d = PyDict::new(py);
    for (c, name) in KINEMATICS_NAMES.iter().enumerate() {
        d.set_item(*name, PyArray1::from_iter(py, rows.iter().map(|row| row[c])))?;
    }
    Ok(d)
}

/// A 2-D MPS simulation (see `_core.pyi`).
#[pyclass(module = "slosh._core")]
struct Simulation {
    inner: mps_core::Simulation,
}

/// A read-only NumPy view of Rust-owned memory kept alive by `owner`.
fn frozen<'py, A>(array: Bound<'py, A>) -> PyResult<Bound<'py, A>> {
    let kwargs = PyDict::new(array.py());
    kwargs.set_item("write", false)?;
    array.as_any().call_method("setflags", (), Some(&kwargs))?;
    Ok(array)
}

/// A read-only NumPy view (no copy) of one scalar column of the store.
fn column_view<'py, T: numpy::Element>(
    slf: &Bound<'py, Simulation>,
    pick: impl Fn(&Particles) -> &[T],
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let this = slf.borrow();
    let column = pick(this.inner.particles());
    // SAFETY: the store's columns are allocated once and never reallocated,
    // and `slf` becomes the array's base object, so the memory outlives the view.
    let array = unsafe { PyArray1::borrow_from_array(&ArrayView1::from(column), slf.clone().into_any()) };
    frozen(array)
}

/// A read-only (N, 2) NumPy view (no copy) of one vector column of the store.
fn vector_view<'py>(
    slf: &Bound<'py, Simulation>,
    pick: impl Fn(&Particles) -> &[[f64; 2]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let this = slf.borrow();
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
            return Err(input_error(format!(
                "Simulation: position and velocity must be (N, 2) and kind, phase (N,), with N = {n}"
            )));
        }
        let pairs = |a: &PyReadonlyArray2<'_, f64>| -> Vec<[f64; 2]> {
            a.as_array().rows().into_iter().map(|r| [r[0], r[1]]).collect()
        };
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
        if let Some(i) = phase.iter().position(|&p| p as usize >= phases.len()) {
            return Err(input_error(format!("phase[{i}]: {} is not an index into phases", phase[i])));
        }
        let params = params_from_dict(&params, phases.len())?;
        let particles = Particles::new(pairs(&position), pairs(&velocity), kinds, phase, &phases);
        let domain = [domain_m.0, domain_m.1, domain_m.2, domain_m.3];
        let inner = py
            .detach(|| mps_core::Simulation::new(particles, phases, spacing_m, params, domain))
            .map_err(CoreError)?;
        Ok(Self { inner })
    }

    /// Advance by `steps` steps or until `until_s`; releases the GIL.
    #[pyo3(signature = (steps=None, until_s=None))]
    fn advance<'py>(&mut self, py: Python<'py>, steps: Option<u64>, until_s: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
        let how = match (steps, until_s) {
            (Some(n), None) => Advance::Steps(n),
            (None, Some(t)) if t.is_finite() => Advance::Until(t),
            _ => return Err(input_error("advance: give exactly one of steps or until_s (finite)")),
        };
        let info = py.detach(|| self.inner.advance(how)).map_err(CoreError)?;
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
    #[pyo3(signature = (harmonics, center_m=(0.0, 0.0), ramp_s=0.0, table=None))]
    fn set_motion(
        &mut self,
        harmonics: Vec<(String, f64, f64, f64)>,
        center_m: (f64, f64),
        ramp_s: f64,
        table: Option<Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let motion = tank_motion(harmonics, center_m, ramp_s, table)?;
        self.inner.set_motion(motion).map_err(|e| CoreError(e).into())
    }

    /// Put back a checkpointed state of the same scene (see `_core.pyi`).
    fn restore_state(
        &mut self,
        position: PyReadonlyArray2<'_, f64>,
        velocity: PyReadonlyArray2<'_, f64>,
        pressure: PyReadonlyArray1<'_, f64>,
        time_s: f64,
        steps: u64,
    ) -> PyResult<()> {
        let pairs = |a: &PyReadonlyArray2<'_, f64>| -> PyResult<Vec<[f64; 2]>> {
            if a.shape()[1] != 2 {
                return Err(input_error("restore_state: position and velocity must be (N, 2)"));
            }
            Ok(a.as_array().rows().into_iter().map(|r| [r[0], r[1]]).collect())
        };
        let (x, u) = (pairs(&position)?, pairs(&velocity)?);
        let p = pressure.as_array().to_vec();
        self.inner.restore_state(&x, &u, &p, time_s, steps).map_err(|e| CoreError(e).into())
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
        vector_view(&slf, |p| &p.position)
    }

    /// (N, 2) velocities, m/s (live read-only view).
    #[getter]
    fn velocity<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        vector_view(&slf, |p| &p.velocity)
    }

    /// (N,) gauge pressure, Pa (live read-only view).
    #[getter]
    fn pressure<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        column_view(&slf, |p| &p.pressure)
    }

    /// (N,) particle number density (live read-only view).
    #[getter]
    fn number_density<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        column_view(&slf, |p| &p.number_density)
    }

    /// (N,) phase index (live read-only view).
    #[getter]
    fn phase<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u32>>> {
        column_view(&slf, |p| &p.phase)
    }

    /// (N,) stable particle id (live read-only view).
    #[getter]
    fn particle_id<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u64>>> {
        column_view(&slf, |p| &p.particle_id)
    }

    /// (N,) free-surface flag (live read-only view).
    #[getter]
    fn free_surface<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        column_view(&slf, |p| &p.free_surface)
    }

    /// (N,) density used by the PPE, kg/m^3 (live read-only view).
    #[getter]
    fn density<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        column_view(&slf, |p| &p.density)
    }

    /// (N,) kind codes FLUID / WALL / DUMMY_WALL (live read-only view).
    #[getter]
    fn kind<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        // SAFETY: ParticleKind is repr(u8), so the column reads as a valid [u8].
        column_view(&slf, |p| unsafe { std::slice::from_raw_parts(p.kind.as_ptr().cast::<u8>(), p.kind.len()) })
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

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("FLUID", ParticleKind::Fluid as u8)?;
    m.add("WALL", ParticleKind::Wall as u8)?;
    m.add("DUMMY_WALL", ParticleKind::DummyWall as u8)?;
    m.add("SloshError", py.get_type::<SloshError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("DivergedError", py.get_type::<DivergedError>())?;
    m.add_class::<Simulation>()?;
    m.add_function(wrap_pyfunction!(build_tank, m)?)?;
    m.add_function(wrap_pyfunction!(default_params, m)?)?;
    m.add_function(wrap_pyfunction!(tank_kinematics_history, m)?)?;
    Ok(())
}
