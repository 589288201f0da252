use mps_core::geometry::{FluidRegion, Tank};
use mps_core::{Advance, ParticleKind, Particles, Phase, Simulation, SimulationParams};
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let spacing = 0.01; let depth = 0.3;
    let tank = Tank { length: 0.4, height: 0.5, baffles: vec![] };
    let mut params = SimulationParams::default();
    if args.len() > 0 { params.ppe.gamma = args[0]; }
    if args.len() > 1 && args[1] == 0.0 { params.collision = None; }
    if args.len() > 2 { params.time_step = mps_core::timestep::TimeStepRule::Adaptive { courant: args[2], viscous_number: 0.125, dt_max: 1e-3 }; }
    if args.len() > 3 { params.radii.laplacian = args[3]; }
    if args.len() > 4 { params.gravity = [0.0, -args[4]]; }
    let layers = params.radii.max().ceil() as usize;
    let built = tank.particles(spacing, layers, &[FluidRegion { x: [0.0, 0.4], y: [0.0, depth], phase: 0 }]);
    let n = built.position.len();
    let mu: f64 = std::env::var("MU").map(|v| v.parse().unwrap()).unwrap_or(1e-3); let phases = vec![Phase { density: 1000.0, viscosity: mu }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
    let mut sim = Simulation::new(particles, phases, spacing, params, [0.0, 0.4, 0.0, 0.5]).unwrap();
    for k in 1..=20 {
        let t0 = std::time::Instant::now();
        let info = sim.advance(Advance::Until(0.1 * k as f64)).unwrap();
        let p = sim.particles();
        let (mut vmax, mut imax) = (0.0, 0);
        for i in 0..p.len() { if p.kind[i] == ParticleKind::Fluid { let v = p.velocity[i][0].hypot(p.velocity[i][1]); if v > vmax { vmax = v; imax = i; } } }
        let nfs = (0..p.len()).filter(|&i| p.kind[i]==ParticleKind::Fluid && p.free_surface[i]==1).count();
        let ke: f64 = (0..p.len()).filter(|&i| p.kind[i]==ParticleKind::Fluid).map(|i| p.velocity[i][0].powi(2)+p.velocity[i][1].powi(2)).sum::<f64>() / p.fluid_count() as f64; let urms = ke.sqrt();
        let top = |lo: f64, hi: f64| (0..p.len()).filter(|&i| p.kind[i]==ParticleKind::Fluid && p.position[i][0] > lo && p.position[i][0] < hi && p.number_density[i] > 0.5*sim.reference_values().n0_number_density).map(|i| p.position[i][1]).fold(0.0, f64::max);
        print!("L {:.4} R {:.4} ", top(0.0, 0.03), top(0.37, 0.4));
        println!("urms {:.4} t={:.1} steps {} dt {:.2e} it/solve {:.1} vmax {:.3} at ({:.3},{:.3}) n/n0 {:.3} fs {} | fluid fs count {} | {:.1} ms/step", urms, sim.time(), info.steps, info.dt, info.solves.iterations as f64 / info.solves.solves as f64, vmax, p.position[imax][0], p.position[imax][1], p.number_density[imax]/sim.reference_values().n0_number_density, p.free_surface[imax], nfs, t0.elapsed().as_secs_f64()*1e3/info.steps as f64);
    }
    let t = sim.phase_times();
    for ph in mps_core::step::StepPhase::ALL { print!("{} {:.3}s  ", ph.name(), t.get(ph)); }
    println!();
}
