//! The liquid's load on the tank: the force on each wall particle, per unit
//! width, from the pressure on its faces towards the liquid and from the
//! viscous stress of the liquid beside it. Summed over the walls it is the
//! force and moment that the liquid puts on the tank (docs/loads.md).
//!
//! Pressure: a wall particle of the first type stands for a lattice cell of
//! side l0; each side of that cell that borders the tank's inside is a face
//! of the wall, and the liquid presses on it with the wall particle's
//! pressure carried half a spacing along the hydrostatic gradient rho f to
//! the face, p_w + rho_w f . n l0 / 2, over the length l0 (n the face's unit
//! normal into the liquid). A dry wall particle (the free-surface test holds
//! for it) carries no load. A corner cell, which touches the inside only
//! diagonally, has no face.
//!
//! Viscosity: the reaction of each wall neighbour's term of the fluid
//! particle's viscous acceleration, eq. (16): the wall at j takes
//! m_i C mu_i (u_i - u_j) W_ij / rho_i from fluid particle i, m_i = rho_i l0^2,
//! C the Laplacian's coefficient 2d / (lambda n0). Pair by pair it is the
//! opposite of what the fluid receives, so the tank takes exactly the
//! momentum the walls give the liquid.

use std::collections::HashSet;

use rayon::prelude::*;

use crate::kernel::weight_between;
use crate::models::viscosity::ViscosityMean;
use crate::motion::frame::BodyForce;
use crate::neighbours::NeighbourList;
use crate::operators::ReferenceValues;
use crate::particles::{ParticleKind, Particles};

/// One face of a wall particle's cell that borders the tank's inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallFace {
    /// Index of the wall particle (of the first type).
    pub particle: usize,
    /// Unit normal of the face, from the wall into the liquid.
    pub normal: [f64; 2],
}

/// The faces of the wall particles of the first type in `particles` (on a
/// lattice of spacing `spacing`, m): each of the four sides of a wall
/// particle's cell whose neighbouring lattice site lies inside `inside` =
/// [x0, x1, y0, y1] (m) and holds no wall particle. Read from the positions
/// the walls were built at, which the tank frame keeps.
pub fn wall_faces(particles: &Particles, spacing: f64, inside: [f64; 4]) -> Vec<WallFace> {
    let site = |x: [f64; 2]| ((x[0] / spacing).floor() as i64, (x[1] / spacing).floor() as i64);
    let walls: HashSet<(i64, i64)> =
        (0..particles.len()).filter(|&i| particles.kind[i].is_wall()).map(|i| site(particles.position[i])).collect();
    let mut faces = Vec::new();
    for i in (0..particles.len()).filter(|&i| particles.kind[i] == ParticleKind::Wall) {
        let x = particles.position[i];
        for normal in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
            let next = [x[0] + spacing * normal[0], x[1] + spacing * normal[1]];
            let within = next[0] > inside[0] && next[0] < inside[1] && next[1] > inside[2] && next[1] < inside[3];
            if within && !walls.contains(&site(next)) {
                faces.push(WallFace { particle: i, normal });
            }
        }
    }
    faces
}

/// The liquid's force on each particle, N/m (zero for fluid particles), in
/// the tank frame: the pressure on `faces` under the body force `body`, and
/// where `viscosity` is on, the viscous reaction of every wall particle
/// within the Laplacian radius of a fluid particle (see the module notes).
/// `neighbours` must hold every pair within the Laplacian radius.
pub fn wall_forces(
    particles: &Particles,
    neighbours: &NeighbourList,
    faces: &[WallFace],
    body: &BodyForce,
    viscosity: Option<ViscosityMean>,
    refv: &ReferenceValues,
) -> Vec<[f64; 2]> {
    let l0 = refv.spacing;
    let mut force: Vec<[f64; 2]> = match viscosity {
        Some(_) => (0..particles.len()).into_par_iter().map(|j| viscous_reaction(j, neighbours.of(j), particles, refv)).collect(),
        None => vec![[0.0; 2]; particles.len()],
    };
    for face in faces {
        let w = face.particle;
        if particles.free_surface[w] {
            continue;
        }
        let (x, n) = (particles.position[w], face.normal);
        let f = body.at(x);
        let pressure = particles.pressure[w] + particles.density[w] * 0.5 * l0 * (f[0] * n[0] + f[1] * n[1]);
        force[w][0] -= pressure * l0 * n[0];
        force[w][1] -= pressure * l0 * n[1];
    }
    force
}

/// The viscous force of the fluid on wall particle `j`, N/m: the sum over
/// its fluid neighbours i of m_i C mu_i (u_i - u_j) W_ij / rho_i, the
/// opposite of the term j adds to i's acceleration in
/// [`crate::models::viscosity::acceleration`]; zero for a fluid particle.
fn viscous_reaction(j: usize, nbr: &[u32], particles: &Particles, refv: &ReferenceValues) -> [f64; 2] {
    let Particles { position, velocity, viscosity, kind, .. } = particles;
    if kind[j] == ParticleKind::Fluid {
        return [0.0; 2];
    }
    let area = refv.spacing * refv.spacing;
    let mut sum = [0.0; 2];
    for &i in nbr {
        let i = i as usize;
        if kind[i] != ParticleKind::Fluid {
            continue;
        }
        let w = weight_between(position[i], position[j], refv.re_laplacian);
        sum[0] += viscosity[i] * (velocity[i][0] - velocity[j][0]) * w;
        sum[1] += viscosity[i] * (velocity[i][1] - velocity[j][1]) * w;
    }
    let c = area * refv.laplacian_coefficient();
    [c * sum[0], c * sum[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tank::{Baffle, FluidRegion, Tank};

    #[test]
    fn faces_line_the_inside_and_corners_have_none() {
        let s = 0.1;
        let tank = Tank { length: 1.0, height: 0.5, baffles: vec![Baffle { x: 0.55, height: 0.2, thickness: 0.1 }] };
        let built = tank.particles(s, 3, &[FluidRegion::rectangle([0.0, 1.0], [0.0, 0.3], 0)]);
        let n = built.position.len();
        let particles = Particles::at_rest(built.position, built.kind, built.phase);
        let faces = wall_faces(&particles, s, [0.0, 1.0, 0.0, 0.5]);
        let count = |normal: [f64; 2]| faces.iter().filter(|f| f.normal == normal).count();
        // Bottom 10 cells less the baffle's one, roof 10, baffle top 1.
        assert_eq!(count([0.0, 1.0]), 9 + 1);
        assert_eq!(count([0.0, -1.0]), 10);
        // Side walls 5 cells each, the baffle's two sides 2 cells each.
        assert_eq!((count([1.0, 0.0]), count([-1.0, 0.0])), (5 + 2, 5 + 2));
        assert!(n > faces.len());
    }
}
