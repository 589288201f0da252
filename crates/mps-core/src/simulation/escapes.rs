//! The fluid particles that leave the tank. Under
//! [`crate::params::EscapePolicy::Stop`] the first one out fails its step;
//! under [`crate::params::EscapePolicy::Remove`] each is taken out of the
//! flow ([`ParticleKind::Escaped`]: at rest where it left, without pressure,
//! in no neighbour list once the list is next built), until more have left
//! than the limit allows. The count removed is the store's: its particles of
//! that kind.

use crate::error::Divergence;
use crate::neighbours::NeighbourList;
use crate::particles::{ParticleKind, Particles};

/// Answers the fluid particles outside `domain` = [x0, x1, y0, y1], m, the
/// first of them `first`, under the most particles a run may lose, `limit`:
/// fails with [`Divergence::LeftDomain`] where none may leave (`None`), with
/// [`Divergence::Escaped`] where the count would pass the limit (changing
/// nothing), and otherwise takes them out of the flow, invalidating
/// `neighbours`, which still holds them.
pub(crate) fn remove_outside(
    particles: &mut Particles,
    neighbours: &mut NeighbourList,
    domain: [f64; 4],
    first: usize,
    limit: Option<usize>,
) -> Result<(), Divergence> {
    let Some(limit) = limit else { return Err(Divergence::LeftDomain) };
    let out: Vec<usize> = (first..particles.len()).filter(|&i| outside(particles, i, domain)).collect();
    let count = escaped_count(&particles.kind) + out.len();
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
    neighbours.invalidate();
    Ok(())
}

/// The fluid particles removed from the flow.
pub(crate) fn escaped_count(kind: &[ParticleKind]) -> usize {
    kind.iter().filter(|&&k| k == ParticleKind::Escaped).count()
}

/// Whether particle `i` is fluid in the flow outside `domain` = [x0, x1, y0, y1], m.
pub(crate) fn outside(particles: &Particles, i: usize, domain: [f64; 4]) -> bool {
    let x = particles.position[i];
    particles.kind[i] == ParticleKind::Fluid && !(x[0] >= domain[0] && x[0] <= domain[1] && x[1] >= domain[2] && x[1] <= domain[3])
}
