//! Every model switch and parameter of a simulation, with defaults, and
//! their names as a front end sets them ([`settings`]).

pub mod settings;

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
use crate::timestep::TimeStepRule;
use serde::{Deserialize, Serialize};
pub use settings::Settings;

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
    /// What a fluid particle leaving the tank does to the run.
    pub escaped: EscapePolicy,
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
            escaped: EscapePolicy::Stop,
            threads: 0,
        }
    }
}

/// The positions at which a step's projection (number density, free
/// surface, source, PPE and pressure gradient) is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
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

/// What a fluid particle that leaves the tank's interior (a step takes it
/// past a wall, or through one) does to the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EscapePolicy {
    /// The step fails: the run stops on the first particle out.
    Stop,
    /// The particle is removed from the flow at the end of the step
    /// ([`crate::particles::ParticleKind::Escaped`]); the step fails only
    /// once more than `limit` particles have been removed.
    Remove {
        /// The most particles removed before a step fails.
        limit: EscapeLimit,
    },
}

impl EscapePolicy {
    /// The most fluid particles a run of a scene of `fluid` fluid particles
    /// may lose; `None` where the first one out fails its step.
    pub fn limit(self, fluid: usize) -> Option<usize> {
        match self {
            Self::Stop => None,
            Self::Remove { limit } => Some(limit.count(fluid)),
        }
    }
}

/// The most fluid particles [`EscapePolicy::Remove`] takes out of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EscapeLimit {
    /// [`EscapeLimit::DEFAULT_SHARE`] of the scene's fluid particles,
    /// rounded up: at least one in any scene with fluid.
    Share,
    /// A count of particles.
    Count(usize),
}

impl EscapeLimit {
    /// The default limit's share of the fluid particles: 0.1%, a loss of
    /// volume well inside the drift a run warns of (1%).
    pub const DEFAULT_SHARE: f64 = 1e-3;

    /// The limit for a scene of `fluid` fluid particles.
    pub fn count(self, fluid: usize) -> usize {
        match self {
            Self::Share => (Self::DEFAULT_SHARE * fluid as f64).ceil() as usize,
            Self::Count(n) => n,
        }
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

    /// Checks every parameter in force; the error names the first bad one by
    /// its setting ([`Settings::validate`]).
    pub fn validate(&self) -> Result<(), MpsError> {
        Settings::from(self).validate()
    }
}
