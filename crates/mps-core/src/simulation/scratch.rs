//! The per-step work buffers of a simulation, and the copy of the state a
//! failed step is put back to. The optional models keep their own state
//! (see [`super::Simulation`]).

use crate::particles::{ParticleKind, Particles};

/// Per-step work buffers, sized once.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// A per-particle vector: acceleration, velocity change or shift.
    pub delta: Vec<[f64; 2]>,
    /// A per-particle scalar: the densities of phase 1b before they are swapped
    /// into the store (leaving the old ones here), the PPE source, then
    /// interpolated pressures.
    pub source: Vec<f64>,
    saved_position: Vec<[f64; 2]>,
    saved_velocity: Vec<[f64; 2]>,
    saved_pressure: Vec<f64>,
    /// The kinds: a particle removed from the flow within a failed step is put back in it.
    saved_kind: Vec<ParticleKind>,
    /// Index of the particle that failed the last state check.
    pub offender: Option<usize>,
}

impl Scratch {
    pub(super) fn new(n: usize) -> Self {
        Self {
            delta: vec![[0.0; 2]; n],
            source: vec![0.0; n],
            saved_position: vec![[0.0; 2]; n],
            saved_velocity: vec![[0.0; 2]; n],
            saved_pressure: vec![0.0; n],
            saved_kind: vec![ParticleKind::Fluid; n],
            offender: None,
        }
    }

    pub fn save(&mut self, particles: &Particles) {
        self.saved_position.copy_from_slice(&particles.position);
        self.saved_velocity.copy_from_slice(&particles.velocity);
        self.saved_pressure.copy_from_slice(&particles.pressure);
        self.saved_kind.copy_from_slice(&particles.kind);
        self.offender = None;
    }

    /// Puts the saved state back; true where that changed a kind (a particle
    /// removed from the flow since the save is back in it).
    pub fn restore(&self, particles: &mut Particles) -> bool {
        particles.position.copy_from_slice(&self.saved_position);
        particles.velocity.copy_from_slice(&self.saved_velocity);
        particles.pressure.copy_from_slice(&self.saved_pressure);
        let changed = particles.kind != self.saved_kind;
        particles.kind.copy_from_slice(&self.saved_kind);
        changed
    }
}
