//! Every model switch and parameter of a simulation, with defaults.

use crate::error::MpsError;
use crate::models::collision::CollisionParams;
use crate::models::free_surface::FreeSurfaceParams;
use crate::models::particle_shifting::ParticleShifting;
use crate::models::pressure_gradient::{ContactRepulsion, PressureGradientModel};
use crate::models::surface_tension::SurfaceTensionParams;
use crate::models::viscosity::ViscosityMean;
use crate::models::xsph::VelocitySmoothing;
use crate::operators::Radii;
use crate::pressure::PpeParams;
use crate::strength::Strength;
use crate::timestep::TimeStepRule;

/// Parameters of a simulation. A model set to `None` is off and costs nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationParams {
    /// Gravity in the inertial frame, m/s^2 (the tank frame's at rest; a
    /// rolling tank sees it rotated, see [`crate::motion::frame`]).
    pub gravity: [f64; 2],
    /// Interaction radii, ratios of the spacing.
    pub radii: Radii,
    /// Extra reach of the neighbour list beyond the largest radius, ratio of
    /// the spacing. The list is kept across steps until some particle has
    /// moved half the skin from where it was built, and rebuilt then; what a
    /// step computes does not depend on the skin, only its cost does. 0.2 l0:
    /// at the few hundredths of a spacing a sloshing particle moves per step
    /// the list lasts several steps, while the list, whose every pair each
    /// sum tests, holds only (3.3 / 3.1)^2 - 1, about 13%, more pairs than
    /// one without skin at the default radii.
    pub neighbour_skin: f64,
    /// Free-surface thresholds, eqs. (11)-(12).
    pub free_surface: FreeSurfaceParams,
    /// Pressure solve, eq. (9).
    pub ppe: PpeParams,
    /// Viscosity, eqs. (15)-(16); `None` for inviscid.
    pub viscosity: Option<ViscosityMean>,
    /// Collision model, eqs. (23)-(24); `None` for off.
    pub collision: Option<CollisionParams>,
    /// Density smoothing near phase interfaces, eq. (14). It acts only where
    /// a particle has neighbours of another phase, and not at all in a
    /// single-phase scene.
    pub density_smoothing: bool,
    /// Interfacial tension, eqs. (17)-(22), and optionally the tension of
    /// each liquid against air at the free surface; `None` for off.
    pub surface_tension: Option<SurfaceTensionParams>,
    /// XSPH velocity smoothing (Monaghan 1989) after the correction, the
    /// stabilisation of eq. (13) against row sliding of the lattice; `None`
    /// for off. See [`crate::models::xsph`].
    pub velocity_smoothing: Option<VelocitySmoothing>,
    /// Particle shifting (Lind et al. 2012) at the end of each step; `None`
    /// for off. See [`crate::models::particle_shifting`].
    pub particle_shifting: Option<ParticleShifting>,
    /// Pressure-gradient model of the correction: the corrected gradient
    /// with contact repulsion by default, eq. (13) as an option. See
    /// [`crate::models::pressure_gradient`] and docs/stabilisation.md.
    pub pressure_gradient: PressureGradientModel,
    /// Where the pressure projection reads the particles: at the predicted
    /// positions (the seed's order) or at the step's start. See
    /// [`ProjectionPositions`].
    pub projection_positions: ProjectionPositions,
    /// Time-step rule.
    pub time_step: TimeStepRule,
    /// Worker threads; 0 takes one per core.
    pub threads: usize,
}

impl Default for SimulationParams {
    fn default() -> Self {
        Self {
            gravity: [0.0, -9.81],
            radii: Radii::default(),
            neighbour_skin: 0.2,
            free_surface: FreeSurfaceParams::default(),
            ppe: PpeParams::default(),
            viscosity: Some(ViscosityMean::Harmonic),
            collision: Some(CollisionParams::default()),
            density_smoothing: true,
            surface_tension: None,
            velocity_smoothing: Some(VelocitySmoothing::default()),
            particle_shifting: None,
            pressure_gradient: PressureGradientModel::Corrected(ContactRepulsion::default()),
            projection_positions: ProjectionPositions::Predicted,
            time_step: TimeStepRule::default(),
            threads: 0,
        }
    }
}

/// The positions at which a step's projection (number density, free
/// surface, source, PPE and pressure gradient) is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProjectionPositions {
    /// At x* = x + dt u*, the order of section 1.4 (Koshizuka & Oka 1996):
    /// the restoring pressure of a displaced surface or interface is read
    /// where the step will put it, an implicit treatment of the gravity
    /// wave that damps it at a ratio of about omega dt / 2.
    Predicted,
    /// At the step's start x^n, the particles moved once by dt u^{n+1}
    /// after the correction (Cummins & Rudman 1999; Lind et al. 2012): a
    /// symplectic Euler step of the wave, which keeps its energy at any
    /// stable dt.
    Start,
}

fn require(ok: bool, field: &str, reason: &str) -> Result<(), MpsError> {
    if ok {
        Ok(())
    } else {
        Err(MpsError::InvalidInput(format!("{field}: {reason}")))
    }
}

impl SimulationParams {
    /// The largest radius of any model in force, ratio of the spacing: the
    /// radii of the operators, and the surface-tension radius where that
    /// model is on. The neighbour list holds every pair within it.
    pub fn interaction_radius(&self) -> f64 {
        self.surface_tension.as_ref().map_or(self.radii.max(), |st| st.radius.max(self.radii.max()))
    }

    /// Radius the neighbour list is built for: the interaction radius plus
    /// the skin, ratio of the spacing.
    pub fn neighbour_radius(&self) -> f64 {
        self.interaction_radius() + self.neighbour_skin
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<(), MpsError> {
        require(self.gravity.iter().all(|g| g.is_finite()), "gravity_m_s2", "must be finite")?;
        let r = &self.radii;
        for (name, v) in [("radius_number_density", r.number_density), ("radius_gradient", r.gradient), ("radius_laplacian", r.laplacian)] {
            require(v.is_finite() && v > 1.0, name, "must be a ratio of the spacing above 1")?;
        }
        require(self.neighbour_skin >= 0.0, "neighbour_skin", "must be >= 0")?;
        let fs = &self.free_surface;
        require(fs.beta1 > 0.0 && fs.beta1 <= fs.beta2 && fs.beta2 <= 1.0, "surface_beta1/surface_beta2", "need 0 < beta1 <= beta2 <= 1")?;
        require(fs.alpha > 0.0, "surface_alpha", "must be > 0")?;
        require((0.0..1.0).contains(&self.ppe.gamma), "gamma", "must be in [0, 1)")?;
        if let crate::pressure::DivergenceRelaxation::Time(theta) = self.ppe.divergence_relaxation {
            require(theta.is_finite() && theta > 0.0, "divergence_relaxation_time_s", "must be > 0 s, 0 for off, or auto")?;
        }
        if let Some(tau) = self.ppe.density_relaxation_time {
            require(tau.is_finite() && tau > 0.0, "density_relaxation_time_s", "must be > 0 s, or 0 for off")?;
        }
        require((0.0..=1.0).contains(&self.ppe.free_surface_depth), "free_surface_depth", "must be a ratio of the spacing in [0, 1]")?;
        require(self.ppe.rel_tolerance > 0.0 && self.ppe.rel_tolerance < 1.0, "ppe_rel_tolerance", "must be in (0, 1)")?;
        require(self.ppe.max_iterations > 0, "ppe_max_iterations", "must be > 0")?;
        if let Some(c) = &self.collision {
            require(c.distance > 0.0 && c.distance < 1.0, "collision_distance", "must be a ratio of the spacing in (0, 1)")?;
            require((0.0..=1.0).contains(&c.epsilon), "collision_epsilon", "must be in [0, 1]")?;
        }
        if let Some(st) = &self.surface_tension {
            require(st.radius > 1.0, "surface_tension_radius", "must be a ratio of the spacing above 1")?;
            require(st.pair_tension.len() == st.phases * st.phases, "interfacial_tension_n_m", "must be a P x P table for P phases")?;
            for a in 0..st.phases {
                for b in 0..st.phases {
                    let (s_ab, s_ba) = (st.pair_tension[a * st.phases + b], st.pair_tension[b * st.phases + a]);
                    require(
                        s_ab.is_finite() && s_ab >= 0.0 && s_ab == s_ba,
                        "interfacial_tension_n_m",
                        "must be symmetric, finite and >= 0",
                    )?;
                }
            }
            if let Some(sigma) = &st.free_surface_tension {
                require(sigma.len() == st.phases, "free_surface_tension_n_m", "needs one value per phase")?;
                require(sigma.iter().all(|s| s.is_finite() && *s >= 0.0), "free_surface_tension_n_m", "must be finite and >= 0")?;
            }
        }
        if let PressureGradientModel::Corrected(c) = &self.pressure_gradient {
            require(
                c.radius > 0.0 && c.radius <= self.radii.gradient,
                "pressure_repulsion_radius",
                "must be a ratio of the spacing in (0, radius_gradient]",
            )?;
            require(c.stiffness.is_finite() && c.stiffness >= 0.0, "pressure_repulsion_stiffness", "must be finite and >= 0")?;
            require((0.0..=1.0).contains(&c.head), "pressure_repulsion_head", "must be a share in [0, 1]")?;
        }
        match self.velocity_smoothing.map(|s| s.strength) {
            Some(Strength::PerStep(e)) => require((0.0..=0.5).contains(&e), "velocity_smoothing_epsilon", "must be in [0, 0.5]")?,
            Some(Strength::PerSecond(r)) => {
                require(r.is_finite() && r > 0.0, "velocity_smoothing_rate_per_s", "must be > 0, or 0 for off")?
            }
            None => {}
        }
        match self.particle_shifting.map(|s| s.coefficient) {
            Some(Strength::PerStep(a)) => require(a > 0.0 && a <= 1.0, "particle_shifting", "must be in (0, 1], or 0 for off")?,
            Some(Strength::PerSecond(r)) => require(r.is_finite() && r > 0.0, "particle_shifting_rate_per_s", "must be > 0, or 0 for off")?,
            None => {}
        }
        match self.time_step {
            TimeStepRule::Fixed(dt) => require(dt > 0.0 && dt.is_finite(), "dt_s", "must be > 0")?,
            TimeStepRule::Adaptive { courant, viscous_number, dt_max, acceleration_number } => {
                require(courant > 0.0 && courant <= 1.0, "courant", "must be in (0, 1]")?;
                if let Some(c_a) = acceleration_number {
                    require(c_a > 0.0 && c_a <= 1.0, "acceleration_number", "must be in (0, 1], or 0 for off")?;
                }
                require(viscous_number > 0.0, "viscous_number", "must be > 0")?;
                require(dt_max > 0.0 && dt_max.is_finite(), "dt_max_s", "must be > 0")?;
            }
        }
        Ok(())
    }
}
