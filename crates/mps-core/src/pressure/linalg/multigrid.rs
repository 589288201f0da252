//! Smoothed-aggregation algebraic multigrid (Vanek, Mandel & Brezina,
//! "Algebraic multigrid by smoothed aggregation for second and fourth order
//! elliptic problems", Computing 56, 1996) as a preconditioner for
//! conjugate gradients on the pressure Poisson matrix.
//!
//! Setup, level by level until the operator is small:
//! 1. strength of connection: j is strongly coupled to i if
//!    |a_ij| >= theta sqrt(a_ii a_jj) (Vanek et al. eq. 3.2), theta halved on
//!    each coarser level;
//! 2. aggregation: greedy strong neighbourhoods, then every leftover node
//!    joins the aggregate it is most strongly coupled to (their section 5);
//!    nodes without strong couplings stay out and are left to the smoother;
//! 3. prolongator: the piecewise-constant tentative P_0 (the constant is the
//!    near null space of a Laplacian) smoothed by one damped Jacobi step on
//!    the filtered matrix, P = (I - omega D_F^-1 A_F) P_0, omega =
//!    (4/3) / rho(D_F^-1 A_F) (their eq. 4.1 and section 4);
//! 4. Galerkin coarse operator A_c = P^T A P.
//!
//! The cycle is a V(1,1)-cycle with a block-hybrid l1 Gauss-Seidel smoother
//! (Baker, Falgout, Kolev & Yang, "Multigrid smoothers for ultraparallel
//! computing", SIAM J. Sci. Comput. 33, 2011): Gauss-Seidel inside each of
//! one block of rows per thread, the couplings between blocks taken from the
//! previous iterate and added in absolute value to the diagonal, which keeps
//! the sweep convergent for any SPD matrix. A forward sweep before the coarse
//! correction and a backward sweep after it, with an exact (dense Cholesky)
//! solve on the coarsest level, make the cycle a symmetric positive definite
//! operator, as conjugate gradients need.
//!
//! A hierarchy can be rebound to a later matrix of the same problem (see
//! [`Hierarchy::rebind`]): only the finest smoother and the rows of the
//! finest prolongator follow the new matrix, the coarse levels stay as they
//! were built. The cycle stays symmetric positive definite with any symmetric
//! positive definite coarse operator, since its smoothers converge on the
//! operator of their own level; what a stale coarse level costs is
//! iterations, never correctness.

use faer::linalg::solvers::Solve;
use faer::{ColMut, Mat, Side};
use rayon::prelude::*;

use crate::pressure::linalg::cg::Preconditioner;
use crate::pressure::linalg::sparse::{row_dot, Csr};

/// theta on the finest level. On the MPS Laplacian of a lattice (radius
/// 3.1 l0, weight r_e / r - 1) the diagonal is about 19, the weights at
/// distances 1, sqrt 2 and 2 l0 are 2.1, 1.19 and 0.55, and 0.05 x 19 = 0.95
/// makes the eight nearest neighbours strong and the rest weak: aggregates
/// of about 3 x 3 particles, a coarsening by 9 per level.
const STRENGTH: f64 = 0.05;

/// Unknowns at or below which a level is solved directly: a dense Cholesky
/// factor of 256 unknowns costs less than one fine-level sweep.
const COARSEST_SIZE: usize = 256;

/// Coarsening stops when a level keeps more than this fraction of the
/// unknowns of the one above, where aggregation no longer pays.
const MIN_COARSENING: f64 = 0.8;

/// Marks a node outside every aggregate during aggregation.
const UNAGGREGATED: u32 = u32::MAX;
/// Marks a node without strong couplings: no aggregate, zero row in P.
const ISOLATED: u32 = u32::MAX - 1;

/// Marks, in [`Hierarchy::rebind`], a row the matrix of the build did not have.
pub const NEW_ROW: u32 = u32::MAX;

/// The setup failed: the coarsest operator is not positive definite, so
/// neither is the matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite;

/// The multigrid hierarchy of one matrix. Buffers are kept between builds.
#[derive(Debug, Default)]
pub struct Hierarchy {
    /// Smoother of level l (finest first), every level but the coarsest.
    smoothers: Vec<Smoother>,
    /// P_l from level l + 1 to level l.
    prolongators: Vec<Csr>,
    /// R_l = P_l^T.
    restrictors: Vec<Csr>,
    /// Galerkin operators of levels 1..=L (level 0 is the caller's matrix).
    operators: Vec<Csr>,
    /// Cholesky factor of the coarsest operator.
    coarsest: Option<faer::linalg::solvers::Llt<f64>>,
    /// Right-hand side, iterate and residual of every level.
    work: Vec<LevelWork>,
    /// P_0 as built, its rows those of the matrix of the last build; the
    /// finest prolongator in use is gathered from it by [`Hierarchy::rebind`].
    built_prolongator: Csr,
    /// The built row of every row of the finest prolongator in use.
    fine_rows: Vec<u32>,
}

#[derive(Debug, Default)]
struct LevelWork {
    b: Vec<f64>,
    x: Vec<f64>,
    t: Vec<f64>,
}

impl Hierarchy {
    /// Unknowns per level, finest first.
    pub fn sizes(&self) -> Vec<usize> {
        self.smoothers.iter().map(|s| s.inv_m.len()).chain(self.coarsest.as_ref().map(|c| c.L().nrows())).collect()
    }

    /// Operator complexity: stored entries of all levels over those of the
    /// finest.
    pub fn operator_complexity(&self, a: &Csr) -> f64 {
        (a.nnz() + self.operators.iter().map(Csr::nnz).sum::<usize>()) as f64 / a.nnz() as f64
    }

    /// Builds the hierarchy of the symmetric positive definite matrix `a`.
    pub fn build(&mut self, a: &Csr) -> Result<(), NotPositiveDefinite> {
        self.smoothers.clear();
        self.prolongators.clear();
        self.restrictors.clear();
        self.operators.clear();
        let mut theta = STRENGTH;
        loop {
            let level = self.operators.last().unwrap_or(a);
            let n = level.nrows();
            if n <= COARSEST_SIZE {
                break;
            }
            let diag = level.diagonal();
            let strength = Strength::new(&diag, theta);
            let (aggregate_of, aggregates) = aggregate(level, &strength);
            if aggregates == 0 || aggregates as f64 > MIN_COARSENING * n as f64 {
                break;
            }
            let prolongator = smoothed_prolongator(level, &diag, &strength, &aggregate_of, aggregates);
            let restrictor = prolongator.transpose();
            let coarse = restrictor.mul(&level.mul(&prolongator));
            self.smoothers.push(Smoother::new(level, &diag));
            self.prolongators.push(prolongator);
            self.restrictors.push(restrictor);
            self.operators.push(coarse);
            theta *= 0.5;
        }
        let last = self.operators.last().unwrap_or(a);
        self.coarsest = Some(dense(last).llt(Side::Lower).map_err(|_| NotPositiveDefinite)?);
        self.built_prolongator = self.prolongators.first().cloned().unwrap_or_default();
        self.fine_rows.clear();
        self.fine_rows.extend(0..self.built_prolongator.nrows() as u32);
        self.resize_work();
        Ok(())
    }

    /// Binds the hierarchy to `a`, a later matrix of the problem it was built
    /// for, whose row k was row `built_row[k]` of the build's matrix
    /// (`NEW_ROW` for a row the build did not have): the finest smoother is
    /// made for `a`, the finest prolongator takes the built rows in the new
    /// order (a new row gets none and is left to the smoother), the coarse
    /// levels are kept. Costs a few passes over `a`, against the tens of
    /// matrix-vector products of [`Hierarchy::build`]. Returns false, and
    /// changes nothing, for a hierarchy of one level (a direct solve of the
    /// build's matrix), which only a build can follow.
    pub fn rebind(&mut self, a: &Csr, built_row: &[u32]) -> bool {
        assert_eq!(built_row.len(), a.nrows(), "one built row per row of the new matrix");
        if self.smoothers.is_empty() {
            return false;
        }
        self.smoothers[0] = Smoother::new(a, &a.diagonal());
        // The rows often stay as they were (no particle crossed the free
        // surface since the last solve): then P_0 and R_0 stay too.
        if self.fine_rows != built_row {
            let built = &self.built_prolongator;
            let prolongator = Csr::from_rows(
                a.nrows(),
                built.ncols(),
                || (),
                |k, (), col, val| {
                    if built_row[k] != NEW_ROW {
                        let (cols, vals) = built.row(built_row[k] as usize);
                        col.extend_from_slice(cols);
                        val.extend_from_slice(vals);
                    }
                },
            );
            self.restrictors[0] = prolongator.transpose();
            self.prolongators[0] = prolongator;
            self.fine_rows.clear();
            self.fine_rows.extend_from_slice(built_row);
        }
        self.resize_work();
        true
    }

    /// Sizes the work vectors of every level to the level's unknowns.
    fn resize_work(&mut self) {
        let sizes = self.sizes();
        self.work.resize_with(sizes.len(), LevelWork::default);
        for (w, &n) in self.work.iter_mut().zip(&sizes) {
            for v in [&mut w.b, &mut w.x, &mut w.t] {
                v.resize(n, 0.0);
            }
        }
    }

    /// One V(1,1)-cycle on `a` (the matrix of the last build or rebind)
    /// from a zero initial guess: z = B r.
    fn cycle(&mut self, a: &Csr, r: &[f64], z: &mut [f64]) {
        let coarse_levels = self.prolongators.len();
        self.work[0].b.copy_from_slice(r);
        for l in 0..coarse_levels {
            let (upper, lower) = self.work.split_at_mut(l + 1);
            let w = &mut upper[l];
            let level = if l == 0 { a } else { &self.operators[l - 1] };
            self.smoothers[l].forward_from_zero(level, &w.b, &mut w.x);
            level.residual(&w.b, &w.x, &mut w.t);
            self.restrictors[l].mul_vec(&w.t, &mut lower[0].b);
        }
        let w = &mut self.work[coarse_levels];
        w.x.copy_from_slice(&w.b);
        self.coarsest.as_ref().expect("built").solve_in_place(ColMut::from_slice_mut(&mut w.x).as_mat_mut());
        for l in (0..coarse_levels).rev() {
            let (upper, lower) = self.work.split_at_mut(l + 1);
            let w = &mut upper[l];
            let level = if l == 0 { a } else { &self.operators[l - 1] };
            self.prolongators[l].mul_vec_add(&lower[0].x, &mut w.x);
            w.t.copy_from_slice(&w.x);
            self.smoothers[l].backward(level, &w.b, &mut w.x, &w.t);
        }
        z.copy_from_slice(&self.work[0].x);
    }

    /// The V-cycle as a preconditioner for `a`, the matrix of the last build
    /// or rebind.
    pub fn preconditioner<'a>(&'a mut self, a: &'a Csr) -> VCycle<'a> {
        VCycle { hierarchy: self, matrix: a }
    }
}

/// The V-cycle of a built hierarchy, applied as z = B r.
#[derive(Debug)]
pub struct VCycle<'a> {
    hierarchy: &'a mut Hierarchy,
    matrix: &'a Csr,
}

impl Preconditioner for VCycle<'_> {
    fn apply(&mut self, r: &[f64], z: &mut [f64]) {
        self.hierarchy.cycle(self.matrix, r, z);
    }
}

/// Strength of connection, Vanek et al. eq. (3.2).
struct Strength {
    /// theta sqrt(|a_ii|) per row.
    scaled_root_diag: Vec<f64>,
}

impl Strength {
    fn new(diag: &[f64], theta: f64) -> Self {
        Self { scaled_root_diag: diag.iter().map(|d| theta.sqrt() * d.abs().sqrt()).collect() }
    }

    /// Whether j != i is strongly coupled to i: |a_ij| >= theta sqrt(a_ii a_jj).
    #[inline]
    fn strong(&self, i: usize, j: usize, a_ij: f64) -> bool {
        j != i && a_ij.abs() >= self.scaled_root_diag[i] * self.scaled_root_diag[j]
    }
}

/// Aggregates of the strong-coupling graph: the aggregate of every node
/// (`ISOLATED` for nodes without strong couplings) and their number.
///
/// First pass: a node whose strong neighbourhood is wholly unaggregated
/// founds an aggregate of that neighbourhood. Every node left over has an
/// aggregated strong neighbour (else it would have founded one), and the
/// second pass adds it to the aggregate of its strongest first-pass
/// neighbour, so that aggregates grow by one ring at most.
fn aggregate(a: &Csr, strength: &Strength) -> (Vec<u32>, usize) {
    let n = a.nrows();
    let mut aggregate_of = vec![UNAGGREGATED; n];
    let mut count = 0u32;
    for i in 0..n {
        if aggregate_of[i] != UNAGGREGATED {
            continue;
        }
        let (cols, vals) = a.row(i);
        let mut neighbours = cols.iter().zip(vals).filter(|&(&j, &v)| strength.strong(i, j as usize, v)).map(|(&j, _)| j as usize);
        let Some(first) = neighbours.next() else {
            aggregate_of[i] = ISOLATED;
            continue;
        };
        if std::iter::once(first).chain(neighbours).all(|j| aggregate_of[j] == UNAGGREGATED) {
            aggregate_of[i] = count;
            for (&j, &v) in cols.iter().zip(vals) {
                if strength.strong(i, j as usize, v) {
                    aggregate_of[j as usize] = count;
                }
            }
            count += 1;
        }
    }
    let founded = aggregate_of.clone();
    for (i, aggregate) in aggregate_of.iter_mut().enumerate() {
        if *aggregate != UNAGGREGATED {
            continue;
        }
        let (cols, vals) = a.row(i);
        let strongest = cols.iter().zip(vals).filter(|&(&j, &v)| founded[j as usize] < ISOLATED && strength.strong(i, j as usize, v)).fold(
            None,
            |best: Option<(u32, f64)>, (&j, &v)| match best {
                Some((_, b)) if b >= v.abs() => best,
                _ => Some((founded[j as usize], v.abs())),
            },
        );
        *aggregate = strongest.expect("a leftover node has an aggregated strong neighbour").0;
    }
    (aggregate_of, count as usize)
}

/// The smoothed prolongator P = (I - omega D_F^-1 A_F) P_0 of Vanek et al.
/// eq. (4.1). A_F keeps the strong couplings of A and moves the weak ones
/// onto the diagonal, d_F,i = a_ii + sum of weak a_ij, so that it has the
/// row sums of A while P spreads no wider than the aggregates' strong
/// neighbourhoods. omega = (4/3) / rho, with rho bounded by Gershgorin's
/// theorem.
fn smoothed_prolongator(a: &Csr, diag: &[f64], strength: &Strength, aggregate_of: &[u32], aggregates: usize) -> Csr {
    let n = a.nrows();
    // d_F per row, and the row's Gershgorin radius over d_F.
    let filtered: Vec<(f64, f64)> = (0..n)
        .into_par_iter()
        .with_min_len(512)
        .map(|i| {
            let (cols, vals) = a.row(i);
            let (mut d, mut radius) = (diag[i], 0.0);
            for (&j, &v) in cols.iter().zip(vals) {
                if strength.strong(i, j as usize, v) {
                    radius += v.abs();
                } else if j as usize != i {
                    d += v;
                }
            }
            // A coarse row whose weak couplings outweigh its diagonal keeps
            // its own diagonal: lumping would make D_F singular there.
            let d = if d > 0.0 { d } else { diag[i] };
            (d, if d > 0.0 { 1.0 + radius / d } else { 0.0 })
        })
        .collect();
    let rho = filtered.iter().map(|f| f.1).fold(1.0, f64::max);
    let omega = 4.0 / 3.0 / rho;
    Csr::from_rows(
        n,
        aggregates,
        || (),
        |i, (), col, val| {
            let d = filtered[i].0;
            if aggregate_of[i] >= ISOLATED || d <= 0.0 {
                return;
            }
            let start = col.len();
            let mut add = |aggregate: u32, v: f64| {
                if aggregate < ISOLATED {
                    match col[start..].iter().position(|&c| c == aggregate) {
                        Some(k) => val[start + k] += v,
                        None => {
                            col.push(aggregate);
                            val.push(v);
                        }
                    }
                }
            };
            add(aggregate_of[i], 1.0 - omega);
            let (cols, vals) = a.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                if strength.strong(i, j as usize, v) {
                    add(aggregate_of[j as usize], -omega * v / d);
                }
            }
        },
    )
}

/// The dense form of a small sparse matrix.
fn dense(a: &Csr) -> Mat<f64> {
    let mut m = Mat::zeros(a.nrows(), a.ncols());
    for i in 0..a.nrows() {
        let (cols, vals) = a.row(i);
        for (&j, &v) in cols.iter().zip(vals) {
            m[(i, j as usize)] = v;
        }
    }
    m
}

/// Block-hybrid l1 Gauss-Seidel of Baker et al. (2011), section 6.2: rows
/// split into one contiguous block per thread; inside a block plain
/// Gauss-Seidel, across blocks the previous iterate, with
/// m_ii = a_ii + sum over other blocks of |a_ij|. The forward sweep is
/// x <- x + M^-1 (b - A x) with M the block lower triangle of A plus the l1
/// terms, the backward sweep the same with its transpose.
#[derive(Debug)]
struct Smoother {
    /// 1 / m_ii.
    inv_m: Vec<f64>,
    /// Block boundaries: block k holds rows bounds[k]..bounds[k + 1].
    bounds: Vec<usize>,
    /// Per row, positions in the column array (columns are sorted) where
    /// the row's own block starts, where its diagonal is and where its
    /// block ends.
    segments: Vec<[u32; 3]>,
}

impl Smoother {
    fn new(a: &Csr, diag: &[f64]) -> Self {
        let n = a.nrows();
        let blocks = rayon::current_num_threads().clamp(1, n.max(1));
        let bounds: Vec<usize> = (0..=blocks).map(|k| k * n / blocks).collect();
        let (inv_m, segments) = (0..blocks)
            .into_par_iter()
            .flat_map_iter(|k| {
                let (start, end) = (bounds[k], bounds[k + 1]);
                (start..end).map(move |i| {
                    let (cols, vals) = a.row(i);
                    let position = |column: usize| cols.partition_point(|&j| (j as usize) < column);
                    let (first, centre, last) = (position(start), position(i), position(end));
                    let l1: f64 = vals[..first].iter().chain(&vals[last..]).map(|v| v.abs()).sum();
                    let m = diag[i] + l1;
                    let offset = a.row_ptr[i];
                    let segment = [first, centre, last].map(|k| offset + k as u32);
                    (if m > 0.0 { 1.0 / m } else { 0.0 }, segment)
                })
            })
            .unzip();
        Self { inv_m, bounds, segments }
    }

    /// The blocks of `x` with their first rows, for one parallel sweep.
    fn blocks<'x>(&self, mut x: &'x mut [f64]) -> Vec<(usize, &'x mut [f64])> {
        let mut blocks = Vec::with_capacity(self.bounds.len() - 1);
        for w in self.bounds.windows(2) {
            let (head, tail) = std::mem::take(&mut x).split_at_mut(w[1] - w[0]);
            blocks.push((w[0], head));
            x = tail;
        }
        blocks
    }

    /// The forward sweep from x = 0, where only the entries left of the
    /// diagonal inside the block meet non-zero values.
    fn forward_from_zero(&self, a: &Csr, b: &[f64], x: &mut [f64]) {
        x.fill(0.0);
        self.blocks(x).into_par_iter().for_each(|(start, xs)| {
            for i in start..start + xs.len() {
                let [first, centre, _] = self.segments[i].map(|k| k as usize);
                let s = b[i] - row_dot(&a.col[first..centre], &a.val[first..centre], xs, start);
                xs[i - start] = s * self.inv_m[i];
            }
        });
    }

    /// The backward sweep; `before` holds x as it was, for the couplings
    /// between blocks.
    fn backward(&self, a: &Csr, b: &[f64], x: &mut [f64], before: &[f64]) {
        self.blocks(x).into_par_iter().for_each(|(start, xs)| {
            for i in (start..start + xs.len()).rev() {
                let (row_start, row_end) = (a.row_ptr[i] as usize, a.row_ptr[i + 1] as usize);
                let [first, _, last] = self.segments[i].map(|k| k as usize);
                let s = b[i]
                    - row_dot(&a.col[first..last], &a.val[first..last], xs, start)
                    - row_dot(&a.col[row_start..first], &a.val[row_start..first], before, 0)
                    - row_dot(&a.col[last..row_end], &a.val[last..row_end], before, 0);
                xs[i - start] += s * self.inv_m[i];
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pressure::linalg::cg::{self as cg, CgParams, CgWork, Jacobi};
    use crate::pressure::linalg::sparse::dot;
    use crate::pressure::tests::lattice_system;

    /// Reproducible vectors with entries in [-1, 1) (a linear congruential
    /// generator; the tests need variety, not statistical quality).
    fn pseudo_random(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    fn lattice_hierarchy(n: usize) -> (Csr, Hierarchy) {
        let (sys, _, _) = lattice_system(n, -1.0e4);
        let a = sys.matrix().clone();
        let mut h = Hierarchy::default();
        h.build(&a).expect("SPD");
        (a, h)
    }

    #[test]
    fn aggregates_coarsen_the_lattice_by_about_nine() {
        // 3 x 3 aggregates (STRENGTH) would give 9; the greedy pass leaves
        // gaps that the second pass fills unevenly, so accept 5 to 12.
        let (_, h) = lattice_hierarchy(64);
        let sizes = h.sizes();
        assert!(sizes.len() >= 3, "{sizes:?}");
        let ratio = sizes[0] as f64 / sizes[1] as f64;
        assert!((5.0..12.0).contains(&ratio), "coarsening {ratio} in {sizes:?}");
        assert!(*sizes.last().expect("levels") <= COARSEST_SIZE);
    }

    /// Asserts that the V-cycle of `h` on `a` is symmetric and positive on
    /// a few random vectors.
    fn assert_symmetric_positive(a: &Csr, h: &mut Hierarchy) {
        let n = a.nrows();
        let mut b = h.preconditioner(a);
        let (mut mx, mut my) = (vec![0.0; n], vec![0.0; n]);
        for seed in 0..4 {
            let (x, y) = (pseudo_random(n, 2 * seed), pseudo_random(n, 2 * seed + 1));
            b.apply(&x, &mut mx);
            b.apply(&y, &mut my);
            let (ymx, xmy) = (dot(&y, &mx), dot(&x, &my));
            // Round-off of a few hundred operations per entry, well below
            // 1e-12 relative.
            assert!((ymx - xmy).abs() <= 1e-12 * ymx.abs().max(xmy.abs()), "y.Bx {ymx} x.By {xmy}");
            assert!(dot(&x, &mx) > 0.0 && dot(&y, &my) > 0.0);
        }
    }

    #[test]
    fn v_cycle_is_symmetric_and_positive() {
        let (a, mut h) = lattice_hierarchy(48);
        assert_symmetric_positive(&a, &mut h);
    }

    /// The principal submatrix of `a` on the rows `keep` (increasing), and
    /// `a` rescaled as D A D with D = diag(1 + 0.2 sin k): symmetric positive
    /// definite like `a`, a later matrix of the same problem.
    fn later_matrix(a: &Csr, keep: &[u32]) -> Csr {
        let mut new_of = vec![NEW_ROW; a.nrows()];
        for (k, &i) in keep.iter().enumerate() {
            new_of[i as usize] = k as u32;
        }
        let scale = |i: u32| 1.0 + 0.2 * (i as f64).sin();
        Csr::from_rows(
            keep.len(),
            keep.len(),
            || (),
            |k, (), col, val| {
                let i = keep[k];
                let (cols, vals) = a.row(i as usize);
                for (&j, &v) in cols.iter().zip(vals) {
                    if new_of[j as usize] != NEW_ROW {
                        col.push(new_of[j as usize]);
                        val.push(scale(i) * v * scale(j));
                    }
                }
            },
        )
    }

    #[test]
    fn rebound_hierarchy_stays_symmetric_positive_and_effective() {
        let (a, mut h) = lattice_hierarchy(48);
        // Every seventh unknown leaves, and the matrix changes elsewhere.
        let keep: Vec<u32> = (0..a.nrows() as u32).filter(|k| k % 7 != 3).collect();
        let later = later_matrix(&a, &keep);
        assert!(h.rebind(&later, &keep));
        assert_symmetric_positive(&later, &mut h);
        let b = pseudo_random(later.nrows(), 99);
        let params = CgParams { rel_tolerance: 1e-8, max_iterations: 1000 };
        let solve = |h: &mut Hierarchy| {
            let mut x = vec![0.0; later.nrows()];
            cg::solve(&later, &b, &mut x, &mut h.preconditioner(&later), &params, &mut CgWork::default()).expect("converges").iterations
        };
        let rebound = solve(&mut h);
        h.build(&later).expect("SPD");
        let fresh = solve(&mut h);
        // The stale coarse levels cost iterations, a few, never convergence.
        assert!(rebound <= 2 * fresh + 5, "rebound {rebound}, fresh {fresh}");
    }

    /// Iterations of a cold-started solve to 1e-7 on an n x n lattice.
    fn iterations(n: usize, multigrid: bool) -> usize {
        let (sys, _, _) = lattice_system(n, -1.0e4);
        let a = sys.matrix();
        let mut x = vec![0.0; a.nrows()];
        let params = CgParams { rel_tolerance: 1e-7, max_iterations: 1000 };
        let mut work = CgWork::default();
        let info = if multigrid {
            let mut h = Hierarchy::default();
            h.build(a).expect("SPD");
            cg::solve(a, sys.rhs(), &mut x, &mut h.preconditioner(a), &params, &mut work)
        } else {
            let inv_diag: Vec<f64> = a.diagonal().iter().map(|d| 1.0 / d).collect();
            cg::solve(a, sys.rhs(), &mut x, &mut Jacobi { inv_diag: &inv_diag }, &params, &mut work)
        };
        info.expect("converges").iterations
    }

    #[test]
    fn multigrid_iterations_stay_bounded_as_the_lattice_grows() {
        let (small, large) = (iterations(40, true), iterations(80, true));
        let (jacobi_small, jacobi_large) = (iterations(40, false), iterations(80, false));
        // 4x the unknowns: Jacobi's iterations grow with the condition
        // number's square root, about 2x; the multigrid's must grow by less
        // than 30%, and stay a fraction of Jacobi's.
        assert!(jacobi_large as f64 > 1.6 * jacobi_small as f64, "Jacobi {jacobi_small} -> {jacobi_large}");
        assert!((large as f64) < 1.3 * small as f64, "multigrid {small} -> {large}");
        assert!(4 * large < jacobi_large, "multigrid {large}, Jacobi {jacobi_large}");
    }
}
