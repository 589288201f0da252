//! Interfacial tension by the continuum surface force (CSF) of Brackbill et
//! al. (1992), eq. (17) of Wen, Zhao & Wan (2021), with the density-weighted
//! colour function of Zhang et al. (2015), eq. (18), and the curvature of the
//! contoured CSF (CCSF) model of Duan et al. (2015), eqs. (19)-(22).

use crate::particles::ParticleKind;

/// Parameters of the surface-tension model.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceTensionParams {
    /// Radius r_s of the Gaussian G of eq. (20), ratio of the spacing. 3.1 l0:
    /// G has fallen to e^-9 there, and three lattice shells give smooth second
    /// derivatives of the colour function. Must not exceed the neighbour list.
    pub radius: f64,
    /// Tension of each pair of phases, N/m, row-major P x P, symmetric, zero
    /// diagonal.
    pub pair_tension: Vec<f64>,
    /// Number of phases P.
    pub phases: usize,
}

impl SurfaceTensionParams {
    /// sigma of the pair (a, b), N/m.
    #[inline]
    pub fn tension(&self, a: u32, b: u32) -> f64 {
        self.pair_tension[a as usize * self.phases + b as usize]
    }
}

/// Gaussian kernel eq. (20) without its constant factor 9 / (pi r_s^2),
/// which cancels in every ratio of eq. (19) and its derivatives.
#[inline]
fn gaussian(r2: f64, rs2: f64) -> f64 {
    (-9.0 * r2 / rs2).exp()
}

/// Acceleration F^S / rho_i of fluid particle `i`, eqs. (17)-(22).
///
/// The smoothed colour f(x, y) of eq. (19) is built from `i`'s side: C_ij = 0
/// for a neighbour of i's phase and 2 rho_i / (rho_i + rho_j) otherwise,
/// eq. (18), so f rises towards the other phase. Its first and second
/// derivatives at r_i come from differentiating the Gaussian quotient
/// analytically, the curvature from eq. (22) (with the denominator
/// (f_x^2 + f_y^2)^(3/2); the seed prints (1 + y')^(3/2) in the middle
/// member, a typo). The force is F^S = sigma kappa grad f: with C the colour of
/// i's own phase, f = 1 - C and this is eq. (17)'s -sigma kappa grad C. It
/// points to the centre of curvature on both sides of an interface, and the
/// density weighting makes the acceleration equal on both sides.
///
/// Zero where no other phase lies within r_s, so the model costs nothing
/// away from interfaces. |kappa| is capped at 1 / l0: a smaller radius is not
/// resolved by the particles.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn acceleration(
    i: usize,
    nbr: &[u32],
    position: &[[f64; 2]],
    phase: &[u32],
    density: &[f64],
    kind: &[ParticleKind],
    params: &SurfaceTensionParams,
    spacing: f64,
) -> [f64; 2] {
    let rs = params.radius * spacing;
    let rs2 = rs * rs;
    let c = 18.0 / rs2;
    let (p, own, rho_i) = (position[i], phase[i], density[i]);
    // Sums of G and of C G and their derivatives in x, y, xx, xy, yy.
    let mut s0 = [1.0, 0.0, 0.0, -c, 0.0, -c];
    let mut s1 = [0.0; 6];
    let (mut sigma_sum, mut sigma_weight) = (0.0, 0.0);
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (p[0] - position[j][0], p[1] - position[j][1]);
        let r2 = dx * dx + dy * dy;
        if r2 >= rs2 {
            continue;
        }
        let g = gaussian(r2, rs2);
        let terms = [g, -c * dx * g, -c * dy * g, (c * c * dx * dx - c) * g, c * c * dx * dy * g, (c * c * dy * dy - c) * g];
        for k in 0..6 {
            s0[k] += terms[k];
        }
        if kind[j] == ParticleKind::Fluid && phase[j] != own {
            let colour = 2.0 * rho_i / (rho_i + density[j]);
            for k in 0..6 {
                s1[k] += colour * terms[k];
            }
            sigma_sum += g * params.tension(own, phase[j]);
            sigma_weight += g;
        }
    }
    if sigma_weight == 0.0 {
        return [0.0; 2];
    }
    let f = s1[0] / s0[0];
    let fx = (s1[1] - f * s0[1]) / s0[0];
    let fy = (s1[2] - f * s0[2]) / s0[0];
    let fxx = (s1[3] - 2.0 * fx * s0[1] - f * s0[3]) / s0[0];
    let fxy = (s1[4] - fx * s0[2] - fy * s0[1] - f * s0[4]) / s0[0];
    let fyy = (s1[5] - 2.0 * fy * s0[2] - f * s0[5]) / s0[0];
    let grad2 = fx * fx + fy * fy;
    if grad2 <= 0.0 {
        return [0.0; 2];
    }
    let kappa = (2.0 * fx * fy * fxy - fx * fx * fyy - fy * fy * fxx) / grad2.powf(1.5);
    let kappa = kappa.clamp(-1.0 / spacing, 1.0 / spacing);
    let sigma = sigma_sum / sigma_weight;
    let scale = sigma * kappa / rho_i;
    [scale * fx, scale * fy]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disc of phase 1 (radius R) in phase 0 on a lattice.
    fn disc(radius: f64, l0: f64) -> (Vec<[f64; 2]>, Vec<u32>) {
        let m = 40i64;
        let mut pos = Vec::new();
        let mut phase = Vec::new();
        for j in -m..=m {
            for i in -m..=m {
                let (x, y) = (i as f64 * l0, j as f64 * l0);
                pos.push([x, y]);
                phase.push(u32::from(x.hypot(y) < radius));
            }
        }
        (pos, phase)
    }

    #[test]
    fn force_on_half_a_drop_equals_twice_sigma_inward() {
        // The CSF force density integrated over the half plane x > 0 of a
        // circular drop is -sigma/R times the integral of n_x over the right
        // semicircle: -2 sigma (N/m in 2-D), whatever the radius.
        let (l0, radius, sigma) = (0.001, 0.015, 0.05);
        let (pos, phase) = disc(radius, l0);
        let n = pos.len();
        let density = vec![1000.0; n];
        let kind = vec![ParticleKind::Fluid; n];
        let params = SurfaceTensionParams { radius: 3.1, pair_tension: vec![0.0, sigma, sigma, 0.0], phases: 2 };
        let rs = 3.1 * l0;
        let mut total = [0.0; 2];
        for k in 0..n {
            let p = pos[k];
            if p[0] <= 0.0 || p[0].hypot(p[1]) > radius + rs || p[0].hypot(p[1]) < radius - rs {
                continue;
            }
            let nbr: Vec<u32> = (0..n as u32)
                .filter(|&j| j as usize != k && (pos[j as usize][0] - p[0]).hypot(pos[j as usize][1] - p[1]) < rs)
                .collect();
            let a = acceleration(k, &nbr, &pos, &phase, &density, &kind, &params, l0);
            total[0] += a[0] * density[k] * l0 * l0;
            total[1] += a[1] * density[k] * l0 * l0;
        }
        let expected = -2.0 * sigma;
        assert!((total[0] - expected).abs() < 0.1 * expected.abs(), "F_x = {} N/m against {expected}", total[0]);
        assert!(total[1].abs() < 0.01 * expected.abs());
    }
}
