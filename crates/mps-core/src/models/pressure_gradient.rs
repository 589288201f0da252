//! The modified pressure gradient, eq. (13) of Wen, Zhao & Wan (2021) after
//! Koshizuka, Nobe & Oka (1998), and the interpolated pressure of wall
//! particles of the second type (section 1.5).

use crate::kernel::{weight, weight_of_squared};
use crate::models::xsph::SmoothingScope;
use crate::motion::frame::BodyForce;
use crate::operators::{gradient, ReferenceValues, DIM};
use crate::particles::{ParticleKind, Particles};

/// Pressure gradient at particle `i` by eq. (13): the gradient model with
/// P_i replaced by the smallest pressure of the particle and its neighbours,
/// so that every pair repels and the tensile instability cannot start.
/// `pair(j)` weights each pair's difference (the density weighting, 1 for
/// one fluid). Reads the positions and pressures of `particles`.
#[inline]
pub fn modified_gradient(i: usize, nbr: &[u32], particles: &Particles, pair: impl Fn(usize) -> f64, refv: &ReferenceValues) -> [f64; 2] {
    let Particles { position, pressure, .. } = particles;
    let xi = position[i];
    let re2 = refv.re_gradient * refv.re_gradient;
    let p_min = nbr
        .iter()
        .filter(|&&j| {
            let xj = position[j as usize];
            (xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2) < re2
        })
        .map(|&j| pressure[j as usize])
        .fold(pressure[i], f64::min);
    gradient(i, nbr, position, pressure, p_min, pair, refv)
}

/// Pressure of a wall particle of the second type: the kernel-weighted mean
/// of its PPE neighbours' pressures, each carried to the dummy's position
/// along the hydrostatic gradient rho_j f_j of the body force at j. Zero
/// with no such neighbour. Reads the positions, pressures, densities and
/// kinds of `particles`.
#[inline]
pub fn interpolated_wall_pressure(i: usize, nbr: &[u32], particles: &Particles, body: &BodyForce, refv: &ReferenceValues) -> f64 {
    let Particles { position, pressure, density, kind, .. } = particles;
    let re = refv.re_number_density;
    let xi = position[i];
    let (mut sum, mut wsum) = (0.0, 0.0);
    for &j in nbr {
        let j = j as usize;
        if kind[j] == ParticleKind::DummyWall {
            continue;
        }
        let xj = position[j];
        let (dx, dy) = (xi[0] - xj[0], xi[1] - xj[1]);
        let w = weight((dx * dx + dy * dy).sqrt(), re);
        if w > 0.0 {
            let f = body.at(xj);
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

/// The pressure-gradient model of the correction step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PressureGradientModel {
    /// Eq. (13) as the paper has it: P_i replaced by the neighbourhood
    /// minimum, a repulsive prestress on every pair (see
    /// [`modified_gradient`]).
    Modified,
    /// The consistent gradient of [`corrected_gradient`], with repulsion only
    /// between pairs closer than the contact radius.
    Corrected(ContactRepulsion),
}

impl PressureGradientModel {
    /// The fluid particles the velocity smoothing must reach with this model,
    /// the default of a case that does not say: eq. (13)'s prestress makes
    /// the whole lattice unstable, the corrected gradient leaves only the
    /// free surface without a restoring force (see [`crate::models::xsph`]).
    pub fn smoothing_scope(&self) -> SmoothingScope {
        match self {
            PressureGradientModel::Modified => SmoothingScope::All,
            PressureGradientModel::Corrected(_) => SmoothingScope::FreeSurface,
        }
    }
}

/// The close-pair repulsion of [`corrected_gradient`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRepulsion {
    /// Pairs closer than this repel, ratio of the spacing. At 1 the start
    /// lattice carries no prestress: its nearest pairs sit exactly there.
    pub radius: f64,
    /// kappa, the pair weight's multiple of W(r) - W(r_c) (dimensionless).
    pub stiffness: f64,
    /// beta, the share of the hydrostatic head that the repulsion's pressure
    /// keeps: p_i - min_j (p_j - (1 - beta) rho_i f . r_ij), each neighbour's
    /// pressure carried that far towards i's level (see [`corrected_gradient`]).
    /// 1 is eq. (13)'s p_i - p_min, which under gravity holds the head of the
    /// gradient radius, rho g r_e, everywhere: a confining pressure that makes
    /// every contact of a shear flow a friction, so that rows of particles
    /// sliding past each other in an internal wave lose half its amplitude
    /// in half a period. 0 leaves the pressure noise only, and still water
    /// does not stay still. 1 by default, the per-step scheme's; the
    /// per-unit-time scheme sets 0 (docs/stabilisation.md has the figures).
    pub head: f64,
}

impl Default for ContactRepulsion {
    /// r_c = l0 and kappa = 5: a stiffer or harder weight jams buoyant flow,
    /// a softer one lets a swayed tank's surface run away at its natural
    /// modes (docs/stabilisation.md, the contact weight's table).
    fn default() -> Self {
        Self { radius: 1.0, stiffness: 5.0, head: 1.0 }
    }
}

/// Smallest determinant of the normalised moment matrix M for which the
/// gradient is corrected; 1 on a full lattice, about 1/2 under a flat free
/// surface. Below it (a splash, a corner with few neighbours) M cannot be
/// trusted to invert and the plain gradient model (4) is used.
const MIN_MOMENT_DETERMINANT: f64 = 0.25;

/// Pressure gradient at particle `i`: the corrective-matrix gradient of
/// Randles & Libersky (1996), in MPS form as in the gradient correction of
/// Khayyer & Gotoh (2011), plus a contact repulsion:
///
///   grad p_i = M_i^-1 D/n0 sum_j (p_j - p_i) r_ij / |r_ij|^2 W_ij
///            + (p_i - p_min) D/n0 sum_j kappa [W_ij - W(r_c)]_+ r_ij / |r_ij|^2,
///   M_i = D/n0 sum_j W_ij r_ij r_ij^T / |r_ij|^2,
///
/// over the neighbours within the gradient radius, each difference p_j - p_i
/// multiplied by `pair(j)` (the density weighting: rho_i / rho_ij, so that
/// the result over rho_i is grad(p) / rho taken pair by pair; 1 for one
/// fluid). The first term is exact for a linear pressure field wherever M
/// can be inverted, under a free surface too, and puts no prestress on the
/// pairs: unlike eq. (13) it gives the lattice no negative shear stiffness,
/// so still water stays still, and no elastic resistance to the flow's shear
/// either. The second term is eq. (13)'s repulsion (p_i - p_min) times the
/// gradient of the particle concentration, kept only for pairs closer than
/// r_c, where it stops clumping; its weight rises continuously from zero at
/// r_c. p_min is the lowest neighbour pressure, each carried the share 1 -
/// beta of the way to i's level along `head` = rho_i f, the hydrostatic
/// gradient at i (see [`ContactRepulsion::head`]). Reads the positions and
/// pressures of `particles`.
#[inline]
pub fn corrected_gradient(
    i: usize,
    nbr: &[u32],
    particles: &Particles,
    pair: impl Fn(usize) -> f64,
    refv: &ReferenceValues,
    contact: &ContactRepulsion,
    head: [f64; 2],
) -> [f64; 2] {
    let Particles { position, pressure, .. } = particles;
    let re = refv.re_gradient;
    let w_contact = weight(contact.radius * refv.spacing, re);
    // The share 1 - beta of the hydrostatic gradient along which neighbours' pressures are carried.
    let carry = [(1.0 - contact.head) * head[0], (1.0 - contact.head) * head[1]];
    let (xi, p_i) = (position[i], pressure[i]);
    let mut p_min = p_i;
    let (mut g, mut m, mut repulsion) = ([0.0; 2], [0.0; 3], [0.0; 2]);
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (position[j][0] - xi[0], position[j][1] - xi[1]);
        let r2 = dx * dx + dy * dy;
        let w = weight_of_squared(r2, re);
        if w > 0.0 {
            p_min = p_min.min(pressure[j] - (carry[0] * dx + carry[1] * dy));
            let c = pair(j) * (pressure[j] - p_i) / r2 * w;
            g[0] += c * dx;
            g[1] += c * dy;
            m[0] += w * dx * dx / r2;
            m[1] += w * dx * dy / r2;
            m[2] += w * dy * dy / r2;
            let close = contact.stiffness * (w - w_contact).max(0.0) / r2;
            repulsion[0] += close * dx;
            repulsion[1] += close * dy;
        }
    }
    let s = DIM / refv.n0_gradient;
    let (a, b, d) = (m[0] * s, m[1] * s, m[2] * s);
    let (gx, gy) = (g[0] * s, g[1] * s);
    let det = a * d - b * b;
    let consistent = if det >= MIN_MOMENT_DETERMINANT { [(d * gx - b * gy) / det, (a * gy - b * gx) / det] } else { [gx, gy] };
    let q = (p_i - p_min) * s;
    [consistent[0] + q * repulsion[0], consistent[1] + q * repulsion[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::NeighbourList;
    use crate::operators::test_lattice::{self, L0};

    /// An n x rows lattice block whose top row is a flat free surface, with a list of the gradient radius.
    fn block(n: usize, rows: usize) -> (Vec<[f64; 2]>, ReferenceValues, NeighbourList) {
        test_lattice::block(n, rows, |refv| refv.re_gradient)
    }

    /// A store of fluid particles at `position` under `pressure`.
    fn store(position: &[[f64; 2]], pressure: &[f64]) -> Particles {
        let n = position.len();
        let mut particles = Particles::at_rest(position.to_vec(), vec![ParticleKind::Fluid; n], vec![0; n]);
        particles.pressure = pressure.to_vec();
        particles
    }

    #[test]
    fn corrected_gradient_of_a_linear_field_is_exact_at_the_free_surface() {
        let (position, refv, list) = block(11, 6);
        let pressure: Vec<f64> = position.iter().map(|q| 900.0 - 9810.0 * q[1] + 300.0 * q[0]).collect();
        let surface = 5 * 11 + 5; // middle of the top row: no neighbour above
        let contact = ContactRepulsion { stiffness: 0.0, ..ContactRepulsion::default() };
        let g = corrected_gradient(surface, list.of(surface), &store(&position, &pressure), |_| 1.0, &refv, &contact, [0.0; 2]);
        assert!((g[0] - 300.0).abs() < 1e-9 && (g[1] + 9810.0).abs() < 1e-9, "{g:?}");
        // Eq. (13) there sees only half the hydrostatic gradient.
        let m = modified_gradient(surface, list.of(surface), &store(&position, &pressure), |_| 1.0, &refv);
        assert!(m[1] > -0.8 * 9810.0, "{m:?}");
    }

    #[test]
    fn eq_13_needs_smoothing_everywhere_the_corrected_gradient_at_the_surface() {
        assert_eq!(PressureGradientModel::Modified.smoothing_scope(), SmoothingScope::All);
        let corrected = PressureGradientModel::Corrected(ContactRepulsion::default());
        assert_eq!(corrected.smoothing_scope(), SmoothingScope::FreeSurface);
    }

    #[test]
    fn the_start_lattice_carries_no_contact_prestress() {
        // Pressure rising with depth: p_i - p_min > 0 everywhere below the top row.
        let (position, refv, list) = block(11, 11);
        let pressure: Vec<f64> = position.iter().map(|q| 1000.0 * (0.1 - q[1])).collect();
        let centre = 5 * 11 + 5;
        let particles = store(&position, &pressure);
        let gradient =
            |contact: &ContactRepulsion| corrected_gradient(centre, list.of(centre), &particles, |_| 1.0, &refv, contact, [0.0; 2]);
        let with = gradient(&ContactRepulsion::default());
        let without = gradient(&ContactRepulsion { stiffness: 0.0, ..ContactRepulsion::default() });
        // Equal up to the rounding of lattice distances a hair under l0.
        assert!((with[0] - without[0]).abs() < 1e-9 && (with[1] - without[1]).abs() < 1e-9, "{with:?} vs {without:?}");
    }

    #[test]
    fn a_close_pair_repels_and_the_repulsion_grows_as_it_closes() {
        let (mut position, refv, mut list) = block(11, 11);
        let pressure: Vec<f64> = position.iter().map(|q| 1000.0 * (0.2 - q[1])).collect();
        let (centre, right) = (5 * 11 + 5, 5 * 11 + 6);
        let push = |position: &[[f64; 2]], list: &NeighbourList| {
            corrected_gradient(centre, list.of(centre), &store(position, &pressure), |_| 1.0, &refv, &ContactRepulsion::default(), [0.0; 2])
                [0]
        };
        let mut previous = push(&position, &list);
        for gap in [0.95, 0.9, 0.8] {
            position[right][0] = position[centre][0] + gap * L0;
            list.build(&position, refv.re_gradient);
            // A positive x gradient pushes the particle away from its right neighbour.
            let now = push(&position, &list);
            assert!(now > previous, "gap {gap}: {now} after {previous}");
            previous = now;
        }
    }

    #[test]
    fn the_hydrostatic_head_alone_makes_no_contact_force() {
        // A pair closed to 0.8 l0 in water at rest: p = rho g (h - y), rho f = (0, -rho g).
        let (mut position, refv, mut list) = block(11, 11);
        let (centre, right) = (5 * 11 + 5, 5 * 11 + 6);
        position[right][0] = position[centre][0] + 0.8 * L0;
        list.build(&position, refv.re_gradient);
        let rho_f = [0.0, -9810.0];
        let mut pressure: Vec<f64> = position.iter().map(|q| 9810.0 * (0.2 - q[1])).collect();
        let with_head = |head: f64| ContactRepulsion { head, ..ContactRepulsion::default() };
        let none = ContactRepulsion { stiffness: 0.0, ..ContactRepulsion::default() };
        let gradient = |pressure: &[f64], contact: &ContactRepulsion| {
            corrected_gradient(centre, list.of(centre), &store(&position, pressure), |_| 1.0, &refv, contact, rho_f)
        };
        let still = gradient(&pressure, &with_head(0.0));
        assert!(still[0].abs() < 1e-6 && (still[1] + 9810.0).abs() < 1e-6, "{still:?}");
        // Eq. (13)'s p_i - p_min holds the head of the gradient radius and pushes the pair apart;
        // a share of the head gives that share of the push.
        let (total, fifth) = (gradient(&pressure, &with_head(1.0))[0], gradient(&pressure, &with_head(0.2))[0]);
        assert!(total > 1000.0 && (fifth - 0.2 * total).abs() < 1e-6 * total, "{total} {fifth}");
        // A pressure excess at the particle, as a clumping pair raises it, does.
        pressure[centre] += 100.0;
        assert!(gradient(&pressure, &with_head(0.0))[0] - gradient(&pressure, &none)[0] > 100.0);
    }
}
