//! One semi-implicit MPS step (section 1.4 of Wen, Zhao & Wan 2021), as a
//! fixed sequence of phases, each a function with one job and a timer:
//!
//! 1. neighbours: the cell-grid neighbour list, used by every phase. It is
//!    kept across steps and rebuilt only once some particle has moved half
//!    the skin from where it was built, a test made again after each phase
//!    that moves particles (prediction, collision, correction), so that every
//!    phase finds every pair within its radius: a step computes the same,
//!    bit for bit, as with a list built afresh for each phase;
//!
//!    1b. density: smoothing (14) near phase interfaces, and the density walls
//!    take from the liquid beside them (multiphase scenes only);
//!
//!    1c. surface tension (17)-(22) at phase interfaces, if on;
//! 2. explicit forces: viscosity (16), gravity and the fictitious forces of
//!    the tank's motion (evaluated at mid-step) give u*;
//!    prediction moves particles to x* = x + dt u*, unless the projection
//!    reads the step's start ([`ProjectionPositions::Start`]: phases 3-6 then
//!    see x^n, and the particles move once, by dt u, after the correction);
//! 3. collision (23)-(24) corrects the approaching pairs the step brings
//!    closer than the collision distance (at x*, or under
//!    [`ProjectionPositions::Start`] at x + dt u*, where the move is still
//!    to come: tested at x^n, a pair would be caught only once it is too
//!    close);
//! 4. number density (7) at x* and free-surface detection (10)-(12);
//!
//!    4b. the Young-Laplace pressure of the free-surface particles, if tension
//!    at the free surface is on;
//! 5. PPE assembly with the mixed source (9), and its solve; wall particles
//!    of the second type get interpolated pressures;
//! 6. correction by the modified pressure gradient (13), then the XSPH
//!    velocity smoothing that keeps (13) from shearing the lattice (timed
//!    with the correction);
//! 7. particle shifting (Lind et al. 2012), if on: positions only.

use rayon::prelude::*;

use super::counters::{PhaseTimes, StepInfo, StepPhase};
use super::escapes::{outside, remove_outside};
use super::scratch::Scratch;
use super::Simulation;
use crate::error::{Divergence, MpsError};
use crate::models::collision;
use crate::models::density_smoothing;
use crate::models::free_surface::{asymmetry, is_free_surface};
use crate::models::pressure_gradient::{
    corrected_gradient, interpolated_wall_pressure, modified_gradient, ContactRepulsion, PressureGradientModel,
};
use crate::models::viscosity;
use crate::models::xsph::{self, SmoothingScope};
use crate::motion::frame::BodyForce;
use crate::neighbours::NeighbourList;
use crate::operators::ReferenceValues;
use crate::operators::{divergence, lattice_scale_part, number_density, smooth_number_density};
use crate::params::{ProjectionPositions, SimulationParams};
use crate::particles::{ParticleKind, Particles};
use crate::pressure::{
    mixed_source, projected_share, relaxation_source, relaxation_target, DivergenceRelaxation, Head, RightHandSide, SurfaceHead,
};

/// What the phases of a step read and none changes.
#[derive(Clone, Copy)]
struct Scene<'a> {
    params: &'a SimulationParams,
    refv: &'a ReferenceValues,
    /// Density of each phase, kg/m^3.
    phase_density: &'a [f64],
    /// Fluid must stay inside [x0, x1] x [y0, y1], m.
    domain: [f64; 4],
    /// The most fluid particles the run may lose; `None` where the first one
    /// out fails its step.
    escape_limit: Option<usize>,
}

/// The lattice-scale part of the divergence error that a step leaves to the
/// next (see [`DivergenceRelaxation`]), with the buffer of each particle's
/// error it is read from.
struct LatticeCarry<'a> {
    /// The share of the error carried, 1 - [`projected_share`].
    share: f64,
    error: &'a mut [f64],
}

impl Simulation {
    /// Takes one step of length `dt`. On failure the particle store, and the
    /// particles removed from the flow, are put back to their state before the step.
    pub(crate) fn step(&mut self, dt: f64) -> Result<StepInfo, MpsError> {
        self.scratch.save(&self.particles);
        match self.try_step(dt) {
            Ok(info) => {
                self.time += dt;
                self.steps += 1;
                Ok(info)
            }
            Err(reason) => {
                // A particle removed within the step is back in the flow, and in no list built since.
                if self.scratch.restore(&mut self.particles) {
                    self.neighbours.invalidate();
                }
                Err(self.diverged(reason))
            }
        }
    }

    fn try_step(&mut self, dt: f64) -> Result<StepInfo, Divergence> {
        let mut timers = std::mem::take(&mut self.timers);
        let result = self.run_phases(dt, &mut timers);
        self.timers = timers;
        result
    }

    /// The share of the lattice-scale divergence error a step of length `dt`
    /// leaves to the next; zero where the relaxation is off, or where the
    /// lattice has no response time (a still tank without gravity) and all
    /// of it is projected.
    fn carried_share(&self, dt: f64) -> f64 {
        let theta = match self.params.ppe.divergence_relaxation {
            DivergenceRelaxation::Off => None,
            DivergenceRelaxation::Time(theta) => Some(theta),
            DivergenceRelaxation::Lattice => Some(self.lattice_time),
        };
        theta.filter(|theta| theta.is_finite()).map_or(0.0, |theta| 1.0 - projected_share(dt, theta))
    }

    /// The phases of one step, in order, each timed into `timers` and handed
    /// what it reads and writes.
    fn run_phases(&mut self, dt: f64, timers: &mut PhaseTimes) -> Result<StepInfo, Divergence> {
        let body = self.body_force(self.time + 0.5 * dt);
        let (multiphase, carried) = (self.phases.len() > 1, self.carried_share(dt));
        let Simulation {
            particles,
            neighbours,
            neighbour_rebuilds: rebuilds,
            scratch,
            ppe,
            tension,
            shifting,
            divergence_error,
            head_gradient,
            params,
            refv,
            phase_density,
            domain,
            steps,
            solve_stats,
            escape_limit,
            ..
        } = self;
        let scene = Scene { params, refv, phase_density, domain: *domain, escape_limit: *escape_limit };
        // The list may predate the positions: a failed step or a restored
        // state put back positions it was not checked against.
        timers.time(StepPhase::Neighbours, || refresh_neighbours(neighbours, rebuilds, particles, &scene, scratch))?;
        if multiphase {
            timers.time(StepPhase::Density, || update_density(particles, neighbours, &scene, &mut scratch.source));
        }
        if let Some(tension) = tension.as_mut() {
            timers.time(StepPhase::SurfaceTension, || tension.update_acceleration(particles, neighbours, refv.spacing));
        }
        let surface = tension.as_ref().map(|t| &t.acceleration[..]);
        timers.time(StepPhase::ExplicitForces, || predict(particles, neighbours, &scene, scratch, surface, dt, &body));
        timers.time(StepPhase::Neighbours, || refresh_neighbours(neighbours, rebuilds, particles, &scene, scratch))?;
        if params.collision.is_some() {
            timers.time(StepPhase::Collision, || collide(particles, neighbours, &scene, scratch, dt));
            timers.time(StepPhase::Neighbours, || refresh_neighbours(neighbours, rebuilds, particles, &scene, scratch))?;
        }
        timers.time(StepPhase::NumberDensity, || detect_free_surface(particles, neighbours, &scene));
        if let Some(tension) = tension.as_mut().filter(|t| t.capillary.is_some()) {
            let depth = params.ppe.free_surface_depth * refv.spacing;
            timers.time(StepPhase::SurfaceTension, || tension.update_capillary_pressure(particles, neighbours, refv.spacing, depth));
        }
        timers.time(StepPhase::PpeAssembly, || {
            let gradient = head_gradient.as_mut().filter(|_| *steps > 0);
            let filled = gradient.map(|g| surface_head_gradient(particles, neighbours, &scene, g));
            let lattice = divergence_error.as_mut().filter(|_| carried > 0.0).map(|e| LatticeCarry { share: carried, error: e });
            fill_source(particles, neighbours, &scene, scratch, lattice, dt, &body);
            let capillary = tension.as_ref().and_then(|t| t.capillary.as_ref()).map(|c| &c.pressure[..]);
            let head = match (params.ppe.free_surface_head, filled) {
                (SurfaceHead::PressureGradient, Some(g)) => Head::Gradient(g),
                (SurfaceHead::PressureGradient | SurfaceHead::BodyForce, _) => Head::BodyForce,
                (SurfaceHead::Uniform, _) => Head::Uniform,
            };
            ppe.assemble(particles, neighbours, &body, refv, &params.ppe, RightHandSide { source: &scratch.source, capillary, head });
        });
        let info = timers.time(StepPhase::PpeSolve, || {
            let info = ppe
                .solve(&mut particles.pressure, &particles.kind, &params.ppe)
                .map_err(|f| Divergence::PressureSolve { iterations: f.iterations, residual: f.residual })?;
            interpolate_wall_pressure(particles, neighbours, &scene, scratch, &body);
            solve_stats.record(info.iterations, info.residual);
            Ok(info)
        })?;
        timers.time(StepPhase::Correction, || correct(particles, neighbours, &scene, scratch, dt, &body));
        // Smoothing moves no particle, so one refresh serves it and the shift.
        if params.velocity_smoothing.is_some() || shifting.is_some() {
            timers.time(StepPhase::Neighbours, || refresh_neighbours(neighbours, rebuilds, particles, &scene, scratch))?;
        }
        if let Some(smoothing) = params.velocity_smoothing {
            let epsilon = smoothing.epsilon(dt);
            timers.time(StepPhase::Correction, || smooth_velocity(particles, neighbours, &scene, scratch, epsilon, smoothing.scope));
        }
        if let Some(shifting) = shifting.as_mut() {
            let coefficient = shifting.params.coefficient.per_step(dt);
            timers.time(StepPhase::ParticleShifting, || {
                shifting.shift_particles(particles, neighbours, refv, coefficient, &mut scratch.delta);
            });
        }
        check_state(particles, neighbours, &scene, scratch, 0.0)?;
        Ok(StepInfo { dt, cg_iterations: info.iterations, cg_residual: info.residual })
    }

    /// Brings the neighbour list to the present positions, as the step's phase
    /// 1 does.
    pub(crate) fn refresh_neighbour_list(&mut self) -> Result<(), Divergence> {
        let Simulation { particles, neighbours, neighbour_rebuilds, scratch, params, refv, phase_density, domain, escape_limit, .. } = self;
        let scene = Scene { params, refv, phase_density, domain: *domain, escape_limit: *escape_limit };
        refresh_neighbours(neighbours, neighbour_rebuilds, particles, &scene, scratch)
    }

    /// The largest acceleration of a fluid particle in the present state, m/s^2:
    /// of the body force f and of f - grad(p) / rho (the last solve's pressure
    /// at the present positions, by the correction's gradient), whichever is
    /// larger. In still water it is |g|; where a flow strikes a wall the
    /// pressure's. The neighbour list and the densities are first brought to
    /// the present positions, as the step's first phases do.
    pub(crate) fn acceleration_for_step(&mut self) -> Result<f64, Divergence> {
        let (body, multiphase) = (self.body_force(self.time), self.phases.len() > 1);
        let Simulation { particles, neighbours, neighbour_rebuilds, scratch, params, refv, phase_density, domain, escape_limit, .. } = self;
        let scene = Scene { params, refv, phase_density, domain: *domain, escape_limit: *escape_limit };
        refresh_neighbours(neighbours, neighbour_rebuilds, particles, &scene, scratch)?;
        if multiphase {
            update_density(particles, neighbours, &scene, &mut scratch.source);
        }
        let store = &*particles;
        let largest = (0..store.len())
            .into_par_iter()
            .filter(|&i| store.kind[i] == ParticleKind::Fluid)
            .map(|i| {
                let f = body.at(store.position[i]);
                let g = pressure_gradient_at(i, store, neighbours.of(i), refv, params, &body);
                let a = [f[0] - g[0] / store.density[i], f[1] - g[1] / store.density[i]];
                f[0].hypot(f[1]).max(a[0].hypot(a[1]))
            })
            .reduce(|| 0.0, f64::max);
        Ok(largest)
    }
}

/// Phase 1: rebuilds the neighbour list unless it still holds every pair
/// within the interaction radius at the present positions, counting the
/// rebuild. A state to be gridded must be finite with its fluid no farther
/// outside the domain than the list reaches: a grid stretched out to a
/// particle beyond that could outgrow memory, so such a particle fails the
/// step, or is removed where the escape policy allows
/// ([`check_state`]).
fn refresh_neighbours(
    neighbours: &mut NeighbourList,
    rebuilds: &mut u64,
    particles: &mut Particles,
    scene: &Scene,
    scratch: &mut Scratch,
) -> Result<(), Divergence> {
    let (params, l0) = (scene.params, scene.refv.spacing);
    if !neighbours.covers(&particles.position, params.interaction_radius() * l0) {
        check_state(particles, neighbours, scene, scratch, params.neighbour_radius() * l0)?;
        let kind = &particles.kind;
        neighbours.build_for(&particles.position, params.neighbour_radius() * l0, |i| kind[i] != ParticleKind::Escaped);
        *rebuilds += 1;
    }
    Ok(())
}

/// Phase 1b: fluid densities by eq. (14) where smoothing is on (phase
/// densities otherwise), and wall densities from the adjacent liquid;
/// computed into `scratch` (the models read the store), then swapped into
/// the store.
fn update_density(particles: &mut Particles, neighbours: &NeighbourList, scene: &Scene, scratch: &mut Vec<f64>) {
    let (store, re, phase_density) = (&*particles, scene.refv.re_number_density, scene.phase_density);
    let smoothing = scene.params.density_smoothing;
    scratch.par_iter_mut().enumerate().for_each(|(i, rho)| {
        let nbr = neighbours.of(i);
        let own = phase_density[store.phase[i] as usize];
        *rho = match store.kind[i] {
            ParticleKind::Fluid if smoothing => density_smoothing::smoothed_density(i, nbr, store, phase_density, re),
            ParticleKind::Fluid | ParticleKind::Escaped => own,
            ParticleKind::Wall | ParticleKind::DummyWall => density_smoothing::wall_density(i, nbr, store, phase_density, re, own),
        };
    });
    std::mem::swap(&mut particles.density, scratch);
}

/// Phase 2: u* = u + dt (F^V / rho + F^S / rho + f_body + f_Coriolis), F^S /
/// rho read from `surface` where tension is on, and x* = x + dt u* where the
/// projection reads the predicted positions.
fn predict(
    particles: &mut Particles,
    neighbours: &NeighbourList,
    scene: &Scene,
    scratch: &mut Scratch,
    surface: Option<&[[f64; 2]]>,
    dt: f64,
    body: &BodyForce,
) {
    let (store, refv, viscosity_mean) = (&*particles, scene.refv, scene.params.viscosity);
    scratch.delta.par_iter_mut().enumerate().for_each(|(i, a)| {
        *a = if store.kind[i] != ParticleKind::Fluid {
            [0.0; 2]
        } else {
            let v = match viscosity_mean {
                Some(mean) => viscosity::acceleration(i, neighbours.of(i), store, mean, refv),
                None => [0.0; 2],
            };
            let s = surface.map_or([0.0; 2], |s| s[i]);
            let (f, c) = (body.at(store.position[i]), body.coriolis(store.velocity[i]));
            [v[0] + s[0] + f[0] + c[0], v[1] + s[1] + f[1] + c[1]]
        };
    });
    particles.velocity.par_iter_mut().zip(scratch.delta.par_iter()).for_each(|(u, a)| {
        u[0] += dt * a[0];
        u[1] += dt * a[1];
    });
    if scene.params.projection_positions == ProjectionPositions::Predicted {
        advect(&mut particles.position, &particles.velocity, dt);
    }
}

/// Phase 3: velocity and position corrections of colliding fluid pairs.
fn collide(particles: &mut Particles, neighbours: &NeighbourList, scene: &Scene, scratch: &mut Scratch, dt: f64) {
    let (params, store) = (scene.params, &*particles);
    let Some(c) = params.collision else { return };
    let distance = c.distance * scene.refv.spacing;
    // The pairs the step brings too close: at x* where the particles have
    // moved to it, else at the end of the move by dt u* still to come.
    let lead = if params.projection_positions == ProjectionPositions::Start { dt } else { 0.0 };
    scratch.delta.par_iter_mut().enumerate().for_each(|(i, du)| {
        *du = if store.kind[i] == ParticleKind::Fluid {
            collision::velocity_change(i, neighbours.of(i), store, distance, c.epsilon, lead)
        } else {
            [0.0; 2]
        };
    });
    apply_velocity_change(particles, &scratch.delta, dt, PositionUpdate::before_correction(params.projection_positions));
}

/// Phase 4: number density at x* (or x^n) for every particle, and the free-surface
/// flag for the particles that take part in the PPE: eqs. (10)-(12) for
/// fluid, the density test alone for wall particles of the first type.
fn detect_free_surface(particles: &mut Particles, neighbours: &NeighbourList, scene: &Scene) {
    let Particles { position, kind, number_density: n_all, free_surface, .. } = particles;
    let (refv, fs_params) = (scene.refv, &scene.params.free_surface);
    let re = refv.re_number_density;
    n_all.par_iter_mut().zip(free_surface.par_iter_mut()).enumerate().for_each(|(i, (n, fs))| {
        let nbr = neighbours.of(i);
        *n = number_density(i, nbr, position, re);
        *fs = match kind[i] {
            ParticleKind::Fluid => is_free_surface(*n, || asymmetry(i, nbr, position, refv), refv, fs_params),
            // Behind a wall particle the dummies fill the kernel by
            // construction, so the asymmetry (10) cannot see the water
            // line; a wall particle is dry when fluid is missing from
            // its support, the density test of Koshizuka & Oka (1996)
            // with beta2. Without it the wall particle level with the
            // surface row keeps a positive pressure and pushes the
            // surface particles off the wall.
            ParticleKind::Wall => *n < fs_params.beta2 * refv.n0_number_density,
            ParticleKind::DummyWall | ParticleKind::Escaped => false,
        };
    });
}

/// Phase 5a, for [`SurfaceHead::PressureGradient`] after the first step
/// (on the first the liquid starts at rest and its head is the body
/// force's): the magnitude of the consistent gradient (the corrected
/// gradient without contact repulsion) of the previous step's pressure at
/// each free-surface fluid particle's current position, zero elsewhere,
/// into `gradient`, which it returns.
fn surface_head_gradient<'g>(particles: &Particles, neighbours: &NeighbourList, scene: &Scene, gradient: &'g mut [f64]) -> &'g [f64] {
    let consistent = ContactRepulsion { stiffness: 0.0, ..ContactRepulsion::default() };
    let weighting = scene.params.ppe.density_weighting;
    gradient.par_iter_mut().enumerate().for_each(|(i, g)| {
        *g = if particles.kind[i] == ParticleKind::Fluid && particles.free_surface[i] {
            let pair = |j: usize| weighting.relative(particles.density[i], particles.density[j]);
            let v = corrected_gradient(i, neighbours.of(i), particles, pair, scene.refv, &consistent, [0.0; 2]);
            v[0].hypot(v[1])
        } else {
            0.0
        };
    });
    gradient
}

/// Phase 5a: the source term (9), with the density relaxation where on,
/// into `scratch.source`; where the divergence relaxation carries part of
/// the lattice-scale error to the next step (`lattice`), the error of each
/// particle into its buffer and only the share 1 - carried of its
/// lattice-scale part projected.
fn fill_source(
    particles: &Particles,
    neighbours: &NeighbourList,
    scene: &Scene,
    scratch: &mut Scratch,
    lattice: Option<LatticeCarry>,
    dt: f64,
    body: &BodyForce,
) {
    let (refv, ppe) = (scene.refv, &scene.params.ppe);
    let (gamma, relaxation) = (ppe.gamma, ppe.density_relaxation_time);
    let n0 = refv.n0_number_density;
    // The divergence sees the walls moving with u_wall + dt f: the body
    // force's share of u* is carried to the walls by the hydrostatic
    // Neumann closure of the assembly, so counting the jump of dt g
    // between fluid and walls here too would load the walls twice (a still
    // tank then starts at twice rho g h). What is left is the velocity
    // relative to the wall, the impermeability the walls must enforce.
    scratch.delta.par_iter_mut().enumerate().for_each(|(i, u)| {
        let v = particles.velocity[i];
        *u = if particles.kind[i] == ParticleKind::Fluid {
            v
        } else {
            let f = body.at(particles.position[i]);
            [v[0] + dt * f[0], v[1] + dt * f[1]]
        };
    });
    let projected = &scratch.delta;
    let in_ppe = |i: usize| particles.kind[i].in_pressure_solve() && !particles.free_surface[i];
    // The source of eq. (9) (with the density relaxation, where on) and the divergence error.
    let source_and_error = |i: usize| {
        if !in_ppe(i) {
            return (0.0, 0.0);
        }
        let div = divergence(i, neighbours.of(i), &particles.position, projected, refv);
        let mixed = mixed_source(gamma, particles.density[i], dt, div, particles.number_density[i], n0);
        match relaxation {
            Some(tau) => {
                let n = smooth_number_density(i, neighbours.of(i), &particles.position, refv.re_laplacian);
                (
                    mixed + relaxation_source(tau, particles.density[i], dt, n, refv.n0_smooth),
                    (1.0 - gamma) * div - relaxation_target(tau, n, refv.n0_smooth),
                )
            }
            None => (mixed, (1.0 - gamma) * div),
        }
    };
    let Some(LatticeCarry { share: carried, error }) = lattice else {
        scratch.source.par_iter_mut().enumerate().for_each(|(i, s)| *s = source_and_error(i).0);
        return;
    };
    scratch.source.par_iter_mut().zip(error.par_iter_mut()).enumerate().for_each(|(i, (s, e))| (*s, *e) = source_and_error(i));
    // The lattice-scale part of the error is projected by the share 1 - carried only,
    // where the free surface leaves its average two-sided.
    let error = &*error;
    let on_surface = |j: usize| particles.kind[j] == ParticleKind::Fluid && particles.free_surface[j];
    scratch.source.par_iter_mut().enumerate().filter(|&(i, _)| in_ppe(i)).for_each(|(i, s)| {
        if let Some(rough) = lattice_scale_part(i, neighbours.of(i), &particles.position, error, in_ppe, on_surface, refv.re_laplacian) {
            *s -= particles.density[i] / dt * carried * rough;
        }
    });
}

/// Phase 5b, after the solve: the interpolated pressure of wall particles of
/// the second type.
fn interpolate_wall_pressure(
    particles: &mut Particles,
    neighbours: &NeighbourList,
    scene: &Scene,
    scratch: &mut Scratch,
    body: &BodyForce,
) {
    let store = &*particles;
    scratch.source.par_iter_mut().enumerate().for_each(|(i, s)| {
        *s = if store.kind[i] == ParticleKind::DummyWall {
            interpolated_wall_pressure(i, neighbours.of(i), store, body, scene.refv)
        } else {
            store.pressure[i]
        };
    });
    particles.pressure.copy_from_slice(&scratch.source);
}

/// Phase 6a: u = u* - dt grad(p) / rho by the case's gradient model
/// (eq. 13 or the corrected gradient) with the density weighting of the
/// PPE, and the matching position correction from x*, or x = x^n + dt u
/// where the projection read the step's start.
fn correct(particles: &mut Particles, neighbours: &NeighbourList, scene: &Scene, scratch: &mut Scratch, dt: f64, body: &BodyForce) {
    let store = &*particles;
    scratch.delta.par_iter_mut().enumerate().for_each(|(i, du)| {
        *du = if store.kind[i] == ParticleKind::Fluid {
            let g = pressure_gradient_at(i, store, neighbours.of(i), scene.refv, scene.params, body);
            [-dt * g[0] / store.density[i], -dt * g[1] / store.density[i]]
        } else {
            [0.0; 2]
        };
    });
    apply_velocity_change(particles, &scratch.delta, dt, PositionUpdate::of_correction(scene.params.projection_positions));
}

/// Phase 6b: the velocity smoothing by `epsilon` over `scope`. Velocities only: the positions of
/// the step are final. All changes come from the corrected velocities
/// before any is applied, so the result does not depend on particle order.
fn smooth_velocity(
    particles: &mut Particles,
    neighbours: &NeighbourList,
    scene: &Scene,
    scratch: &mut Scratch,
    epsilon: f64,
    scope: SmoothingScope,
) {
    let store = &*particles;
    let (re, n0) = (scene.refv.re_number_density, scene.refv.n0_number_density);
    let surface_only = scope == SmoothingScope::FreeSurface;
    scratch.delta.par_iter_mut().enumerate().for_each(|(i, du)| {
        *du = if store.kind[i] == ParticleKind::Fluid && (!surface_only || store.free_surface[i]) {
            xsph::velocity_change(i, neighbours.of(i), store, re, n0, epsilon)
        } else {
            [0.0; 2]
        };
    });
    particles.velocity.par_iter_mut().zip(scratch.delta.par_iter()).for_each(|(u, du)| {
        u[0] += du[0];
        u[1] += du[1];
    });
}

/// Fails on a non-finite state, naming the offending particle in `scratch`,
/// and answers the fluid particles outside the domain widened by `margin`,
/// m, by the escape policy ([`remove_outside`]), naming the first.
fn check_state(
    particles: &mut Particles,
    neighbours: &mut NeighbourList,
    scene: &Scene,
    scratch: &mut Scratch,
    margin: f64,
) -> Result<(), Divergence> {
    let domain = scene.domain;
    let d = [domain[0] - margin, domain[1] + margin, domain[2] - margin, domain[3] + margin];
    let bad_value = (0..particles.len()).find(|&i| {
        !(particles.position[i].iter().chain(&particles.velocity[i]).all(|v| v.is_finite()) && particles.pressure[i].is_finite())
    });
    if let Some(i) = bad_value {
        scratch.offender = Some(i);
        return Err(Divergence::NonFinite);
    }
    if let Some(i) = (0..particles.len()).find(|&i| outside(particles, i, d)) {
        scratch.offender = Some(i);
        remove_outside(particles, neighbours, d, i, scene.escape_limit)?;
    }
    Ok(())
}

/// grad(p) at fluid particle `i` by the case's gradient model (eq. 13 or the
/// corrected gradient) with the density weighting of the PPE.
fn pressure_gradient_at(
    i: usize,
    particles: &Particles,
    nbr: &[u32],
    refv: &ReferenceValues,
    params: &SimulationParams,
    body: &BodyForce,
) -> [f64; 2] {
    let weighting = params.ppe.density_weighting;
    let pair = |j: usize| weighting.relative(particles.density[i], particles.density[j]);
    match &params.pressure_gradient {
        PressureGradientModel::Modified => modified_gradient(i, nbr, particles, pair, refv),
        PressureGradientModel::Corrected(contact) => {
            // The hydrostatic gradient rho_i f matters only where the repulsion sheds part of the head.
            let head = if contact.head < 1.0 {
                let f = body.at(particles.position[i]);
                [particles.density[i] * f[0], particles.density[i] * f[1]]
            } else {
                [0.0; 2]
            };
            corrected_gradient(i, nbr, particles, pair, refv, contact, head)
        }
    }
}

/// How a velocity change moves the particles.
#[derive(Clone, Copy, PartialEq)]
enum PositionUpdate {
    /// x += dt du: the particles stand at x*, which the change corrects.
    WithChange,
    /// None: the particles stand at the step's start and move once, after
    /// the correction.
    Deferred,
    /// x += dt u with the changed u: that one move.
    Final,
}

impl PositionUpdate {
    /// The update of a velocity change before the correction (collision).
    fn before_correction(positions: ProjectionPositions) -> Self {
        match positions {
            ProjectionPositions::Predicted => PositionUpdate::WithChange,
            ProjectionPositions::Start => PositionUpdate::Deferred,
        }
    }

    /// The update of the correction's velocity change.
    fn of_correction(positions: ProjectionPositions) -> Self {
        match positions {
            ProjectionPositions::Predicted => PositionUpdate::WithChange,
            ProjectionPositions::Start => PositionUpdate::Final,
        }
    }
}

/// x += dt u for every particle.
fn advect(position: &mut [[f64; 2]], velocity: &[[f64; 2]], dt: f64) {
    position.par_iter_mut().zip(velocity.par_iter()).for_each(|(x, u)| {
        x[0] += dt * u[0];
        x[1] += dt * u[1];
    });
}

/// u += du for every particle, and its position moved as `update` says.
fn apply_velocity_change(particles: &mut Particles, delta: &[[f64; 2]], dt: f64, update: PositionUpdate) {
    particles.velocity.par_iter_mut().zip(particles.position.par_iter_mut()).zip(delta.par_iter()).for_each(|((u, x), du)| {
        u[0] += du[0];
        u[1] += du[1];
        match update {
            PositionUpdate::WithChange => {
                x[0] += dt * du[0];
                x[1] += dt * du[1];
            }
            PositionUpdate::Deferred => {}
            PositionUpdate::Final => {
                x[0] += dt * u[0];
                x[1] += dt * u[1];
            }
        }
    });
}
