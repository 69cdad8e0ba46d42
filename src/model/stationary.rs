//! The stationary solution: the equilibrium position (all velocities and accelerations
//! zero) on straight track or in the curve — the quasi-static curving position, found by
//! damped Newton iteration on the accelerations with a finite-difference Jacobian.

use super::*;
use nalgebra::{DMatrix, DVector};

/// Why no stationary solution was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StationaryError {
    #[error("stationary solution did not converge in {iterations} iterations (residual {residual:.3e} m/s²)")]
    NoConvergence { iterations: usize, residual: f64 },
    #[error("stationary iteration produced a non-finite state")]
    NonFinite,
    #[error("stationary Jacobian is singular")]
    Singular,
}

/// The static sag of the suspension and contacts under gravity: the starting guess.
fn static_guess(model: &Model<f64>) -> Vec<f64> {
    let p = &model.params;
    let g = p.normal_acceleration;
    let mut q = vec![0.0; N_DOF];
    let axle_load = (0.5 * p.body_mass + p.wheelset_mass) * g;
    let rail_sag = -0.5 * axle_load / p.rail_stiffness;
    let spring_sag = -0.25 * p.body_mass * g / p.k_primary[2];
    // Each wheel already pressed into its rail by its Hertz approach under half the axle load.
    let centre = model.table.sample(0.0, 0.0);
    let wheel = &centre.wheels[0];
    let hertz = wheel.approach * (0.5 * axle_load).powf(2.0 / 3.0) / wheel.contact_angle.cos();
    for i in 0..2 {
        q[rail_vertical(i, 0)] = rail_sag;
        q[rail_vertical(i, 1)] = rail_sag;
        q[wheelset(i) + WS_Z] = rail_sag + centre.z_shift - hertz;
    }
    q[BODY_Z] = q[wheelset(0) + WS_Z] + spring_sag;
    q
}

/// The full state at the static sag (velocities zero, wheelsets centred): where the
/// stationary iteration starts, and where a run starts when no stationary solution is found.
pub fn static_state(model: &Model<f64>) -> Vec<f64> {
    let mut x = vec![0.0; N_STATE];
    x[..N_DOF].copy_from_slice(&static_guess(model));
    x
}

/// Accelerations at positions `q` with all velocities zero.
fn accelerations(model: &Model<f64>, q: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; N_STATE];
    x[..N_DOF].copy_from_slice(q);
    let mut dx = vec![0.0; N_STATE];
    model.rhs(&x, &mut dx);
    dx[N_DOF..].to_vec()
}

/// Root-mean-square position correction below which the iteration stops [m].
pub const TOLERANCE: f64 = 1e-11;

/// Solves for the stationary positions; returns the full state (velocities zero).
pub fn stationary_state(model: &Model<f64>) -> Result<Vec<f64>, StationaryError> {
    let mut q = static_guess(model);
    let max_iterations = 60;
    for _ in 0..max_iterations {
        let f = accelerations(model, &q);
        let mut jac = DMatrix::zeros(N_DOF, N_DOF);
        for k in 0..N_DOF {
            let h = 1e-7;
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            let (fp, fm) = (accelerations(model, &qp), accelerations(model, &qm));
            for r in 0..N_DOF {
                jac[(r, k)] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        let step = jac
            .lu()
            .solve(&(-DVector::from_vec(f.clone())))
            .ok_or(StationaryError::Singular)?;
        // Damping: limit the largest correction to 1 mm / 1 mrad per iteration.
        let largest = step.amax();
        let scale = if largest > 1e-3 { 1e-3 / largest } else { 1.0 };
        for k in 0..N_DOF {
            q[k] += scale * step[k];
        }
        if q.iter().any(|v| !v.is_finite()) {
            return Err(StationaryError::NonFinite);
        }
        if scale == 1.0 && (step.norm() / (N_DOF as f64).sqrt()) < TOLERANCE {
            let mut x = vec![0.0; N_STATE];
            x[..N_DOF].copy_from_slice(&q);
            return Ok(x);
        }
    }
    let f = accelerations(model, &q);
    Err(StationaryError::NoConvergence {
        iterations: max_iterations,
        residual: f.iter().map(|v| v * v).sum::<f64>().sqrt(),
    })
}
