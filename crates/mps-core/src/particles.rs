//! The particle store: one structure of arrays holding every per-particle
//! quantity, allocated once at construction and never reallocated, so that
//! views handed to Python stay valid between steps.

/// What a particle is, after section 1.5 of Wen, Zhao & Wan (2021).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ParticleKind {
    /// A liquid particle of any phase.
    Fluid = 0,
    /// A wall particle of the first type: the single layer touching the fluid,
    /// whose pressure is solved in the PPE.
    Wall = 1,
    /// A wall particle of the second type: it fills the kernel support behind
    /// the wall and its pressure is interpolated from its neighbours.
    DummyWall = 2,
    /// A fluid particle that left the tank and was removed from the flow
    /// ([`crate::params::EscapePolicy::Remove`]): it is in no neighbour list
    /// and takes part in no phase, and keeps the position it left at, with
    /// zero velocity and pressure. Only the core marks a particle so.
    Escaped = 3,
}

impl ParticleKind {
    /// The kind a scene is built with of the given code (0, 1, 2), or `None`
    /// (an escaped particle is the core's mark, not a kind to build).
    pub fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Self::Fluid),
            1 => Some(Self::Wall),
            2 => Some(Self::DummyWall),
            _ => None,
        }
    }

    /// Whether the particle is part of the tank: a wall particle of either type.
    pub fn is_wall(self) -> bool {
        matches!(self, Self::Wall | Self::DummyWall)
    }

    /// Whether the particle may have a row in the pressure solve: fluid, or
    /// a wall particle of the first type.
    pub fn in_pressure_solve(self) -> bool {
        matches!(self, Self::Fluid | Self::Wall)
    }
}

/// Per-phase material constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase {
    /// Density, kg/m^3.
    pub density: f64,
    /// Dynamic viscosity, Pa s.
    pub viscosity: f64,
}

/// Structure-of-arrays particle storage. Every column has one entry per
/// particle; any reordering must permute all columns together.
#[derive(Clone, Debug)]
pub struct Particles {
    /// Position in the tank frame, m.
    pub position: Vec<[f64; 2]>,
    /// Velocity in the tank frame, m/s.
    pub velocity: Vec<[f64; 2]>,
    /// Gauge pressure, Pa.
    pub pressure: Vec<f64>,
    /// Particle number density, eq. (7), at the end of the last step.
    pub number_density: Vec<f64>,
    /// Kind of particle.
    pub kind: Vec<ParticleKind>,
    /// Index into the phase table.
    pub phase: Vec<u32>,
    /// Density used by the PPE and the pressure gradient, kg/m^3. Equal to the
    /// phase density unless density smoothing, eq. (14), changed it.
    pub density: Vec<f64>,
    /// Dynamic viscosity of the particle, Pa s.
    pub viscosity: Vec<f64>,
    /// Whether the free-surface test, eqs. (11)-(12), holds.
    pub free_surface: Vec<bool>,
    /// Stable identifier, fixed at construction.
    pub particle_id: Vec<u64>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when the store holds no particle.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Builds a store from positions, velocities, kinds and phases; density and
    /// viscosity come from the phase table, ids are the input order.
    pub fn new(position: Vec<[f64; 2]>, velocity: Vec<[f64; 2]>, kind: Vec<ParticleKind>, phase: Vec<u32>, phases: &[Phase]) -> Self {
        let n = position.len();
        let density = phase.iter().map(|&index| phases[index as usize].density).collect();
        let viscosity = phase.iter().map(|&index| phases[index as usize].viscosity).collect();
        Self {
            position,
            velocity,
            pressure: vec![0.0; n],
            number_density: vec![0.0; n],
            kind,
            phase,
            density,
            viscosity,
            free_surface: vec![false; n],
            particle_id: (0..n as u64).collect(),
        }
    }

    /// Number of fluid particles still in the flow.
    pub fn fluid_count(&self) -> usize {
        self.kind.iter().filter(|&&k| k == ParticleKind::Fluid).count()
    }
}

#[cfg(test)]
impl Particles {
    /// A store at rest of the given positions, kinds and phases, every phase
    /// of water (1000 kg/m^3, 1e-3 Pa s): for the models' tests, which set
    /// the other columns they read.
    pub(crate) fn at_rest(position: Vec<[f64; 2]>, kind: Vec<ParticleKind>, phase: Vec<u32>) -> Self {
        let phases = vec![Phase { density: 1000.0, viscosity: 1e-3 }; phase.iter().max().map_or(1, |&last| last as usize + 1)];
        let n = position.len();
        Self::new(position, vec![[0.0; 2]; n], kind, phase, &phases)
    }
}
