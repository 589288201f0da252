//! A simulation: the particle store, its reference values and solver state,
//! and the loop that advances it in time.

use std::sync::Arc;

use rayon::{ThreadPool, ThreadPoolBuilder};

use crate::error::{Divergence, MpsError};
use crate::loads::{wall_faces, wall_forces, WallFace};
use crate::models::particle_shifting::ShiftingField;
use crate::models::surface_tension::TensionField;
use crate::motion::frame::BodyForce;
use crate::motion::{Kinematics, TankMotion};
use crate::neighbours::NeighbourList;
use crate::operators::ReferenceValues;
use crate::params::SimulationParams;
use crate::particles::{ParticleKind, Particles, Phase};
use crate::pressure::{DivergenceRelaxation, PressureSystem, SurfaceHead};

mod counters;
mod escapes;
mod scratch;
mod step;

pub use counters::{AdvanceInfo, PhaseTimes, SolveStats, StepInfo, StepPhase};
use scratch::Scratch;

/// How far to advance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Advance {
    /// A number of steps.
    Steps(u64),
    /// Until the given simulated time, s; the steps are evened out to land on it.
    Until(f64),
    /// One step of the sequence [`Advance::Until`] takes towards the given time,
    /// s: a run that observes every step (a per-step statistic) takes the same
    /// steps as one that does not. `fresh` rebuilds the preconditioner as the
    /// first solve of an `Until` advance does; the later steps towards the
    /// same time keep it, as within one `Until` advance.
    StepToward { until: f64, fresh: bool },
}

/// A state saved from a simulation, to be put back into one of the same
/// scene ([`Simulation::restore_state`]).
#[derive(Clone, Copy, Debug)]
pub struct SavedState<'a> {
    /// Positions of every particle in store order, m.
    pub position: &'a [[f64; 2]],
    /// Velocities, m/s.
    pub velocity: &'a [[f64; 2]],
    /// Pressures, Pa.
    pub pressure: &'a [f64],
    /// Indices of the fluid particles removed from the flow.
    pub escaped: &'a [usize],
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
}

/// A 2-D multiphase MPS simulation.
#[derive(Debug)]
pub struct Simulation {
    pub(crate) particles: Particles,
    pub(crate) phases: Vec<Phase>,
    /// Density of each phase, kg/m^3.
    pub(crate) phase_density: Vec<f64>,
    pub(crate) params: SimulationParams,
    pub(crate) refv: ReferenceValues,
    /// Fluid must stay inside [x0, x1] x [y0, y1], m.
    pub(crate) domain: [f64; 4],
    pub(crate) neighbours: NeighbourList,
    pub(crate) ppe: PressureSystem,
    pub(crate) scratch: Scratch,
    /// The surface-tension model's state; `None` where it is off.
    pub(crate) tension: Option<TensionField>,
    /// The particle shifting's state; `None` where it is off.
    pub(crate) shifting: Option<ShiftingField>,
    /// Each PPE particle's divergence error, 1/s: the share 1 - gamma of the
    /// divergence of u* less the density relaxation's target; `None` where
    /// [`DivergenceRelaxation`] is off.
    pub(crate) divergence_error: Option<Vec<f64>>,
    /// Magnitude of the previous pressure's gradient at each free-surface
    /// fluid particle, Pa/m, zero elsewhere: the gradient its Dirichlet head
    /// is taken along; `None` unless that head is
    /// [`SurfaceHead::PressureGradient`].
    pub(crate) head_gradient: Option<Vec<f64>>,
    pub(crate) timers: PhaseTimes,
    /// The tank's prescribed motion; `None` for a tank at rest.
    pub(crate) motion: Option<TankMotion>,
    pub(crate) time: f64,
    pub(crate) steps: u64,
    pub(crate) solve_stats: SolveStats,
    /// Rebuilds of the neighbour list by steps, since construction.
    pub(crate) neighbour_rebuilds: u64,
    /// The most fluid particles the run may lose; `None` where the first one
    /// out fails its step ([`crate::params::EscapePolicy`]).
    pub(crate) escape_limit: Option<usize>,
    /// Velocity scale below which the adaptive step without an acceleration
    /// limit does not grow: the free-fall speed sqrt(2 |g| h) over the
    /// initial fluid height h, m/s.
    velocity_floor: f64,
    /// Largest kinematic viscosity of the phases, m^2/s.
    kinematic_viscosity_max: f64,
    /// The largest sigma_ab / rho_ab of the surface tension, m^3/s^2, that
    /// the capillary limit of the step reads (0 without surface tension).
    tension_per_density_max: f64,
    /// The lattice's response time of the state the next step starts from,
    /// s ([`crate::timestep::lattice_time`]), set with the step by
    /// [`Simulation::next_time_step`] where the divergence relaxation reads
    /// it; infinite otherwise, and where nothing limits it (a still tank
    /// without gravity, viscosity or tension).
    pub(crate) lattice_time: f64,
    /// The caller-owned pool every parallel loop of this simulation runs in.
    pool: Arc<ThreadPool>,
    /// The faces of the walls, found on the first call of
    /// [`Simulation::wall_forces`].
    wall_faces: Option<Vec<WallFace>>,
}

impl Simulation {
    /// A simulation of `particles` with initial spacing `spacing` (m). The
    /// fluid must stay in `domain` = [x0, x1, y0, y1] (m), widened here by
    /// half a spacing so that a particle is out only once it has passed the
    /// centre line of the first wall layer.
    pub fn new(
        particles: Particles,
        phases: Vec<Phase>,
        spacing: f64,
        params: SimulationParams,
        domain: [f64; 4],
    ) -> Result<Self, MpsError> {
        params.validate()?;
        let invalid = |m: String| Err(MpsError::InvalidInput(m));
        if !(spacing.is_finite() && spacing > 0.0) {
            return invalid(format!("spacing_m: must be > 0, got {spacing}"));
        }
        if !(domain[0] < domain[1] && domain[2] < domain[3]) {
            return invalid("domain_m: needs x0 < x1 and y0 < y1".into());
        }
        if phases.is_empty() {
            return invalid("phases: at least one phase is needed".into());
        }
        for (k, ph) in phases.iter().enumerate() {
            if !(ph.density > 0.0 && ph.density.is_finite() && ph.viscosity >= 0.0 && ph.viscosity.is_finite()) {
                return invalid(format!("phases[{k}]: density must be > 0 and viscosity >= 0"));
            }
        }
        if let Some(st) = params.surface_tension.as_ref().filter(|st| st.phases != phases.len()) {
            return invalid(format!("interfacial_tension_n_m: a table for {} phases, but there are {}", st.phases, phases.len()));
        }
        let n = particles.len();
        if let Some(i) = particles.phase.iter().position(|&ph| ph as usize >= phases.len()) {
            return invalid(format!("phase[{i}]: {} is not an index into phases", particles.phase[i]));
        }
        if let Some(i) = (0..n).find(|&i| !particles.position[i].iter().chain(&particles.velocity[i]).all(|v| v.is_finite())) {
            return invalid(format!("position/velocity[{i}]: not finite"));
        }
        let half = 0.5 * spacing;
        let domain = [domain[0] - half, domain[1] + half, domain[2] - half, domain[3] + half];
        let fluid_y = particles.position.iter().zip(&particles.kind).filter(|(_, &k)| k == ParticleKind::Fluid).map(|(x, _)| x[1]);
        let (lo, hi) = fluid_y.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
        let g = (params.gravity[0].powi(2) + params.gravity[1].powi(2)).sqrt();
        let velocity_floor = if hi > lo { (2.0 * g * (hi - lo + spacing)).sqrt() } else { 0.0 };
        let kinematic_viscosity_max = phases.iter().map(|phase| phase.viscosity / phase.density).fold(0.0, f64::max);
        let tension_per_density_max = params.surface_tension.as_ref().map_or(0.0, |st| st.tension_per_density_max(&phases));
        let pool = Arc::new(
            ThreadPoolBuilder::new().num_threads(params.threads).build().map_err(|e| MpsError::InvalidInput(format!("threads: {e}")))?,
        );
        let refv = ReferenceValues::from_lattice(spacing, &params.radii);
        let escape_limit = params.escaped.limit(particles.fluid_count());
        let phase_density = phases.iter().map(|phase| phase.density).collect();
        let mut sim = Self {
            particles,
            phases,
            phase_density,
            refv,
            domain,
            neighbours: NeighbourList::default(),
            ppe: PressureSystem::default(),
            scratch: Scratch::new(n),
            tension: params.surface_tension.as_ref().map(|st| TensionField::new(n, st)),
            shifting: params.particle_shifting.map(|shifting| ShiftingField::new(n, shifting)),
            divergence_error: (params.ppe.divergence_relaxation != DivergenceRelaxation::Off).then(|| vec![0.0; n]),
            head_gradient: (params.ppe.free_surface_head == SurfaceHead::PressureGradient).then(|| vec![0.0; n]),
            timers: PhaseTimes::default(),
            motion: None,
            time: 0.0,
            steps: 0,
            solve_stats: SolveStats::default(),
            neighbour_rebuilds: 0,
            escape_limit,
            velocity_floor,
            kinematic_viscosity_max,
            tension_per_density_max,
            lattice_time: f64::INFINITY,
            params,
            pool,
            wall_faces: None,
        };
        sim.initialise_number_density();
        Ok(sim)
    }

    /// Number density and free-surface flags of the initial state, so that
    /// they are meaningful before the first step.
    fn initialise_number_density(&mut self) {
        let pool = Arc::clone(&self.pool);
        pool.install(|| {
            self.neighbours.build(&self.particles.position, self.params.neighbour_radius() * self.refv.spacing);
            let re = self.refv.re_number_density;
            for i in 0..self.particles.len() {
                self.particles.number_density[i] = crate::operators::number_density(i, self.neighbours.of(i), &self.particles.position, re);
            }
        });
    }

    /// The time step the rule gives for the current state. Where the
    /// divergence relaxation reads it, it also sets the lattice time of that
    /// state, which the next [`Simulation::step`] reads. Where either needs
    /// the acceleration, the neighbour list and the densities
    /// are first brought to the present positions (as the step's own first
    /// phases do), so that a state restored from a checkpoint gets the same
    /// step as the run that was never stopped.
    pub fn next_time_step(&mut self) -> Result<f64, MpsError> {
        let pool = Arc::clone(&self.pool);
        pool.install(|| {
            let rule = self.params.time_step;
            let lattice = self.params.ppe.divergence_relaxation == DivergenceRelaxation::Lattice;
            let acceleration = if rule.limits_acceleration() || lattice {
                self.acceleration_for_step().map_err(|reason| self.diverged(reason))?
            } else {
                0.0
            };
            let fastest = self.fastest_fluid_speed();
            let speed = if rule.floors_speed() { fastest.max(self.velocity_floor) } else { fastest };
            if lattice {
                let (l0, nu, sigma) = (self.refv.spacing, self.kinematic_viscosity_max, self.tension_per_density_max);
                self.lattice_time = crate::timestep::lattice_time(l0, fastest, nu, acceleration, sigma);
            }
            Ok(rule.step(self.refv.spacing, speed, self.kinematic_viscosity_max, acceleration, self.tension_per_density_max))
        })
    }

    /// The length of the next step towards `t_end`, s, or `None` once there:
    /// the steps are evened out to land on it, since a sliver of a last step
    /// would inflate the number-density source term, ~ 1/dt^2.
    fn step_toward(&mut self, t_end: f64) -> Result<Option<f64>, MpsError> {
        if t_end - self.time <= 1e-12 * t_end.abs().max(1.0) {
            return Ok(None);
        }
        let remaining = t_end - self.time;
        let dt = self.next_time_step()?;
        let count = (remaining / dt).ceil().max(1.0);
        Ok(Some(remaining / count))
    }

    /// The largest speed of a fluid particle, m/s.
    fn fastest_fluid_speed(&self) -> f64 {
        let particles = &self.particles;
        (0..particles.len())
            .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
            .map(|i| particles.velocity[i][0].hypot(particles.velocity[i][1]))
            .fold(0.0, f64::max)
    }

    /// The longest step the present state's flow allows
    /// ([`crate::timestep::stable_step`]), s, whatever the rule in force: a
    /// fixed step above it is the caller's to warn of.
    pub fn stable_time_step(&mut self) -> Result<f64, MpsError> {
        let pool = Arc::clone(&self.pool);
        pool.install(|| {
            let acceleration = self.acceleration_for_step().map_err(|reason| self.diverged(reason))?;
            let fastest = self.fastest_fluid_speed();
            let (l0, nu, sigma) = (self.refv.spacing, self.kinematic_viscosity_max, self.tension_per_density_max);
            Ok(crate::timestep::stable_step(l0, fastest, nu, acceleration, sigma))
        })
    }

    /// The error of a divergence found at the present step.
    pub(crate) fn diverged(&self, reason: Divergence) -> MpsError {
        let particle_id = self.scratch.offender.map(|i| self.particles.particle_id[i]);
        MpsError::Diverged { reason, step: self.steps, time: self.time, particle_id }
    }

    /// Advances the simulation. On a divergence the store holds the last good
    /// state and the error says where and why.
    ///
    /// The first pressure solve of every advance builds its multigrid
    /// hierarchy afresh (see [`crate::pressure::linalg::reuse`]), so that what a run
    /// computes never depends on state older than the last advance: a run
    /// restored from a checkpoint taken between advances goes on exactly as
    /// the run that was never stopped.
    pub fn advance(&mut self, how: Advance) -> Result<AdvanceInfo, MpsError> {
        if !matches!(how, Advance::StepToward { fresh: false, .. }) {
            self.ppe.invalidate_preconditioner();
        }
        let pool = Arc::clone(&self.pool);
        pool.install(|| self.advance_in_pool(how))
    }

    fn advance_in_pool(&mut self, how: Advance) -> Result<AdvanceInfo, MpsError> {
        let mut info = AdvanceInfo::default();
        let mut take = |sim: &mut Self, dt: f64| -> Result<StepInfo, MpsError> {
            let s = sim.step(dt)?;
            info.steps += 1;
            info.dt = s.dt;
            // This advance's own figures: the simulation's totals run from its construction.
            info.solves.record(s.cg_iterations, s.cg_residual);
            Ok(s)
        };
        match how {
            Advance::Steps(n) => {
                for _ in 0..n {
                    let dt = self.next_time_step()?;
                    take(self, dt)?;
                }
            }
            Advance::Until(t_end) => {
                while let Some(dt) = self.step_toward(t_end)? {
                    take(self, dt)?;
                }
            }
            Advance::StepToward { until, .. } => {
                if let Some(dt) = self.step_toward(until)? {
                    take(self, dt)?;
                }
            }
        }
        Ok(info)
    }

    /// The particle store.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The phase table.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The parameters in force.
    pub fn params(&self) -> &SimulationParams {
        &self.params
    }

    /// Reference values of the initial lattice.
    pub fn reference_values(&self) -> &ReferenceValues {
        &self.refv
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Completed steps.
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// Wall seconds per step phase since construction.
    pub fn phase_times(&self) -> &PhaseTimes {
        &self.timers
    }

    /// Pressure-solve totals since construction.
    pub fn solve_stats(&self) -> SolveStats {
        self.solve_stats
    }

    /// Sets the tank's motion (`None` for a tank at rest); the simulation
    /// then runs in the tank-fixed frame with the fictitious forces of
    /// [`crate::motion::frame`].
    pub fn set_motion(&mut self, motion: Option<TankMotion>) -> Result<(), MpsError> {
        if let Some(m) = &motion {
            m.validate()?;
        }
        self.motion = motion;
        Ok(())
    }

    /// Puts back a state saved from a simulation of the same scene: the
    /// positions, velocities and pressures (the warm start of the next solve)
    /// of every particle in store order, the fluid particles `escaped` had
    /// removed (their indices), the time and the step count. The
    /// wall particles must be where they are: the tank frame keeps them fixed.
    /// Everything else a step needs is recomputed from these, so the
    /// continued run is bitwise identical to one never stopped (same thread
    /// count). The neighbour list is not state: each phase finds in it every
    /// pair within its radius, whenever the list was built (see
    /// [`crate::simulation`]), so a list built at other positions than the
    /// uninterrupted run's gives the same sums, only its rebuild count differs.
    pub fn restore_state(&mut self, state: SavedState<'_>) -> Result<(), MpsError> {
        let SavedState { position, velocity, pressure, escaped, time, steps } = state;
        let n = self.particles.len();
        if position.len() != n || velocity.len() != n || pressure.len() != n {
            return Err(MpsError::InvalidInput(format!("checkpoint: holds {} particles, the scene {n}", position.len())));
        }
        let finite = position.iter().chain(velocity).flatten().chain(pressure).all(|v| v.is_finite());
        if !(finite && time.is_finite() && time >= 0.0) {
            return Err(MpsError::InvalidInput("checkpoint: non-finite state or negative time".into()));
        }
        let kind = &self.particles.kind;
        // The walls are fixed in the tank frame: a state that moves one is another scene's.
        if let Some(i) = (0..n).find(|&i| kind[i].is_wall() && position[i] != self.particles.position[i]) {
            return Err(MpsError::InvalidInput(format!(
                "checkpoint: position[{i}] moves a wall particle, which the tank frame keeps fixed"
            )));
        }
        if let Some(&i) = escaped.iter().find(|&&i| i >= n || kind[i].is_wall()) {
            return Err(MpsError::InvalidInput(format!("checkpoint: escaped particle {i} is not a fluid particle of the scene")));
        }
        self.particles.position.copy_from_slice(position);
        self.particles.velocity.copy_from_slice(velocity);
        self.particles.pressure.copy_from_slice(pressure);
        let kind = &mut self.particles.kind;
        kind.iter_mut().filter(|k| **k == ParticleKind::Escaped).for_each(|k| *k = ParticleKind::Fluid);
        escaped.iter().for_each(|&i| kind[i] = ParticleKind::Escaped);
        self.neighbours.invalidate();
        self.time = time;
        self.steps = steps;
        Ok(())
    }

    /// Fluid particles removed from the flow since the start
    /// ([`crate::params::EscapePolicy::Remove`]).
    pub fn escaped_count(&self) -> usize {
        escapes::escaped_count(&self.particles.kind)
    }

    /// The most fluid particles the run may lose before a step fails; `None`
    /// where the first one out stops it ([`crate::params::EscapePolicy::Stop`]).
    pub fn escape_limit(&self) -> Option<usize> {
        self.escape_limit
    }

    /// The tank's displacement and angle at time `t`, s (zero at rest).
    pub fn tank_kinematics(&self, t: f64) -> Kinematics {
        self.motion.as_ref().map_or_else(Kinematics::default, |m| m.at(t))
    }

    /// The tank frame's body force at time `t`, s.
    pub(crate) fn body_force(&self, t: f64) -> BodyForce {
        match &self.motion {
            None => BodyForce::still(self.params.gravity),
            Some(m) => BodyForce::of_tank(self.params.gravity, &m.at(t), m.center),
        }
    }

    /// The faces of the walls ([`crate::loads::wall_faces`]), found once.
    pub fn wall_faces(&mut self) -> &[WallFace] {
        let (particles, spacing, domain) = (&self.particles, self.refv.spacing, self.domain);
        self.wall_faces.get_or_insert_with(|| wall_faces(particles, spacing, domain))
    }

    /// The liquid's force on each particle of the tank in the present state,
    /// N/m per unit width, tank frame (zero for fluid particles): the
    /// pressure of the last solve on the walls' faces and the viscous stress,
    /// as [`crate::loads`] has them. The neighbour list is first brought to
    /// the present positions.
    pub fn wall_forces(&mut self) -> Result<Vec<[f64; 2]>, MpsError> {
        let pool = Arc::clone(&self.pool);
        pool.install(|| {
            self.refresh_neighbour_list().map_err(|reason| self.diverged(reason))?;
            let (spacing, domain, body) = (self.refv.spacing, self.domain, self.body_force(self.time));
            let particles = &self.particles;
            let faces = self.wall_faces.get_or_insert_with(|| wall_faces(particles, spacing, domain));
            Ok(wall_forces(particles, &self.neighbours, faces, &body, self.params.viscosity, &self.refv))
        })
    }

    /// Pairs in the neighbour list in use (its last build).
    pub fn neighbour_pairs(&self) -> usize {
        self.neighbours.pair_count()
    }

    /// Rebuilds of the neighbour list by steps since construction; fewer
    /// than the steps while particles move less than the skin per step.
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.neighbour_rebuilds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::surface_tension::SurfaceTensionParams;
    use crate::tank::{FluidRegion, Tank};

    #[test]
    fn a_tension_table_for_other_phases_is_an_input_error() {
        let spacing = 0.02;
        let tank = Tank { length: 0.2, height: 0.2, baffles: vec![] };
        let built = tank.particles(
            spacing,
            4,
            &[FluidRegion::rectangle([0.0, 0.2], [0.0, 0.05], 0), FluidRegion::rectangle([0.0, 0.2], [0.05, 0.1], 1)],
        );
        let phases = vec![Phase { density: 1300.0, viscosity: 1e-3 }, Phase { density: 1000.0, viscosity: 1e-3 }];
        let n = built.position.len();
        let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
        let one_phase = SurfaceTensionParams { radius: 3.1, pair_tension: vec![0.0], phases: 1, free_surface_tension: None };
        let params = SimulationParams { surface_tension: Some(one_phase), ..SimulationParams::default() };
        match Simulation::new(particles, phases, spacing, params, [0.0, 0.2, 0.0, 0.2]) {
            Err(MpsError::InvalidInput(m)) => assert!(m.starts_with("interfacial_tension_n_m"), "{m}"),
            other => panic!("expected an input error, got {:?}", other.err()),
        }
    }
}
