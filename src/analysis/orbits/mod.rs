//! Periodic orbits computed directly, as boundary-value problems: the orbit at one
//! parameter value by single shooting ([`solve_orbit`]: Newton on `phi(x0, T) - x0 = 0` with
//! the start on a Poincaré section), its Floquet multipliers from the monodromy matrix
//! ([`Floquet`]), and the branch of orbits followed in the parameter by pseudo-arclength
//! continuation through folds down to the Hopf point ([`follow_branch`]), and the whole
//! study of one track's branch as one call ([`orbit_study`]).
//!
//! Everything runs on a [`Flow`]: a batch of trajectories of fixed duration. The monodromy
//! matrix's columns are one such batch (base run plus one run per perturbed state component
//! and, in continuation, one with the parameter perturbed), so the vehicle's flow
//! ([`VehicleFlow`]) hands them to the batch engine's backend, CPU threads or GPU.
//!
//! Why single shooting: the track and vertical modes are stiff but strongly damped, so
//! their directions contract over a period (multipliers near 0) and do not spoil the
//! Newton matrix; the hunting modes' multipliers stay of order one on both branches.

mod branch;
mod flow;
mod newton;
mod orbit;
pub mod study;
mod vehicle;

pub use branch::{follow_branch, Branch, BranchEnd, BranchOptions, BranchPoint};
pub use flow::{integrate, run_on_pool, Flow, FlowRun, Section};
pub use newton::{correct, linearize, Constraint, Converged, Linearization, NewtonOptions, Point};
pub use orbit::{cycle_guess, solve_orbit, steps_for, Floquet, Orbit, TRIVIAL_TOLERANCE};
pub use study::{orbit_study, BranchSummary, OrbitStudy, OrbitStudyResult};
pub use vehicle::{VehicleFlow, ORBIT_MAX_DT_S};

/// Why an orbit could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrbitError {
    /// A run of the flow failed (left the tables, became non-finite, bad parameter).
    #[error("at parameter {param}: {reason}")]
    Flow { param: f64, reason: String },
    /// The guess is unusable (wrong length, no oscillation to start from).
    #[error("bad starting guess: {0}")]
    BadGuess(String),
    /// The Newton matrix is singular (or gave non-finite steps).
    #[error("at parameter {param}: singular Newton matrix in iteration {iteration}")]
    Singular { param: f64, iteration: usize },
    /// No damped Newton step lowered the residual.
    #[error(
        "at parameter {param}: no damped Newton step lowers the residual {residual:.3e} \
         (iteration {iteration})"
    )]
    NoDecrease {
        param: f64,
        iteration: usize,
        residual: f64,
    },
    /// The iteration limit was reached.
    #[error(
        "at parameter {param}: Newton did not converge in {iterations} iterations \
         (residual {residual:.3e})"
    )]
    NoConvergence {
        param: f64,
        iterations: usize,
        residual: f64,
    },
    /// Newton converged to a stationary solution instead of an orbit.
    #[error(
        "at parameter {param}: Newton converged to a stationary solution, not an orbit \
         (no Floquet multiplier near 1; the nearest is {trivial:.3} away)"
    )]
    Stationary { param: f64, trivial: f64 },
    /// The eigenvalues of the monodromy matrix could not be computed.
    #[error("Floquet multipliers: {0}")]
    Multipliers(String),
}

#[cfg(test)]
mod gpu_tests;
#[cfg(test)]
mod tests;
