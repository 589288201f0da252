//! What a simulation counts: the wall time of each phase of the step, what
//! one step did, and the totals of the pressure solves.

use std::time::Instant;

/// Totals of the pressure solves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// Number of solves.
    pub solves: u64,
    /// Sum of iterations.
    pub iterations: u64,
    /// Largest iteration count of one solve.
    pub max_iterations: usize,
    /// Largest final relative residual.
    pub max_residual: f64,
}

impl SolveStats {
    /// Counts one solve of `iterations` reaching `residual`.
    pub(crate) fn record(&mut self, iterations: usize, residual: f64) {
        self.solves += 1;
        self.iterations += iterations as u64;
        self.max_iterations = self.max_iterations.max(iterations);
        self.max_residual = self.max_residual.max(residual);
    }
}

/// What [`super::Simulation::advance`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdvanceInfo {
    /// Steps taken.
    pub steps: u64,
    /// Last step length, s.
    pub dt: f64,
    /// Pressure-solve totals over these steps.
    pub solves: SolveStats,
}

/// The timed phases of a step, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepPhase {
    Neighbours,
    Density,
    SurfaceTension,
    ExplicitForces,
    Collision,
    NumberDensity,
    PpeAssembly,
    PpeSolve,
    Correction,
    ParticleShifting,
}

impl StepPhase {
    /// All phases in step order.
    pub const ALL: [StepPhase; 10] = [
        StepPhase::Neighbours,
        StepPhase::Density,
        StepPhase::SurfaceTension,
        StepPhase::ExplicitForces,
        StepPhase::Collision,
        StepPhase::NumberDensity,
        StepPhase::PpeAssembly,
        StepPhase::PpeSolve,
        StepPhase::Correction,
        StepPhase::ParticleShifting,
    ];

    /// Name used in run summaries.
    pub fn name(self) -> &'static str {
        match self {
            StepPhase::Neighbours => "neighbours",
            StepPhase::Density => "density",
            StepPhase::SurfaceTension => "surface_tension",
            StepPhase::ExplicitForces => "explicit_forces",
            StepPhase::Collision => "collision",
            StepPhase::NumberDensity => "number_density",
            StepPhase::PpeAssembly => "ppe_assembly",
            StepPhase::PpeSolve => "ppe_solve",
            StepPhase::Correction => "correction",
            StepPhase::ParticleShifting => "particle_shifting",
        }
    }
}

/// Accumulated wall seconds per phase.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    seconds: [f64; StepPhase::ALL.len()],
}

impl PhaseTimes {
    /// Seconds spent in `phase` so far.
    pub fn get(&self, phase: StepPhase) -> f64 {
        self.seconds[phase as usize]
    }

    pub(super) fn time<T>(&mut self, phase: StepPhase, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        self.seconds[phase as usize] += start.elapsed().as_secs_f64();
        out
    }
}

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepInfo {
    /// Time step taken, s.
    pub dt: f64,
    /// Pressure-solve iterations.
    pub cg_iterations: usize,
    /// Final relative residual of the pressure solve.
    pub cg_residual: f64,
}
