use mps_core::geometry::{FluidRegion, Tank};
use mps_core::{Advance, ParticleKind, Particles, Phase, Simulation, SimulationParams};
fn main() {
    let spacing = 0.01; let depth = 0.3;
    let tank = Tank { length: 0.4, height: 0.5, baffles: vec![] };
    let params = SimulationParams::default();
    let layers = params.radii.max().ceil() as usize;
    let built = tank.particles(spacing, layers, &[FluidRegion { x: [0.0, 0.4], y: [0.0, depth], phase: 0 }]);
    let n = built.position.len();
    let phases = vec![Phase { density: 1000.0, viscosity: 1e-3 }];
    let particles = Particles::new(built.position, vec![[0.0; 2]; n], built.kind, built.phase, &phases);
    let mut sim = Simulation::new(particles, phases, spacing, params, [0.0, 0.4, 0.0, 0.5]).unwrap();
    for steps in [600u64] {
        sim.advance(Advance::Steps(steps)).unwrap();
        let p = sim.particles();
        println!("after {} steps t={:.4}", sim.step_count(), sim.time());
        for jy in (0..6).rev() { for ix in 0..8 { let (x0,y0)=(ix as f64*0.05, jy as f64*0.05); let sel: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i]==ParticleKind::Fluid && p.position[i][0]>=x0 && p.position[i][0]<x0+0.05 && p.position[i][1]>=y0 && p.position[i][1]<y0+0.05).collect(); let m = sel.len().max(1) as f64; let u: f64 = sel.iter().map(|&i| p.velocity[i][0]).sum::<f64>()/m; let v: f64 = sel.iter().map(|&i| p.velocity[i][1]).sum::<f64>()/m; let r: f64 = (sel.iter().map(|&i| p.velocity[i][0].powi(2)+p.velocity[i][1].powi(2)).sum::<f64>()/m).sqrt(); print!("({:+.3},{:+.3}|{:.3}) ", u, v, r); } println!(); }
        for &xc in &[] as &[f64] {
            let mut rows: Vec<usize> = (0..p.len()).filter(|&i| (p.position[i][0]-xc).abs() < 0.004 && p.position[i][1] < 0.31 && p.position[i][1] > -0.04).collect();
            rows.sort_by(|&a,&b| p.position[b][1].partial_cmp(&p.position[a][1]).unwrap());
            print!("x={xc}: ");
            for &i in rows.iter().take(40).step_by(3) { print!("[y {:.3} k{} fs{} p {:.0}/{:.0} v {:.4} n {:.3}] ", p.position[i][1], p.kind[i] as u8, p.free_surface[i], p.pressure[i], 9810.0*(0.3-p.position[i][1]), p.velocity[i][1], p.number_density[i]/sim.reference_values().n0_number_density); }
            println!();
        }
    }
}
