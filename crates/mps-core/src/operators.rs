//! Particle interaction models, eqs. (4)-(8) of Wen, Zhao & Wan (2021), and
//! the reference values n0 and lambda taken from the initial square lattice.
//!
//! All radii here are in metres; the caller converts ratios of the spacing.

use crate::kernel::{smooth_weight, weight, weight_between, weight_of_squared};

/// Number of space dimensions, D in eqs. (4)-(6).
pub const DIM: f64 = 2.0;

/// Interaction radii of the models, as ratios of the particle spacing l0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radii {
    /// Radius of the number density, eq. (7), and of free-surface detection,
    /// eqs. (10)-(12). 2.1 l0 is the usual MPS choice (Koshizuka & Oka 1996):
    /// it spans the first two lattice shells, enough to sense a missing side.
    pub number_density: f64,
    /// Radius of the gradient and divergence models, eqs. (4), (5) and (13).
    /// 2.1 l0 keeps the pressure gradient local (Koshizuka & Oka 1996).
    pub gradient: f64,
    /// Radius of the Laplacian model, eq. (6), used by the PPE and viscosity.
    /// 3.1 l0 smooths the pressure field better than 2.1 l0 at about twice the
    /// matrix fill, the compromise used by Lee et al. (2011).
    pub laplacian: f64,
}

impl Default for Radii {
    fn default() -> Self {
        Self { number_density: 2.1, gradient: 2.1, laplacian: 3.1 }
    }
}

impl Radii {
    /// The largest radius, which the neighbour list must cover.
    pub fn max(&self) -> f64 {
        self.number_density.max(self.gradient).max(self.laplacian)
    }
}

/// Constants of the discrete operators, computed on the initial lattice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceValues {
    /// Particle spacing l0, m.
    pub spacing: f64,
    /// Radii in metres.
    pub re_number_density: f64,
    pub re_gradient: f64,
    pub re_laplacian: f64,
    /// n0 of eq. (7) for each radius.
    pub n0_number_density: f64,
    pub n0_gradient: f64,
    pub n0_laplacian: f64,
    /// The lattice sum of [`crate::kernel::smooth_weight`] over the
    /// Laplacian radius: the reference of [`smooth_number_density`].
    pub n0_smooth: f64,
    /// lambda of eq. (8), m^2, with the Laplacian radius.
    pub lambda: f64,
    /// |F^0|: length of the asymmetry vector eq. (10) of a particle on a flat
    /// free surface of the lattice (all its neighbours on one side);
    /// dimensionless, since eq. (10) sums unit vectors.
    pub asymmetry_flat_surface: f64,
}

/// Offsets (in units of l0) of the lattice points around a point, within `re`.
fn lattice_offsets(re: f64) -> impl Iterator<Item = (f64, f64)> {
    let m = re.ceil() as i64;
    (-m..=m)
        .flat_map(move |i| (-m..=m).map(move |j| (i as f64, j as f64)))
        .filter(move |&(x, y)| (x != 0.0 || y != 0.0) && (x * x + y * y).sqrt() < re)
}

impl ReferenceValues {
    /// Reference values for a square lattice of spacing `spacing` (m) and radii
    /// given as ratios of the spacing.
    pub fn from_lattice(spacing: f64, radii: &Radii) -> Self {
        let n0 = |re: f64| lattice_offsets(re).map(|(x, y)| weight((x * x + y * y).sqrt(), re)).sum::<f64>();
        let re_lap = radii.laplacian;
        let lambda_l0 = lattice_offsets(re_lap)
            .map(|(x, y)| {
                let r2 = x * x + y * y;
                weight(r2.sqrt(), re_lap) * r2
            })
            .sum::<f64>()
            / n0(re_lap);
        let re_nd = radii.number_density;
        let n0_nd = n0(re_nd);
        // Flat free surface: the particle sits on the top row, neighbours at y <= 0.
        let f_y: f64 = lattice_offsets(re_nd)
            .filter(|&(_, y)| y <= 0.0)
            .map(|(x, y)| {
                let r = (x * x + y * y).sqrt();
                -y / r * weight(r, re_nd)
            })
            .sum();
        Self {
            spacing,
            re_number_density: re_nd * spacing,
            re_gradient: radii.gradient * spacing,
            re_laplacian: re_lap * spacing,
            n0_number_density: n0_nd,
            n0_gradient: n0(radii.gradient),
            n0_laplacian: n0(re_lap),
            n0_smooth: lattice_offsets(re_lap).map(|(x, y)| smooth_weight((x * x + y * y).sqrt(), re_lap)).sum(),
            lambda: lambda_l0 * spacing * spacing,
            asymmetry_flat_surface: DIM / n0_nd * f_y,
        }
    }

    /// Coefficient 2D / (n0 lambda) of the Laplacian model, eq. (6), 1/m^2.
    pub fn laplacian_coefficient(&self) -> f64 {
        2.0 * DIM / (self.n0_laplacian * self.lambda)
    }
}

/// Gradient model eq. (4) of a scalar field `phi` at particle `i`, over the
/// neighbours `nbr` within the gradient radius, with `phi_ref` in place of
/// phi_i (eq. (13) passes the neighbourhood minimum here) and each pair's
/// difference multiplied by `pair(j)` (1 for the plain model; the pressure
/// gradient passes the density weighting of [`crate::pressure::DensityWeighting`]).
#[inline]
pub fn gradient(
    i: usize,
    nbr: &[u32],
    position: &[[f64; 2]],
    phi: &[f64],
    phi_ref: f64,
    pair: impl Fn(usize) -> f64,
    refv: &ReferenceValues,
) -> [f64; 2] {
    let re = refv.re_gradient;
    let xi = position[i];
    let mut g = [0.0; 2];
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (position[j][0] - xi[0], position[j][1] - xi[1]);
        let r2 = dx * dx + dy * dy;
        let w = weight_of_squared(r2, re);
        if w > 0.0 {
            let c = pair(j) * (phi[j] - phi_ref) / r2 * w;
            g[0] += c * dx;
            g[1] += c * dy;
        }
    }
    let s = DIM / refv.n0_gradient;
    [g[0] * s, g[1] * s]
}

/// Divergence model eq. (5) of a vector field `u` at particle `i`.
#[inline]
pub fn divergence(i: usize, nbr: &[u32], position: &[[f64; 2]], u: &[[f64; 2]], refv: &ReferenceValues) -> f64 {
    let re = refv.re_gradient;
    let (xi, ui) = (position[i], u[i]);
    let mut div = 0.0;
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (position[j][0] - xi[0], position[j][1] - xi[1]);
        let r2 = dx * dx + dy * dy;
        let w = weight_of_squared(r2, re);
        if w > 0.0 {
            div += ((u[j][0] - ui[0]) * dx + (u[j][1] - ui[1]) * dy) / r2 * w;
        }
    }
    div * DIM / refv.n0_gradient
}

/// Laplacian model eq. (6) of a scalar field `phi` at particle `i`.
#[inline]
pub fn laplacian(i: usize, nbr: &[u32], position: &[[f64; 2]], phi: &[f64], refv: &ReferenceValues) -> f64 {
    let re = refv.re_laplacian;
    let xi = position[i];
    let mut sum = 0.0;
    for &j in nbr {
        let j = j as usize;
        let (dx, dy) = (position[j][0] - xi[0], position[j][1] - xi[1]);
        sum += (phi[j] - phi[i]) * weight_of_squared(dx * dx + dy * dy, re);
    }
    sum * refv.laplacian_coefficient()
}

/// Number density eq. (7) at particle `i` with radius `re` (m). Only the
/// pairs inside `re` are summed, so that the result, down to the sign of a
/// zero, does not depend on which candidates beyond it the list holds.
#[inline]
pub fn number_density(i: usize, nbr: &[u32], position: &[[f64; 2]], re: f64) -> f64 {
    let xi = position[i];
    nbr.iter().map(|&j| weight_between(xi, position[j as usize], re)).filter(|&w| w > 0.0).sum()
}

/// The number density of particle `i` by the smooth kernel
/// [`smooth_weight`] of radius `h`, m, to be read against
/// [`ReferenceValues::n0_smooth`] at the Laplacian radius: the volume error
/// that the density relaxation answers (docs/stabilisation.md). With eq. (3)'s
/// kernel the relaxation also answers the lattice's jostling, read as
/// compression pair by pair, and its pressure then shakes still water the
/// harder the shorter the step.
pub fn smooth_number_density(i: usize, nbr: &[u32], position: &[[f64; 2]], h: f64) -> f64 {
    let xi = position[i];
    nbr.iter()
        .map(|&j| {
            let xj = position[j as usize];
            (xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2)
        })
        .filter(|&r2| r2 < h * h) // the list reaches beyond h: no root for those pairs
        .map(|r2| smooth_weight(r2.sqrt(), h))
        .sum()
}

/// The lattice-scale part of a scalar field `phi` at particle `i`: phi_i less
/// its average over the particles within `h` (m) for which `counts` holds,
/// i included, weighted by the smooth kernel
/// ([`crate::kernel::smooth_weight`]). Zero for a field that is uniform over
/// the neighbourhood; a field that alternates from particle to particle
/// keeps most of its value. `None` where a particle within `h` is `open` (on
/// the free surface): beside it the average is one-sided, and a smooth field
/// would read a lattice-scale part.
#[inline]
pub fn lattice_scale_part(
    i: usize,
    nbr: &[u32],
    position: &[[f64; 2]],
    phi: &[f64],
    counts: impl Fn(usize) -> bool,
    open: impl Fn(usize) -> bool,
    h: f64,
) -> Option<f64> {
    let xi = position[i];
    let (mut weights, mut sum) = (1.0, phi[i]);
    for &j in nbr {
        let j = j as usize;
        let xj = position[j];
        let r2 = (xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2);
        if r2 < h * h {
            if open(j) {
                return None;
            }
            if counts(j) {
                let w = smooth_weight(r2.sqrt(), h);
                weights += w;
                sum += w * phi[j];
            }
        }
    }
    Some(phi[i] - sum / weights)
}

/// The square lattice blocks the operator and pressure-gradient tests build on.
#[cfg(test)]
pub(crate) mod test_lattice {
    use super::{Radii, ReferenceValues};
    use crate::neighbours::NeighbourList;

    /// The lattice spacing, m.
    pub(crate) const L0: f64 = 0.01;

    /// The points (i L0, j L0) with 0 <= i < columns, 0 <= j < rows (the top row a flat free
    /// surface), their reference values at the default radii, and a neighbour list of radius
    /// `radius(refv)`.
    pub(crate) fn block(
        columns: usize,
        rows: usize,
        radius: impl Fn(&ReferenceValues) -> f64,
    ) -> (Vec<[f64; 2]>, ReferenceValues, NeighbourList) {
        let position: Vec<[f64; 2]> = (0..columns * rows).map(|k| [(k % columns) as f64 * L0, (k / columns) as f64 * L0]).collect();
        let refv = ReferenceValues::from_lattice(L0, &Radii::default());
        let mut list = NeighbourList::default();
        list.build(&position, radius(&refv));
        (position, refv, list)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::NeighbourList;

    /// An n x n lattice with its reference values and a neighbour list of the Laplacian radius.
    fn lattice_with_neighbours(n: usize) -> (Vec<[f64; 2]>, ReferenceValues, NeighbourList) {
        test_lattice::block(n, n, |refv| refv.re_laplacian)
    }

    #[test]
    fn n0_and_lambda_equal_hand_sums() {
        // Radius 2.1: shells at 1 (4 points), sqrt2 (4), 2 (4); W = re/(0.85 r + 0.15 re) - 1.
        let w = |r: f64| 2.1 / (0.85 * r + 0.15 * 2.1) - 1.0;
        let hand_n0 = 4.0 * (w(1.0) + w(2f64.sqrt()) + w(2.0));
        let hand_lambda = 4.0 * (w(1.0) * 1.0 + w(2f64.sqrt()) * 2.0 + w(2.0) * 4.0) / hand_n0;
        let radii = Radii { number_density: 2.1, gradient: 2.1, laplacian: 2.1 };
        let r = ReferenceValues::from_lattice(0.01, &radii);
        assert!((r.n0_number_density - hand_n0).abs() < 1e-12);
        assert!((r.lambda - hand_lambda * 1e-4).abs() < 1e-16);
        // Radius 3.1 adds the shells at sqrt5 (8 points), sqrt8 (4) and 3 (4).
        let w3 = |r: f64| 3.1 / (0.85 * r + 0.15 * 3.1) - 1.0;
        let shells = [(1.0, 4.0), (2.0, 4.0), (4.0, 4.0), (5.0, 8.0), (8.0, 4.0), (9.0, 4.0)];
        let n0_3: f64 = shells.iter().map(|&(r2, m)| m * w3(f64::sqrt(r2))).sum();
        let r3 = ReferenceValues::from_lattice(1.0, &Radii::default());
        assert!((r3.n0_laplacian - n0_3).abs() < 1e-12);
    }

    #[test]
    fn lattice_number_density_is_n0_inside() {
        let (pos, refv, list) = lattice_with_neighbours(15);
        let centre = 7 * 15 + 7;
        let n = number_density(centre, list.of(centre), &pos, refv.re_number_density);
        assert!((n - refv.n0_number_density).abs() < 1e-12);
    }

    #[test]
    fn the_smooth_number_density_is_its_n0_inside_and_reads_a_compression() {
        let (mut pos, refv, mut list) = lattice_with_neighbours(21);
        let centre = 10 * 21 + 10;
        let n = smooth_number_density(centre, list.of(centre), &pos, refv.re_laplacian);
        assert!((n / refv.n0_smooth - 1.0).abs() < 1e-12);
        // The lattice squeezed by 1% along x: the particles a hundredth closer, the error positive.
        for q in pos.iter_mut() {
            q[0] *= 0.99;
        }
        list.build(&pos, refv.re_laplacian);
        let e = smooth_number_density(centre, list.of(centre), &pos, refv.re_laplacian) / refv.n0_smooth - 1.0;
        assert!(e > 0.005 && e < 0.02, "{e}");
    }

    #[test]
    fn gradient_of_linear_field_is_exact_inside() {
        let (pos, refv, list) = lattice_with_neighbours(15);
        let phi: Vec<f64> = pos.iter().map(|x| 3.0 * x[0] - 2.0 * x[1] + 1.0).collect();
        for i in 0..pos.len() {
            let (cx, cy) = (i % 15, i / 15);
            if (4..11).contains(&cx) && (4..11).contains(&cy) {
                let g = gradient(i, list.of(i), &pos, &phi, phi[i], |_| 1.0, &refv);
                assert!((g[0] - 3.0).abs() < 1e-9 && (g[1] + 2.0).abs() < 1e-9, "{g:?}");
            }
        }
    }

    #[test]
    fn laplacian_of_r_squared_is_four() {
        let (pos, refv, list) = lattice_with_neighbours(21);
        let phi: Vec<f64> = pos.iter().map(|x| x[0] * x[0] + x[1] * x[1]).collect();
        let centre = 10 * 21 + 10;
        let lap = laplacian(centre, list.of(centre), &pos, &phi, &refv);
        assert!((lap - 4.0).abs() < 0.04, "Laplacian of r^2 = {lap}");
    }

    #[test]
    fn lattice_scale_part_keeps_an_alternating_field_and_drops_a_smooth_one() {
        let (pos, refv, list) = lattice_with_neighbours(15);
        let (centre, h) = (7 * 15 + 7, refv.re_laplacian);
        let part = |phi: &[f64]| lattice_scale_part(centre, list.of(centre), &pos, phi, |_| true, |_| false, h).unwrap();
        let uniform = vec![0.7; pos.len()];
        assert!(part(&uniform).abs() < 1e-12);
        // A linear field averages to its centre value over the symmetric neighbourhood.
        let linear: Vec<f64> = pos.iter().map(|q| 3.0 * q[0] - 2.0 * q[1]).collect();
        assert!(part(&linear).abs() < 1e-12, "{}", part(&linear));
        // The lattice's shortest wave, +1 and -1 from particle to particle, keeps most of itself.
        let alternating: Vec<f64> = (0..pos.len()).map(|k| if (k / 15 + k % 15) % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let kept = part(&alternating) / alternating[centre];
        assert!(kept > 0.8 && kept < 1.0, "{kept}");
        // Only the particles counted enter the average.
        let only_self = lattice_scale_part(centre, list.of(centre), &pos, &alternating, |_| false, |_| false, h);
        assert_eq!(only_self, Some(0.0));
    }

    #[test]
    fn lattice_scale_part_is_not_read_beside_the_free_surface() {
        // The top row of the block is free surface: three rows below it the Laplacian's radius
        // (3.1 l0) still reaches it, four rows below it does not.
        let (pos, refv, list) = test_lattice::block(15, 15, |refv| refv.re_laplacian);
        let h = refv.re_laplacian;
        let open = |j: usize| j / 15 == 14;
        let linear: Vec<f64> = pos.iter().map(|q| 3.0 * q[0] - 2.0 * q[1]).collect();
        let at_row = |row: usize| lattice_scale_part(row * 15 + 7, list.of(row * 15 + 7), &pos, &linear, |_| true, open, h);
        assert_eq!(at_row(11), None);
        assert!(at_row(10).is_some_and(|part| part.abs() < 1e-12), "{:?}", at_row(10));
    }

    #[test]
    fn divergence_of_linear_field_is_exact_inside() {
        let (pos, refv, list) = lattice_with_neighbours(15);
        let u: Vec<[f64; 2]> = pos.iter().map(|x| [2.0 * x[0], -0.5 * x[1] + x[0]]).collect();
        let centre = 7 * 15 + 7;
        let div = divergence(centre, list.of(centre), &pos, &u, &refv);
        assert!((div - 1.5).abs() < 1e-9, "{div}");
    }
}
