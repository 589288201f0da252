//! The physical models of section 1 of Wen, Zhao & Wan (2021), one module
//! each, and the stabilisers beyond the paper (docs/stabilisation.md).

pub mod collision;
pub mod density_smoothing;
pub mod free_surface;
pub mod particle_shifting;
pub mod pressure_gradient;
pub mod surface_tension;
pub mod viscosity;
pub mod xsph;
