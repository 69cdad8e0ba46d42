//! Time integration of ordinary differential equations `dx/dt = f(t, x)`: the [`OdeSystem`]
//! trait every model implements, the fixed-step classic Runge–Kutta 4 scheme ([`Rk4`],
//! [`run_fixed`]) that the GPU kernel mirrors, and adaptive Dormand–Prince 5(4)
//! ([`run_adaptive`]) as the f64 accuracy reference.
//!
//! # Conventions shared by both drivers
//! * Time is never accumulated: the state after `n` fixed steps belongs to
//!   `t = R::of(n as f64 * dt)`, and adaptive output `k` to `t = k as f64 * dt_out`, so that
//!   round-off in `t` does not grow with the run length (important in f32).
//! * An observer `FnMut(index: u64, t: f64, x: &[R]) -> Control` sees the initial state
//!   (index 0) and then every step (fixed) or every output time (adaptive); returning
//!   [`Control::Stop`] ends the run early, e.g. when a model becomes unbounded. Neither driver
//!   checks the state for NaN on its own (the fixed one must stay as plain as the GPU's): the
//!   observer is where a model says "this run is over".
//! * Bad options and mismatched lengths are [`IntegrateError`]s, never panics.

mod dopri5;
mod error;
pub mod fixtures;
mod rk4;
pub mod step;

pub use dopri5::{run_adaptive, AdaptiveRun, DopriOptions, DopriStats};
pub use error::IntegrateError;
pub use rk4::{run_fixed, FixedRun, Rk4};
pub use step::{whole_steps, StepRule, StepSize, AUTO_STEP_FACTOR, DT_RANGE_S, MAX_AUTO_DT_S};

use crate::Real;

/// A first-order system `dx/dt = f(t, x)` of fixed dimension.
///
/// `rhs` must not allocate (it runs millions of times) and may keep state only through
/// `&self` (e.g. interior caches), so that one system can be shared by many runs.
pub trait OdeSystem<R: Real> {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// Writes `f(t, x)` into `dxdt` (both of length [`OdeSystem::dim`]).
    fn rhs(&self, t: R, x: &[R], dxdt: &mut [R]);
}

/// What an observer tells the driver after seeing a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Keep integrating.
    Continue,
    /// End the run now; the driver returns the state just observed.
    Stop,
}

/// How a run ended: the index and time of the last observed state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOutcome {
    /// Step count (fixed) or output index (adaptive) of the last observed state.
    pub last_index: u64,
    /// Time of that state, s.
    pub t: f64,
    /// True when the observer ended the run before its last step / output.
    pub stopped: bool,
}

/// Checks that a state has the system's dimension.
fn check_dim(expected: usize, got: usize) -> Result<(), IntegrateError> {
    if expected == got {
        Ok(())
    } else {
        Err(IntegrateError::DimensionMismatch { expected, got })
    }
}

/// Checks that a step or output interval is finite and positive.
fn check_positive(field: &'static str, value: f64) -> Result<(), IntegrateError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(IntegrateError::InvalidOption {
            field,
            value,
            reason: "must be finite and > 0",
        })
    }
}

#[cfg(test)]
mod tests;
