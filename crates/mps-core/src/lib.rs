//! `mps-core`: a 2-D multiphase moving particle semi-implicit (MPS) solver
//! for layered-liquid sloshing, after Wen, Zhao & Wan, "Numerical simulations
//! of multi-layer-liquid sloshing by multiphase MPS method", J. Hydrodynamics
//! (2021). Equation numbers in the doc comments refer to that paper.
//!
//! The layout follows the method: the particle store ([`particles`]), its
//! neighbour search ([`neighbours`]) and the tank that fills it ([`tank`]);
//! the MPS operators and their reference values ([`operators`], with the
//! [`kernel`]); one module per physical model of section 1 ([`models`]); the
//! pressure Poisson equation and the linear algebra that solves it
//! ([`pressure`]); the tank's motion ([`motion`]); and the simulation that
//! steps them in time ([`simulation`], with the step rule of [`timestep`]),
//! set by the parameters of [`params`], whose [`params::settings`] are the
//! names a front end gives them.

pub mod error;
pub mod kernel;
pub mod loads;
pub mod models;
pub mod motion;
pub mod neighbours;
pub mod operators;
pub mod params;
pub mod particles;
pub mod pressure;
pub mod simulation;
pub mod strength;
pub mod tank;
pub mod timestep;

pub use error::{Divergence, MpsError};
pub use params::SimulationParams;
pub use particles::{ParticleKind, Particles, Phase};
pub use simulation::{Advance, AdvanceInfo, SavedState, Simulation};
