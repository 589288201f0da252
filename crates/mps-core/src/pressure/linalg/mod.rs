//! The linear algebra of the pressure solve: the sparse matrix, the
//! preconditioned conjugate gradient, the smoothed-aggregation multigrid that
//! preconditions it, and the rule for reusing its hierarchy across steps.

pub mod cg;
pub mod multigrid;
pub mod reuse;
pub mod sparse;
