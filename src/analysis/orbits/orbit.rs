//! One periodic orbit: solved at a fixed parameter value from a guess ([`solve_orbit`]), its
//! Floquet multipliers ([`Floquet`]) and its extremes; and the guess itself, read off a
//! trajectory that has settled on a cycle ([`cycle_guess`]).

use super::flow::{integrate, Flow, FlowRun};
use super::newton::{correct, Constraint, Converged, NewtonOptions, Point};
use super::OrbitError;
use crate::analysis::linear::eigenvalues;
use crate::integrate::Control;
use nalgebra::{Complex, DMatrix};

/// The Floquet multipliers of an orbit: the eigenvalues of its monodromy matrix. One of them
/// is 1 for every periodic orbit of an autonomous system (a shift along the orbit), the
/// "trivial" multiplier, taken here as the one closest to 1; the orbit is stable when all
/// others lie inside the unit circle.
#[derive(Debug, Clone, PartialEq)]
pub struct Floquet {
    /// All multipliers, largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// The multiplier closest to 1.
    pub trivial: Complex<f64>,
    /// The largest modulus among the others (0 for a one-dimensional system).
    pub max_abs: f64,
    pub stable: bool,
}

impl Floquet {
    /// The multipliers of `monodromy`.
    pub fn of(monodromy: &DMatrix<f64>) -> Result<Floquet, OrbitError> {
        let mut multipliers =
            eigenvalues(monodromy).map_err(|e| OrbitError::Multipliers(e.to_string()))?;
        multipliers.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
        let one = Complex::new(1.0, 0.0);
        let trivial_index = (0..multipliers.len())
            .min_by(|&a, &b| {
                (multipliers[a] - one)
                    .norm()
                    .total_cmp(&(multipliers[b] - one).norm())
            })
            .ok_or_else(|| OrbitError::Multipliers("empty monodromy matrix".to_string()))?;
        let max_abs = multipliers
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != trivial_index)
            .map(|(_, m)| m.norm())
            .fold(0.0, f64::max);
        Ok(Floquet {
            trivial: multipliers[trivial_index],
            stable: max_abs < 1.0,
            max_abs,
            multipliers,
        })
    }

    /// Distance of the trivial multiplier from 1 (a check of the monodromy matrix).
    pub fn trivial_error(&self) -> f64 {
        (self.trivial - Complex::new(1.0, 0.0)).norm()
    }
}

/// Largest distance of the trivial multiplier from 1 for a converged solve to count as an
/// orbit (a stationary point has none near 1; a resolved orbit is within ~1e-6).
pub const TRIVIAL_TOLERANCE: f64 = 0.05;

/// A computed periodic orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    pub param: f64,
    pub period: f64,
    /// The start state (on the section).
    pub start: Vec<f64>,
    /// RK4 steps per period.
    pub steps: u64,
    /// Smallest and largest value of the flow's observed component along the orbit.
    pub observed_min: f64,
    pub observed_max: f64,
    pub floquet: Floquet,
    pub newton_iterations: usize,
    /// Scaled residual of the orbit equations.
    pub residual: f64,
}

impl Orbit {
    /// The orbit of a converged Newton solve: extremes and multipliers. A solve that has
    /// collapsed onto a stationary solution (which closes for any period) is an error: no
    /// multiplier lies within [`TRIVIAL_TOLERANCE`] of 1.
    pub fn of<F: Flow>(flow: &F, converged: &Converged) -> Result<Orbit, OrbitError> {
        let p = &converged.point;
        let floquet = Floquet::of(&converged.linearization.monodromy)?;
        if floquet.trivial_error() > TRIVIAL_TOLERANCE {
            return Err(OrbitError::Stationary {
                param: p.param,
                trivial: floquet.trivial_error(),
            });
        }
        let run = FlowRun {
            param: p.param,
            period: p.period,
            steps: converged.steps,
            start: p.start.clone(),
        };
        let (observed_min, observed_max) =
            flow.extremes(&run).map_err(|reason| OrbitError::Flow {
                param: p.param,
                reason,
            })?;
        Ok(Orbit {
            param: p.param,
            period: p.period,
            start: p.start.clone(),
            steps: converged.steps,
            observed_min,
            observed_max,
            floquet,
            newton_iterations: converged.iterations,
            residual: converged.residual,
        })
    }

    /// Peak-to-peak excursion of the observed component.
    pub fn ptp(&self) -> f64 {
        self.observed_max - self.observed_min
    }

    /// The orbit as a Newton point.
    pub fn point(&self) -> Point {
        Point {
            start: self.start.clone(),
            period: self.period,
            param: self.param,
        }
    }
}

/// How far a settled trajectory may still move in one period, as a fraction of its range
/// (Newton removes the rest).
pub const SETTLED_FRACTION: f64 = 0.1;

/// RK4 steps per period for period `period` at `param`: at most the flow's largest step.
pub fn steps_for<F: Flow>(flow: &F, period: f64, param: f64) -> u64 {
    ((period / flow.max_step(param)).ceil() as u64).max(1)
}

/// The orbit through `guess` at the guess's parameter value (single shooting).
pub fn solve_orbit<F: Flow>(
    flow: &F,
    guess: &Point,
    options: &NewtonOptions,
) -> Result<Orbit, OrbitError> {
    Orbit::of(flow, &converge_at(flow, guess, false, options)?)
}

/// Newton at the guess's parameter value with the steps per period of [`steps_for`] (with
/// `param_column`, the linearisation includes `dphi/dp`).
pub fn converge_at<F: Flow>(
    flow: &F,
    guess: &Point,
    param_column: bool,
    options: &NewtonOptions,
) -> Result<Converged, OrbitError> {
    let steps = steps_for(flow, guess.period, guess.param);
    correct(
        flow,
        guess,
        steps,
        Constraint::FixedParam,
        param_column,
        None,
        options,
    )
}

/// A guess of the orbit a trajectory from `start` settles on at `param`: integrated with the
/// flow's largest step for at most `max_time` (until the third crossing), the state and
/// time where the section component falls through the section value are interpolated
/// between steps; the third such crossing is the start, the time since the second the period. The trajectory must
/// have settled: the observed component at the third crossing within
/// [`SETTLED_FRACTION`] of its range over the last period from its value at the second.
pub fn cycle_guess<F: Flow>(
    flow: &F,
    param: f64,
    start: &[f64],
    max_time: f64,
) -> Result<Point, OrbitError> {
    let system = flow
        .system(param)
        .map_err(|reason| OrbitError::Flow { param, reason })?;
    let section = flow.section();
    let h = flow.max_step(param);
    let steps = (max_time / h).ceil().max(1.0) as u64;
    let run = FlowRun {
        param,
        period: steps as f64 * h,
        steps,
        start: start.to_vec(),
    };
    let (mut previous, mut index) = (None::<Vec<f64>>, 0u64);
    let mut crossings: Vec<(f64, Vec<f64>)> = Vec::new();
    let k = flow.observed();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let outcome = integrate(&system, &run, |x| {
        if crossings.len() == 2 {
            (lo, hi) = (lo.min(x[k]), hi.max(x[k]));
        }
        if crossings.len() < 3 {
            if let Some(a) = &previous {
                let (da, db) = (
                    a[section.index] - section.value,
                    x[section.index] - section.value,
                );
                if da > 0.0 && db <= 0.0 {
                    let s = da / (da - db);
                    let state = a.iter().zip(x).map(|(p, q)| p + s * (q - p)).collect();
                    crossings.push(((index as f64 - 1.0 + s) * h, state));
                }
            }
            previous = Some(x.to_vec());
        }
        index += 1;
        match crossings.len() {
            3 => Control::Stop,
            _ => Control::Continue,
        }
    });
    outcome.map_err(|reason| OrbitError::Flow { param, reason })?;
    match crossings.as_slice() {
        [_, (t2, x2), (t3, x3)] => {
            let change = (x3[k] - x2[k]).abs();
            if change > SETTLED_FRACTION * (hi - lo) {
                return Err(OrbitError::BadGuess(format!(
                    "the trajectory at {param} has not settled on a cycle: its observed \
                     component moved by {change:.3e} in the last period, {:.0} % of its range \
                     (it may be dying out)",
                    100.0 * change / (hi - lo)
                )));
            }
            Ok(Point {
                start: x3.clone(),
                period: t3 - t2,
                param,
            })
        }
        _ => Err(OrbitError::BadGuess(format!(
            "no oscillation at {param}: the trajectory crossed the section {} times in {max_time} s \
             (it needs 3); it may have come to rest",
            crossings.len()
        ))),
    }
}
