//! The improved kernel of Zhang & Wan (2012), eq. (3) of Wen, Zhao & Wan (2021).

use crate::particles::ParticleKind;

/// Kernel weight W(r, r_e), eq. (3):
/// `r_e / (0.85 r + 0.15 r_e) - 1` for `0 <= r < r_e`, zero beyond.
///
/// Unlike the original `r_e / r - 1` it is finite at r = 0 (W(0) = 1/0.15 - 1),
/// which keeps close pairs from producing unbounded forces.
#[inline]
pub fn weight(r: f64, re: f64) -> f64 {
    if r < re {
        re / (0.85 * r + 0.15 * re) - 1.0
    } else {
        0.0
    }
}

/// Kernel weight W(r, r_e), eq. (3), from the squared distance `r2`, m^2.
/// Beyond the support it is zero without a square root: the neighbour list
/// reaches 3.3 spacings, so for the models of radius 2.1 spacings about
/// three neighbours in five lie outside.
#[inline]
pub fn weight_of_squared(r2: f64, re: f64) -> f64 {
    if r2 < re * re {
        weight(r2.sqrt(), re)
    } else {
        0.0
    }
}

/// Kernel weight between the points `xi` and `xj`: W(|xj - xi|, r_e), eq. (3).
#[inline]
pub fn weight_between(xi: [f64; 2], xj: [f64; 2], re: f64) -> f64 {
    weight_of_squared((xj[0] - xi[0]).powi(2) + (xj[1] - xi[1]).powi(2), re)
}

/// The Wendland (1995) C2 function `(1 - q)^4 (1 + 4 q)` of q = r / h for
/// `0 <= q < 1`, zero beyond: flat at r = 0 and twice differentiable
/// everywhere, so that its sum over a jostled lattice differs from the
/// lattice's at second order in the jostling, where eq. (3)'s steep rise
/// near r = 0 reads every close pair as compression. The density relaxation
/// measures the number-density error with it (see
/// [`crate::operators::smooth_number_density`]).
#[inline]
pub fn smooth_weight(r: f64, h: f64) -> f64 {
    let q = r / h;
    if q < 1.0 {
        (1.0 - q).powi(4) * (1.0 + 4.0 * q)
    } else {
        0.0
    }
}

/// The fluid neighbours `j` of the particle at `xi` that lie inside `re`,
/// with their kernel weights W(r_ij, r_e) > 0.
#[inline]
pub fn weighted_fluid_neighbours<'a>(
    xi: [f64; 2],
    nbr: &'a [u32],
    position: &'a [[f64; 2]],
    kind: &'a [ParticleKind],
    re: f64,
) -> impl Iterator<Item = (usize, f64)> + 'a {
    nbr.iter().map(|&j| j as usize).filter(move |&j| kind[j] == ParticleKind::Fluid).filter_map(move |j| {
        let w = weight_between(xi, position[j], re);
        (w > 0.0).then_some((j, w))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn vanishes_at_and_beyond_the_radius() {
        assert_eq!(weight(2.1, 2.1), 0.0);
        assert_eq!(weight(3.0, 2.1), 0.0);
        assert!((weight(0.0, 2.1) - (1.0 / 0.15 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn the_smooth_weight_is_one_at_the_centre_and_flat_there_and_at_its_edge() {
        assert_eq!(smooth_weight(0.0, 3.1), 1.0);
        assert_eq!(smooth_weight(3.1, 3.1), 0.0);
        let slope = |r: f64| (smooth_weight(r + 1e-6, 3.1) - smooth_weight(r, 3.1)) / 1e-6;
        assert!(slope(0.0).abs() < 1e-5 && slope(3.1 - 1e-6).abs() < 1e-5);
    }

    proptest! {
        #[test]
        fn positive_and_decreasing_inside(re in 0.5f64..5.0, a in 0.0f64..1.0, b in 0.0f64..1.0) {
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            let (r1, r2) = (lo * re * 0.999, hi * re * 0.999);
            prop_assert!(weight(r1, re) > 0.0);
            prop_assert!(weight(r1, re) >= weight(r2, re));
        }
    }
}
