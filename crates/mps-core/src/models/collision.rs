//! The multiphase collision model, eqs. (23)-(24) of Wen, Zhao & Wan (2021)
//! after Shakibaeinia & Jin (2012): particles closer than a threshold
//! exchange normal momentum like spheres of unequal mass.

use crate::particles::{ParticleKind, Particles};

/// Parameters of the collision model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionParams {
    /// Collision distance as a ratio of the spacing l0 ("alpha" of section
    /// 1.10, not the free-surface alpha). 0.5 l0, the distance of Koshizuka &
    /// Oka (1996): pairs that close are already far from the lattice.
    pub distance: f64,
    /// Collision ratio epsilon of eqs. (23)-(24); 0.5 as in the paper.
    pub epsilon: f64,
}

impl Default for CollisionParams {
    fn default() -> Self {
        Self { distance: 0.5, epsilon: 0.5 }
    }
}

/// Velocity change of fluid particle `i` from all its colliding neighbours,
/// eq. (23) summed over pairs, the pairs closer than `distance` at the
/// positions `lead` seconds on (x + lead u; 0 tests them where they are). Each pair's exchange uses the velocities
/// before any collision, so the sum over both partners of rho * du is exactly
/// zero: momentum is conserved pairwise. A wall neighbour is infinitely
/// heavy and moves with its velocity. Reads the positions, velocities,
/// densities and kinds of `particles`.
#[inline]
pub fn velocity_change(i: usize, nbr: &[u32], particles: &Particles, distance: f64, epsilon: f64, lead: f64) -> [f64; 2] {
    let Particles { position, velocity, density, kind, .. } = particles;
    // Pairs are tested where the particles will be `lead` seconds on: x + lead u.
    let ahead = |k: usize| [position[k][0] + lead * velocity[k][0], position[k][1] + lead * velocity[k][1]];
    let (xi, u, rho_i) = (ahead(i), velocity[i], density[i]);
    let d2 = distance * distance;
    let mut du = [0.0; 2];
    for &j in nbr {
        let j = j as usize;
        let xj = ahead(j);
        let (dx, dy) = (xj[0] - xi[0], xj[1] - xi[1]);
        let r2 = dx * dx + dy * dy;
        if r2 >= d2 || r2 == 0.0 {
            continue;
        }
        let r = r2.sqrt();
        let (nx, ny) = (dx / r, dy / r);
        let approach = (u[0] - velocity[j][0]) * nx + (u[1] - velocity[j][1]) * ny;
        if approach <= 0.0 {
            continue;
        }
        // (1 / rho_i) (1 + eps) rho_i rho_j / (rho_i + rho_j) = (1 + eps) rho_j / (rho_i + rho_j).
        let share = if kind[j] == ParticleKind::Fluid { density[j] / (rho_i + density[j]) } else { 1.0 };
        let c = (1.0 + epsilon) * share * approach;
        du[0] -= c * nx;
        du[1] -= c * ny;
    }
    du
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn conserves_momentum_pairwise(
            ux in -2.0f64..2.0, uy in -2.0f64..2.0, vx in -2.0f64..2.0, vy in -2.0f64..2.0,
            dx in -0.4f64..0.4, dy in -0.4f64..0.4, rho_b in 500.0f64..2000.0,
        ) {
            prop_assume!(dx * dx + dy * dy > 1e-6);
            let mut particles = Particles::at_rest(vec![[0.0, 0.0], [dx, dy]], vec![ParticleKind::Fluid; 2], vec![0; 2]);
            particles.velocity = vec![[ux, uy], [vx, vy]];
            particles.density = vec![1000.0, rho_b];
            let da = velocity_change(0, &[1], &particles, 1.0, 0.5, 0.0);
            let db = velocity_change(1, &[0], &particles, 1.0, 0.5, 0.0);
            let density = &particles.density;
            for d in 0..2 {
                prop_assert!((density[0] * da[d] + density[1] * db[d]).abs() < 1e-9);
            }
            // The normal relative velocity after collision is -epsilon times before, if approaching.
            let r = (dx * dx + dy * dy).sqrt();
            let n = [dx / r, dy / r];
            let before = (ux - vx) * n[0] + (uy - vy) * n[1];
            let after = (ux + da[0] - vx - db[0]) * n[0] + (uy + da[1] - vy - db[1]) * n[1];
            if before > 0.0 {
                prop_assert!((after + 0.5 * before).abs() < 1e-9);
            } else {
                prop_assert!(after == before);
            }
        }
    }
}
