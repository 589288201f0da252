//! The modified pressure gradient, eq. (13) of Wen, Zhao & Wan (2021) after
//! Koshizuka, Nobe & Oka (1998), and the interpolated pressure of wall
//! particles of the second type (section 1.5).

use crate::kernel::weight;
use crate::motion::frame::BodyForce;
use crate::operators::{gradient, ReferenceValues};
use crate::particles::ParticleKind;

/// Pressure gradient at particle `i` by eq. (13): the gradient model with
/// P_i replaced by the smallest pressure of the particle and its neighbours,
/// so that every pair repels and the tensile instability cannot start.
#[inline]
pub fn modified_gradient(i: usize, nbr: &[u32], position: &[[f64; 2]], pressure: &[f64], refv: &ReferenceValues) -> [f64; 2] {
    let p = position[i];
    let re2 = refv.re_gradient * refv.re_gradient;
    let p_min = nbr
        .iter()
        .filter(|&&j| {
            let q = position[j as usize];
            (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) < re2
        })
        .map(|&j| pressure[j as usize])
        .fold(pressure[i], f64::min);
    gradient(i, nbr, position, pressure, p_min, refv)
}

/// Pressure of a wall particle of the second type: the kernel-weighted mean
/// of its PPE neighbours' pressures, each carried to the dummy's position
/// along the hydrostatic gradient rho_j f_j of the body force at j. Zero
/// with no such neighbour.
#[inline]
pub fn interpolated_wall_pressure(
    i: usize,
    nbr: &[u32],
    position: &[[f64; 2]],
    pressure: &[f64],
    density: &[f64],
    kind: &[ParticleKind],
    body: &BodyForce,
    refv: &ReferenceValues,
) -> f64 {
    let re = refv.re_number_density;
    let p = position[i];
    let (mut sum, mut wsum) = (0.0, 0.0);
    for &j in nbr {
        let j = j as usize;
        if kind[j] == ParticleKind::DummyWall {
            continue;
        }
        let q = position[j];
        let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
        let w = weight((dx * dx + dy * dy).sqrt(), re);
        if w > 0.0 {
            let f = body.at(q);
            let hydrostatic = density[j] * (f[0] * dx + f[1] * dy);
            sum += w * (pressure[j] + hydrostatic);
            wsum += w;
        }
    }
    if wsum > 0.0 {
        sum / wsum
    } else {
        0.0
    }
}
