//! Benchmarks of the hot phases on still-water tanks of about 10k, 40k and
//! 160k particles: neighbour search, PPE assembly plus solve, a whole step.
//! `cargo bench -p mps-core`; figures go to docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mps_core::geometry::{FluidRegion, Tank};
use mps_core::motion::frame::BodyForce;
use mps_core::neighbours::NeighbourList;
use mps_core::ppe::{mixed_source, PpeParams, PressureSystem};
use mps_core::{Advance, Particles, Phase, Simulation, SimulationParams};

/// A tank twice as long as the water is deep, with about `n` particles in all.
fn tank(n: usize) -> Simulation {
    // Fluid L x L/2 plus walls: about L^2/2/s^2 + 4 * 4 * 2L/s particles.
    let length = 1.0;
    let spacing = (length * length / 2.0 / n as f64).sqrt() * 0.96;
    let params = SimulationParams::default();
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

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("tank");
    group.sample_size(10);
    for n in [10_000usize, 40_000, 160_000] {
        let mut sim = tank(n);
        let count = sim.particles().len() as u64;
        group.throughput(Throughput::Elements(count));
        let radius = (sim.params().radii.max() + sim.params().neighbour_skin) * sim.reference_values().spacing;
        let mut list = NeighbourList::default();
        group.bench_with_input(BenchmarkId::new("neighbours", count), &(), |b, _| {
            b.iter(|| list.build(&sim.particles().position, radius))
        });
        let p = sim.particles();
        let refv = *sim.reference_values();
        let source: Vec<f64> = (0..p.len())
            .map(|i| mixed_source(0.01, p.density[i], 5e-4, 0.0, p.number_density[i], refv.n0_number_density))
            .collect();
        let mut system = PressureSystem::default();
        let mut pressure = p.pressure.clone();
        group.bench_with_input(BenchmarkId::new("ppe_assembly_and_solve", count), &(), |b, _| {
            b.iter(|| {
                system.assemble(&p.position, &list, &p.kind, &p.free_surface, &source, &p.density, &BodyForce::still([0.0, -9.81]), &refv);
                system.solve(&mut pressure, &p.kind, &PpeParams::default()).expect("converges")
            })
        });
        group.bench_with_input(BenchmarkId::new("step", count), &(), |b, _| b.iter(|| sim.advance(Advance::Steps(1)).expect("stable")));
    }
    group.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
