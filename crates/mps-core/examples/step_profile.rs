//! Milliseconds per step phase and pressure-solve iterations on the
//! benchmark tanks for each preconditioner; then, on the last state, the
//! pressure solve alone with each and the multigrid setup alone (fastest of
//! 10): the figures of docs/benchmarks.md that criterion does not give.
//!
//!     cargo run --release -p mps-core --example step_profile -- [STEPS] [N...]
//!
//! Each tank takes 5 steps from rest before STEPS (default 20) timed steps.

use std::time::Instant;

use mps_core::motion::frame::BodyForce;
use mps_core::pressure::linalg::multigrid::Hierarchy;
use mps_core::pressure::{mixed_source, Head, PpeParams, PpePreconditioner, PressureSystem, RightHandSide};
use mps_core::simulation::StepPhase;
use mps_core::{Advance, Simulation, SimulationParams};

#[path = "../benches/common/tank.rs"]
mod common;

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().expect("integer arguments"));
    let steps = args.next().unwrap_or(20);
    let sizes: Vec<usize> = args.collect();
    let sizes = if sizes.is_empty() { vec![10_000, 40_000, 160_000] } else { sizes };
    for n in sizes {
        for preconditioner in [PpePreconditioner::Jacobi, PpePreconditioner::SmoothedAggregation] {
            let mut params = SimulationParams::default();
            params.ppe.preconditioner = preconditioner;
            let mut sim = common::tank(n, params);
            let before = sim.phase_times().clone();
            let start = Instant::now();
            let info = sim.advance(Advance::Steps(steps as u64)).expect("stable");
            let per_step = |s: f64| 1e3 * s / steps as f64;
            println!(
                "{preconditioner:?}: particles {}, {:.2} ms/step, CG iterations mean {:.1} max {}",
                sim.particles().len(),
                per_step(start.elapsed().as_secs_f64()),
                info.solves.iterations as f64 / info.solves.solves as f64,
                info.solves.max_iterations
            );
            for phase in StepPhase::ALL {
                println!("  {:16} {:8.2} ms/step", phase.name(), per_step(sim.phase_times().get(phase) - before.get(phase)));
            }
            if preconditioner == PpePreconditioner::SmoothedAggregation {
                solve_alone(&sim);
            }
        }
    }
}

/// The fastest of 10 repetitions of `f`, ms: on a shared machine the
/// minimum is the figure least disturbed by other work.
fn fastest_ms(mut f: impl FnMut()) -> f64 {
    (0..10)
        .map(|_| {
            let start = Instant::now();
            f();
            1e3 * start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Re-solves the PPE of the simulation's last state from its last pressure
/// with each preconditioner, and times the multigrid setup alone.
fn solve_alone(sim: &Simulation) {
    let particles = sim.particles();
    let refv = sim.reference_values();
    let mut list = mps_core::neighbours::NeighbourList::default();
    list.build(&particles.position, sim.params().neighbour_radius() * refv.spacing);
    let source: Vec<f64> = (0..particles.len())
        .map(|i| mixed_source(0.01, particles.density[i], 5e-4, 0.0, particles.number_density[i], refv.n0_number_density))
        .collect();
    let mut system = PressureSystem::default();
    system.assemble(
        particles,
        &list,
        &BodyForce::still([0.0, -9.81]),
        refv,
        &PpeParams::default(),
        RightHandSide { source: &source, capillary: None, head: Head::BodyForce },
    );
    for preconditioner in [PpePreconditioner::Jacobi, PpePreconditioner::SmoothedAggregation] {
        let params = PpeParams { preconditioner, ..sim.params().ppe };
        let mut pressure = particles.pressure.clone();
        let mut iterations = 0;
        let ms = fastest_ms(|| {
            pressure.copy_from_slice(&particles.pressure);
            iterations = system.solve(&mut pressure, &particles.kind, &params).expect("converges").iterations;
        });
        println!("  solve alone, {preconditioner:?}: {ms:.2} ms, {iterations} iterations");
    }
    let mut h = Hierarchy::default();
    let ms = fastest_ms(|| h.build(system.matrix()).expect("SPD"));
    println!(
        "  multigrid setup: {ms:.2} ms; unknowns per level {:?}, operator complexity {:.2}",
        h.sizes(),
        h.operator_complexity(system.matrix())
    );
}
