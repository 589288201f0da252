//! The per-step work buffers of a simulation, and the copy of the state a
//! failed step is put back to.

use crate::params::SimulationParams;
use crate::particles::Particles;
use crate::pressure::DivergenceRelaxation;

/// Per-step work buffers, sized once.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// A per-particle vector: acceleration or velocity change.
    pub delta: Vec<[f64; 2]>,
    /// A per-particle scalar: the densities of phase 1b before they are swapped
    /// into the store (leaving the old ones here), the PPE source, then
    /// interpolated pressures.
    pub source: Vec<f64>,
    /// Surface-tension acceleration, m/s^2; empty where surface tension is
    /// off, which the parameters fix for the simulation's life.
    pub surface: Vec<[f64; 2]>,
    /// Young-Laplace pressure sigma kappa of each free-surface fluid
    /// particle, Pa, added to its Dirichlet pressure; empty where tension at
    /// the free surface is off.
    pub capillary: Vec<f64>,
    /// Outward normal of the liquid's edge at each free-surface fluid
    /// particle, zero elsewhere; empty where tension at the free surface is
    /// off.
    pub surface_normal: Vec<[f64; 2]>,
    /// Concentration gradient, interface normal and nearness to the free
    /// surface of each particle; empty where particle shifting is off.
    pub concentration: Vec<crate::models::particle_shifting::Concentration>,
    /// Magnitude of the previous pressure's gradient at each free-surface
    /// fluid particle, Pa/m, zero elsewhere: the gradient its Dirichlet head
    /// is taken along; empty unless that head is
    /// [`crate::pressure::SurfaceHead::PressureGradient`].
    pub head_gradient: Vec<f64>,
    /// Each PPE particle's divergence error, 1/s: the share 1 - gamma of the
    /// divergence of u* less the density relaxation's target; empty where
    /// [`crate::pressure::DivergenceRelaxation`] is off.
    pub divergence_error: Vec<f64>,
    saved_position: Vec<[f64; 2]>,
    saved_velocity: Vec<[f64; 2]>,
    saved_pressure: Vec<f64>,
    /// Index of the particle that failed the last state check.
    pub offender: Option<usize>,
}

impl Scratch {
    pub(super) fn new(n: usize, params: &SimulationParams) -> Self {
        let surface_tension = params.surface_tension.as_ref();
        let free_surface_tension = surface_tension.is_some_and(|st| st.free_surface_tension.is_some());
        Self {
            delta: vec![[0.0; 2]; n],
            source: vec![0.0; n],
            surface: if surface_tension.is_some() { vec![[0.0; 2]; n] } else { Vec::new() },
            capillary: if free_surface_tension { vec![0.0; n] } else { Vec::new() },
            surface_normal: if free_surface_tension { vec![[0.0; 2]; n] } else { Vec::new() },
            concentration: if params.particle_shifting.is_some() { vec![Default::default(); n] } else { Vec::new() },
            head_gradient: if params.ppe.free_surface_head == crate::pressure::SurfaceHead::PressureGradient {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            divergence_error: if params.ppe.divergence_relaxation != DivergenceRelaxation::Off { vec![0.0; n] } else { Vec::new() },
            saved_position: vec![[0.0; 2]; n],
            saved_velocity: vec![[0.0; 2]; n],
            saved_pressure: vec![0.0; n],
            offender: None,
        }
    }

    pub fn save(&mut self, p: &Particles) {
        self.saved_position.copy_from_slice(&p.position);
        self.saved_velocity.copy_from_slice(&p.velocity);
        self.saved_pressure.copy_from_slice(&p.pressure);
        self.offender = None;
    }

    pub fn restore(&self, p: &mut Particles) {
        p.position.copy_from_slice(&self.saved_position);
        p.velocity.copy_from_slice(&self.saved_velocity);
        p.pressure.copy_from_slice(&self.saved_pressure);
    }
}
