//! Density smoothing near phase interfaces, eq. (14) of Wen, Zhao & Wan
//! (2021) after Shakibaeinia & Jin (2012), and the density that wall
//! particles take from the liquid beside them.

use crate::kernel::{weight, weighted_fluid_neighbours};
use crate::particles::Particles;

/// Kernel-weighted sums over the fluid neighbours of `i` within `re`:
/// (sum of W rho_phase, sum of W, whether a neighbour is of a phase other
/// than `own`). Reads the positions, phases and kinds of `particles`.
#[inline]
fn fluid_density_sums(i: usize, nbr: &[u32], particles: &Particles, phase_density: &[f64], re: f64, own: u32) -> (f64, f64, bool) {
    let Particles { position, phase, kind, .. } = particles;
    let (mut sum, mut wsum, mut mixed) = (0.0, 0.0, false);
    for (j, w) in weighted_fluid_neighbours(position[i], nbr, position, kind, re) {
        mixed |= phase[j] != own;
        sum += w * phase_density[phase[j] as usize];
        wsum += w;
    }
    (sum, wsum, mixed)
}

/// Smoothed density of fluid particle `i`, eq. (14): the kernel-weighted
/// mean of the phase densities of `i` (weight W(0)) and of its fluid
/// neighbours within `re`. A particle with no neighbour of another phase
/// keeps its phase density exactly, so smoothing acts only at interfaces.
/// The phase densities (not the smoothed ones) enter the mean, so repeated
/// smoothing never spreads the interface over time. Reads the positions,
/// phases and kinds of `particles`, not their densities.
#[inline]
pub fn smoothed_density(i: usize, nbr: &[u32], particles: &Particles, phase_density: &[f64], re: f64) -> f64 {
    let own = particles.phase[i];
    let rho_i = phase_density[own as usize];
    let (sum, wsum, mixed) = fluid_density_sums(i, nbr, particles, phase_density, re, own);
    if mixed {
        let w0 = weight(0.0, re);
        (sum + w0 * rho_i) / (wsum + w0)
    } else {
        rho_i
    }
}

/// Density of a wall particle: the kernel-weighted mean phase density of the
/// fluid within `re`, so that a wall beside the upper layer of a stack takes
/// that layer's density in the PPE source and the hydrostatic closures.
/// `fallback` (the wall's own) when no fluid is near. Reads the positions,
/// phases and kinds of `particles`, not their densities.
#[inline]
pub fn wall_density(i: usize, nbr: &[u32], particles: &Particles, phase_density: &[f64], re: f64, fallback: f64) -> f64 {
    let (sum, wsum, _) = fluid_density_sums(i, nbr, particles, phase_density, re, particles.phase[i]);
    if wsum > 0.0 {
        sum / wsum
    } else {
        fallback
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleKind;

    #[test]
    fn smoothing_touches_only_interface_particles_and_stays_between_the_phases() {
        // Two rows of a lattice: phase 0 below (1000), phase 1 above (780).
        let (n, l0) = (12usize, 0.01);
        let position: Vec<[f64; 2]> = (0..n * 6).map(|k| [(k % n) as f64 * l0, (k / n) as f64 * l0]).collect();
        let phase: Vec<u32> = (0..n * 6).map(|k| u32::from(k / n >= 3)).collect();
        let particles = Particles::at_rest(position, vec![ParticleKind::Fluid; n * 6], phase);
        let phase = &particles.phase;
        let rho = [1000.0, 780.0];
        let re = 2.1 * l0;
        let all: Vec<u32> = (0..(n * 6) as u32).collect();
        for i in 0..n * 6 {
            let nbr: Vec<u32> = all.iter().copied().filter(|&j| j as usize != i).collect();
            let s = smoothed_density(i, &nbr, &particles, &rho, re);
            let row = i / n;
            if row == 0 || row == 5 {
                assert_eq!(s, rho[phase[i] as usize], "row {row} is two spacings from the interface");
            } else {
                assert!(s > 780.0 && s < 1000.0 && s != rho[phase[i] as usize]);
            }
        }
    }
}
