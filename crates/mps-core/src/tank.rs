//! Particles of a closed rectangular tank on a square lattice: fluid
//! rectangles inside, walls (two types, section 1.5) around, and vertical
//! baffles standing on the bottom.

use crate::particles::ParticleKind;

/// A displacement `amplitude * cos(wavenumber * x)` of a horizontal edge, m,
/// x from the tank's left wall: with `wavenumber = n pi / length` the n-th
/// standing mode of the tank. The default is a flat edge.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wave {
    /// m; negative puts a trough at the left wall.
    pub amplitude: f64,
    /// rad/m.
    pub wavenumber: f64,
}

impl Wave {
    /// The edge's displacement at `x`, m.
    pub fn at(&self, x: f64) -> f64 {
        self.amplitude * (self.wavenumber * x).cos()
    }
}

/// Fluid of one phase between x[0] and x[1] and between the bottom edge
/// y[0] + bottom_wave(x) and the top edge y[1] + top_wave(x), m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidRegion {
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub phase: u32,
    pub bottom_wave: Wave,
    pub top_wave: Wave,
}

impl FluidRegion {
    /// A rectangle with flat edges.
    pub fn rectangle(x: [f64; 2], y: [f64; 2], phase: u32) -> Self {
        Self { x, y, phase, ..Self::default() }
    }

    fn contains(&self, x: f64, y: f64) -> bool {
        x > self.x[0] && x < self.x[1] && y > self.y[0] + self.bottom_wave.at(x) && y < self.y[1] + self.top_wave.at(x)
    }
}

/// A vertical plate standing on the tank bottom, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Baffle {
    /// x of the plate's centre line.
    pub x: f64,
    pub height: f64,
    pub thickness: f64,
}

/// A closed tank [0, length] x [0, height].
#[derive(Clone, Debug, PartialEq)]
pub struct Tank {
    pub length: f64,
    pub height: f64,
    pub baffles: Vec<Baffle>,
}

/// Particles produced by [`Tank::particles`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TankParticles {
    pub position: Vec<[f64; 2]>,
    pub kind: Vec<ParticleKind>,
    pub phase: Vec<u32>,
}

impl Tank {
    fn in_baffle(&self, x: f64, y: f64) -> bool {
        self.baffles.iter().any(|b| (x - b.x).abs() < 0.5 * b.thickness && y < b.height)
    }

    fn is_solid(&self, x: f64, y: f64) -> bool {
        x < 0.0 || x > self.length || y < 0.0 || y > self.height || self.in_baffle(x, y)
    }

    /// Lattice points ((i + 1/2) s, (j + 1/2) s). Fluid points take the phase
    /// of the last region containing them; interior points outside every
    /// region stay empty. Solid points within `wall_layers` spacings of the
    /// interior become walls: WALL where an interior point lies within 1.5 s
    /// (the layer touching the fluid, diagonals included), DUMMY_WALL
    /// elsewhere. Fluid come first, walls after.
    pub fn particles(&self, spacing: f64, wall_layers: usize, regions: &[FluidRegion]) -> TankParticles {
        let s = spacing;
        let w = wall_layers as i64;
        let nx = (self.length / s).round() as i64;
        let ny = (self.height / s).round() as i64;
        let coord = |i: i64| (i as f64 + 0.5) * s;
        let interior = |i: i64, j: i64| i >= 0 && i < nx && j >= 0 && j < ny && !self.in_baffle(coord(i), coord(j));
        let mut out = TankParticles::default();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (coord(i), coord(j));
                if !interior(i, j) {
                    continue;
                }
                let phase = regions.iter().rev().find(|r| r.contains(x, y)).map(|r| r.phase);
                if let Some(phase) = phase {
                    out.position.push([x, y]);
                    out.kind.push(ParticleKind::Fluid);
                    out.phase.push(phase);
                }
            }
        }
        for j in -w..ny + w {
            for i in -w..nx + w {
                let (x, y) = (coord(i), coord(j));
                if !self.is_solid(x, y) && interior(i, j) {
                    continue;
                }
                let near = |reach: i64| (-reach..=reach).any(|dj| (-reach..=reach).any(|di| interior(i + di, j + dj)));
                if !near(w) {
                    continue;
                }
                let touching = (-1..=1).any(|dj| (-1..=1).any(|di| interior(i + di, j + dj)));
                out.position.push([x, y]);
                out.kind.push(if touching { ParticleKind::Wall } else { ParticleKind::DummyWall });
                out.phase.push(0);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_of_a_small_tank() {
        let tank = Tank { length: 0.1, height: 0.1, baffles: vec![] };
        let region = FluidRegion::rectangle([0.0, 0.1], [0.0, 0.05], 0);
        let built = tank.particles(0.01, 3, &[region]);
        let fluid = built.kind.iter().filter(|&&k| k == ParticleKind::Fluid).count();
        let wall = built.kind.iter().filter(|&&k| k == ParticleKind::Wall).count();
        let dummy = built.kind.iter().filter(|&&k| k == ParticleKind::DummyWall).count();
        assert_eq!(fluid, 50);
        // One ring of 10 + 1 + 1 per side around a 10 x 10 interior: 4 * 11 = 44 points.
        assert_eq!(wall, 44);
        assert_eq!(wall + dummy, 16 * 16 - 100);
    }

    #[test]
    fn baffle_cuts_the_fluid_and_adds_walls() {
        let tank = Tank { length: 0.2, height: 0.1, baffles: vec![Baffle { x: 0.1, height: 0.04, thickness: 0.02 }] };
        let region = FluidRegion::rectangle([0.0, 0.2], [0.0, 0.05], 0);
        let built = tank.particles(0.01, 3, &[region]);
        let fluid = built.kind.iter().filter(|&&k| k == ParticleKind::Fluid).count();
        assert_eq!(fluid, 100 - 8);
        assert!(built.position.iter().zip(&built.kind).all(|(x, &k)| k != ParticleKind::Fluid || (x[0] - 0.1).abs() > 0.01 || x[1] > 0.04));
    }

    #[test]
    fn a_wave_moves_the_interface_and_keeps_the_layers_in_contact() {
        // Two layers in a 0.2 m tank, their interface at 0.05 m displaced by 0.02 cos(pi x / 0.2).
        let s = 0.01;
        let tank = Tank { length: 0.2, height: 0.1, baffles: vec![] };
        let wave = Wave { amplitude: 0.02, wavenumber: std::f64::consts::PI / 0.2 };
        let lower = FluidRegion { top_wave: wave, ..FluidRegion::rectangle([0.0, 0.2], [0.0, 0.05], 0) };
        let upper = FluidRegion { bottom_wave: wave, ..FluidRegion::rectangle([0.0, 0.2], [0.05, 0.1], 1) };
        let built = tank.particles(s, 3, &[lower, upper]);
        let fluid: Vec<usize> = (0..built.kind.len()).filter(|&i| built.kind[i] == ParticleKind::Fluid).collect();
        assert_eq!(fluid.len(), 200, "the lattice is filled without gaps or overlaps");
        for &i in &fluid {
            let [x, y] = built.position[i];
            let expected = if y < 0.05 + wave.at(x) { 0 } else { 1 };
            assert_eq!(built.phase[i], expected, "particle at ({x}, {y})");
        }
        let lower_count = fluid.iter().filter(|&&i| built.phase[i] == 0).count();
        assert_eq!(lower_count, 100, "an odd mode moves as much fluid up as down");
    }
}
