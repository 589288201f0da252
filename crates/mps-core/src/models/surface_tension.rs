//! Surface tension. Between two liquids: the continuum surface force (CSF)
//! of Brackbill et al. (1992), eq. (17) of Wen, Zhao & Wan (2021), with the
//! density-weighted colour function of Zhang et al. (2015), eq. (18), and the
//! curvature of the contoured CSF (CCSF) model of Duan et al. (2015), eqs.
//! (19)-(22). At the free surface, against air: the Young-Laplace pressure
//! sigma kappa added to the surface particles' Dirichlet pressure, kappa by
//! eq. (22) from the liquid's own smoothed particle distribution (see
//! [`free_surface_curvature`]).

use rayon::prelude::*;

use crate::neighbours::NeighbourList;
use crate::particles::{ParticleKind, Particles, Phase};

/// Parameters of the surface-tension model.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceTensionParams {
    /// Radius r_s of the Gaussian G of eq. (20), ratio of the spacing. 3.1 l0:
    /// G has fallen to e^-9 there, and three lattice shells give smooth second
    /// derivatives of the colour function. The neighbour list reaches it (see
    /// [`crate::SimulationParams::interaction_radius`]).
    pub radius: f64,
    /// Tension of each pair of phases, N/m, row-major P x P, symmetric, zero
    /// diagonal.
    pub pair_tension: Vec<f64>,
    /// Number of phases P.
    pub phases: usize,
    /// Tension of each phase against air, N/m, one per phase, applied at the
    /// free surface; `None` for off, which costs nothing.
    pub free_surface_tension: Option<Vec<f64>>,
}

impl SurfaceTensionParams {
    /// The default radius r_s, ratio of the spacing (see [`SurfaceTensionParams::radius`]).
    pub const DEFAULT_RADIUS: f64 = 3.1;

    /// sigma of the pair (a, b), N/m.
    #[inline]
    pub fn tension(&self, a: u32, b: u32) -> f64 {
        self.pair_tension[a as usize * self.phases + b as usize]
    }

    /// The largest sigma_ab / rho_ab over the pairs of phases and each phase
    /// against air, rho_ab the pair's mean density (half the phase's against
    /// air), m^3/s^2: what the capillary limit of the time step reads
    /// ([`crate::timestep::CAPILLARY_NUMBER`]).
    pub fn tension_per_density_max(&self, phases: &[Phase]) -> f64 {
        let mean_density = |a: usize, b: Option<usize>| 0.5 * (phases[a].density + b.map_or(0.0, |b| phases[b].density));
        let pairs = (0..self.phases)
            .flat_map(|a| (0..self.phases).map(move |b| (a, b)))
            .map(|(a, b)| self.pair_tension[a * self.phases + b] / mean_density(a, Some(b)));
        let air = self.free_surface_tension.iter().flatten().enumerate().map(|(a, sigma)| sigma / mean_density(a, None));
        pairs.chain(air).fold(0.0, f64::max)
    }
}

/// Gaussian kernel eq. (20) without its constant factor 9 / (pi r_s^2),
/// which cancels in every ratio of eq. (19) and its derivatives.
#[inline]
fn gaussian(r2: f64, rs2: f64) -> f64 {
    (-9.0 * r2 / rs2).exp()
}

/// G of eq. (20) (value `g`, without its constant) and its derivatives with
/// respect to r_i, for r_i - r_j = (dx, dy) and c = 18 / r_s^2:
/// [G, G_x, G_y, G_xx, G_xy, G_yy].
#[inline]
fn gaussian_derivatives(dx: f64, dy: f64, g: f64, c: f64) -> [f64; 6] {
    [g, -c * dx * g, -c * dy * g, (c * c * dx * dx - c) * g, c * c * dx * dy * g, (c * c * dy * dy - c) * g]
}

/// The same at r_j = r_i: the particle's own term of the sums.
#[inline]
fn own_gaussian_derivatives(c: f64) -> [f64; 6] {
    [1.0, 0.0, 0.0, -c, 0.0, -c]
}

/// Curvature eq. (22), 1/m, of the contour of a field f through a point
/// where f and its derivatives are `d` = [f, f_x, f_y, f_xx, f_xy, f_yy]
/// (with the denominator (f_x^2 + f_y^2)^(3/2); the seed prints
/// (1 + y')^(3/2) in the middle member, a typo). Positive where the centre
/// of curvature lies on the side of rising f: 1/r on a circle of radius r
/// with f highest inside. Capped at 1 / l0, the smallest radius the
/// particles resolve; `None` where grad f vanishes.
#[inline]
fn contour_curvature(d: &[f64; 6], spacing: f64) -> Option<f64> {
    let [_, fx, fy, fxx, fxy, fyy] = *d;
    let grad2 = fx * fx + fy * fy;
    (grad2 > 0.0).then(|| {
        let kappa = (2.0 * fx * fy * fxy - fx * fx * fyy - fy * fy * fxx) / grad2.powf(1.5);
        kappa.clamp(-1.0 / spacing, 1.0 / spacing)
    })
}

/// Acceleration F^S / rho_i of fluid particle `i`, eqs. (17)-(22).
///
/// The smoothed colour f(x, y) of eq. (19) is built from `i`'s side: C_ij = 0
/// for a neighbour of i's phase and 2 rho_i / (rho_i + rho_j) otherwise,
/// eq. (18), so f rises towards the other phase. Its first and second
/// derivatives at r_i come from differentiating the Gaussian quotient
/// analytically, the curvature from eq. (22) ([`contour_curvature`]). The
/// force is F^S = sigma kappa grad f: with C the colour of i's own phase,
/// f = 1 - C and this is eq. (17)'s -sigma kappa grad C. It points to the
/// centre of curvature on both sides of an interface, and the density
/// weighting makes the acceleration equal on both sides.
///
/// Zero where no other phase lies within r_s, so the model costs nothing
/// away from interfaces. Reads the positions, phases, densities and kinds of
/// `particles`.
#[inline]
pub fn acceleration(i: usize, nbr: &[u32], particles: &Particles, params: &SurfaceTensionParams, spacing: f64) -> [f64; 2] {
    let Particles { position, phase, density, kind, .. } = particles;
    let rs = params.radius * spacing;
    let rs2 = rs * rs;
    let c = 18.0 / rs2;
    let (xi, own, rho_i) = (position[i], phase[i], density[i]);
    // Sums of G and of C G and their derivatives in x, y, xx, xy, yy.
    let mut s0 = own_gaussian_derivatives(c);
    let mut s1 = [0.0; 6];
    let (mut sigma_sum, mut sigma_weight) = (0.0, 0.0);
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (xi[0] - position[j][0], xi[1] - position[j][1]);
        let r2 = dx * dx + dy * dy;
        if r2 >= rs2 {
            continue;
        }
        let g = gaussian(r2, rs2);
        let terms = gaussian_derivatives(dx, dy, g, c);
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
    let Some(kappa) = contour_curvature(&[f, fx, fy, fxx, fxy, fyy], spacing) else {
        return [0.0; 2];
    };
    let sigma = sigma_sum / sigma_weight;
    let scale = sigma * kappa / rho_i;
    [scale * fx, scale * fy]
}

/// Outward unit normal of the liquid's edge at fluid particle `i`: minus the
/// direction of the gradient of the liquid's smoothed particle distribution
/// f = sum_j G(r_ij, r_s) over the fluid particles of every phase (air has
/// no particles, so the colour of eq. (19) cannot be a quotient here); zero
/// where that gradient vanishes. Reads the positions and kinds of `particles`.
#[inline]
pub fn free_surface_normal(i: usize, nbr: &[u32], particles: &Particles, params: &SurfaceTensionParams, spacing: f64) -> [f64; 2] {
    let Particles { position, kind, .. } = particles;
    let rs2 = (params.radius * spacing).powi(2);
    let c = 18.0 / rs2;
    let xi = position[i];
    let mut grad = [0.0; 2];
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (xi[0] - position[j][0], xi[1] - position[j][1]);
        let r2 = dx * dx + dy * dy;
        if r2 < rs2 && kind[j] == ParticleKind::Fluid {
            let g = gaussian(r2, rs2);
            grad[0] -= c * dx * g;
            grad[1] -= c * dy * g;
        }
    }
    let norm = grad[0].hypot(grad[1]);
    if norm > 0.0 {
        [-grad[0] / norm, -grad[1] / norm]
    } else {
        [0.0; 2]
    }
}

/// Curvature kappa, 1/m, of the liquid's edge at free-surface particle `i`,
/// positive where the liquid is convex; its Young-Laplace pressure against
/// air is sigma kappa. `normal` holds [`free_surface_normal`] of every
/// free-surface particle.
///
/// On a circle of radius R the outward normals satisfy n_j - n_i =
/// (r_j - r_i) / R for any two of its points, so kappa is the least-squares
/// slope of (n_j - n_i) . r_ij against |r_ij|^2 over the free-surface
/// neighbours within r_s, weighted by G of eq. (20). It differentiates the
/// normals once, where eq. (22) at the particle would differentiate the
/// colour twice: at a particle of a rough free surface, eq. (22) sees the
/// particle's own bump in f, and gives several times 1 / R. The circle
/// through the particles' centres runs `depth` (m) inside the edge (a
/// particle stands for the cell of side l0 around it, as for the surface
/// head of [`crate::pressure::surface_pressure`]); the edge, parallel to it, has
/// the curvature kappa / (1 + kappa depth), which removes an error of
/// l0 / 2R.
///
/// Zero where a wall particle lies within r_s, where the edge meets a wall:
/// the contact angle that fixes the curvature there is not modelled, and
/// the normals see the wall's particles.
///
/// This pressure condition rather than a CSF body force: with air absent,
/// the force of eq. (17) would act on only the liquid half of the colour
/// band and give about half the jump, while the condition puts the whole
/// Young-Laplace jump where the PPE already imposes the pressure of the
/// free surface.
///
/// Reads the positions, kinds and free-surface flags of `particles`.
#[inline]
pub fn free_surface_curvature(
    i: usize,
    nbr: &[u32],
    particles: &Particles,
    normal: &[[f64; 2]],
    params: &SurfaceTensionParams,
    spacing: f64,
    depth: f64,
) -> f64 {
    let Particles { position, kind, free_surface, .. } = particles;
    let rs2 = (params.radius * spacing).powi(2);
    let (xi, n_i) = (position[i], normal[i]);
    let (mut turn, mut spread) = (0.0, 0.0);
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (position[j][0] - xi[0], position[j][1] - xi[1]);
        let r2 = dx * dx + dy * dy;
        if r2 >= rs2 {
            continue;
        }
        if kind[j] != ParticleKind::Fluid {
            return 0.0;
        }
        if free_surface[j] && normal[j] != [0.0; 2] {
            let g = gaussian(r2, rs2);
            turn += g * ((normal[j][0] - n_i[0]) * dx + (normal[j][1] - n_i[1]) * dy);
            spread += g * r2;
        }
    }
    if spread == 0.0 || n_i == [0.0; 2] {
        return 0.0;
    }
    let kappa = turn / spread;
    let edge = 1.0 + kappa * depth;
    let kappa = if edge > 0.0 { kappa / edge } else { f64::NEG_INFINITY };
    kappa.clamp(-1.0 / spacing, 1.0 / spacing)
}

/// The model's per-particle state in a simulation, sized once from its
/// parameters: present only where surface tension is on.
#[derive(Debug)]
pub(crate) struct TensionField {
    params: SurfaceTensionParams,
    /// Eq. (17)'s acceleration F^S / rho of each particle, m/s^2; zero off
    /// the fluid.
    pub acceleration: Vec<[f64; 2]>,
    /// Where tension at the free surface is on, its normals and pressures.
    pub capillary: Option<CapillaryField>,
}

/// The free surface's share of the model: present only where tension at the
/// free surface is on.
#[derive(Debug)]
pub(crate) struct CapillaryField {
    /// Tension of each phase against air, N/m.
    sigma: Vec<f64>,
    /// [`free_surface_normal`] at each free-surface fluid particle, zero
    /// elsewhere.
    normal: Vec<[f64; 2]>,
    /// Young-Laplace pressure sigma kappa of each free-surface fluid particle,
    /// Pa, added to its Dirichlet pressure; zero elsewhere.
    pub pressure: Vec<f64>,
}

impl TensionField {
    /// The state of `n` particles under `params`.
    pub(crate) fn new(n: usize, params: &SurfaceTensionParams) -> Self {
        let capillary = params.free_surface_tension.as_ref().map(|sigma| CapillaryField {
            sigma: sigma.clone(),
            normal: vec![[0.0; 2]; n],
            pressure: vec![0.0; n],
        });
        Self { params: params.clone(), acceleration: vec![[0.0; 2]; n], capillary }
    }

    /// [`acceleration`] of every fluid particle at spacing `spacing`, m.
    pub(crate) fn update_acceleration(&mut self, particles: &Particles, neighbours: &NeighbourList, spacing: f64) {
        let params = &self.params;
        self.acceleration.par_iter_mut().enumerate().for_each(|(i, a)| {
            *a = if particles.kind[i] == ParticleKind::Fluid {
                acceleration(i, neighbours.of(i), particles, params, spacing)
            } else {
                [0.0; 2]
            };
        });
    }

    /// sigma kappa at every free-surface fluid particle, sigma its phase's
    /// tension against air and kappa [`free_surface_curvature`] of the
    /// liquid's edge `depth` (m) outside its centre; zero elsewhere. Nothing
    /// where tension at the free surface is off.
    pub(crate) fn update_capillary_pressure(&mut self, particles: &Particles, neighbours: &NeighbourList, spacing: f64, depth: f64) {
        let Some(CapillaryField { sigma, normal, pressure }) = &mut self.capillary else { return };
        let params = &self.params;
        let on_surface =
            |i: usize| particles.kind[i] == ParticleKind::Fluid && particles.free_surface[i] && sigma[particles.phase[i] as usize] > 0.0;
        normal.par_iter_mut().enumerate().for_each(|(i, n)| {
            *n = if on_surface(i) { free_surface_normal(i, neighbours.of(i), particles, params, spacing) } else { [0.0; 2] };
        });
        let normal = &*normal;
        pressure.par_iter_mut().enumerate().for_each(|(i, pc)| {
            *pc = if on_surface(i) {
                let kappa = free_surface_curvature(i, neighbours.of(i), particles, normal, params, spacing, depth);
                sigma[particles.phase[i] as usize] * kappa
            } else {
                0.0
            };
        });
    }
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
        let particles = Particles::at_rest(pos, vec![ParticleKind::Fluid; n], phase);
        let (pos, density) = (&particles.position, &particles.density);
        let params =
            SurfaceTensionParams { radius: 3.1, pair_tension: vec![0.0, sigma, sigma, 0.0], phases: 2, free_surface_tension: None };
        let rs = 3.1 * l0;
        let mut total = [0.0; 2];
        for k in 0..n {
            let xk = pos[k];
            if xk[0] <= 0.0 || xk[0].hypot(xk[1]) > radius + rs || xk[0].hypot(xk[1]) < radius - rs {
                continue;
            }
            let nbr: Vec<u32> =
                (0..n as u32).filter(|&j| j as usize != k && (pos[j as usize][0] - xk[0]).hypot(pos[j as usize][1] - xk[1]) < rs).collect();
            let a = acceleration(k, &nbr, &particles, &params, l0);
            total[0] += a[0] * density[k] * l0 * l0;
            total[1] += a[1] * density[k] * l0 * l0;
        }
        let expected = -2.0 * sigma;
        assert!((total[0] - expected).abs() < 0.1 * expected.abs(), "F_x = {} N/m against {expected}", total[0]);
        assert!(total[1].abs() < 0.01 * expected.abs());
    }

    /// A relaxed free drop of radius R (m): rings of particles l0 apart,
    /// the outermost l0 / 2 inside the edge, each ring's particles about l0
    /// apart along it; with each particle's neighbours within r_s. A square
    /// lattice cut to a disc is no drop at rest: its edge is a staircase,
    /// whose steps the tension rounds off within the first capillary times.
    fn free_drop(radius: f64, l0: f64, rs: f64) -> Vec<([f64; 2], Vec<u32>)> {
        let mut pos = Vec::new();
        let mut ring_radius = radius - 0.5 * l0;
        let mut stagger = 0.0;
        while ring_radius > 0.3 * l0 {
            let count = (2.0 * std::f64::consts::PI * ring_radius / l0).round();
            for q in 0..count as usize {
                let angle = 2.0 * std::f64::consts::PI * (q as f64 + stagger) / count;
                pos.push([ring_radius * angle.cos(), ring_radius * angle.sin()]);
            }
            ring_radius -= l0;
            stagger += 0.5;
        }
        let near = |k: usize| -> Vec<u32> {
            (0..pos.len() as u32)
                .filter(|&j| j as usize != k && (pos[j as usize][0] - pos[k][0]).hypot(pos[j as usize][1] - pos[k][1]) < rs)
                .collect()
        };
        (0..pos.len()).map(|k| (pos[k], near(k))).collect()
    }

    fn free_params() -> SurfaceTensionParams {
        SurfaceTensionParams { radius: 3.1, pair_tension: vec![0.0], phases: 1, free_surface_tension: Some(vec![0.05]) }
    }

    #[test]
    fn free_surface_curvature_of_a_drop_is_one_over_its_radius() {
        // Measured: kappa R = 1.000 at R / l0 = 8.5, 11.3 and 14.1, spread
        // 0.002 along the edge (eq. (22) at the particles, by contrast:
        // 1.03-1.06 on these rings, several times 1 once they are rough).
        let params = free_params();
        let l0 = 0.001;
        for radius in [0.0085, 0.0113, 0.0141] {
            let drop = free_drop(radius, l0, 3.1 * l0);
            let pos: Vec<[f64; 2]> = drop.iter().map(|(x, _)| *x).collect();
            let n = pos.len();
            let mut particles = Particles::at_rest(pos, vec![ParticleKind::Fluid; n], vec![0; n]);
            particles.free_surface = particles.position.iter().map(|x| x[0].hypot(x[1]) > radius - l0).collect();
            let normal: Vec<[f64; 2]> = (0..n).map(|k| free_surface_normal(k, &drop[k].1, &particles, &params, l0)).collect();
            let edge: Vec<usize> = (0..n).filter(|&k| particles.free_surface[k]).collect();
            let kappa: Vec<f64> =
                edge.iter().map(|&k| free_surface_curvature(k, &drop[k].1, &particles, &normal, &params, l0, 0.5 * l0)).collect();
            let mean = kappa.iter().sum::<f64>() / kappa.len() as f64;
            assert!((mean * radius - 1.0).abs() < 0.01, "R/l0 = {}: mean kappa R = {}", radius / l0, mean * radius);
            assert!(kappa.iter().all(|&k| (k * radius - mean * radius).abs() < 0.01), "uniform along the edge");
        }
    }

    #[test]
    fn free_surface_curvature_is_zero_on_a_flat_surface_and_beside_a_wall() {
        let params = free_params();
        let l0 = 0.001;
        // A block 21 wide and 8 deep, its top row at y = 0; the far left
        // column a wall.
        let pos: Vec<[f64; 2]> = (0..21 * 8).map(|k| [(k % 21) as f64 * l0, -((k / 21) as f64) * l0]).collect();
        let mut kind = vec![ParticleKind::Fluid; pos.len()];
        for k in (0..pos.len()).step_by(21) {
            kind[k] = ParticleKind::Wall;
        }
        let near = |k: usize| -> Vec<u32> {
            (0..pos.len() as u32)
                .filter(|&j| j as usize != k && (pos[j as usize][0] - pos[k][0]).hypot(pos[j as usize][1] - pos[k][1]) < 3.1 * l0)
                .collect()
        };
        let mut particles = Particles::at_rest(pos.clone(), kind, vec![0; pos.len()]);
        particles.free_surface = (0..pos.len()).map(|k| k < 21).collect();
        let normal: Vec<[f64; 2]> = (0..pos.len()).map(|k| free_surface_normal(k, &near(k), &particles, &params, l0)).collect();
        let kappa = |k: usize| free_surface_curvature(k, &near(k), &particles, &normal, &params, l0, 0.5 * l0);
        let (middle, beside_wall) = (10, 2);
        assert!(kappa(middle).abs() < 1e-9, "{}", kappa(middle));
        assert_eq!(kappa(beside_wall), 0.0);
    }
}
