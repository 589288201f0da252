//! A fluid particle outside the tank: under `EscapePolicy::Stop` the step
//! fails naming it; under `EscapePolicy::Remove` it leaves the flow at the
//! end of the step, the rest of the tank goes on with its physics intact,
//! and a run restored with it removed goes on bitwise as the one that never
//! stopped. The stray particle is placed among the dummy walls beyond the
//! right wall, where the first step finds it out.

use mps_core::params::{EscapeLimit, EscapePolicy};
use mps_core::tank::{FluidRegion, Tank};
use mps_core::{Advance, Divergence, MpsError, ParticleKind, Particles, Phase, SavedState, Simulation, SimulationParams};

const RHO: f64 = 1000.0;
const G: f64 = 9.81;
const SPACING: f64 = 0.02;
const DEPTH: f64 = 0.2;
const LENGTH: f64 = 0.4;

/// Still water in a closed tank, and one more fluid particle `beyond`
/// spacings beyond the right wall's centre line, the last particle of the store.
fn tank_with_a_stray_at(escaped: EscapePolicy, beyond: f64) -> Simulation {
    let tank = Tank { length: LENGTH, height: 0.4, baffles: vec![] };
    let params = SimulationParams { escaped, ..SimulationParams::default() };
    let built = tank.particles(SPACING, params.radii.max().ceil() as usize, &[FluidRegion::rectangle([0.0, LENGTH], [0.0, DEPTH], 0)]);
    let (mut position, mut kind, mut phase) = (built.position, built.kind, built.phase);
    position.push([LENGTH + beyond * SPACING, 0.5 * DEPTH]);
    kind.push(ParticleKind::Fluid);
    phase.push(0);
    let n = position.len();
    let phases = vec![Phase { density: RHO, viscosity: 1.0e-3 }];
    let particles = Particles::new(position, vec![[0.0; 2]; n], kind, phase, &phases);
    Simulation::new(particles, phases, SPACING, params, [0.0, LENGTH, 0.0, 0.4]).expect("valid scene")
}

/// The stray two spacings out: among the dummy walls, found at the end of the first step.
fn tank_with_a_stray(escaped: EscapePolicy) -> Simulation {
    tank_with_a_stray_at(escaped, 2.0)
}

fn stray(sim: &Simulation) -> usize {
    sim.particles().len() - 1
}

/// Bit patterns of the positions, velocities and pressures.
fn state_bits(sim: &Simulation) -> Vec<u64> {
    let p = sim.particles();
    p.position.iter().chain(&p.velocity).flatten().chain(&p.pressure).map(|v| v.to_bits()).collect()
}

#[test]
fn under_stop_the_first_step_fails_on_the_particle_out() {
    let mut sim = tank_with_a_stray(EscapePolicy::Stop);
    let before = state_bits(&sim);
    match sim.advance(Advance::Steps(1)) {
        Err(MpsError::Diverged { reason: Divergence::LeftDomain, particle_id, step: 0, .. }) => {
            assert_eq!(particle_id, Some(sim.particles().particle_id[stray(&sim)]));
        }
        other => panic!("expected left_domain, got {other:?}"),
    }
    assert!(state_bits(&sim) == before, "a failed step must leave the state it started from");
    assert_eq!(sim.escape_limit(), None);
}

#[test]
fn past_the_limit_the_step_fails_and_removes_nothing() {
    let mut sim = tank_with_a_stray(EscapePolicy::Remove { limit: EscapeLimit::Count(0) });
    match sim.advance(Advance::Steps(1)) {
        Err(MpsError::Diverged { reason: Divergence::Escaped { count: 1, limit: 0 }, .. }) => {}
        other => panic!("expected escaped 1 > 0, got {other:?}"),
    }
    assert_eq!(sim.escaped_count(), 0);
    assert_eq!(sim.particles().kind[stray(&sim)], ParticleKind::Fluid);
}

#[test]
fn the_default_limit_is_a_thousandth_of_the_fluid_rounded_up() {
    let sim = tank_with_a_stray(EscapePolicy::Remove { limit: EscapeLimit::Share });
    let fluid = sim.particles().kind.iter().filter(|&&k| k == ParticleKind::Fluid).count();
    assert_eq!(sim.escape_limit(), Some(fluid.div_ceil(1000)));
}

/// Ten spacings out, farther than the neighbour list reaches (3.3 spacings
/// beyond the domain): the step's first phase finds it, before it can
/// stretch the grid.
#[test]
fn a_particle_beyond_the_lists_reach_is_removed_before_the_grid_is_built() {
    let mut stopped = tank_with_a_stray_at(EscapePolicy::Stop, 10.0);
    match stopped.advance(Advance::Steps(1)) {
        Err(MpsError::Diverged { reason: Divergence::LeftDomain, .. }) => {}
        other => panic!("expected left_domain, got {other:?}"),
    }
    let mut removed = tank_with_a_stray_at(EscapePolicy::Remove { limit: EscapeLimit::Count(1) }, 10.0);
    removed.advance(Advance::Steps(2)).expect("one particle out is within the limit");
    assert_eq!((removed.particles().kind[stray(&removed)], removed.escaped_count()), (ParticleKind::Escaped, 1));
}

#[test]
#[cfg_attr(debug_assertions, ignore = "physics regression: run with --release")]
fn a_removed_particle_leaves_the_flow_and_the_tank_stays_hydrostatic() {
    let mut sim = tank_with_a_stray(EscapePolicy::Remove { limit: EscapeLimit::Count(1) });
    sim.advance(Advance::Steps(1)).expect("one particle out is within the limit");
    let i = stray(&sim);
    let (kind, p) = (sim.particles().kind[i], sim.particles());
    assert_eq!((kind, sim.escaped_count()), (ParticleKind::Escaped, 1));
    assert_eq!((p.velocity[i], p.pressure[i], p.number_density[i]), ([0.0; 2], 0.0, 0.0));
    let left_at = p.position[i];
    // By 1 s the start's transient (+4% at 0.5 s, with or without the stray) has settled.
    sim.advance(Advance::Until(1.0)).expect("stable");
    let p = sim.particles();
    assert_eq!(p.position[i], left_at, "a removed particle stays where it left");
    assert_eq!(sim.escaped_count(), 1, "no other particle left the tank");
    // The bottom row's mean pressure against rho g (h - y), 2%, as the still tank's own test.
    let bottom: Vec<usize> = (0..p.len()).filter(|&j| p.kind[j] == ParticleKind::Fluid && p.position[j][1] < SPACING).collect();
    let mean = bottom.iter().map(|&j| p.pressure[j]).sum::<f64>() / bottom.len() as f64;
    let expected = RHO * G * (DEPTH - 0.5 * SPACING);
    assert!((mean - expected).abs() < 0.02 * expected, "bottom pressure {mean:.1} Pa, hydrostatic {expected:.1} Pa");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "run with --release")]
fn a_run_restored_with_a_particle_removed_goes_on_bitwise() {
    let policy = EscapePolicy::Remove { limit: EscapeLimit::Count(1) };
    let mut whole = tank_with_a_stray(policy);
    whole.advance(Advance::Steps(3)).expect("stable");
    let saved = whole.particles().clone();
    let (time, steps) = (whole.time(), whole.step_count());
    whole.advance(Advance::Steps(20)).expect("stable");
    let mut restored = tank_with_a_stray(policy);
    let escaped = [stray(&restored)];
    let state =
        SavedState { position: &saved.position, velocity: &saved.velocity, pressure: &saved.pressure, escaped: &escaped, time, steps };
    restored.restore_state(state).expect("same scene");
    assert_eq!(restored.escaped_count(), 1);
    restored.advance(Advance::Steps(20)).expect("stable");
    assert!(state_bits(&restored) == state_bits(&whole), "the restored run differs");
    assert_eq!(restored.particles().kind, whole.particles().kind);
}
