//! The parameters of a simulation as flat named settings: the one vocabulary
//! between a front end and the core. Each field's name is the key a front end
//! passes, the case file's own key where the case has one, and the words of
//! each choice are those of its enum's variants; nothing else names them. The
//! conversions to and from [`SimulationParams`] hold the core's reading of a
//! setting ("0 is off", "a step of 0 s is the adaptive rule"), and [`Settings::validate`]
//! its ranges, each error naming the setting from the field itself.

use serde::{Deserialize, Serialize};

use super::{EscapeLimit, EscapePolicy, ProjectionPositions, SimulationParams};
use crate::error::MpsError;
use crate::models::collision::CollisionParams;
use crate::models::free_surface::FreeSurfaceParams;
use crate::models::particle_shifting::ParticleShifting;
use crate::models::pressure_gradient::{ContactRepulsion, PressureGradientModel};
use crate::models::surface_tension::SurfaceTensionParams;
use crate::models::viscosity::ViscosityMean;
use crate::models::xsph::{SmoothingScope, VelocitySmoothing, MAX_EPSILON};
use crate::operators::Radii;
use crate::pressure::{DensityWeighting, DivergenceRelaxation, PpeParams, PpePreconditioner, SurfaceHead};
use crate::strength::Strength;
use crate::timestep::TimeStepRule;

/// Every parameter of [`SimulationParams`] by name, units in the names. A
/// setting left out takes its default ([`SimulationParams::default`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// [gx, gy], m/s^2.
    pub gravity_m_s2: Vec<f64>,
    pub radius_number_density: f64,
    pub radius_gradient: f64,
    pub radius_laplacian: f64,
    pub neighbour_skin: f64,
    pub gamma: f64,
    /// tau, s; 0 is off.
    pub density_relaxation_time_s: f64,
    /// theta, s, or `auto` (the lattice's response time); 0 is off.
    pub divergence_relaxation_time_s: TimeOrAuto,
    pub free_surface_depth: f64,
    pub free_surface_head: SurfaceHead,
    pub ppe_density: DensityWeighting,
    pub surface_alpha: f64,
    pub surface_beta1: f64,
    pub surface_beta2: f64,
    pub viscosity: bool,
    pub viscosity_mean: ViscosityMean,
    pub collision: bool,
    pub collision_distance: f64,
    pub collision_epsilon: f64,
    pub density_smoothing: bool,
    /// A share per step; left out, the default share unless a rate is set.
    #[serde(default)]
    pub velocity_smoothing_epsilon: Option<f64>,
    /// 1/s; 0 is off.
    pub velocity_smoothing_rate_per_s: f64,
    /// A, l0^2 per step; 0 is off.
    pub particle_shifting: f64,
    /// A, l0^2 per second; 0 is off.
    pub particle_shifting_rate_per_s: f64,
    pub velocity_smoothing_scope: ScopeOrAuto,
    pub pressure_gradient: GradientModel,
    pub pressure_repulsion_radius: f64,
    pub pressure_repulsion_stiffness: f64,
    pub pressure_repulsion_head: f64,
    pub surface_tension: bool,
    pub surface_tension_radius: f64,
    /// P x P, N/m, one row per phase; left empty, no tension between phases.
    pub interfacial_tension_n_m: Vec<Vec<f64>>,
    /// One per phase, N/m; empty or all zero is off.
    pub free_surface_tension_n_m: Vec<f64>,
    pub ppe_tolerance: f64,
    pub ppe_max_iterations: usize,
    pub ppe_preconditioner: PpePreconditioner,
    pub projection_positions: ProjectionPositions,
    /// s; 0 is the adaptive rule.
    pub dt_s: f64,
    pub courant: f64,
    pub viscous_number: f64,
    pub dt_max_s: f64,
    /// C_a; 0 floors the speed by the column's free fall instead.
    pub acceleration_number: f64,
    pub escaped: Escaped,
    /// The most particles `remove` takes out, or `auto`: 0.1% of the fluid.
    pub escaped_limit: CountOrAuto,
    /// 0 takes one per core.
    pub threads: usize,
}

/// The word `auto`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Auto {
    Auto,
}

/// A time, s, or `auto`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TimeOrAuto {
    Auto(Auto),
    Seconds(f64),
}

/// A count, or `auto`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CountOrAuto {
    Auto(Auto),
    Count(usize),
}

/// The [`EscapePolicy`]'s name; its limit is a setting of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Escaped {
    Stop,
    Remove,
}

/// A smoothing scope, or `auto`: the one the gradient model needs
/// ([`PressureGradientModel::smoothing_scope`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ScopeOrAuto {
    Auto(Auto),
    Scope(SmoothingScope),
}

/// The pressure-gradient model's name; its contact repulsion has settings of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GradientModel {
    Modified,
    Corrected,
}

impl Default for Settings {
    fn default() -> Self {
        Settings::from(&SimulationParams::default())
    }
}

impl From<&SimulationParams> for Settings {
    fn from(params: &SimulationParams) -> Self {
        let (default_courant, default_viscous_number, _) = TimeStepRule::DEFAULT_ADAPTIVE;
        let split = |s: Option<Strength>| match s {
            Some(Strength::PerStep(v)) => (v, 0.0),
            Some(Strength::PerSecond(v)) => (0.0, v),
            None => (0.0, 0.0),
        };
        let (epsilon, smoothing_rate) = split(params.velocity_smoothing.map(|v| v.strength));
        let (shifting, shifting_rate) = split(params.particle_shifting.map(|s| s.coefficient));
        let scope = params.velocity_smoothing.map_or(params.pressure_gradient.smoothing_scope(), |v| v.scope);
        let (pressure_gradient, contact) = match params.pressure_gradient {
            PressureGradientModel::Modified => (GradientModel::Modified, ContactRepulsion::default()),
            PressureGradientModel::Corrected(contact) => (GradientModel::Corrected, contact),
        };
        let collision = params.collision.unwrap_or_default();
        let tension = params.surface_tension.as_ref();
        let (dt_s, courant, viscous_number, dt_max_s, acceleration_number) = match params.time_step {
            TimeStepRule::Fixed(dt) => (dt, default_courant, default_viscous_number, dt, None),
            TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number } => {
                (0.0, courant, viscous_number, dt_max, acceleration_number)
            }
        };
        Settings {
            gravity_m_s2: params.gravity.to_vec(),
            radius_number_density: params.radii.number_density,
            radius_gradient: params.radii.gradient,
            radius_laplacian: params.radii.laplacian,
            neighbour_skin: params.neighbour_skin,
            gamma: params.ppe.gamma,
            density_relaxation_time_s: params.ppe.density_relaxation_time.unwrap_or(0.0),
            divergence_relaxation_time_s: match params.ppe.divergence_relaxation {
                DivergenceRelaxation::Off => TimeOrAuto::Seconds(0.0),
                DivergenceRelaxation::Time(theta) => TimeOrAuto::Seconds(theta),
                DivergenceRelaxation::Lattice => TimeOrAuto::Auto(Auto::Auto),
            },
            free_surface_depth: params.ppe.free_surface_depth,
            free_surface_head: params.ppe.free_surface_head,
            ppe_density: params.ppe.density_weighting,
            surface_alpha: params.free_surface.alpha,
            surface_beta1: params.free_surface.beta1,
            surface_beta2: params.free_surface.beta2,
            viscosity: params.viscosity.is_some(),
            viscosity_mean: params.viscosity.unwrap_or(ViscosityMean::Harmonic),
            collision: params.collision.is_some(),
            collision_distance: collision.distance,
            collision_epsilon: collision.epsilon,
            density_smoothing: params.density_smoothing,
            velocity_smoothing_epsilon: Some(epsilon),
            velocity_smoothing_rate_per_s: smoothing_rate,
            particle_shifting: shifting,
            particle_shifting_rate_per_s: shifting_rate,
            velocity_smoothing_scope: if scope == params.pressure_gradient.smoothing_scope() {
                ScopeOrAuto::Auto(Auto::Auto)
            } else {
                ScopeOrAuto::Scope(scope)
            },
            pressure_gradient,
            pressure_repulsion_radius: contact.radius,
            pressure_repulsion_stiffness: contact.stiffness,
            pressure_repulsion_head: contact.head,
            surface_tension: tension.is_some(),
            surface_tension_radius: tension.map_or(SurfaceTensionParams::DEFAULT_RADIUS, |s| s.radius),
            interfacial_tension_n_m: tension.map_or_else(Vec::new, |s| s.pair_tension.chunks(s.phases).map(<[f64]>::to_vec).collect()),
            free_surface_tension_n_m: tension.and_then(|s| s.free_surface_tension.clone()).unwrap_or_default(),
            ppe_tolerance: params.ppe.rel_tolerance,
            ppe_max_iterations: params.ppe.max_iterations,
            ppe_preconditioner: params.ppe.preconditioner,
            projection_positions: params.projection_positions,
            dt_s,
            courant,
            viscous_number,
            dt_max_s,
            acceleration_number: acceleration_number.unwrap_or(0.0),
            escaped: match params.escaped {
                EscapePolicy::Stop => Escaped::Stop,
                EscapePolicy::Remove { .. } => Escaped::Remove,
            },
            escaped_limit: match params.escaped {
                EscapePolicy::Remove { limit: EscapeLimit::Count(n) } => CountOrAuto::Count(n),
                EscapePolicy::Stop | EscapePolicy::Remove { limit: EscapeLimit::Share } => CountOrAuto::Auto(Auto::Auto),
            },
            threads: params.threads,
        }
    }
}

/// Fails with the setting's name, taken from the field, and the reason.
macro_rules! require {
    ($ok:expr, $settings:ident . $field:ident, $reason:expr) => {
        let ok: bool = $ok;
        if !ok {
            return Err(MpsError::InvalidInput(format!("{}: {}", stringify!($field), $reason)));
        }
    };
}

impl Settings {
    /// The simulation's parameters for a scene of `phases` phases; the error
    /// names the first bad setting.
    pub fn to_params(&self, phases: usize) -> Result<SimulationParams, MpsError> {
        self.validate()?;
        let s = self;
        require!(s.gravity_m_s2.len() == 2, s.gravity_m_s2, "needs two components [gx, gy]");
        let pair_tension = if s.interfacial_tension_n_m.is_empty() {
            vec![0.0; phases * phases]
        } else {
            let table = &s.interfacial_tension_n_m;
            require!(
                table.len() == phases && table.iter().all(|row| row.len() == phases),
                s.interfacial_tension_n_m,
                format!("needs a {phases} x {phases} table, one row per phase")
            );
            table.concat()
        };
        let sigma = &s.free_surface_tension_n_m;
        require!(sigma.is_empty() || sigma.len() == phases, s.free_surface_tension_n_m, format!("needs {phases} values, one per phase"));
        // All zeros is off: the model then costs nothing.
        let free_surface_tension = sigma.iter().any(|&v| v != 0.0).then(|| sigma.clone());
        require!(
            free_surface_tension.is_none() || s.surface_tension,
            s.free_surface_tension_n_m,
            "tension at the free surface needs surface_tension on"
        );
        let pressure_gradient = match s.pressure_gradient {
            GradientModel::Modified => PressureGradientModel::Modified,
            GradientModel::Corrected => PressureGradientModel::Corrected(ContactRepulsion {
                radius: s.pressure_repulsion_radius,
                stiffness: s.pressure_repulsion_stiffness,
                head: s.pressure_repulsion_head,
            }),
        };
        let scope = match s.velocity_smoothing_scope {
            ScopeOrAuto::Auto(_) => pressure_gradient.smoothing_scope(),
            ScopeOrAuto::Scope(scope) => scope,
        };
        let epsilon = match s.velocity_smoothing_epsilon {
            Some(e) => e,
            None if s.velocity_smoothing_rate_per_s != 0.0 => 0.0,
            None => VelocitySmoothing::default().strength.value(),
        };
        // A rate per second, where given, takes the place of the share per step.
        require!(
            epsilon == 0.0 || s.velocity_smoothing_rate_per_s == 0.0,
            s.velocity_smoothing_rate_per_s,
            "set velocity_smoothing_epsilon (a share per step) or this (a rate per second), not both"
        );
        require!(
            s.particle_shifting == 0.0 || s.particle_shifting_rate_per_s == 0.0,
            s.particle_shifting_rate_per_s,
            "set particle_shifting (a share per step) or this (a rate per second), not both"
        );
        Ok(SimulationParams {
            gravity: [s.gravity_m_s2[0], s.gravity_m_s2[1]],
            radii: Radii { number_density: s.radius_number_density, gradient: s.radius_gradient, laplacian: s.radius_laplacian },
            neighbour_skin: s.neighbour_skin,
            free_surface: FreeSurfaceParams { alpha: s.surface_alpha, beta1: s.surface_beta1, beta2: s.surface_beta2 },
            ppe: PpeParams {
                gamma: s.gamma,
                density_relaxation_time: (s.density_relaxation_time_s != 0.0).then_some(s.density_relaxation_time_s),
                divergence_relaxation: match s.divergence_relaxation_time_s {
                    TimeOrAuto::Auto(_) => DivergenceRelaxation::Lattice,
                    TimeOrAuto::Seconds(0.0) => DivergenceRelaxation::Off,
                    TimeOrAuto::Seconds(theta) => DivergenceRelaxation::Time(theta),
                },
                rel_tolerance: s.ppe_tolerance,
                max_iterations: s.ppe_max_iterations,
                preconditioner: s.ppe_preconditioner,
                free_surface_depth: s.free_surface_depth,
                free_surface_head: s.free_surface_head,
                density_weighting: s.ppe_density,
            },
            viscosity: s.viscosity.then_some(s.viscosity_mean),
            collision: s.collision.then_some(CollisionParams { distance: s.collision_distance, epsilon: s.collision_epsilon }),
            density_smoothing: s.density_smoothing,
            surface_tension: s.surface_tension.then_some(SurfaceTensionParams {
                radius: s.surface_tension_radius,
                pair_tension,
                phases,
                free_surface_tension,
            }),
            velocity_smoothing: strength(epsilon, s.velocity_smoothing_rate_per_s).map(|strength| VelocitySmoothing { strength, scope }),
            particle_shifting: strength(s.particle_shifting, s.particle_shifting_rate_per_s)
                .map(|coefficient| ParticleShifting { coefficient }),
            pressure_gradient,
            projection_positions: s.projection_positions,
            time_step: if s.dt_s > 0.0 {
                TimeStepRule::Fixed(s.dt_s)
            } else {
                TimeStepRule::Adaptive {
                    courant: s.courant,
                    viscous_number: s.viscous_number,
                    dt_max: s.dt_max_s,
                    acceleration_number: (s.acceleration_number != 0.0).then_some(s.acceleration_number),
                }
            },
            escaped: match s.escaped {
                Escaped::Stop => EscapePolicy::Stop,
                Escaped::Remove => EscapePolicy::Remove {
                    limit: match s.escaped_limit {
                        CountOrAuto::Auto(_) => EscapeLimit::Share,
                        CountOrAuto::Count(n) => EscapeLimit::Count(n),
                    },
                },
            },
            threads: s.threads,
        })
    }

    /// Checks the ranges of the settings in force (a model that is off is
    /// not read); the error names the first bad one.
    pub fn validate(&self) -> Result<(), MpsError> {
        let s = self;
        require!(s.gravity_m_s2.iter().all(|g| g.is_finite()), s.gravity_m_s2, "must be finite");
        require!(s.radius_number_density.is_finite() && s.radius_number_density > 1.0, s.radius_number_density, RATIO_ABOVE_1);
        require!(s.radius_gradient.is_finite() && s.radius_gradient > 1.0, s.radius_gradient, RATIO_ABOVE_1);
        require!(s.radius_laplacian.is_finite() && s.radius_laplacian > 1.0, s.radius_laplacian, RATIO_ABOVE_1);
        require!(s.neighbour_skin >= 0.0, s.neighbour_skin, "must be >= 0");
        require!(
            s.surface_beta1 > 0.0 && s.surface_beta1 <= s.surface_beta2 && s.surface_beta2 <= 1.0,
            s.surface_beta1,
            "needs 0 < surface_beta1 <= surface_beta2 <= 1"
        );
        require!(s.surface_alpha > 0.0, s.surface_alpha, "must be > 0");
        require!((0.0..1.0).contains(&s.gamma), s.gamma, "must be in [0, 1)");
        if let TimeOrAuto::Seconds(theta) = s.divergence_relaxation_time_s {
            require!(theta.is_finite() && theta >= 0.0, s.divergence_relaxation_time_s, "must be > 0 s, 0 for off, or auto");
        }
        let tau = s.density_relaxation_time_s;
        require!(tau.is_finite() && tau >= 0.0, s.density_relaxation_time_s, "must be > 0 s, or 0 for off");
        require!((0.0..=1.0).contains(&s.free_surface_depth), s.free_surface_depth, "must be a ratio of the spacing in [0, 1]");
        require!(s.ppe_tolerance > 0.0 && s.ppe_tolerance < 1.0, s.ppe_tolerance, "must be in (0, 1)");
        require!(s.ppe_max_iterations > 0, s.ppe_max_iterations, "must be > 0");
        if s.collision {
            require!(
                s.collision_distance > 0.0 && s.collision_distance < 1.0,
                s.collision_distance,
                "must be a ratio of the spacing in (0, 1)"
            );
            require!((0.0..=1.0).contains(&s.collision_epsilon), s.collision_epsilon, "must be in [0, 1]");
        }
        if s.surface_tension {
            require!(s.surface_tension_radius > 1.0, s.surface_tension_radius, RATIO_ABOVE_1);
            let table = &s.interfacial_tension_n_m;
            let symmetric = table.iter().enumerate().all(|(a, row)| {
                row.len() == table.len() && row.iter().enumerate().all(|(b, &s_ab)| s_ab.is_finite() && s_ab >= 0.0 && s_ab == table[b][a])
            });
            require!(symmetric, s.interfacial_tension_n_m, "must be a symmetric P x P table for P phases, finite and >= 0");
            let sigma = &s.free_surface_tension_n_m;
            require!(
                sigma.is_empty() || table.is_empty() || sigma.len() == table.len(),
                s.free_surface_tension_n_m,
                "needs one value per phase"
            );
            require!(sigma.iter().all(|v| v.is_finite() && *v >= 0.0), s.free_surface_tension_n_m, "must be finite and >= 0");
        }
        if s.pressure_gradient == GradientModel::Corrected {
            require!(
                s.pressure_repulsion_radius > 0.0 && s.pressure_repulsion_radius <= s.radius_gradient,
                s.pressure_repulsion_radius,
                "must be a ratio of the spacing in (0, radius_gradient]"
            );
            require!(
                s.pressure_repulsion_stiffness.is_finite() && s.pressure_repulsion_stiffness >= 0.0,
                s.pressure_repulsion_stiffness,
                "must be finite and >= 0"
            );
            require!((0.0..=1.0).contains(&s.pressure_repulsion_head), s.pressure_repulsion_head, "must be a share in [0, 1]");
        }
        if let Some(e) = s.velocity_smoothing_epsilon {
            require!((0.0..=MAX_EPSILON).contains(&e), s.velocity_smoothing_epsilon, "must be in [0, 0.5]");
        }
        let rate = s.velocity_smoothing_rate_per_s;
        require!(rate.is_finite() && rate >= 0.0, s.velocity_smoothing_rate_per_s, "must be > 0, or 0 for off");
        require!((0.0..=1.0).contains(&s.particle_shifting), s.particle_shifting, "must be in (0, 1], or 0 for off");
        let rate = s.particle_shifting_rate_per_s;
        require!(rate.is_finite() && rate >= 0.0, s.particle_shifting_rate_per_s, "must be > 0, or 0 for off");
        if s.dt_s > 0.0 {
            require!(s.dt_s.is_finite(), s.dt_s, "must be > 0");
        } else {
            require!(s.courant > 0.0 && s.courant <= 1.0, s.courant, "must be in (0, 1]");
            require!((0.0..=1.0).contains(&s.acceleration_number), s.acceleration_number, "must be in (0, 1], or 0 for off");
            require!(s.viscous_number > 0.0, s.viscous_number, "must be > 0");
            require!(s.dt_max_s > 0.0 && s.dt_max_s.is_finite(), s.dt_max_s, "must be > 0");
        }
        Ok(())
    }
}

const RATIO_ABOVE_1: &str = "must be a ratio of the spacing above 1";

/// A stabiliser's strength from its share per step and its rate per second,
/// at most one of them non-zero; `None` when both are 0 (off).
fn strength(share: f64, rate: f64) -> Option<Strength> {
    if rate != 0.0 {
        Some(Strength::PerSecond(rate))
    } else {
        (share != 0.0).then_some(Strength::PerStep(share))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_settings_give_the_default_parameters() {
        assert_eq!(Settings::default().to_params(1).unwrap(), SimulationParams::default());
    }

    #[test]
    fn a_rate_per_second_left_alone_replaces_the_default_share_per_step() {
        let settings = Settings { velocity_smoothing_epsilon: None, velocity_smoothing_rate_per_s: 100.0, ..Settings::default() };
        let smoothing = settings.to_params(1).unwrap().velocity_smoothing.unwrap();
        assert_eq!(smoothing.strength, Strength::PerSecond(100.0));
    }

    #[test]
    fn a_bad_setting_is_named_in_the_error() {
        let settings = Settings { ppe_tolerance: 2.0, ..Settings::default() };
        let MpsError::InvalidInput(message) = settings.to_params(1).unwrap_err() else { panic!("not an input error") };
        assert!(message.starts_with("ppe_tolerance:"), "{message}");
    }
}
