//! The core's error enum: invalid input, and the physical failure modes that
//! stop a simulation.

use std::fmt;

/// Why a simulation stopped on a physical failure.
#[derive(Clone, Debug, PartialEq)]
pub enum Divergence {
    /// A position or velocity became NaN or infinite.
    NonFinite,
    /// A fluid particle left the tank's interior.
    LeftDomain,
    /// More fluid particles left the tank, and were removed, than the
    /// [`crate::params::EscapePolicy::Remove`] limit allows.
    Escaped {
        /// Particles removed with this step's.
        count: usize,
        /// The most the run allows.
        limit: usize,
    },
    /// The pressure Poisson equation did not converge.
    PressureSolve {
        /// Iterations taken before giving up.
        iterations: usize,
        /// Final relative residual.
        residual: f64,
    },
}

/// Errors of the core.
#[derive(Clone, Debug, PartialEq)]
pub enum MpsError {
    /// A parameter or an input array is invalid; the message names it.
    InvalidInput(String),
    /// The step failed; the particle store holds the last good state.
    Diverged {
        /// What went wrong.
        reason: Divergence,
        /// Index of the failed step (0-based count of completed steps).
        step: u64,
        /// Simulated time reached before the failed step, s.
        time: f64,
        /// Stable id of the first offending particle, if one applies.
        particle_id: Option<u64>,
    },
}

impl fmt::Display for MpsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MpsError::InvalidInput(msg) => write!(f, "invalid input: {msg}"),
            MpsError::Diverged { reason, step, time, particle_id } => {
                let what = match reason {
                    Divergence::NonFinite => "a position or velocity became non-finite".to_string(),
                    Divergence::LeftDomain => "a fluid particle left the tank".to_string(),
                    Divergence::Escaped { count, limit } => {
                        format!("{count} fluid particles have left the tank, more than escaped_limit {limit}")
                    }
                    Divergence::PressureSolve { iterations, residual } => {
                        format!("the pressure solve did not converge (relative residual {residual:.3e} after {iterations} iterations)")
                    }
                };
                write!(f, "diverged at step {step} (t = {time:.6} s): {what}")?;
                if let Some(id) = particle_id {
                    write!(f, ", particle {id}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for MpsError {}
