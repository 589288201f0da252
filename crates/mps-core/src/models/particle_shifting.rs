//! Particle shifting after Lind, Xu, Stansby & Rogers (2012), "Incompressible
//! smoothed particle hydrodynamics for free-surface flows: a generalised
//! diffusion-based algorithm for stability and validations for impulsive
//! flows and propagating waves", J. Comput. Phys. 231, 1499-1523, written with
//! the MPS kernel. Not a model of Wen, Zhao & Wan (2021): a way to keep the
//! particle distribution uniform that, unlike a repulsive pressure, puts no
//! confining stress on the lattice.
//!
//! After each step a fluid particle moves down the gradient of the particle
//! concentration, delta r_i = -A l0^2 grad C_i (Fick's law with the
//! diffusion coefficient A l0^2 per step), with
//!
//!   grad C_i = D/n0 sum_j r_ij / |r_ij|^2 W(r_ij, r_e),  r_ij = r_j - r_i,
//!
//! over every particle within the number-density radius, walls included, so
//! that a particle crowded on one side is pushed to the other and a wall
//! keeps fluid at a spacing. Velocities are kept: the shift is a
//! redistribution of the particles over the flow, not a motion of the flow.
//!
//! Where the kernel is cut by the free surface grad C points into the liquid
//! whatever the order, so there (at a free-surface particle or one with a
//! free-surface neighbour) only the part along the surface is kept, the
//! surface's normal being the mean grad C of the free-surface particles
//! nearby, as Lind et al. (2012) do at the free surface. Across an
//! interface between phases the part along the interface's normal (towards
//! the other phase's particles) is removed too, so that shifting does not
//! mix the layers. Measured in docs/stabilisation.md.

use rayon::prelude::*;

use crate::kernel::weight_of_squared;
use crate::neighbours::NeighbourList;
use crate::operators::{ReferenceValues, DIM};
use crate::particles::{ParticleKind, Particles};
use crate::strength::Strength;

/// Parameters of the particle shifting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleShifting {
    /// A: the diffusion coefficient in units of l0^2, per step, or per second
    /// so that a step of length dt takes A dt (see [`crate::strength`]).
    pub coefficient: Strength,
}

/// Largest shift of one step, ratio of the spacing: a particle torn from its
/// neighbours (a splash) has a large grad C that says nothing of order.
pub const MAX_SHIFT: f64 = 0.1;

/// What the shift of a particle needs from its own neighbourhood.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Concentration {
    /// grad C_i, 1/m.
    pub gradient: [f64; 2],
    /// Unit normal towards the particles of other phases; zero where there are none.
    pub interface: [f64; 2],
    /// Whether the particle or a neighbour within the radius is a free-surface fluid particle.
    pub near_surface: bool,
}

/// grad C_i, the interface normal and the free surface's nearness, over the
/// particles within the number-density radius of `i`. Reads the positions,
/// phases, kinds and free-surface flags of `particles`.
#[inline]
pub fn concentration(i: usize, nbr: &[u32], particles: &Particles, refv: &ReferenceValues) -> Concentration {
    let Particles { position, phase, kind, free_surface, .. } = particles;
    let re = refv.re_number_density;
    let xi = position[i];
    let (mut g, mut other) = ([0.0; 2], [0.0; 2]);
    let mut near_surface = at_surface(i, kind, free_surface);
    for &j in nbr.iter().filter(|&&j| j as usize != i) {
        let j = j as usize;
        let (dx, dy) = (position[j][0] - xi[0], position[j][1] - xi[1]);
        let r2 = dx * dx + dy * dy;
        let w = weight_of_squared(r2, re);
        if w > 0.0 {
            let c = w / r2;
            g[0] += c * dx;
            g[1] += c * dy;
            if kind[j] == ParticleKind::Fluid && phase[j] != phase[i] {
                other[0] += c * dx;
                other[1] += c * dy;
            }
            near_surface |= at_surface(j, kind, free_surface);
        }
    }
    let scale = DIM / refv.n0_number_density;
    Concentration { gradient: [scale * g[0], scale * g[1]], interface: unit(other), near_surface }
}

/// Whether particle `j` is a free-surface fluid particle.
fn at_surface(j: usize, kind: &[ParticleKind], free_surface: &[bool]) -> bool {
    kind[j] == ParticleKind::Fluid && free_surface[j]
}

/// `v` scaled to unit length, zero for a zero vector.
fn unit(v: [f64; 2]) -> [f64; 2] {
    let norm = v[0].hypot(v[1]);
    if norm > 0.0 {
        [v[0] / norm, v[1] / norm]
    } else {
        [0.0; 2]
    }
}

/// `v` less its part along the unit vector `n`.
fn without_normal(v: [f64; 2], n: [f64; 2]) -> [f64; 2] {
    let along = v[0] * n[0] + v[1] * n[1];
    [v[0] - along * n[0], v[1] - along * n[1]]
}

/// The shift of fluid particle `i`, m, from the [`Concentration`] of every
/// particle (see the module notes), for the step's coefficient A (in l0^2).
/// Reads the positions, kinds and free-surface flags of `particles`.
#[inline]
pub fn shift(
    i: usize,
    nbr: &[u32],
    particles: &Particles,
    concentration: &[Concentration],
    refv: &ReferenceValues,
    coefficient: f64,
) -> [f64; 2] {
    let Particles { position, kind, free_surface, .. } = particles;
    let Concentration { gradient: g, interface, near_surface } = concentration[i];
    let mut v = g;
    if near_surface {
        let re2 = refv.re_number_density * refv.re_number_density;
        let mut surface = if at_surface(i, kind, free_surface) { g } else { [0.0; 2] };
        for &j in nbr {
            let j = j as usize;
            let r2 = (position[j][0] - position[i][0]).powi(2) + (position[j][1] - position[i][1]).powi(2);
            if j != i && r2 < re2 && at_surface(j, kind, free_surface) {
                surface[0] += concentration[j].gradient[0];
                surface[1] += concentration[j].gradient[1];
            }
        }
        v = without_normal(g, unit(surface));
    }
    if interface != [0.0; 2] {
        v = without_normal(v, interface);
    }
    let d = coefficient * refv.spacing * refv.spacing;
    let mut s = [-d * v[0], -d * v[1]];
    let (len, cap) = (s[0].hypot(s[1]), MAX_SHIFT * refv.spacing);
    if len > cap {
        s = [s[0] * cap / len, s[1] * cap / len];
    }
    s
}

/// The shifting's per-particle state in a simulation: present only where
/// it is on.
#[derive(Debug)]
pub(crate) struct ShiftingField {
    pub params: ParticleShifting,
    /// The [`Concentration`] of each particle; default off the fluid.
    concentration: Vec<Concentration>,
}

impl ShiftingField {
    /// The state of `n` particles under `params`.
    pub(crate) fn new(n: usize, params: ParticleShifting) -> Self {
        Self { params, concentration: vec![Concentration::default(); n] }
    }

    /// Moves every fluid particle by its [`shift`] for the step's
    /// `coefficient` A (in l0^2), all shifts computed from the positions
    /// before any is applied; `shifts` is a work buffer of one entry per
    /// particle.
    pub(crate) fn shift_particles(
        &mut self,
        particles: &mut Particles,
        neighbours: &NeighbourList,
        refv: &ReferenceValues,
        coefficient: f64,
        shifts: &mut [[f64; 2]],
    ) {
        let store = &*particles;
        self.concentration.par_iter_mut().enumerate().for_each(|(i, c)| {
            *c = if store.kind[i] == ParticleKind::Fluid {
                concentration(i, neighbours.of(i), store, refv)
            } else {
                Concentration::default()
            };
        });
        let concentration = &self.concentration;
        shifts.par_iter_mut().enumerate().for_each(|(i, s)| {
            *s = if store.kind[i] == ParticleKind::Fluid {
                shift(i, neighbours.of(i), store, concentration, refv, coefficient)
            } else {
                [0.0; 2]
            };
        });
        particles.position.par_iter_mut().zip(shifts.par_iter()).for_each(|(x, s)| {
            x[0] += s[0];
            x[1] += s[1];
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operators::Radii;

    /// A square lattice of fluid particles, `n` x `n`, spacing 1, with every
    /// particle a neighbour of every other (brute force).
    fn lattice(n: usize) -> (Vec<[f64; 2]>, Vec<u32>) {
        let position = (0..n * n).map(|k| [(k % n) as f64, (k / n) as f64]).collect();
        (position, (0..(n * n) as u32).collect())
    }

    #[test]
    fn a_full_lattice_has_no_gradient_and_a_displaced_particle_is_pushed_back() {
        let refv = ReferenceValues::from_lattice(1.0, &Radii::default());
        let (position, all) = lattice(9);
        let n = position.len();
        let mut particles = Particles::at_rest(position, vec![ParticleKind::Fluid; n], vec![0; n]);
        let centre = 4 * 9 + 4;
        let c = concentration(centre, &all, &particles, &refv);
        assert!(c.gradient[0].abs() < 1e-12 && c.gradient[1].abs() < 1e-12 && c.interface == [0.0; 2] && !c.near_surface);
        particles.position[centre][0] += 0.1;
        let gradient: Vec<_> = (0..n).map(|i| concentration(i, &all, &particles, &refv)).collect();
        let s = shift(centre, &all, &particles, &gradient, &refv, 0.1);
        assert!(s[0] < -0.001 && s[1].abs() < 1e-12, "shift {s:?} must point back towards the lattice site");
    }

    #[test]
    fn a_surface_particle_moves_only_along_the_surface_and_phases_do_not_cross() {
        let refv = ReferenceValues::from_lattice(1.0, &Radii::default());
        let (mut position, all) = lattice(9);
        let n = position.len();
        let top = 8 * 9 + 4;
        position[top][0] += 0.2;
        position[top][1] -= 0.1;
        let mut free_surface = vec![false; n];
        free_surface[8 * 9..].iter_mut().for_each(|f| *f = true);
        let kind = vec![ParticleKind::Fluid; n];
        let phase: Vec<u32> = (0..n).map(|k| u32::from(k >= 5 * 9)).collect();
        let mut particles = Particles::at_rest(position, kind, phase);
        particles.free_surface = free_surface;
        let gradient: Vec<_> = (0..n).map(|i| concentration(i, &all, &particles, &refv)).collect();
        let s = shift(top, &all, &particles, &gradient, &refv, 0.1);
        assert!(s[0] < 0.0 && s[1].abs() < 0.1 * s[0].abs(), "surface shift {s:?} must run along the surface");
        let below = 5 * 9 + 4;
        particles.position[below][1] -= 0.2;
        let gradient: Vec<_> = (0..n).map(|i| concentration(i, &all, &particles, &refv)).collect();
        let s = shift(below, &all, &particles, &gradient, &refv, 0.1);
        assert!(s[1].abs() < 1e-12, "interface shift {s:?} must not cross the interface");
    }
}
