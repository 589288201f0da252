//! When the multigrid hierarchy of an earlier pressure solve may serve the
//! current one.
//!
//! The hierarchy's setup costs about as much as the solve it preconditions
//! (docs/benchmarks.md), yet from one step to the next the particles move by
//! a fraction of a spacing: the aggregates and the coarse operators of a
//! recent step still describe the current Laplacian well. So the hierarchy
//! is rebuilt only when
//! - none has been built since [`HierarchyReuse::invalidate`] (called at the
//!   start of every advance, so that a run resumed from a checkpoint taken
//!   between advances rebuilds where the run never stopped rebuilt too, and
//!   stays bitwise identical to it);
//! - it has served [`MAX_SOLVES`] solves;
//! - the last solve took more than [`ITERATION_MARGIN`] iterations beyond the
//!   first solve on it, the sign that it has gone stale;
//! - more than [`MAX_NEW_ROWS`] of the current unknowns were not unknowns of
//!   the build (free-surface changes), rows that only the smoother serves.
//!
//! Otherwise it is rebound to the new matrix ([`Hierarchy::rebind`]). Every
//! input of the rule is a deterministic function of the state, so the
//! pressure stays reproducible for a given thread count.

use crate::pressure::linalg::multigrid::{Hierarchy, NotPositiveDefinite, NEW_ROW};
use crate::pressure::linalg::sparse::Csr;

/// Solves one hierarchy serves at most. At the default Courant number a
/// particle moves about 0.15 spacings per step, so after 20 steps the
/// neighbourhoods the aggregates were made from have shifted by up to three
/// spacings, about one aggregate width.
pub const MAX_SOLVES: usize = 20;

/// Extra iterations, over those of the first solve on a hierarchy, after
/// which it is rebuilt. One multigrid-preconditioned iteration costs about a
/// tenth of a setup on the benchmark tanks, so two extra iterations per
/// solve are where rebuilding starts to pay.
pub const ITERATION_MARGIN: usize = 2;

/// Largest fraction of the unknowns that may be new since the build.
pub const MAX_NEW_ROWS: f64 = 0.02;

/// What [`HierarchyReuse::prepare`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prepared {
    /// Built the hierarchy for the matrix.
    Built,
    /// Rebound the hierarchy of an earlier build to the matrix.
    Rebound,
}

/// The bookkeeping of the rule, kept by the pressure system between steps.
#[derive(Debug, Default)]
pub struct HierarchyReuse {
    /// Per particle, its unknown in the matrix of the last build, or
    /// `not_a_row`.
    built_row_of: Vec<u32>,
    /// Per current unknown, its unknown in the build (`NEW_ROW` if none).
    built_row: Vec<u32>,
    /// Solves on the current hierarchy; 0 when none is valid.
    solves: usize,
    /// Iterations of the first solve on the current hierarchy.
    first_iterations: usize,
    /// Iterations of the last solve.
    last_iterations: usize,
}

impl HierarchyReuse {
    /// Forgets the hierarchy: the next solve builds one.
    pub fn invalidate(&mut self) {
        self.solves = 0;
    }

    /// Makes `hierarchy` ready for `a`, whose unknowns are the particles
    /// `particle_of_row`; `row_of` maps each particle to its unknown or to
    /// `not_a_row`. Rebinds the hierarchy where the rule allows, builds it
    /// otherwise.
    pub fn prepare(
        &mut self,
        hierarchy: &mut Hierarchy,
        a: &Csr,
        row_of: &[u32],
        particle_of_row: &[u32],
        not_a_row: u32,
    ) -> Result<Prepared, NotPositiveDefinite> {
        let stale = self.solves == 0
            || self.solves >= MAX_SOLVES
            || self.last_iterations > self.first_iterations + ITERATION_MARGIN
            || self.built_row_of.len() != row_of.len();
        if !stale {
            self.built_row.clear();
            self.built_row.extend(particle_of_row.iter().map(|&i| match self.built_row_of[i as usize] {
                r if r == not_a_row => NEW_ROW,
                r => r,
            }));
            let new_rows = self.built_row.iter().filter(|&&r| r == NEW_ROW).count();
            if new_rows as f64 <= MAX_NEW_ROWS * particle_of_row.len() as f64 && hierarchy.rebind(a, &self.built_row) {
                return Ok(Prepared::Rebound);
            }
        }
        self.solves = 0;
        hierarchy.build(a)?;
        self.built_row_of.clear();
        self.built_row_of.extend_from_slice(row_of);
        Ok(Prepared::Built)
    }

    /// Records the iterations of a solve on the prepared hierarchy.
    pub fn record(&mut self, iterations: usize) {
        if self.solves == 0 {
            self.first_iterations = iterations;
        }
        self.solves += 1;
        self.last_iterations = iterations;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pressure::tests::lattice_system;

    const NONE: u32 = u32::MAX;

    /// The lattice's matrix with every particle an unknown of its own row.
    fn lattice() -> (Csr, Vec<u32>) {
        let (sys, _, _) = lattice_system(40, -1.0e4);
        let a = sys.matrix().clone();
        let rows: Vec<u32> = (0..a.nrows() as u32).collect();
        (a, rows)
    }

    #[test]
    fn rebinds_until_a_rule_asks_for_a_build() {
        let (a, rows) = lattice();
        let (mut h, mut reuse) = (Hierarchy::default(), HierarchyReuse::default());
        let mut prepare = |reuse: &mut HierarchyReuse, iterations| {
            let done = reuse.prepare(&mut h, &a, &rows, &rows, NONE).expect("SPD");
            reuse.record(iterations);
            done
        };
        assert_eq!(prepare(&mut reuse, 5), Prepared::Built);
        for _ in 1..MAX_SOLVES {
            assert_eq!(prepare(&mut reuse, 5), Prepared::Rebound);
        }
        assert_eq!(prepare(&mut reuse, 5), Prepared::Built, "after MAX_SOLVES");
        assert_eq!(prepare(&mut reuse, 5 + ITERATION_MARGIN + 1), Prepared::Rebound);
        assert_eq!(prepare(&mut reuse, 5), Prepared::Built, "after iterations grew");
        reuse.invalidate();
        assert_eq!(prepare(&mut reuse, 5), Prepared::Built, "after invalidate");
    }

    #[test]
    fn builds_when_too_many_unknowns_are_new() {
        let (a, rows) = lattice();
        let (mut h, mut reuse) = (Hierarchy::default(), HierarchyReuse::default());
        // Builds with the first `new` particles outside the unknowns, then
        // prepares for all of them.
        let mut after_build_without = |new: usize| {
            let row_of: Vec<u32> = (0..a.nrows() as u32).map(|k| if (k as usize) < new { NONE } else { k }).collect();
            reuse.invalidate();
            reuse.prepare(&mut h, &a, &row_of, &rows, NONE).expect("SPD");
            reuse.record(5);
            reuse.prepare(&mut h, &a, &rows, &rows, NONE).expect("SPD")
        };
        let allowed = (MAX_NEW_ROWS * a.nrows() as f64) as usize;
        assert_eq!(after_build_without(allowed), Prepared::Rebound);
        assert_eq!(after_build_without(allowed + 1), Prepared::Built);
    }
}
