//! The still-water tank the benchmarks and the step profile run on.

use mps_core::tank::{FluidRegion, Tank};
use mps_core::{Advance, Particles, Phase, Simulation, SimulationParams};

/// A tank twice as long as the water is deep, with about `n` particles in
/// all, after 5 steps from rest.
pub fn tank(n: usize, params: SimulationParams) -> Simulation {
    // Fluid L x L/2 plus walls: about L^2/2/s^2 + 4 * 4 * 2L/s particles.
    let length = 1.0;
    let spacing = (length * length / 2.0 / n as f64).sqrt() * 0.96;
    let layers = params.radii.max().ceil() as usize;
    let t = Tank { length, height: 0.6 * length, baffles: vec![] };
    let built = t.particles(spacing, layers, &[FluidRegion::rectangle([0.0, length], [0.0, 0.5 * length], 0)]);
    let count = built.position.len();
    let phases = vec![Phase { density: 1000.0, viscosity: 1.0e-3 }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; count], built.kind, built.phase, &phases);
    let mut sim = Simulation::new(particles, phases, spacing, params, [0.0, length, 0.0, 0.6 * length]).expect("valid");
    sim.advance(Advance::Steps(5)).expect("stable");
    sim
}
