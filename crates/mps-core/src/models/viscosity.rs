//! Viscous acceleration by the Laplacian model with inter-particle
//! viscosity, eqs. (15)-(16) of Wen, Zhao & Wan (2021) after Shakibaeinia &
//! Jin (2012).

use crate::kernel::weight_between;
use crate::operators::ReferenceValues;
use crate::particles::{ParticleKind, Particles};
use serde::{Deserialize, Serialize};

/// How the viscosity of a pair of particles is averaged, eq. (15).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViscosityMean {
    /// theta = -1: `2 mu_i mu_j / (mu_i + mu_j)`, eq. (16). Shakibaeinia & Jin
    /// (2012) found it closest to theory for layered flows, so it is the default.
    Harmonic,
    /// theta = 1: `(mu_i + mu_j) / 2`.
    Arithmetic,
}

impl ViscosityMean {
    /// mu_ij of eq. (15).
    #[inline]
    pub fn pair(self, mu_i: f64, mu_j: f64) -> f64 {
        match self {
            ViscosityMean::Harmonic => {
                let s = mu_i + mu_j;
                if s > 0.0 {
                    2.0 * mu_i * mu_j / s
                } else {
                    0.0
                }
            }
            ViscosityMean::Arithmetic => 0.5 * (mu_i + mu_j),
        }
    }
}

/// Viscous acceleration F^V / rho_i of fluid particle `i`, eq. (16). A wall
/// neighbour takes the viscosity of `i` (no-slip against the wall's velocity).
/// Reads the positions, velocities, viscosities, densities and kinds of
/// `particles`.
#[inline]
pub fn acceleration(i: usize, nbr: &[u32], particles: &Particles, mean: ViscosityMean, refv: &ReferenceValues) -> [f64; 2] {
    let Particles { position, velocity, viscosity, density, kind, .. } = particles;
    let re = refv.re_laplacian;
    let (xi, u, mu_i) = (position[i], velocity[i], viscosity[i]);
    let mut a = [0.0; 2];
    for &j in nbr {
        let j = j as usize;
        let xj = position[j];
        let w = weight_between(xi, xj, re);
        if w > 0.0 {
            let mu = if kind[j] == ParticleKind::Fluid { mean.pair(mu_i, viscosity[j]) } else { mu_i };
            a[0] += mu * (velocity[j][0] - u[0]) * w;
            a[1] += mu * (velocity[j][1] - u[1]) * w;
        }
    }
    let c = refv.laplacian_coefficient() / density[i];
    [a[0] * c, a[1] * c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_of_equal_viscosities_are_that_viscosity() {
        for mean in [ViscosityMean::Harmonic, ViscosityMean::Arithmetic] {
            assert!((mean.pair(1e-3, 1e-3) - 1e-3).abs() < 1e-18);
        }
        assert!((ViscosityMean::Harmonic.pair(1e-3, 4.5e-3) - 2.0 * 4.5e-6 / 5.5e-3).abs() < 1e-15);
        assert_eq!(ViscosityMean::Harmonic.pair(0.0, 0.0), 0.0);
    }
}
