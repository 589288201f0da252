//! A 2-D dam break: a water column a wide and 2a high collapses in a tank 4a
//! long. The surge front x/a against T = t sqrt(2g/a) must follow the
//! experiment of Martin & Moyce (1952) within 10 % for T in [1, 2.5]. Run on
//! an optimised build (`cargo test --release`).

use mps_core::geometry::{FluidRegion, Tank};
use mps_core::{Advance, ParticleKind, Particles, Phase, Simulation, SimulationParams};

const G: f64 = 9.81;
/// Column width of Martin & Moyce's 2.25 in column, m.
const A: f64 = 0.146;

/// (T, x/a) read from Martin & Moyce (1952), fig. 2, n^2 = 2 column.
const MARTIN_MOYCE: [(f64, f64); 8] =
    [(1.19, 1.44), (1.43, 1.67), (1.63, 1.89), (1.83, 2.11), (1.98, 2.33), (2.20, 2.56), (2.32, 2.78), (2.51, 3.00)];

fn collapsing_column(spacing: f64) -> Simulation {
    let tank = Tank { length: 4.0 * A, height: 3.0 * A, baffles: vec![] };
    let params = SimulationParams::default();
    let layers = params.radii.max().ceil() as usize;
    let built = tank.particles(spacing, layers, &[FluidRegion::rectangle([0.0, A], [0.0, 2.0 * A], 0)]);
    let n = built.position.len();
    let phases = vec![Phase { density: 1000.0, viscosity: 1.0e-3 }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
    Simulation::new(particles, phases, spacing, params, [0.0, 4.0 * A, 0.0, 3.0 * A]).expect("valid scene")
}

/// Largest x of the fluid particles within two spacings of the bottom, m.
fn front(sim: &Simulation, spacing: f64) -> f64 {
    let p = sim.particles();
    (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Fluid && p.position[i][1] < 2.0 * spacing)
        .map(|i| p.position[i][0])
        .fold(0.0, f64::max)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "physics regression: run with --release")]
fn surge_front_follows_martin_and_moyce() {
    let spacing = A / 20.0;
    let mut sim = collapsing_column(spacing);
    let time_of = |t_star: f64| t_star / (2.0 * G / A).sqrt();
    let mut worst: f64 = 0.0;
    for (t_star, expected) in MARTIN_MOYCE {
        sim.advance(Advance::Until(time_of(t_star))).expect("stable");
        let z = front(&sim, spacing) / A;
        let error = (z - expected) / expected;
        eprintln!("T {t_star:.2}: x/a {z:.3}, Martin & Moyce {expected:.2}, error {:+.1} %", 100.0 * error);
        worst = worst.max(error.abs());
    }
    eprintln!("steps {}, worst error {:.1} %", sim.step_count(), 100.0 * worst);
    assert!(worst < 0.10, "front off Martin & Moyce by {:.1} %", 100.0 * worst);
}
