//! Free-surface detection by number density plus asymmetry, eqs. (10)-(12)
//! of Wen, Zhao & Wan (2021), after Zhang & Wan (2012).

use crate::kernel::weight;
use crate::operators::{ReferenceValues, DIM};

/// Thresholds of eqs. (11)-(12).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeSurfaceParams {
    /// alpha of eq. (12): the asymmetry, relative to a flat free surface,
    /// above which a particle of intermediate density is on the surface. 0.9
    /// as in the paper.
    pub alpha: f64,
    /// beta1 of eq. (11): below beta1 n0 a particle is on the surface whatever
    /// its asymmetry. 0.80 as in the paper.
    pub beta1: f64,
    /// beta2 of eq. (12): above beta2 n0 a particle is inside whatever its
    /// asymmetry. 0.97 as in the paper.
    pub beta2: f64,
}

impl Default for FreeSurfaceParams {
    fn default() -> Self {
        Self { alpha: 0.9, beta1: 0.80, beta2: 0.97 }
    }
}

/// |F_i| of eq. (10): the length of the kernel-weighted sum of unit vectors
/// from the neighbours to particle `i`, scaled by D / n0.
#[inline]
pub fn asymmetry(i: usize, nbr: &[u32], position: &[[f64; 2]], refv: &ReferenceValues) -> f64 {
    let re = refv.re_number_density;
    let xi = position[i];
    let mut f = [0.0; 2];
    for &j in nbr {
        let xj = position[j as usize];
        let (dx, dy) = (xi[0] - xj[0], xi[1] - xj[1]);
        let r = (dx * dx + dy * dy).sqrt();
        let w = weight(r, re);
        if w > 0.0 {
            f[0] += dx / r * w;
            f[1] += dy / r * w;
        }
    }
    DIM / refv.n0_number_density * (f[0] * f[0] + f[1] * f[1]).sqrt()
}

/// Whether a particle of number density `n` is on the free surface, eqs.
/// (11)-(12). `asymmetry` is evaluated only when the density leaves the test
/// undecided.
#[inline]
pub fn is_free_surface(n: f64, asymmetry: impl FnOnce() -> f64, refv: &ReferenceValues, params: &FreeSurfaceParams) -> bool {
    let n0 = refv.n0_number_density;
    if n < params.beta1 * n0 {
        true
    } else if n < params.beta2 * n0 {
        asymmetry() > params.alpha * refv.asymmetry_flat_surface
    } else {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::NeighbourList;
    use crate::operators::{number_density, Radii};

    #[test]
    fn finds_exactly_the_top_rows_of_a_lattice_block() {
        let (nx, ny, l0) = (20, 12, 0.01);
        let pos: Vec<[f64; 2]> = (0..nx * ny).map(|k| [(k % nx) as f64 * l0, (k / nx) as f64 * l0]).collect();
        let refv = ReferenceValues::from_lattice(l0, &Radii::default());
        let mut list = NeighbourList::default();
        list.build(&pos, refv.re_laplacian);
        let params = FreeSurfaceParams::default();
        for i in 0..pos.len() {
            let (cx, cy) = (i % nx, i / nx);
            if (3..nx - 3).contains(&cx) && cy >= 3 {
                let n = number_density(i, list.of(i), &pos, refv.re_number_density);
                let fs = is_free_surface(n, || asymmetry(i, list.of(i), &pos, &refv), &refv, &params);
                assert_eq!(fs, cy == ny - 1, "row {cy} misclassified");
            }
        }
    }
}
