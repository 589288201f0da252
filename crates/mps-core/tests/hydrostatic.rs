//! Still water in a closed tank: the pressure at the bottom must be rho g h
//! and the water must stay at rest. Run on an optimised build
//! (`cargo test --release`); the debug build skips it, being too slow.

use mps_core::tank::{FluidRegion, Tank};
use mps_core::{Advance, ParticleKind, Particles, Phase, Simulation, SimulationParams};

const RHO: f64 = 1000.0;
const G: f64 = 9.81;

fn still_tank(spacing: f64, depth: f64, params: SimulationParams) -> Simulation {
    let tank = Tank { length: 0.4, height: 0.5, baffles: vec![] };
    let layers = params.radii.max().ceil() as usize;
    let built = tank.particles(spacing, layers, &[FluidRegion::rectangle([0.0, 0.4], [0.0, depth], 0)]);
    let n = built.position.len();
    let phases = vec![Phase { density: RHO, viscosity: 1.0e-3 }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
    Simulation::new(particles, phases, spacing, params, [0.0, 0.4, 0.0, 0.5]).expect("valid scene")
}

/// Mean pressure of fluid particles within `radius` of `point`.
fn probe(sim: &Simulation, point: [f64; 2], radius: f64) -> f64 {
    let particles = sim.particles();
    let (sum, count) = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
        .filter(|&i| (particles.position[i][0] - point[0]).hypot(particles.position[i][1] - point[1]) < radius)
        .fold((0.0, 0), |(s, c), i| (s + particles.pressure[i], c + 1));
    sum / count as f64
}

#[test]
#[cfg_attr(debug_assertions, ignore = "physics regression: run with --release")]
fn bottom_pressure_is_hydrostatic_and_water_stays_still() {
    let (spacing, depth) = (0.01, 0.3);
    let mut sim = still_tank(spacing, depth, SimulationParams::default());
    let probe_at = [0.2, 0.02];
    let expected = RHO * G * (depth - probe_at[1]);
    sim.advance(Advance::Until(1.0)).expect("stable");
    let mut samples = Vec::new();
    for k in 1..=100 {
        sim.advance(Advance::Until(1.0 + 0.01 * k as f64)).expect("stable");
        samples.push(probe(&sim, probe_at, 2.0 * spacing));
    }
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let rms = (samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
    let particles = sim.particles();
    let speed = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
        .map(|i| particles.velocity[i][0].hypot(particles.velocity[i][1]))
        .fold(0.0, f64::max);
    eprintln!("mean {mean:.1} Pa, expected {expected:.1} Pa, rms {rms:.1} Pa, max speed {speed:.4} m/s, steps {}", sim.step_count());
    assert!((mean - expected).abs() < 0.02 * expected, "mean {mean} vs {expected}");
    assert!(rms < 0.05 * expected, "rms {rms}");
    assert!(speed < 0.05, "max speed {speed}");
}

/// The first pressure solve of a tank at rest must already be hydrostatic
/// along the bottom, at the side walls as in the middle: the wall closure
/// and the divergence source must not both carry the water's weight (which
/// doubles the pressure), nor neither (which lets it sag at the corners).
#[test]
fn first_solve_is_hydrostatic_along_the_bottom() {
    let (spacing, depth) = (0.01, 0.3);
    let mut sim = still_tank(spacing, depth, SimulationParams::default());
    sim.advance(Advance::Steps(1)).expect("stable");
    for x in [0.005, 0.025, 0.105, 0.205, 0.395] {
        let point = [x, 0.005];
        let expected = RHO * G * (depth - point[1]);
        let pressure = probe(&sim, point, 0.5 * spacing);
        assert!((pressure - expected).abs() < 0.02 * expected, "p({x}, 0.005) = {pressure:.1} Pa, hydrostatic {expected:.1} Pa");
    }
}

/// The free-surface head taken along the pressure's own gradient
/// (`SurfaceHead::PressureGradient`) must in still water be the body force's,
/// rho g l0 / 2 for a centre half a spacing below the edge: it differs from
/// it only where the flow sets the gradient.
#[test]
fn pressure_gradient_head_of_still_water_is_the_hydrostatic_head() {
    let (spacing, depth) = (0.01, 0.3);
    let mut params = SimulationParams::default();
    params.ppe.free_surface_head = mps_core::pressure::SurfaceHead::PressureGradient;
    let mut sim = still_tank(spacing, depth, params);
    sim.advance(Advance::Steps(20)).expect("stable");
    let particles = sim.particles();
    let heads: Vec<f64> = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid && particles.free_surface[i])
        .filter(|&i| (0.05..0.35).contains(&particles.position[i][0]) && particles.position[i][1] > depth - spacing)
        .map(|i| particles.pressure[i])
        .collect();
    let expected = RHO * G * spacing / 2.0;
    assert!(heads.len() >= 25, "{} surface particles in the middle", heads.len());
    let mean = heads.iter().sum::<f64>() / heads.len() as f64;
    let worst = heads.iter().map(|h| (h - expected).abs()).fold(0.0, f64::max);
    eprintln!("{} surface heads: mean {mean:.2} Pa, worst off by {worst:.2} Pa, hydrostatic {expected:.2} Pa", heads.len());
    assert!((mean - expected).abs() < 0.02 * expected, "mean head {mean:.2} Pa against {expected:.2} Pa");
    assert!(worst < 0.10 * expected, "worst head off by {worst:.2} Pa of {expected:.2} Pa");
}
