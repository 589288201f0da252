//! The fluid particles that leave the tank. Under
//! [`EscapePolicy::Stop`] the first one out fails its step; under
//! [`EscapePolicy::Remove`] each is taken out of the flow
//! ([`ParticleKind::Escaped`]: at rest where it left, without pressure, in
//! no neighbour list once the list is next built), until more have left
//! than the limit allows.

use crate::error::Divergence;
use crate::neighbours::NeighbourList;
use crate::params::EscapePolicy;
use crate::particles::{ParticleKind, Particles};

/// The particles removed so far and the most a run may lose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Escapes {
    /// Fluid particles removed from the flow.
    pub count: usize,
    /// The most particles the run may lose; `None` where the first one out
    /// fails its step.
    pub limit: Option<usize>,
}

impl Escapes {
    /// None removed yet, under `policy` in a scene of `fluid` fluid particles.
    pub fn new(policy: EscapePolicy, fluid: usize) -> Self {
        let limit = match policy {
            EscapePolicy::Stop => None,
            EscapePolicy::Remove { limit } => Some(limit.count(fluid)),
        };
        Self { count: 0, limit }
    }

    /// Answers the fluid particles outside `domain` = [x0, x1, y0, y1], m, the
    /// first of them `first`: fails with [`Divergence::LeftDomain`] where
    /// none may leave, with [`Divergence::Escaped`] where the count would pass
    /// the limit (changing nothing), and otherwise takes them out of the flow,
    /// invalidating `neighbours`, which still holds them.
    pub fn remove_outside(
        &mut self,
        particles: &mut Particles,
        neighbours: &mut NeighbourList,
        domain: [f64; 4],
        first: usize,
    ) -> Result<(), Divergence> {
        let Some(limit) = self.limit else { return Err(Divergence::LeftDomain) };
        let out: Vec<usize> = (first..particles.len()).filter(|&i| outside(particles, i, domain)).collect();
        let count = self.count + out.len();
        if count > limit {
            return Err(Divergence::Escaped { count, limit });
        }
        for i in out {
            particles.kind[i] = ParticleKind::Escaped;
            particles.velocity[i] = [0.0; 2];
            particles.pressure[i] = 0.0;
            particles.number_density[i] = 0.0;
            particles.free_surface[i] = false;
        }
        self.count = count;
        neighbours.invalidate();
        Ok(())
    }
}

/// Whether particle `i` is fluid in the flow outside `domain` = [x0, x1, y0, y1], m.
pub(crate) fn outside(particles: &Particles, i: usize, domain: [f64; 4]) -> bool {
    let x = particles.position[i];
    particles.kind[i] == ParticleKind::Fluid && !(x[0] >= domain[0] && x[0] <= domain[1] && x[1] >= domain[2] && x[1] <= domain[3])
}
