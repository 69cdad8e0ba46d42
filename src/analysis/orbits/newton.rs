//! Newton's method on the periodic-orbit equations, shared by the orbit at one parameter
//! value and by the corrector of the continuation.
//!
//! Unknowns `u = (x0, T, p)`: the start state on the section, the period and the parameter.
//! Equations (`n + 2` of them for `n` states):
//! ```text
//! phi(x0, T; p) - x0 = 0        n   (the orbit closes)
//! x0[k] - c          = 0        1   (the start lies on the section)
//! constraint(u)      = 0        1   (p fixed, or the pseudo-arclength condition)
//! ```
//! The Jacobian's columns come from one batch of the flow: the base run and one run per
//! perturbed state component (forward differences, `h_j = fd_step * scale_j`), plus one with
//! the parameter perturbed when the caller needs `dphi/dp` (continuation); `dphi/dT` is the
//! vector field at the end of the base run. At the converged point the state columns are the
//! monodromy matrix. Each Newton step is damped (halved until the scaled residual falls).

use super::flow::{Flow, FlowRun};
use super::OrbitError;
use nalgebra::{DMatrix, DVector};

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Converged when the scaled residual (each equation divided by its unknown's scale,
    /// 2-norm) is below this.
    pub tolerance: f64,
    /// Newton steps allowed.
    pub max_iterations: usize,
    /// Finite-difference perturbation as a fraction of each component's scale.
    pub fd_step: f64,
    /// Halvings of a step that does not lower the residual before giving up.
    pub max_halvings: u32,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tolerance: 1e-8,
            max_iterations: 12,
            fd_step: 1e-6,
            max_halvings: 6,
        }
    }
}

/// A candidate orbit: start state, period and parameter (the unknowns `u`).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub start: Vec<f64>,
    pub period: f64,
    pub param: f64,
}

impl Point {
    /// `u = (x0, T, p)` as one vector.
    pub fn to_vector(&self) -> Vec<f64> {
        let mut u = self.start.clone();
        u.extend([self.period, self.param]);
        u
    }

    /// The point of a vector `u = (x0, T, p)`.
    pub fn from_vector(u: &[f64]) -> Point {
        let n = u.len() - 2;
        Point {
            start: u[..n].to_vec(),
            period: u[n],
            param: u[n + 1],
        }
    }

    fn run(&self, steps: u64) -> FlowRun {
        FlowRun {
            param: self.param,
            period: self.period,
            steps,
            start: self.start.clone(),
        }
    }
}

/// The flow linearised about a point: `dphi/dx0` (the monodromy matrix at an orbit),
/// `dphi/dT` and, when asked for, `dphi/dp`.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    pub monodromy: DMatrix<f64>,
    pub d_period: Vec<f64>,
    pub d_param: Option<Vec<f64>>,
}

/// The extra equation that closes the system.
#[derive(Debug, Clone, Copy)]
pub enum Constraint<'a> {
    /// The parameter keeps the guess's value.
    FixedParam,
    /// `sum_j tangent_j (u_j - predicted_j) / scale_j = 0`: the corrector moves
    /// perpendicular to the (scaled) tangent through the predicted point.
    Arclength {
        predicted: &'a [f64],
        tangent: &'a [f64],
        /// The period's scale in the tangent's units (kept along a branch).
        period_scale: f64,
    },
}

/// A converged point with the linearisation there.
#[derive(Debug, Clone, PartialEq)]
pub struct Converged {
    pub point: Point,
    /// RK4 steps per period used throughout.
    pub steps: u64,
    pub linearization: Linearization,
    /// Newton steps taken.
    pub iterations: usize,
    /// Linearisations computed (batches of perturbed runs), the converged point's included.
    pub jacobians: usize,
    /// Scaled residual at the converged point.
    pub residual: f64,
}

/// The scales of `u = (x0, T, p)`: the flow's state scales, `period_scale`, the flow's
/// parameter scale.
pub fn unknown_scales<F: Flow>(flow: &F, period_scale: f64) -> Vec<f64> {
    let mut s = flow.scales();
    s.extend([period_scale, flow.param_scale()]);
    s
}

/// Solves the orbit equations from `guess` with `steps` RK4 steps per period; with
/// `param_column`, the linearisation includes `dphi/dp`.
///
/// Without `chord`, Newton's method with a fresh linearisation at every step. With it, the
/// steps start from that linearisation (the previous orbit's, in continuation: a chord
/// method, one run per step instead of a batch) and keep the one in use while each step at
/// least halves the residual; a fresh one is taken when a step does not. The converged
/// point always gets its own linearisation (multipliers, tangent).
pub fn correct<F: Flow>(
    flow: &F,
    guess: &Point,
    steps: u64,
    constraint: Constraint<'_>,
    param_column: bool,
    chord: Option<&Linearization>,
    options: &NewtonOptions,
) -> Result<Converged, OrbitError> {
    let n = flow.dim();
    if guess.start.len() != n {
        return Err(OrbitError::BadGuess(format!(
            "start state has {} components, the system {n}",
            guess.start.len()
        )));
    }
    let period_scale = match constraint {
        Constraint::FixedParam => guess.period,
        Constraint::Arclength { period_scale, .. } => period_scale,
    };
    let scales = unknown_scales(flow, period_scale);
    let section = flow.section().index;
    let mut point = guess.clone();
    let mut end = run_one(flow, &point, steps)?;
    let mut residual = residual_vector(flow, &point, &end, constraint, &scales);
    let mut norm = scaled_norm(&residual, &scales, section);
    // The linearisation kept from an earlier point (the chord), if any.
    let mut kept: Option<Linearization> = chord.cloned();
    let mut jacobians = 0;
    let mut iteration = 0;
    loop {
        if norm < options.tolerance {
            jacobians += 1;
            let linearization = linearize(flow, &point, &end, steps, param_column, options)?;
            return Ok(Converged {
                point,
                steps,
                linearization,
                iterations: iteration,
                jacobians,
                residual: norm,
            });
        }
        if iteration == options.max_iterations {
            return Err(OrbitError::NoConvergence {
                param: point.param,
                iterations: options.max_iterations,
                residual: norm,
            });
        }
        let (linearization, fresh) = match kept.take() {
            Some(l) => (l, false),
            None => {
                jacobians += 1;
                (
                    linearize(flow, &point, &end, steps, param_column, options)?,
                    true,
                )
            }
        };
        let matrix = full_jacobian(flow, &linearization, constraint, &scales);
        let rhs = DVector::from_iterator(n + 2, residual.iter().map(|r| -r));
        let delta = matrix
            .lu()
            .solve(&rhs)
            .filter(|d| d.iter().all(|v| v.is_finite()))
            .ok_or(OrbitError::Singular {
                param: point.param,
                iteration,
            })?;
        let accepted = damped_step(
            flow, &point, &delta, steps, constraint, &scales, norm, options,
        );
        iteration += 1;
        match accepted {
            Some((trial, trial_end, r, trial_norm)) => {
                // Without a chord every step takes a fresh linearisation; with one, a step
                // that does not halve the residual asks for a fresh one next.
                let keep = chord.is_some() && trial_norm < 0.5 * norm;
                (point, end, residual, norm) = (trial, trial_end, r, trial_norm);
                kept = keep.then_some(linearization);
            }
            // A stale linearisation may be the reason: retry with a fresh one.
            None if !fresh => {}
            None => {
                return Err(OrbitError::NoDecrease {
                    param: point.param,
                    iteration,
                    residual: norm,
                })
            }
        }
    }
}

/// The Newton step `delta` from `point`, halved until the scaled residual falls below
/// `norm` (at most `max_halvings` times): the new point, its end state, residual and norm.
#[allow(clippy::too_many_arguments)]
fn damped_step<F: Flow>(
    flow: &F,
    point: &Point,
    delta: &DVector<f64>,
    steps: u64,
    constraint: Constraint<'_>,
    scales: &[f64],
    norm: f64,
    options: &NewtonOptions,
) -> Option<(Point, Vec<f64>, Vec<f64>, f64)> {
    let section = flow.section().index;
    let u = point.to_vector();
    let mut lambda = 1.0;
    for _ in 0..=options.max_halvings {
        let trial = Point::from_vector(
            &u.iter()
                .zip(delta.iter())
                .map(|(a, d)| a + lambda * d)
                .collect::<Vec<_>>(),
        );
        if trial.period > 0.0 {
            if let Ok(trial_end) = run_one(flow, &trial, steps) {
                let r = residual_vector(flow, &trial, &trial_end, constraint, scales);
                let trial_norm = scaled_norm(&r, scales, section);
                if trial_norm < norm {
                    return Some((trial, trial_end, r, trial_norm));
                }
            }
        }
        lambda *= 0.5;
    }
    None
}

/// The end state of the base run of `point`.
fn run_one<F: Flow>(flow: &F, point: &Point, steps: u64) -> Result<Vec<f64>, OrbitError> {
    let mut ends = flow.run(&[point.run(steps)]);
    ends.pop()
        .unwrap_or_else(|| Err("the backend returned no run".to_string()))
        .map_err(|reason| OrbitError::Flow {
            param: point.param,
            reason,
        })
}

/// The residual `(phi - x0, x0[k] - c, constraint)` of `point` whose base run ended at `end`.
fn residual_vector<F: Flow>(
    flow: &F,
    point: &Point,
    end: &[f64],
    constraint: Constraint<'_>,
    scales: &[f64],
) -> Vec<f64> {
    let section = flow.section();
    let mut r: Vec<f64> = end.iter().zip(&point.start).map(|(a, b)| a - b).collect();
    r.push(point.start[section.index] - section.value);
    r.push(match constraint {
        Constraint::FixedParam => 0.0,
        Constraint::Arclength {
            predicted, tangent, ..
        } => point
            .to_vector()
            .iter()
            .zip(predicted)
            .zip(tangent.iter().zip(scales))
            .map(|((u, p), (t, s))| t * (u - p) / s)
            .sum(),
    });
    r
}

/// The residual's 2-norm with each equation in its unknown's scale (the phase equation in
/// that of the section component `section`, the constraint as it is).
fn scaled_norm(residual: &[f64], scales: &[f64], section: usize) -> f64 {
    let n = residual.len() - 2;
    let phase_scale = scales[section];
    residual
        .iter()
        .enumerate()
        .map(|(i, r)| match i {
            i if i < n => (r / scales[i]).powi(2),
            i if i == n => (r / phase_scale).powi(2),
            _ => r * r,
        })
        .sum::<f64>()
        .sqrt()
}

/// The flow linearised about `point` (base run ending at `end`): one batch of the `n`
/// state-perturbed runs and, with `param_column`, the parameter-perturbed one.
pub fn linearize<F: Flow>(
    flow: &F,
    point: &Point,
    end: &[f64],
    steps: u64,
    param_column: bool,
    options: &NewtonOptions,
) -> Result<Linearization, OrbitError> {
    let n = flow.dim();
    let scales = flow.scales();
    let mut runs = Vec::with_capacity(n + 1);
    let mut steps_taken = Vec::with_capacity(n + 1);
    for (j, scale) in scales.iter().enumerate() {
        let mut run = point.run(steps);
        let h = options.fd_step * scale;
        run.start[j] += h;
        steps_taken.push(run.start[j] - point.start[j]);
        runs.push(run);
    }
    if param_column {
        let mut run = point.run(steps);
        run.param += options.fd_step * flow.param_scale();
        steps_taken.push(run.param - point.param);
        runs.push(run);
    }
    let ends = flow.run(&runs);
    let mut columns = Vec::with_capacity(runs.len());
    for (end_j, h) in ends.into_iter().zip(&steps_taken) {
        let end_j = end_j.map_err(|reason| OrbitError::Flow {
            param: point.param,
            reason: format!("perturbed run: {reason}"),
        })?;
        columns.push(
            end_j
                .iter()
                .zip(end)
                .map(|(a, b)| (a - b) / h)
                .collect::<Vec<_>>(),
        );
    }
    let d_param = param_column.then(|| columns.pop()).flatten();
    let monodromy = DMatrix::from_fn(n, n, |i, j| columns[j][i]);
    let d_period = flow
        .field(point.param, end)
        .map_err(|reason| OrbitError::Flow {
            param: point.param,
            reason,
        })?;
    Ok(Linearization {
        monodromy,
        d_period,
        d_param,
    })
}

/// The `(n + 1) x (n + 2)` Jacobian of the orbit and section equations in `u = (x0, T, p)`
/// (the `p` column zero without `dphi/dp`).
pub fn orbit_jacobian<F: Flow>(flow: &F, linearization: &Linearization) -> DMatrix<f64> {
    let n = flow.dim();
    let section = flow.section();
    let mut j = DMatrix::zeros(n + 1, n + 2);
    for r in 0..n {
        for c in 0..n {
            j[(r, c)] = linearization.monodromy[(r, c)] - if r == c { 1.0 } else { 0.0 };
        }
        j[(r, n)] = linearization.d_period[r];
        if let Some(dp) = &linearization.d_param {
            j[(r, n + 1)] = dp[r];
        }
    }
    j[(n, section.index)] = 1.0;
    j
}

/// The square Newton matrix: the orbit Jacobian and the constraint's row.
fn full_jacobian<F: Flow>(
    flow: &F,
    linearization: &Linearization,
    constraint: Constraint<'_>,
    scales: &[f64],
) -> DMatrix<f64> {
    let n = flow.dim();
    let top = orbit_jacobian(flow, linearization);
    let mut j = DMatrix::zeros(n + 2, n + 2);
    j.view_mut((0, 0), (n + 1, n + 2)).copy_from(&top);
    match constraint {
        Constraint::FixedParam => j[(n + 1, n + 1)] = 1.0,
        Constraint::Arclength { tangent, .. } => {
            for c in 0..n + 2 {
                j[(n + 1, c)] = tangent[c] / scales[c];
            }
        }
    }
    j
}
