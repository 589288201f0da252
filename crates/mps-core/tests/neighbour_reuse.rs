//! Keeping the neighbour list across steps must not change what a step
//! computes: runs that differ only in the skin, from none (the list is
//! rebuilt wherever any particle has moved, so every phase sees a list built
//! at its own positions) to a wide one (rebuilt rarely), must give the same
//! particle states bit for bit. Run on an optimised build (`cargo test
//! --release`); the debug build skips them, being too slow.

use mps_core::motion::{Dof, Harmonic, TankMotion};
use mps_core::tank::{FluidRegion, Tank};
use mps_core::{Advance, Particles, Phase, SavedState, Simulation, SimulationParams};

const STEPS: u64 = 200;

/// Two layers, water under a lighter oil, in a tank swayed near its first
/// natural frequency: the slow flow of sloshing, with an interface.
fn swayed_layers(skin: f64) -> Simulation {
    let (length, spacing) = (0.4, 0.01);
    let tank = Tank { length, height: 0.3, baffles: vec![] };
    let params = SimulationParams { neighbour_skin: skin, ..SimulationParams::default() };
    let layers = params.radii.max().ceil() as usize;
    let regions = [FluidRegion::rectangle([0.0, length], [0.0, 0.06], 0), FluidRegion::rectangle([0.0, length], [0.06, 0.12], 1)];
    let built = tank.particles(spacing, layers, &regions);
    let n = built.position.len();
    let phases = vec![Phase { density: 1000.0, viscosity: 1.0e-3 }, Phase { density: 780.0, viscosity: 1.0e-3 }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
    let mut sim = Simulation::new(particles, phases, spacing, params, [0.0, length, 0.0, 0.3]).expect("valid scene");
    let sway = Harmonic { dof: Dof::Sway, amplitude: 0.01, omega: 8.0, phase: 0.0 };
    sim.set_motion(Some(TankMotion { harmonics: vec![sway], table: None, center: [0.2, 0.06], ramp_duration: 0.0 })).expect("valid motion");
    sim
}

/// A collapsing water column: speeds above the free-fall floor, so that the
/// list must also be rebuilt within steps.
fn collapsing_column(skin: f64) -> Simulation {
    let (a, spacing) = (0.1, 0.01);
    let tank = Tank { length: 4.0 * a, height: 3.0 * a, baffles: vec![] };
    let params = SimulationParams { neighbour_skin: skin, ..SimulationParams::default() };
    let layers = params.radii.max().ceil() as usize;
    let built = tank.particles(spacing, layers, &[FluidRegion::rectangle([0.0, a], [0.0, 2.0 * a], 0)]);
    let n = built.position.len();
    let phases = vec![Phase { density: 1000.0, viscosity: 1.0e-3 }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
    Simulation::new(particles, phases, spacing, params, [0.0, 4.0 * a, 0.0, 3.0 * a]).expect("valid scene")
}

/// Runs each skin for `STEPS` steps and checks that every state equals the
/// first's bitwise; returns the rebuild count of each.
fn same_states_for_every_skin(scene: fn(f64) -> Simulation, skins: &[f64]) -> Vec<u64> {
    let runs: Vec<Simulation> = skins
        .iter()
        .map(|&skin| {
            let mut sim = scene(skin);
            sim.advance(Advance::Steps(STEPS)).expect("stable");
            sim
        })
        .collect();
    for (run, skin) in runs.iter().zip(skins).skip(1) {
        assert_eq!(run.time().to_bits(), runs[0].time().to_bits(), "time with skin {skin}");
        assert!(state_bits(run) == state_bits(&runs[0]), "states differ with skin {skin}");
    }
    runs.iter().map(Simulation::neighbour_rebuilds).collect()
}

/// Bit patterns of a particle state, for exact comparison.
fn state_bits(sim: &Simulation) -> Vec<u64> {
    let particles = sim.particles();
    particles.position.iter().chain(&particles.velocity).flatten().chain(&particles.pressure).map(|x| x.to_bits()).collect()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "run with --release")]
fn a_run_restored_halfway_goes_on_as_the_run_never_stopped() {
    let half = Advance::Steps(STEPS / 2);
    let mut whole = swayed_layers(0.2);
    whole.advance(half).expect("stable");
    let halfway = whole.particles().clone();
    let (time, steps) = (whole.time(), whole.step_count());
    whole.advance(half).expect("stable");
    // The restored run's list was built at the start positions, not where
    // the uninterrupted run last built its own.
    let mut restored = swayed_layers(0.2);
    let state =
        SavedState { position: &halfway.position, velocity: &halfway.velocity, pressure: &halfway.pressure, escaped: &[], time, steps };
    restored.restore_state(state).expect("same scene");
    restored.advance(half).expect("stable");
    assert!(state_bits(&restored) == state_bits(&whole), "the restored run differs");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "run with --release")]
fn sloshing_layers_are_the_same_whatever_the_skin() {
    let rebuilds = same_states_for_every_skin(swayed_layers, &[0.0, 0.2, 0.5]);
    eprintln!("rebuilds over {STEPS} steps for skins 0, 0.2, 0.5: {rebuilds:?}");
    assert!(rebuilds[0] >= STEPS, "without skin every step rebuilds");
    assert!(rebuilds[1] < STEPS / 2, "the default skin lasts several steps of sloshing");
    assert!(rebuilds[2] < rebuilds[1]);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "run with --release")]
fn a_collapsing_column_is_the_same_whatever_the_skin() {
    let rebuilds = same_states_for_every_skin(collapsing_column, &[0.0, 0.2, 0.5]);
    eprintln!("rebuilds over {STEPS} steps for skins 0, 0.2, 0.5: {rebuilds:?}");
    assert!(rebuilds[2] < rebuilds[0]);
}
