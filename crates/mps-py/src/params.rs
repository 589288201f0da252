//! The model parameters between a Python dict and `SimulationParams`.

use mps_core::models::collision::CollisionParams;
use mps_core::models::particle_shifting::ParticleShifting;
use mps_core::models::pressure_gradient::{ContactRepulsion, PressureGradientModel};
use mps_core::models::surface_tension::SurfaceTensionParams;
use mps_core::models::viscosity::ViscosityMean;
use mps_core::models::xsph::{SmoothingScope, VelocitySmoothing};
use mps_core::params::ProjectionPositions;
use mps_core::pressure::{DensityWeighting, DivergenceRelaxation, PpePreconditioner, SurfaceHead};
use mps_core::strength::Strength;
use mps_core::timestep::TimeStepRule;
use mps_core::SimulationParams;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{input_error, CoreError};

/// The model parameters as a dict, keys with units in their names.
pub(crate) fn params_to_dict<'py>(py: Python<'py>, p: &SimulationParams) -> PyResult<Bound<'py, PyDict>> {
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
            SurfaceHead::Uniform => "uniform",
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
    let table: Vec<Vec<f64>> =
        p.surface_tension.as_ref().map_or_else(Vec::new, |s| s.pair_tension.chunks(s.phases).map(<[f64]>::to_vec).collect());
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
        TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number } => {
            (0.0, courant, viscous_number, dt_max, acceleration_number)
        }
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
pub(crate) const DEFAULT_SURFACE_TENSION_RADIUS: f64 = 3.1;

/// Parameters from a dict for a scene of `phases` phases; every key optional,
/// unknown keys rejected.
pub(crate) fn params_from_dict(d: &Bound<'_, PyDict>, phases: usize) -> PyResult<SimulationParams> {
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
                    Ok(other) => {
                        return Err(input_error(format!("params.divergence_relaxation_time_s: '{other}' is not auto or a time in s")))
                    }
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
                    "uniform" => SurfaceHead::Uniform,
                    other => {
                        return Err(input_error(format!(
                            "params.free_surface_head: '{other}' is not body_force, pressure_gradient or uniform"
                        )))
                    }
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
                    other => {
                        return Err(input_error(format!("params.velocity_smoothing_scope: '{other}' is not auto, all or free_surface")))
                    }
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
                    return Err(input_error(format!(
                        "params.interfacial_tension_n_m: needs a {phases} x {phases} table, one row per phase"
                    )));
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
        (true, true) => {
            Err(input_error(format!("params.{rate_key}: set {share_key} (a share per step) or {rate_key} (a rate per second), not both")))
        }
        (_, true) => Ok(Some(Strength::PerSecond(rate))),
        (true, false) => Ok(Some(Strength::PerStep(share))),
        (false, false) => Ok(None),
    };
    let epsilon = match smoothing_epsilon {
        Some(e) => e,
        None if smoothing_rate != 0.0 => 0.0,
        None => VelocitySmoothing::default().strength.value(),
    };
    p.velocity_smoothing = strength("velocity_smoothing_epsilon", "velocity_smoothing_rate_per_s", epsilon, smoothing_rate)?
        .map(|strength| VelocitySmoothing { strength, scope });
    p.particle_shifting = strength("particle_shifting", "particle_shifting_rate_per_s", shifting, shifting_rate)?
        .map(|coefficient| ParticleShifting { coefficient });
    if free_surface_tension.is_some() && !surface_tension_on {
        return Err(input_error("params.free_surface_tension_n_m: tension at the free surface needs surface_tension on"));
    }
    p.surface_tension =
        surface_tension_on.then(|| SurfaceTensionParams { radius: surface_tension_radius, pair_tension, phases, free_surface_tension });
    p.time_step = if dt > 0.0 {
        TimeStepRule::Fixed(dt)
    } else {
        TimeStepRule::Adaptive {
            courant,
            viscous_number,
            dt_max,
            acceleration_number: (acceleration_number != 0.0).then_some(acceleration_number),
        }
    };
    p.validate().map_err(CoreError)?;
    Ok(p)
}

/// Every model parameter with its default value.
#[pyfunction]
pub(crate) fn default_params(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    params_to_dict(py, &SimulationParams::default())
}
