//! Runs one benchmark tank with the default parameters and prints its size
//! and the time per step: a plain process to measure from outside, for the
//! peak resident memory (`/usr/bin/time -v`) or a sampling profile (`perf
//! record`) of docs/benchmarks.md.
//!
//!     cargo run --release -p mps-core --example tank_run -- [N] [STEPS]
//!
//! N (default 160,000) is the tank's approximate particle count; the tank
//! takes 5 steps from rest, then STEPS (default 10) more.

use std::time::Instant;

use mps_core::{Advance, SimulationParams};

#[path = "../benches/common/tank.rs"]
mod common;

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<usize>().expect("integer arguments"));
    let n = args.next().unwrap_or(160_000);
    let steps = args.next().unwrap_or(10);
    let mut sim = common::tank(n, SimulationParams::default());
    let start = Instant::now();
    let info = sim.advance(Advance::Steps(steps as u64)).expect("stable");
    println!(
        "particles {}, {:.2} ms/step, CG iterations mean {:.1}",
        sim.particles().len(),
        1e3 * start.elapsed().as_secs_f64() / steps as f64,
        info.solves.iterations as f64 / info.solves.solves as f64
    );
}
