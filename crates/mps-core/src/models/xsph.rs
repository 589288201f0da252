//! XSPH velocity smoothing after Monaghan (1989), "On the problem of
//! penetration in particle methods", J. Comput. Phys. 82, 1-15, eq. (2.4),
//! written with the MPS kernel and number density. Not a model of Wen, Zhao &
//! Wan (2021): a stabilisation of its pressure gradient eq. (13).
//!
//! Why it is needed: with eq. (13) every pair repels with a force of order
//! 2 rho g l0 in still water (P_i is replaced by the neighbourhood minimum).
//! Under that isotropic prestress the square start lattice is unstable to
//! rows sliding past each other (about 28 1/s in a 0.3 m tank at l0 = 0.01
//! m); row sliding changes neither the divergence nor the number density at
//! first order, so the PPE cannot restore it. Smoothing each velocity towards
//! its neighbours' mean damps exactly the mode that differs from particle to
//! particle. With eq. (13) it must act on every particle
//! ([`SmoothingScope::All`]), and then it damps every flow too.
//!
//! The default corrected gradient ([`crate::models::pressure_gradient`]) puts no
//! prestress on the bulk, which stays still unsmoothed. What is left is the
//! free surface, where the particles hold p = 0 and so feel no pressure
//! force from their neighbours along the surface: there the smoothing acts
//! alone ([`SmoothingScope::FreeSurface`]), and the bulk flow is untouched.

use crate::kernel::weighted_fluid_neighbours;
use crate::particles::Particles;
use crate::strength::Strength;
use serde::{Deserialize, Serialize};

/// The largest share a step may smooth, Monaghan's (1989) 0.5.
pub const MAX_EPSILON: f64 = 0.5;

/// Parameters of the velocity smoothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocitySmoothing {
    /// epsilon of Monaghan's XSPH: a share per step, dimensionless, or a
    /// rate per second that gives a step of length dt the share rate x dt
    /// (at most [`MAX_EPSILON`]; see [`crate::strength`]). Per step: In the
    /// alternating row-sliding mode on the square lattice (r_e = 2.1 l0) the
    /// rows above and below hold 64 % of n0, so a step removes 2 x 0.64 x
    /// epsilon of the mode; the per-step scheme's 0.2, at or below the 0.5
    /// Monaghan used, is the least that keeps the still tank still
    /// (docs/stabilisation.md, "XSPH's share per step"). On a smooth field
    /// the pass acts like a viscosity epsilon lambda / (2 D dt) (about 9e-3
    /// m^2/s at l0 = 0.01 m, dt = 0.8 ms), which vanishes on irrotational
    /// flow (grad^2 u = 0) but not near the free surface or in shear layers:
    /// set `None` to study its effect.
    pub strength: Strength,
    /// Which fluid particles are smoothed: the free surface by default (with
    /// the corrected gradient), every particle for eq. (13).
    pub scope: SmoothingScope,
}

/// The fluid particles the velocity smoothing acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingScope {
    /// Every fluid particle.
    All,
    /// Only the particles flagged free surface by eqs. (10)-(12).
    FreeSurface,
}

impl VelocitySmoothing {
    /// epsilon for a step of length `dt`, s.
    pub fn epsilon(&self, dt: f64) -> f64 {
        self.strength.per_step(dt).min(MAX_EPSILON)
    }
}

impl Default for VelocitySmoothing {
    fn default() -> Self {
        Self { strength: Strength::PerStep(0.2), scope: SmoothingScope::FreeSurface }
    }
}

/// Velocity change of fluid particle `i`:
/// `epsilon sum_j 2 rho_j / (rho_i + rho_j) (u_j - u_i) W(r_ij, r_e) / n0`
/// over its fluid neighbours within `re`. The density weight makes
/// `rho_i du_i` antisymmetric in the pair, so the smoothing conserves
/// momentum exactly (Monaghan's m_j / rho_ij in the MPS form). Walls are left
/// out, so that it adds no wall friction. Reads the positions, velocities,
/// densities and kinds of `particles`.
#[inline]
pub fn velocity_change(i: usize, nbr: &[u32], particles: &Particles, re: f64, n0: f64, epsilon: f64) -> [f64; 2] {
    let Particles { position, velocity, density, kind, .. } = particles;
    let (u, rho_i) = (velocity[i], density[i]);
    let mut du = [0.0; 2];
    for (j, w) in weighted_fluid_neighbours(position[i], nbr, position, kind, re) {
        let c = 2.0 * density[j] / (rho_i + density[j]) * w;
        du[0] += c * (velocity[j][0] - u[0]);
        du[1] += c * (velocity[j][1] - u[1]);
    }
    let s = epsilon / n0;
    [du[0] * s, du[1] * s]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleKind;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn conserves_momentum_and_keeps_a_uniform_velocity(
            ux in -2.0f64..2.0, uy in -2.0f64..2.0, vx in -2.0f64..2.0, vy in -2.0f64..2.0,
            dx in -0.02f64..0.02, dy in -0.02f64..0.02, rho_b in 500.0f64..2000.0,
        ) {
            let mut particles = Particles::at_rest(vec![[0.0, 0.0], [dx, dy]], vec![ParticleKind::Fluid; 2], vec![0; 2]);
            particles.density = vec![1000.0, rho_b];
            particles.velocity = vec![[ux, uy], [vx, vy]];
            let da = velocity_change(0, &[1], &particles, 0.021, 4.9, 0.1);
            let db = velocity_change(1, &[0], &particles, 0.021, 4.9, 0.1);
            let density = &particles.density;
            for d in 0..2 {
                prop_assert!((density[0] * da[d] + density[1] * db[d]).abs() < 1e-9);
            }
            let uniform = Particles { velocity: vec![[ux, uy]; 2], ..particles.clone() };
            let du = velocity_change(0, &[1], &uniform, 0.021, 4.9, 0.1);
            prop_assert!(du == [0.0, 0.0]);
        }
    }
}
