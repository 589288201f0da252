//! Benchmarks of the hot phases on still-water tanks of about 10k, 40k and
//! 160k particles: neighbour search, PPE assembly plus solve and a whole step
//! with each preconditioner.
//! `cargo bench -p mps-core`; figures go to docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mps_core::motion::frame::BodyForce;
use mps_core::neighbours::NeighbourList;
use mps_core::pressure::{mixed_source, Head, PpeParams, PpePreconditioner, PressureSystem, RightHandSide};
use mps_core::{Advance, SimulationParams};

#[path = "common/tank.rs"]
mod common;
use common::tank;

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("tank");
    group.sample_size(10);
    for n in [10_000usize, 40_000, 160_000] {
        let sim = tank(n, SimulationParams::default());
        let count = sim.particles().len() as u64;
        group.throughput(Throughput::Elements(count));
        let radius = sim.params().neighbour_radius() * sim.reference_values().spacing;
        let mut list = NeighbourList::default();
        group.bench_with_input(BenchmarkId::new("neighbours", count), &(), |b, _| b.iter(|| list.build(&sim.particles().position, radius)));
        for (name, preconditioner) in [("jacobi", PpePreconditioner::Jacobi), ("multigrid", PpePreconditioner::SmoothedAggregation)] {
            let particles = sim.particles();
            let refv = *sim.reference_values();
            let source: Vec<f64> = (0..particles.len())
                .map(|i| mixed_source(0.01, particles.density[i], 5e-4, 0.0, particles.number_density[i], refv.n0_number_density))
                .collect();
            let mut system = PressureSystem::default();
            let params = PpeParams { preconditioner, ..Default::default() };
            // Each solve starts from the pressure of the last step, as in a step.
            let mut pressure = particles.pressure.clone();
            group.bench_with_input(BenchmarkId::new(format!("ppe_assembly_and_solve_{name}"), count), &(), |b, _| {
                b.iter(|| {
                    pressure.copy_from_slice(&particles.pressure);
                    system.assemble(
                        particles,
                        &list,
                        &BodyForce::still([0.0, -9.81]),
                        &refv,
                        &PpeParams::default(),
                        RightHandSide { source: &source, capillary: None, head: Head::BodyForce },
                    );
                    system.solve(&mut pressure, &particles.kind, &params).expect("converges")
                })
            });
            let mut params = SimulationParams::default();
            params.ppe.preconditioner = preconditioner;
            let mut stepping = tank(n, params);
            group.bench_with_input(BenchmarkId::new(format!("step_{name}"), count), &(), |b, _| {
                b.iter(|| stepping.advance(Advance::Steps(1)).expect("stable"))
            });
        }
    }
    group.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
