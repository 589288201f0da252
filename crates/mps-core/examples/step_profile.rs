//! Milliseconds per step phase and pressure-solve iterations on the
//! benchmark tanks, the figures of docs/benchmarks.md that criterion does
//! not give:
//!
//!     cargo run --release -p mps-core --example step_profile -- [STEPS] [N...]
//!
//! Each tank takes 5 steps from rest before STEPS (default 20) timed steps.

use mps_core::step::StepPhase;
use mps_core::{Advance, SimulationParams};

#[path = "../benches/common/tank.rs"]
mod common;

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().expect("integer arguments"));
    let steps = args.next().unwrap_or(20);
    let sizes: Vec<usize> = args.collect();
    let sizes = if sizes.is_empty() { vec![10_000, 40_000, 160_000] } else { sizes };
    for n in sizes {
        let mut sim = common::tank(n, SimulationParams::default());
        let before = sim.phase_times().clone();
        let start = std::time::Instant::now();
        let info = sim.advance(Advance::Steps(steps as u64)).expect("stable");
        let wall = start.elapsed().as_secs_f64();
        let per_step = |s: f64| 1e3 * s / steps as f64;
        println!(
            "particles {}, {:.2} ms/step, CG iterations mean {:.1} max {}",
            sim.particles().len(),
            per_step(wall),
            info.solves.iterations as f64 / info.solves.solves as f64,
            info.solves.max_iterations
        );
        for phase in StepPhase::ALL {
            println!("  {:16} {:8.2} ms/step", phase.name(), per_step(sim.phase_times().get(phase) - before.get(phase)));
        }
    }
}
