//! Linear stability analysis of any [`OdeSystem<f64>`](crate::integrate::OdeSystem): the
//! Jacobian about a state by central differences ([`jacobian`]), its eigenvalues
//! ([`eigenvalues`], via nalgebra's real Schur decomposition), the modes they describe
//! ([`Mode`]: frequency and damping ratio), and the linear critical speed ([`critical_speed`]):
//! the lowest speed at which an oscillatory eigenvalue pair crosses into the right half-plane
//! (a Hopf bifurcation of the stationary solution).
//!
//! [`wheelset`] holds the reference problem with a closed-form critical speed: one suspended
//! wheelset with linear creep forces and conical wheels.

mod critical;
mod eigen;
mod jacobian;
pub mod wheelset;

pub use critical::{
    critical_speed, stability_scan, CriticalSpeed, CriticalSpeedOptions, ScanPoint,
};
pub use eigen::{eigenvalues, growth_rate, least_damped_oscillatory, max_real_part, Mode};
pub use jacobian::{jacobian, FdStep};
pub use nalgebra::{Complex, DMatrix};

/// Jacobian of the vehicle model of `sim` on `track` about its stationary solution at speed
/// `v` [m/s].
pub fn stationary_jacobian(
    sim: &crate::simulate::Simulation,
    track: &crate::track::Track,
    v: f64,
) -> anyhow::Result<DMatrix<f64>> {
    let case = sim.track_case(track, v)?;
    let model = sim.model(&case);
    let x = crate::model::stationary::stationary_state(&model)?;
    Ok(jacobian(&model, 0.0, &x, FdStep::default())?)
}

/// Why a linear analysis could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearError {
    /// The state does not have the system's dimension.
    #[error("state has {got} components but the system has {expected}")]
    DimensionMismatch { expected: usize, got: usize },
    /// The system's right-hand side gave a NaN or infinity near the state.
    #[error("non-finite Jacobian entry ({row}, {column}) = {value}")]
    NonFiniteJacobian {
        row: usize,
        column: usize,
        value: f64,
    },
    /// The matrix is not square or holds non-finite entries.
    #[error("cannot take eigenvalues of a {rows}x{columns} matrix with non-finite entries or non-square shape")]
    BadMatrix { rows: usize, columns: usize },
    /// The Schur iteration did not converge.
    #[error("eigenvalue iteration did not converge for a {dim}x{dim} matrix")]
    NoConvergence { dim: usize },
    /// No oscillatory mode where the growth rate said one was unstable (cannot happen for
    /// a deterministic Jacobian).
    #[error("no oscillatory mode at v = {v} m/s")]
    NoMode { v: f64 },
    /// A speed scan argument out of range.
    #[error("invalid speed scan {field} = {value}: {reason}")]
    InvalidScan {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
}

#[cfg(test)]
mod tests;
