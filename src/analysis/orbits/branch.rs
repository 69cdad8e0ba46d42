//! Pseudo-arclength continuation of a branch of periodic orbits in the parameter.
//!
//! In scaled unknowns `w = u / s` (`u = (x0, T, p)`, `s` from [`unknown_scales`] with the
//! first orbit's period) each step predicts along the unit tangent of the branch,
//! `w + ds t`, and corrects perpendicular to it ([`Constraint::Arclength`]). The tangent is
//! the null vector of the scaled orbit Jacobian, oriented along the previous one, so the
//! continuation passes folds (where `dp/ds` changes sign: a saddle-node of cycles, one
//! multiplier through +1) without noticing them. The step grows after easy corrections,
//! shrinks after hard ones and is halved after a failure down to `ds_min`, and never moves
//! the parameter by more than `max_param_step`. The corrector starts as a chord method on
//! the previous orbit's linearisation (one run per Newton step); the step grows by 1.5
//! when that sufficed within 4 steps (one batch, at the converged orbit), is kept when one
//! more linearisation was needed and shrinks by 0.7 beyond.
//!
//! The branch ends when the parameter leaves its window, when the orbit's amplitude falls
//! below `min_ptp` (the orbit shrinks into the stationary solution at a Hopf point,
//! estimated from the last two orbits above `min_ptp` by `ptp^2` linear in `p`; the step is
//! halved whenever the amplitude has more than halved, and a step that jumps from above
//! `4 min_ptp` to below `min_ptp` is retried with a quarter of its length), after
//! `max_points`, or
//! when the corrector fails at the smallest step.

use super::flow::Flow;
use super::newton::{
    correct, orbit_jacobian, unknown_scales, Constraint, Converged, NewtonOptions, Point,
};
use super::orbit::{converge_at, steps_for, Orbit};
use super::OrbitError;
use nalgebra::{DMatrix, DVector};

/// Settings of the continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchOptions {
    /// The parameter window `(lo, hi)`; the branch ends where it leaves it.
    pub param_range: (f64, f64),
    /// +1 to start towards larger parameter values, -1 towards smaller.
    pub direction: f64,
    /// First, smallest and largest arclength step (scaled units).
    pub ds: f64,
    pub ds_min: f64,
    pub ds_max: f64,
    /// Largest change of the parameter between two orbits.
    pub max_param_step: f64,
    /// The branch ends at orbits with a smaller peak-to-peak amplitude (the Hopf end).
    pub min_ptp: f64,
    pub max_points: usize,
    pub newton: NewtonOptions,
}

/// A point of the branch: the orbit, its arclength from the first (sum of the scaled chords)
/// and `dp/ds` there (parameter units per unit of scaled arclength).
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    pub orbit: Orbit,
    pub arclength: f64,
    pub dparam_ds: f64,
}

/// Why the continuation ended.
#[derive(Debug, Clone, PartialEq)]
pub enum BranchEnd {
    /// The amplitude fell below `min_ptp`: the branch ends in a Hopf point.
    Hopf,
    /// The parameter left its window.
    LeftWindow,
    MaxPoints,
    /// The corrector failed at the smallest step (the error's text).
    CorrectorFailed(String),
}

impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BranchEnd::Hopf => f.write_str("the amplitude fell below the Hopf-end threshold"),
            BranchEnd::LeftWindow => f.write_str("the speed left its window"),
            BranchEnd::MaxPoints => f.write_str("the largest number of orbits was reached"),
            BranchEnd::CorrectorFailed(why) => {
                write!(f, "the corrector failed at the smallest step: {why}")
            }
        }
    }
}

/// A computed branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub points: Vec<BranchPoint>,
    /// Parameter values of the folds (saddle-nodes of cycles) passed, in branch order.
    pub folds: Vec<f64>,
    /// The Hopf point's parameter, where the branch ended in one.
    pub hopf: Option<f64>,
    pub end: BranchEnd,
}

/// Follows the branch through the orbit near `guess` (corrected first at the guess's
/// parameter), calling `on_point` with every orbit as it is found.
pub fn follow_branch<F: Flow>(
    flow: &F,
    guess: &Point,
    options: &BranchOptions,
    mut on_point: impl FnMut(&BranchPoint),
) -> Result<Branch, OrbitError> {
    let n = flow.dim();
    let first = converge_at(flow, guess, true, &options.newton)?;
    let scales = unknown_scales(flow, first.point.period);
    let mut seed = vec![0.0; n + 2];
    seed[n + 1] = options.direction.signum();
    let mut tangent = null_tangent(flow, &first, &scales, &seed)?;
    let mut current = first;
    let mut points = vec![BranchPoint {
        orbit: Orbit::of(flow, &current)?,
        arclength: 0.0,
        dparam_ds: tangent[n + 1] * scales[n + 1],
    }];
    on_point(&points[0]);
    let mut ds = options.ds.clamp(options.ds_min, options.ds_max);
    let end = loop {
        if points.len() >= options.max_points {
            break BranchEnd::MaxPoints;
        }
        let param_scale = scales[n + 1];
        let ds_param_cap = options.max_param_step / (tangent[n + 1].abs() * param_scale);
        let step = ds.min(ds_param_cap).max(options.ds_min);
        let u = current.point.to_vector();
        let predicted: Vec<f64> = (0..n + 2)
            .map(|j| u[j] + step * tangent[j] * scales[j])
            .collect();
        let guess = Point::from_vector(&predicted);
        let steps = steps_for(flow, guess.period, guess.param);
        let constraint = Constraint::Arclength {
            predicted: &predicted,
            tangent: &tangent,
            period_scale: scales[n],
        };
        let last_ptp = points.last().expect("the first point").orbit.ptp();
        let chord = Some(&current.linearization);
        let outcome = correct(
            flow,
            &guess,
            steps,
            constraint,
            true,
            chord,
            &options.newton,
        )
        .and_then(|next| Ok((Orbit::of(flow, &next)?, next)));
        match outcome {
            Ok((orbit, next)) => {
                let (lo, hi) = options.param_range;
                if !(lo..=hi).contains(&next.point.param) {
                    break BranchEnd::LeftWindow;
                }
                // An orbit below the end amplitude right after a much larger one: the step
                // jumped past the approach to the Hopf point; go back with a quarter of it.
                if orbit.ptp() < options.min_ptp
                    && last_ptp > 4.0 * options.min_ptp
                    && step > options.ds_min
                {
                    ds = (step * 0.25).max(options.ds_min);
                    continue;
                }
                let next_tangent = null_tangent(flow, &next, &scales, &tangent)?;
                let chord = scaled_distance(&u, &next.point.to_vector(), &scales);
                let arclength = points.last().map_or(0.0, |p| p.arclength) + chord;
                points.push(BranchPoint {
                    orbit,
                    arclength,
                    dparam_ds: next_tangent[n + 1] * scales[n + 1],
                });
                on_point(points.last().expect("just pushed"));
                ds = match (next.jacobians, next.iterations) {
                    (1, 0..=4) => (ds * 1.5).min(options.ds_max),
                    (1, _) | (2, _) => ds,
                    _ => (ds * 0.7).max(options.ds_min),
                };
                // Towards a Hopf point the amplitude falls ever faster along the arclength:
                // halve the step whenever it has more than halved, to resolve the end.
                let ptp = points.last().expect("just pushed").orbit.ptp();
                if ptp < 0.5 * last_ptp {
                    ds = (step * 0.5).max(options.ds_min);
                }
                current = next;
                tangent = next_tangent;
                if ptp < options.min_ptp {
                    break BranchEnd::Hopf;
                }
            }
            // Next to the Hopf point the corrector may slide onto the stationary solution.
            Err(OrbitError::Stationary { .. }) if last_ptp <= 4.0 * options.min_ptp => {
                break BranchEnd::Hopf;
            }
            Err(err) => {
                if step <= options.ds_min {
                    break BranchEnd::CorrectorFailed(err.to_string());
                }
                ds = (step * 0.5).max(options.ds_min);
            }
        }
    };
    let folds = folds(&points);
    let hopf = (end == BranchEnd::Hopf)
        .then(|| hopf_estimate(&points, options.min_ptp))
        .flatten();
    Ok(Branch {
        points,
        folds,
        hopf,
        end,
    })
}

/// The unit null vector of the scaled orbit Jacobian at `at`, oriented along `previous`
/// (`[J diag(s); previous] t = [0; 1]`, then normalised).
fn null_tangent<F: Flow>(
    flow: &F,
    at: &Converged,
    scales: &[f64],
    previous: &[f64],
) -> Result<Vec<f64>, OrbitError> {
    let n = flow.dim();
    let j = orbit_jacobian(flow, &at.linearization);
    let mut a = DMatrix::zeros(n + 2, n + 2);
    for r in 0..n + 1 {
        for c in 0..n + 2 {
            a[(r, c)] = j[(r, c)] * scales[c];
        }
    }
    for c in 0..n + 2 {
        a[(n + 1, c)] = previous[c];
    }
    let mut rhs = DVector::zeros(n + 2);
    rhs[n + 1] = 1.0;
    let t = a
        .lu()
        .solve(&rhs)
        .filter(|t| t.iter().all(|v| v.is_finite()) && t.norm() > 0.0)
        .ok_or(OrbitError::Singular {
            param: at.point.param,
            iteration: at.iterations,
        })?;
    let norm = t.norm();
    Ok(t.iter().map(|v| v / norm).collect())
}

/// The distance between two unknown vectors in scaled units.
fn scaled_distance(a: &[f64], b: &[f64], scales: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(scales)
        .map(|((a, b), s)| ((a - b) / s).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The folds of a branch: where `dp/ds` changes sign between two orbits, the extreme of
/// the cubic Hermite interpolant of `p(s)` through them (values and slopes).
fn folds(points: &[BranchPoint]) -> Vec<f64> {
    points
        .windows(2)
        .filter(|w| w[0].dparam_ds * w[1].dparam_ds < 0.0)
        .map(|w| hermite_extreme(&w[0], &w[1]))
        .collect()
}

/// The extreme value of the cubic with values `p` and slopes `dp/ds` of `a` and `b` at
/// their arclengths, between them (the slopes have opposite signs, so there is one).
fn hermite_extreme(a: &BranchPoint, b: &BranchPoint) -> f64 {
    let length = b.arclength - a.arclength;
    let (p0, p1) = (a.orbit.param, b.orbit.param);
    let (m0, m1) = (a.dparam_ds * length, b.dparam_ds * length);
    // p(t) = h00 p0 + h10 m0 + h01 p1 + h11 m1 on t in [0, 1]; p'(t) = c2 t^2 + c1 t + c0.
    let c2 = 6.0 * p0 + 3.0 * m0 - 6.0 * p1 + 3.0 * m1;
    let c1 = -6.0 * p0 - 4.0 * m0 + 6.0 * p1 - 2.0 * m1;
    let c0 = m0;
    let roots = if c2.abs() < 1e-14 * (c1.abs() + c0.abs()) {
        vec![-c0 / c1]
    } else {
        let disc = (c1 * c1 - 4.0 * c2 * c0).max(0.0).sqrt();
        vec![(-c1 + disc) / (2.0 * c2), (-c1 - disc) / (2.0 * c2)]
    };
    let t = roots
        .into_iter()
        .find(|t| (0.0..=1.0).contains(t))
        .unwrap_or(0.5);
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * p0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * p1
        + (t3 - t2) * m1
}

/// The Hopf point from the last two orbits of a branch shrinking into it that are still
/// above `min_ptp` (the one below may have collapsed onto the stationary solution, which
/// closes for any period): `ptp^2` is linear in the parameter near a Hopf point.
fn hopf_estimate(points: &[BranchPoint], min_ptp: f64) -> Option<f64> {
    let above: Vec<&BranchPoint> = points.iter().filter(|p| p.orbit.ptp() >= min_ptp).collect();
    let [.., a, b] = above.as_slice() else {
        return None;
    };
    let (pa, pb) = (a.orbit.ptp().powi(2), b.orbit.ptp().powi(2));
    if pa <= pb || pa.is_nan() || pb.is_nan() {
        return None;
    }
    let (va, vb) = (a.orbit.param, b.orbit.param);
    Some(vb - pb * (vb - va) / (pb - pa))
}
