//! Preconditioned conjugate gradients, Algorithm 9.1 of Saad, "Iterative
//! Methods for Sparse Linear Systems" (2nd ed., 2003), for a symmetric
//! positive definite matrix and a symmetric positive definite
//! preconditioner. Written out rather than taken from faer so that the
//! vector updates run in parallel, fused with the reductions they feed, and
//! every sum has a fixed order.

use rayon::prelude::*;

use crate::pressure::linalg::sparse::{dot, Csr};

/// Entries of one chunk of the fused vector updates.
const CHUNK: usize = 4096;

/// z = M r for a symmetric positive definite approximation M of A^-1.
pub trait Preconditioner {
    /// Writes M r into z.
    fn apply(&mut self, r: &[f64], z: &mut [f64]);
}

/// Jacobi: M = diag(A)^-1.
#[derive(Debug)]
pub struct Jacobi<'a> {
    /// 1 / A_ii, 0 where A_ii is not positive.
    pub inv_diag: &'a [f64],
}

impl Preconditioner for Jacobi<'_> {
    fn apply(&mut self, r: &[f64], z: &mut [f64]) {
        z.par_iter_mut().with_min_len(CHUNK).zip(r).zip(self.inv_diag).for_each(|((z, r), d)| *z = d * r);
    }
}

/// Stopping rule of a solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CgParams {
    /// Stop once |b - A x| <= rel_tolerance |b|.
    pub rel_tolerance: f64,
    /// Give up after this many iterations.
    pub max_iterations: usize,
}

/// A converged solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CgInfo {
    /// Iterations taken.
    pub iterations: usize,
    /// |b - A x| / |b| of the recurrence residual at exit.
    pub rel_residual: f64,
}

/// Why a solve stopped without converging.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CgError {
    /// The iteration cap was reached at this relative residual.
    NoConvergence { rel_residual: f64 },
    /// p . A p <= 0 or r . M r <= 0: the matrix or the preconditioner is not
    /// positive definite.
    NotPositiveDefinite { iterations: usize },
}

/// Work vectors of a solve, kept by the caller so that repeated solves do
/// not allocate.
#[derive(Debug, Default)]
pub struct CgWork {
    r: Vec<f64>,
    z: Vec<f64>,
    /// The search direction, p in Saad's Algorithm 9.1.
    direction: Vec<f64>,
    /// A times the search direction.
    a_direction: Vec<f64>,
}

/// Solves A x = b from the initial guess in `x`.
pub fn solve(
    a: &Csr,
    b: &[f64],
    x: &mut [f64],
    precond: &mut impl Preconditioner,
    params: &CgParams,
    work: &mut CgWork,
) -> Result<CgInfo, CgError> {
    let n = b.len();
    let CgWork { r, z, direction, a_direction } = work;
    for v in [&mut *r, &mut *z, &mut *direction, &mut *a_direction] {
        v.resize(n, 0.0);
    }
    let b_norm = dot(b, b).sqrt();
    if b_norm == 0.0 {
        x.fill(0.0);
        return Ok(CgInfo::default());
    }
    let threshold = params.rel_tolerance * b_norm;
    a.residual(b, x, r);
    let mut r_norm = dot(r, r).sqrt();
    if r_norm <= threshold {
        return Ok(CgInfo { iterations: 0, rel_residual: r_norm / b_norm });
    }
    precond.apply(r, z);
    direction.copy_from_slice(z);
    let mut rz = dot(r, z);
    for iteration in 1..=params.max_iterations {
        a.mul_vec(direction, a_direction);
        let curvature = dot(direction, a_direction);
        if !(curvature > 0.0 && rz > 0.0) {
            return Err(CgError::NotPositiveDefinite { iterations: iteration });
        }
        let alpha = rz / curvature;
        r_norm = step(alpha, direction, a_direction, x, r).sqrt();
        if r_norm <= threshold {
            return Ok(CgInfo { iterations: iteration, rel_residual: r_norm / b_norm });
        }
        precond.apply(r, z);
        let rz_next = dot(r, z);
        let beta = rz_next / rz;
        rz = rz_next;
        direction.par_chunks_mut(CHUNK).zip(z.par_chunks(CHUNK)).for_each(|(direction, z)| {
            for (d, z) in direction.iter_mut().zip(z) {
                *d = z + beta * *d;
            }
        });
    }
    Err(CgError::NoConvergence { rel_residual: r_norm / b_norm })
}

/// x += alpha p, r -= alpha A p for the direction p; returns |r|^2 summed
/// over fixed chunks.
fn step(alpha: f64, direction: &[f64], a_direction: &[f64], x: &mut [f64], r: &mut [f64]) -> f64 {
    x.par_chunks_mut(CHUNK)
        .zip(r.par_chunks_mut(CHUNK))
        .zip(direction.par_chunks(CHUNK).zip(a_direction.par_chunks(CHUNK)))
        .map(|((x, r), (direction, a_direction))| {
            let mut rr = 0.0;
            for ((x, r), (d, ad)) in x.iter_mut().zip(r.iter_mut()).zip(direction.iter().zip(a_direction)) {
                *x += alpha * d;
                *r -= alpha * ad;
                rr += *r * *r;
            }
            rr
        })
        .collect::<Vec<f64>>()
        .iter()
        .sum()
}
